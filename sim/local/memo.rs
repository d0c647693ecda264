//! The memos of local products: LiDAR sweeps per CAV in stamp order, front ends per (CAV,
//! stamp). Both are safe to share between runs on several threads; what they return does not
//! depend on which run asked first.

use crate::kernel::{RngStreams, StreamRng};
use crate::sensors::{DriftStreams, LidarSweep, SweepStats};
use crate::world::scene::PointLabel;
use slammot_algos::perception::FrontEnd;
use slammot_algos::PointCloud;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock};

/// A LiDAR sweep as the run uses it: the cloud shared, the labels counted.
#[derive(Debug, Clone)]
pub struct SweepProduct {
    pub cloud: Arc<PointCloud>,
    pub stats: SweepStats,
    /// Points labelled ground, static object and vehicle.
    pub ground_hits: usize,
    pub static_hits: usize,
    pub vehicle_hits: usize,
}

impl SweepProduct {
    pub fn new(s: LidarSweep) -> Self {
        let count = |f: fn(&PointLabel) -> bool| s.labels.iter().filter(|l| f(l)).count();
        let ground_hits = count(|l| matches!(l, PointLabel::Ground));
        let static_hits = count(|l| matches!(l, PointLabel::Static { .. }));
        let vehicle_hits = count(|l| matches!(l, PointLabel::Vehicle { .. }));
        Self { cloud: Arc::new(s.cloud), stats: s.stats, ground_hits, static_hits, vehicle_hits }
    }

    fn bytes(&self) -> usize {
        self.cloud.points.len() * std::mem::size_of::<slammot_algos::LidarPoint>()
    }
}

/// The random streams of one CAV's LiDAR: "lidar" (dropout, range noise) and the drift
/// effects' own streams ("lidar.mixed_pixel", "lidar.column_jitter", "lidar.sweep_stamp"),
/// so that switching one effect off does not shift the draws of the others.
pub struct SweepRngs {
    pub lidar: StreamRng,
    pub drift: DriftStreams<StreamRng>,
}

impl SweepRngs {
    pub fn new(streams: &RngStreams, vehicle: u64) -> Self {
        Self {
            lidar: streams.stream(vehicle, "lidar"),
            drift: DriftStreams {
                mixed_pixel: streams.stream(vehicle, "lidar.mixed_pixel"),
                column_jitter: streams.stream(vehicle, "lidar.column_jitter"),
                sweep_stamp: streams.stream(vehicle, "lidar.sweep_stamp"),
            },
        }
    }
}

/// One CAV's sweeps: its LiDAR streams and, when retained, every sweep produced so far.
struct Producer {
    rng: SweepRngs,
    sweeps: Vec<(u64, Arc<SweepProduct>)>,
    last_stamp_ns: Option<u64>,
}

/// LiDAR sweeps of every CAV, produced in stamp order with the CAV's own stream.
pub struct SweepMemo {
    producers: Vec<Mutex<Producer>>,
    retain: bool,
}

impl SweepMemo {
    /// One producer per CAV in `vehicles` (world vehicle ids, in CAV order).
    pub fn new(streams: &RngStreams, vehicles: &[usize], retain: bool) -> Self {
        let producers = vehicles
            .iter()
            .map(|&v| {
                Mutex::new(Producer {
                    rng: SweepRngs::new(streams, v as u64),
                    sweeps: Vec::new(),
                    last_stamp_ns: None,
                })
            })
            .collect();
        Self { producers, retain }
    }

    /// The sweep of CAV `cav` starting at `stamp_ns`: the memoized one, or `produce` run with the
    /// CAV's LiDAR stream. Every run asks for the same stamps in increasing order; `None` when
    /// a stamp is asked out of that order (a caller's error) or `cav` is unknown.
    pub fn get(
        &self,
        cav: usize,
        stamp_ns: u64,
        produce: impl FnOnce(&mut SweepRngs) -> LidarSweep,
    ) -> Option<Arc<SweepProduct>> {
        let mut p = self.producers.get(cav)?.lock().unwrap_or_else(|e| e.into_inner());
        if let Ok(i) = p.sweeps.binary_search_by_key(&stamp_ns, |(s, _)| *s) {
            return Some(p.sweeps[i].1.clone());
        }
        if p.last_stamp_ns.is_some_and(|last| stamp_ns <= last) {
            return None;
        }
        let product = Arc::new(SweepProduct::new(produce(&mut p.rng)));
        p.last_stamp_ns = Some(stamp_ns);
        if self.retain {
            p.sweeps.push((stamp_ns, product.clone()));
        }
        Some(product)
    }

    /// Drops the sweeps that start before `before_ns` (no run will ask for them again: every
    /// run of the key has passed that time). The streams stay where they are.
    pub fn evict_before(&self, before_ns: u64) {
        for p in &self.producers {
            let mut p = p.lock().unwrap_or_else(|e| e.into_inner());
            p.sweeps.retain(|(stamp, _)| *stamp >= before_ns);
        }
    }

    pub fn retained_bytes(&self) -> usize {
        self.producers
            .iter()
            .map(|p| {
                let p = p.lock().unwrap_or_else(|e| e.into_inner());
                p.sweeps.iter().map(|(_, s)| s.bytes()).sum::<usize>()
            })
            .sum()
    }
}

type Cell = Arc<OnceLock<Arc<FrontEnd>>>;

/// Front ends per (CAV, sweep stamp).
#[derive(Default)]
pub struct FrontEndMemo {
    cells: Mutex<BTreeMap<(u32, u64), Cell>>,
    retain: bool,
}

impl FrontEndMemo {
    pub fn new(retain: bool) -> Self {
        Self { cells: Mutex::new(BTreeMap::new()), retain }
    }

    /// The front end of CAV `cav`'s sweep `stamp_ns`: memoized, or `compute()` (once, even
    /// when several runs ask at the same time).
    pub fn get(
        &self,
        cav: u32,
        stamp_ns: u64,
        compute: impl FnOnce() -> FrontEnd,
    ) -> Arc<FrontEnd> {
        if !self.retain {
            return Arc::new(compute());
        }
        let cell: Cell = {
            let mut cells = self.cells.lock().unwrap_or_else(|e| e.into_inner());
            cells.entry((cav, stamp_ns)).or_default().clone()
        };
        cell.get_or_init(|| Arc::new(compute())).clone()
    }

    /// Drops the front ends of sweeps that start before `before_ns` (one asked for again would be
    /// recomputed, identically).
    pub fn evict_before(&self, before_ns: u64) {
        let mut cells = self.cells.lock().unwrap_or_else(|e| e.into_inner());
        cells.retain(|(_, stamp), _| *stamp >= before_ns);
    }

    pub fn retained_bytes(&self) -> usize {
        let cells = self.cells.lock().unwrap_or_else(|e| e.into_inner());
        cells.values().filter_map(|c| c.get()).map(|f| front_end_bytes(f)).sum()
    }
}

fn front_end_bytes(f: &FrontEnd) -> usize {
    f.features.data.len() * 4
        + f.features.present.len()
        + f.confidence.len() * 4
        + f.request.len() * 4
        + f.dynamic.cells.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;
    use std::cell::Cell;

    /// A "sweep" whose point count is the stream's next draw: shows which stream state made it.
    fn sweep_from(rng: &mut StreamRng) -> LidarSweep {
        let mut s = LidarSweep::default();
        let n = rng.gen_range(1..50usize);
        s.cloud.points = vec![slammot_algos::LidarPoint::default(); n];
        s
    }

    #[test]
    fn sweeps_come_in_stamp_order_from_the_cav_stream_whoever_asks() {
        let streams = RngStreams::new(3);
        let (shared, alone) =
            (SweepMemo::new(&streams, &[4, 9], true), SweepMemo::new(&streams, &[4, 9], false));
        let calls = Cell::new(0);
        let produce = |rng: &mut SweepRngs| {
            calls.set(calls.get() + 1);
            sweep_from(&mut rng.lidar)
        };
        let len = |m: &SweepMemo, cav, t| m.get(cav, t, produce).map(|s| s.cloud.len());
        let first: Vec<_> = [10, 20, 30].iter().map(|&t| len(&shared, 0, t)).collect();
        // A second run asking for the same stamps gets the same sweeps without producing them.
        let again: Vec<_> = [10, 20, 30].iter().map(|&t| len(&shared, 0, t)).collect();
        assert_eq!((first.clone(), calls.get()), (again, 3));
        // Unshared sweeps are the same (the same stream, in the same order) but not kept.
        let fresh: Vec<_> = [10, 20, 30].iter().map(|&t| len(&alone, 0, t)).collect();
        assert_eq!(first, fresh);
        assert_eq!(len(&alone, 0, 20), None, "a stamp before the last one is refused");
        assert_eq!(len(&shared, 7, 10), None, "an unknown CAV is refused");
        // Another CAV has its own stream.
        assert!(len(&shared, 1, 10).is_some());
        shared.evict_before(25);
        assert_eq!(len(&shared, 0, 20), None, "an evicted stamp is not produced again");
        assert_eq!(len(&shared, 0, 30), first[2]);
    }

    #[test]
    fn front_ends_are_computed_once_when_retained() {
        let calls = Cell::new(0);
        let compute = || {
            calls.set(calls.get() + 1);
            let g = slammot_algos::perception::BevGrid::square_51_2m();
            FrontEnd {
                features: slammot_algos::perception::FeatureMap::zeros(g, 1),
                confidence: Vec::new(),
                dynamic: slammot_algos::perception::BinaryMask::new(0, 0),
                request: Vec::new(),
                detections: Vec::new(),
            }
        };
        let memo = FrontEndMemo::new(true);
        memo.get(0, 10, compute);
        memo.get(0, 10, compute);
        memo.get(1, 10, compute);
        assert_eq!(calls.get(), 2);
        memo.evict_before(11);
        memo.get(0, 10, compute);
        assert_eq!(calls.get(), 3, "an evicted front end is computed again");
        let alone = FrontEndMemo::new(false);
        alone.get(0, 10, compute);
        alone.get(0, 10, compute);
        assert_eq!(calls.get(), 5);
    }
}
