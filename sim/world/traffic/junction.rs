//! Right of way at conflict zones.
//!
//! Rule (documented in `scenarios/README.md`): the conflict zones a route passes are chained
//! into groups (zones closer than a vehicle length plus margins form one group, so a vehicle
//! never has to wait between them). Before entering a group a vehicle must hold a claim on
//! all its zone sides. A claim is granted, atomically, only if
//! 1. the vehicle is first in line (no other body between it and the group),
//! 2. no other vehicle holds a claim on, or has its body in, a partner side of the group,
//! 3. no vehicle on a partner lane of strictly higher `priority` reaches its side within
//!    `yield_gap_s` (equal priorities: first come, first served, in order of distance),
//! 4. there is room to leave: no stopped vehicle just after the group.
//!
//! A vehicle without a claim stops before the group (IDM against a standing obstacle at the
//! group start minus the margin). Claims are released once the rear has left the group. A
//! granted vehicle can always drive through, so claims are always released again.

use super::bodies::Bodies;
use crate::world::conflict::ZoneSide;
use crate::world::lane::LaneGeom;
use crate::world::route::Route;

/// A group of zone sides along one route, in route coordinates [m].
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub sides: Vec<usize>,
    pub start_m: f64,
    pub end_m: f64,
    /// Priority of the lane of the first side.
    pub priority: i32,
}

/// Route coordinates of every zone side a route passes, with the side index.
pub fn route_sides(route: &Route, sides: &[ZoneSide]) -> Vec<(usize, f64, f64)> {
    let mut out: Vec<(usize, f64, f64)> = sides
        .iter()
        .enumerate()
        .filter_map(|(i, z)| route.offset_of(z.lane).map(|o| (i, o + z.lo_m, o + z.hi_m)))
        .collect();
    out.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    out
}

/// Chains the zones of a route into groups: zones whose gap is below `chain_gap_m` join.
pub fn groups(
    route: &Route,
    sides: &[ZoneSide],
    geoms: &[LaneGeom],
    chain_gap_m: f64,
) -> Vec<Group> {
    let mut out: Vec<Group> = Vec::new();
    for (i, lo, hi) in route_sides(route, sides) {
        match out.last_mut() {
            Some(g) if lo <= g.end_m + chain_gap_m => {
                g.sides.push(i);
                g.end_m = g.end_m.max(hi);
            }
            _ => out.push(Group {
                sides: vec![i],
                start_m: lo,
                end_m: hi,
                priority: geoms[sides[i].lane].priority,
            }),
        }
    }
    out
}

/// Who holds claims on which side.
#[derive(Debug, Clone, Default)]
pub struct Claims {
    holders: Vec<Vec<usize>>,
}

impl Claims {
    pub fn new(n_sides: usize) -> Self {
        Self { holders: vec![Vec::new(); n_sides] }
    }

    pub fn claimed_by_other(&self, side: usize, me: usize) -> bool {
        self.holders[side].iter().any(|&h| h != me)
    }

    pub fn grant(&mut self, group: &Group, me: usize) {
        for &s in &group.sides {
            if !self.holders[s].contains(&me) {
                self.holders[s].push(me);
            }
        }
    }

    pub fn release(&mut self, group: &Group, me: usize) {
        for &s in &group.sides {
            self.holders[s].retain(|&h| h != me);
        }
    }
}

/// What the grant test needs to know about the other vehicles.
pub struct Others<'a> {
    pub bodies: &'a Bodies,
    pub claims: &'a Claims,
    /// Per vehicle: None if not driving, else (route coordinate of the front, speed).
    pub fronts: &'a [Option<(f64, f64)>],
    pub routes: &'a [Route],
    pub lane_priority: &'a [i32],
}

/// Conditions 2 and 3 of the rule: whether `group` may be granted to `me` as far as other
/// lanes are concerned. `check_priority` is off for a vehicle already inside the group.
pub fn partners_clear(
    me: usize,
    group: &Group,
    sides: &[ZoneSide],
    o: &Others<'_>,
    margin_m: f64,
    yield_gap_s: f64,
    check_priority: bool,
) -> bool {
    for &s in &group.sides {
        let p = sides[s].partner;
        let z = &sides[p];
        if o.claims.claimed_by_other(p, me)
            || o.bodies.occupied_by_other(z.lane, z.lo_m - margin_m, z.hi_m + margin_m, me)
        {
            return false;
        }
        if !check_priority || o.lane_priority[z.lane] <= o.lane_priority[sides[s].lane] {
            continue;
        }
        for (u, f) in o.fronts.iter().enumerate() {
            let (Some((front, v)), Some(off)) = (f, o.routes[u].offset_of(z.lane)) else {
                continue;
            };
            let dist = off + z.lo_m - margin_m - front;
            if u != me && dist > -1e-9 && dist < v.max(0.1) * yield_gap_s {
                return false;
            }
        }
    }
    true
}
