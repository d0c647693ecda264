//! Where vehicle bodies are on the lanes at one step, and leader search along a route.

use crate::world::lane::LaneGeom;
use crate::world::route::Route;

/// One piece of a vehicle body on one lane: arc-length interval [lo, hi] [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub vehicle: usize,
    pub lo_m: f64,
    pub hi_m: f64,
}

/// Body pieces by lane.
#[derive(Debug, Clone, Default)]
pub struct Bodies {
    pub by_lane: Vec<Vec<Piece>>,
}

impl Bodies {
    pub fn new(n_lanes: usize) -> Self {
        Self { by_lane: vec![Vec::new(); n_lanes] }
    }

    /// Records the body of `vehicle` covering route interval [rear, front].
    pub fn add(&mut self, vehicle: usize, route: &Route, rear: f64, front: f64, g: &[LaneGeom]) {
        for (lane, lo_m, hi_m) in route.pieces(rear, front, g) {
            self.by_lane[lane].push(Piece { vehicle, lo_m, hi_m });
        }
    }

    /// Whether a vehicle other than `me` has a body piece overlapping [lo, hi] on `lane`.
    pub fn occupied_by_other(&self, lane: usize, lo: f64, hi: f64, me: usize) -> bool {
        self.by_lane[lane].iter().any(|p| p.vehicle != me && p.lo_m <= hi && p.hi_m >= lo)
    }

    /// Nearest body of another vehicle ahead of route coordinate `front` along `route`, within
    /// `horizon_m`: (vehicle, route coordinate of its rear).
    pub fn leader(
        &self,
        me: usize,
        route: &Route,
        front: f64,
        horizon_m: f64,
    ) -> Option<(usize, f64)> {
        let (k0, _) = route.locate(front);
        let mut best: Option<(usize, f64)> = None;
        for k in k0..route.lanes.len() {
            let o = route.offsets_m[k];
            if o > front + horizon_m {
                break;
            }
            for p in &self.by_lane[route.lanes[k]] {
                let rear = o + p.lo_m;
                // Pieces that reach back behind our front belong to ourselves or to a vehicle
                // beside us on a merge/diverge; those are handled by conflict zones.
                if p.vehicle != me && rear >= front - 1e-9 && best.is_none_or(|b| rear < b.1) {
                    best = Some((p.vehicle, rear));
                }
            }
            if best.is_some() {
                break;
            }
        }
        best.filter(|b| b.1 - front <= horizon_m)
    }
}
