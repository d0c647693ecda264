//! The consistency checks, one per registry name.

#[cfg(test)]
use super::BeaconTrack;
use super::{Claim, ConsistencyCheck, FreeSpace, FreeSpaceParams, Timing, Verdict};
use crate::perception::Detection;
use crate::{OrientedBox, PointCloud, Pose2};
use serde::{Deserialize, Serialize};

/// The registry of checks (`[defences] checks = [...]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckKind {
    /// The claimed pose against the neighbour's beacon track and the ego's view of its body.
    Pose,
    /// The objects the neighbour's data claims against the ego's own free space.
    FreeSpace,
    /// The claimed stamps against the ego's frames and the arrival times.
    Time,
}

impl CheckKind {
    pub const ALL: [CheckKind; 3] = [CheckKind::Pose, CheckKind::FreeSpace, CheckKind::Time];

    pub fn name(self) -> &'static str {
        match self {
            CheckKind::Pose => "pose",
            CheckKind::FreeSpace => "free-space",
            CheckKind::Time => "time",
        }
    }
}

/// Thresholds of the checks. Each is a physical tolerance, stated with its reason.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CheckParams {
    pub free_space: FreeSpaceParams,
    /// The claimed body is shrunk by this on every side before it is compared with the ego's
    /// free space (box fits and the neighbour's own motion within a frame) [m].
    pub body_shrink_m: f64,
    /// A claimed body more free than this (of its cells the ego observed) is inconsistent.
    pub body_free_fraction: f64,
    /// Fewest observed cells (of a body, of an object) a check judges.
    pub min_cells: usize,
    /// The claimed position may differ from the beacon track by this, plus the speed times
    /// `sweep_offset_s` [m].
    pub beacon_tolerance_m: f64,
    /// The claimed heading may differ from the beacon's by this [rad].
    pub beacon_yaw_tolerance_rad: f64,
    /// The largest time between a neighbour's sweep start and the ego's (one frame, plus the
    /// beacon period's half) [s].
    pub sweep_offset_s: f64,
    /// An obstacle point conflicts with the ego's view when its cell and every cell within this
    /// many cells are free (registration error, one frame of motion).
    pub tolerance_cells: usize,
    /// An object with more of its observed points conflicting than this is inconsistent.
    pub object_conflict_fraction: f64,
    /// A message whose stamp is older than its arrival by more than this is stale [ms] (sweep,
    /// processing and the channel's deadline).
    pub max_latency_ms: f64,
}

impl Default for CheckParams {
    fn default() -> Self {
        Self {
            free_space: FreeSpaceParams::default(),
            body_shrink_m: 0.4,
            body_free_fraction: 0.5,
            min_cells: 4,
            beacon_tolerance_m: 1.5,
            beacon_yaw_tolerance_rad: 0.2,
            sweep_offset_s: 0.15,
            tolerance_cells: 1,
            object_conflict_fraction: 0.6,
            max_latency_ms: 500.0,
        }
    }
}

impl CheckParams {
    /// A message of what is wrong, naming the key.
    pub fn validate(&self) -> Result<(), String> {
        let f = &self.free_space;
        let in_range = |name: &str, v: f64, lo: f64, hi: f64, unit: &str| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(format!("{name} = {v} must be within {lo}..={hi}{unit}"))
            }
        };
        in_range("body_shrink_m", self.body_shrink_m, 0.0, 2.0, " m")?;
        in_range("body_free_fraction", self.body_free_fraction, 0.0, 1.0, "")?;
        in_range("beacon_tolerance_m", self.beacon_tolerance_m, 0.0, 100.0, " m")?;
        in_range("beacon_yaw_tolerance_rad", self.beacon_yaw_tolerance_rad, 0.0, 3.2, " rad")?;
        in_range("sweep_offset_s", self.sweep_offset_s, 0.0, 10.0, " s")?;
        in_range("object_conflict_fraction", self.object_conflict_fraction, 0.0, 1.0, "")?;
        in_range("max_latency_ms", self.max_latency_ms, 0.0, 60_000.0, " ms")?;
        in_range("free_space.band_min_m", f.band_min_m, 0.0, 5.0, " m")?;
        in_range("free_space.band_max_m", f.band_max_m, f.band_min_m, 5.0, " m")?;
        in_range("free_space.obstacle_min_m", f.obstacle_min_m, 0.0, 10.0, " m")?;
        in_range("free_space.obstacle_max_m", f.obstacle_max_m, f.obstacle_min_m, 10.0, " m")?;
        in_range("free_space.end_clearance_m", f.end_clearance_m, 0.0, 10.0, " m")?;
        if self.min_cells == 0 || self.min_cells > 10_000 {
            return Err(format!("min_cells = {} must be within 1..=10000", self.min_cells));
        }
        if self.tolerance_cells > 10 {
            return Err(format!(
                "tolerance_cells = {} must be within 0..=10",
                self.tolerance_cells
            ));
        }
        Ok(())
    }
}

/// The check of `kind` with `params`.
pub fn check(kind: CheckKind, params: CheckParams) -> Box<dyn ConsistencyCheck + Send + Sync> {
    match kind {
        CheckKind::Pose => Box::new(PoseCheck { params }),
        CheckKind::FreeSpace => Box::new(FreeSpaceCheck { params }),
        CheckKind::Time => Box::new(TimeCheck { params }),
    }
}

/// `pose`: the claimed pose must agree with the neighbour's beacon track (within the distance it
/// can drive in one sweep offset), and its claimed body must not lie in cells the ego's beams
/// crossed unobstructed. Value: the beacon gap [m] when the beacon decides, else the body's
/// free fraction.
pub struct PoseCheck {
    pub params: CheckParams,
}

impl ConsistencyCheck for PoseCheck {
    fn kind(&self) -> CheckKind {
        CheckKind::Pose
    }

    fn judge(&self, free: &FreeSpace, claim: &Claim) -> Verdict {
        let p = &self.params;
        let Some(claimed) = claim.sender_in_ego else { return Verdict::Unknown };
        let beacon = claim.beacon.map(|b| {
            let gap_m = (claimed.x_m - b.pose_in_ego.x_m).hypot(claimed.y_m - b.pose_in_ego.y_m);
            let yaw = crate::geometry::wrap_angle(claimed.yaw_rad - b.pose_in_ego.yaw_rad).abs();
            let off = gap_m > p.beacon_tolerance_m + b.speed_mps * p.sweep_offset_s
                || yaw > p.beacon_yaw_tolerance_rad;
            (gap_m, off)
        });
        if let Some((gap_m, true)) = beacon {
            return Verdict::Inconsistent { value: gap_m };
        }
        let body = claim.sender_size_m.and_then(|[l, w]| {
            let b = OrientedBox::new(
                claimed.x_m,
                claimed.y_m,
                claimed.yaw_rad,
                (l - 2.0 * p.body_shrink_m).max(free.grid.cell_m),
                (w - 2.0 * p.body_shrink_m).max(free.grid.cell_m),
            );
            let (mut observed, mut free_cells) = (0usize, 0usize);
            for q in box_interior(&b, free.grid.cell_m) {
                match free.state_at(q) {
                    super::CellState::Unknown => {}
                    super::CellState::Free => {
                        observed += 1;
                        free_cells += 1;
                    }
                    super::CellState::Occupied => observed += 1,
                }
            }
            (observed >= p.min_cells).then(|| free_cells as f64 / observed as f64)
        });
        match (body, beacon) {
            (Some(f), _) if f > p.body_free_fraction => Verdict::Inconsistent { value: f },
            (Some(f), _) => Verdict::Consistent { value: f },
            (None, Some((gap_m, _))) => Verdict::Consistent { value: gap_m },
            (None, None) => Verdict::Unknown,
        }
    }
}

/// `free-space`: an object the neighbour's data claims must not lie where the ego's beams
/// passed unobstructed. Value: the number of conflicting objects.
pub struct FreeSpaceCheck {
    pub params: CheckParams,
}

impl ConsistencyCheck for FreeSpaceCheck {
    fn kind(&self) -> CheckKind {
        CheckKind::FreeSpace
    }

    fn judge(&self, free: &FreeSpace, claim: &Claim) -> Verdict {
        let p = &self.params;
        let (mut judged, mut conflicting) = (0usize, 0usize);
        for object in &claim.objects_m {
            let observed: Vec<&[f64; 2]> = (object.iter())
                .filter(|q| free.state_at(**q) != super::CellState::Unknown)
                .collect();
            if observed.len() < p.min_cells {
                continue;
            }
            judged += 1;
            let conflicts = observed.iter().filter(|q| free.free_around(***q, p.tolerance_cells));
            let nc = conflicts.count();
            if nc as f64 > p.object_conflict_fraction * observed.len() as f64 {
                conflicting += 1;
            }
        }
        match (judged, conflicting) {
            (0, _) => Verdict::Unknown,
            (_, 0) => Verdict::Consistent { value: 0.0 },
            (_, n) => Verdict::Inconsistent { value: n as f64 },
        }
    }
}

/// `time`: a stamp must be one of the ego's frames when it answers one, must not lie after its
/// arrival, and must not be older than `max_latency_ms`. Value: the largest offset [s].
pub struct TimeCheck {
    pub params: CheckParams,
}

impl TimeCheck {
    fn wrong(&self, t: &Timing) -> bool {
        let max_ns = (self.params.max_latency_ms * 1e6) as u64;
        t.known_frame == Some(false)
            || t.claimed_stamp_ns > t.arrival_ns
            || t.arrival_ns - t.claimed_stamp_ns > max_ns
    }
}

impl ConsistencyCheck for TimeCheck {
    fn kind(&self) -> CheckKind {
        CheckKind::Time
    }

    fn judge(&self, _free: &FreeSpace, claim: &Claim) -> Verdict {
        if claim.timings.is_empty() {
            return Verdict::Unknown;
        }
        let value = (claim.timings.iter())
            .map(|t| (t.arrival_ns as f64 - t.claimed_stamp_ns as f64).abs() * 1e-9)
            .fold(0.0, f64::max);
        if claim.timings.iter().any(|t| self.wrong(t)) {
            Verdict::Inconsistent { value }
        } else {
            Verdict::Consistent { value }
        }
    }
}

/// Points on a `step_m` lattice inside `b`.
fn box_interior(b: &OrientedBox, step_m: f64) -> Vec<[f64; 2]> {
    let (nl, nw) = ((b.length_m / step_m).ceil() as i64, (b.width_m / step_m).ceil() as i64);
    let pose = b.pose();
    let mut out = Vec::new();
    for i in 0..nl.max(1) {
        for j in 0..nw.max(1) {
            let u = -0.5 * b.length_m + (i as f64 + 0.5) * b.length_m / nl.max(1) as f64;
            let v = -0.5 * b.width_m + (j as f64 + 0.5) * b.width_m / nw.max(1) as f64;
            out.push(pose.transform_point([u, v]));
        }
    }
    out
}

/// The objects of a feature map (cells whose obstacle points lie mostly at car-body height,
/// grouped by 8-connectivity) in the ego frame: each cell's obstacle points' mean position,
/// moved by `sender_in_ego`. Tree crowns and other overhangs are left out: the ego's beams pass
/// under them, so they would contradict its free space without anything being wrong.
pub fn objects_from_features(
    map: &crate::bev::FeatureMap,
    sender_in_ego: &Pose2,
) -> Vec<Vec<[f64; 2]>> {
    use crate::perception::encoder::{
        CH_BAND_FRACTION, CH_LOG_OBSTACLE, CH_OFFSET_X, CH_OFFSET_Y, CH_TALL_FRACTION,
    };
    let g = &map.grid;
    let obstacle: Vec<bool> = (0..map.num_cells())
        .map(|i| {
            let f = map.cell(i);
            map.present[i]
                && f[CH_LOG_OBSTACLE] > 0.0
                && f[CH_BAND_FRACTION] >= 0.5
                && f[CH_TALL_FRACTION] < 0.5
        })
        .collect();
    let cell_point = |i: usize| {
        let c = g.centre_of_index(i);
        let f = map.cell(i);
        sender_in_ego.transform_point([c[0] + f[CH_OFFSET_X] as f64, c[1] + f[CH_OFFSET_Y] as f64])
    };
    crate::bev::components_8(g.rows(), g.cols(), &obstacle)
        .into_iter()
        .map(|comp| comp.into_iter().map(|i| cell_point(i as usize)).collect())
        .collect()
}

/// The objects of a list of boxes: each box's outline sampled every `step_m`, in the ego frame.
pub fn objects_from_boxes(
    boxes: &[Detection],
    sender_in_ego: &Pose2,
    step_m: f64,
) -> Vec<Vec<[f64; 2]>> {
    boxes.iter().map(|d| box_interior(&d.bbox.transformed(sender_in_ego), step_m)).collect()
}

/// The objects of a raw cloud: its obstacle points binned into `grid` (the sender's frame),
/// grouped as a feature map's cells are.
pub fn objects_from_cloud(
    cloud: &PointCloud,
    sender_in_ego: &Pose2,
    grid: crate::bev::BevGrid,
    sensor_height_m: f64,
    p: &FreeSpaceParams,
) -> Vec<Vec<[f64; 2]>> {
    use crate::perception::encoder::{CH_BAND_FRACTION, CH_LOG_OBSTACLE};
    let mut map = crate::bev::FeatureMap::empty(grid, crate::perception::NUM_CHANNELS);
    for pt in &cloud.points {
        let h = pt.z_m as f64 + sensor_height_m;
        if !(p.obstacle_min_m..=p.obstacle_max_m).contains(&h) {
            continue;
        }
        if let Some(i) = grid.index_of(pt.x_m as f64, pt.y_m as f64) {
            map.present[i] = true;
            map.cell_mut(i)[CH_LOG_OBSTACLE] = 1.0;
            map.cell_mut(i)[CH_BAND_FRACTION] = 1.0;
        }
    }
    objects_from_features(&map, sender_in_ego)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bev::BevGrid;
    use crate::LidarPoint;

    /// The ego's sweep: ground returns fanning out ahead to 30 m, and a car's side at 10 m
    /// to the left (obstacle returns), so the road ahead is free and the car's cells occupied.
    fn ego_view() -> FreeSpace {
        let mut points = Vec::new();
        for i in 0..400 {
            let a = -0.6 + 1.2 * i as f64 / 400.0;
            points.push(LidarPoint {
                x_m: (30.0 * a.cos()) as f32,
                y_m: (30.0 * a.sin()) as f32,
                z_m: -1.9,
                intensity: 0.3,
                time_offset_s: 0.0,
            });
        }
        for i in 0..20 {
            points.push(LidarPoint {
                x_m: 8.0 + 0.2 * i as f32,
                y_m: 9.0,
                z_m: -1.0,
                intensity: 0.3,
                time_offset_s: 0.0,
            });
        }
        let cloud = PointCloud { stamp_ns: 0, points };
        FreeSpace::from_cloud(&cloud, BevGrid::square_51_2m(), 1.9, &FreeSpaceParams::default())
    }

    fn car_at(x: f64, y: f64) -> Vec<[f64; 2]> {
        box_interior(&OrientedBox::new(x, y, 0.0, 4.0, 1.6), 0.4)
    }

    #[test]
    fn an_object_claimed_on_the_free_road_is_inconsistent_and_one_on_a_seen_car_is_not() {
        let free = ego_view();
        let check = FreeSpaceCheck { params: CheckParams::default() };
        let phantom = Claim { objects_m: vec![car_at(12.0, 0.0)], ..Claim::default() };
        assert!(check.judge(&free, &phantom).is_inconsistent());
        let real = Claim { objects_m: vec![car_at(10.0, 9.6)], ..Claim::default() };
        assert!(!check.judge(&free, &real).is_inconsistent(), "{:?}", check.judge(&free, &real));
        let hidden = Claim { objects_m: vec![car_at(-20.0, 0.0)], ..Claim::default() };
        assert_eq!(check.judge(&free, &hidden), Verdict::Unknown, "behind the ego: not seen");
    }

    #[test]
    fn a_body_claimed_on_free_road_or_away_from_its_beacons_is_inconsistent() {
        let free = ego_view();
        let check = PoseCheck { params: CheckParams::default() };
        let on_road = Claim {
            sender_in_ego: Some(Pose2::new(12.0, 0.0, 0.0)),
            sender_size_m: Some([4.5, 1.9]),
            ..Claim::default()
        };
        assert!(check.judge(&free, &on_road).is_inconsistent());
        let beacon =
            |x: f64| BeaconTrack { pose_in_ego: Pose2::new(x, -20.0, 0.0), speed_mps: 10.0 };
        let far = Claim {
            sender_in_ego: Some(Pose2::new(-10.0, -20.0, 0.0)),
            beacon: Some(beacon(-14.0)),
            ..Claim::default()
        };
        assert!(check.judge(&free, &far).is_inconsistent(), "4 m off its beacon track");
        let near = Claim { beacon: Some(beacon(-11.0)), ..far.clone() };
        assert!(
            !check.judge(&free, &near).is_inconsistent(),
            "1 m is within 1.5 m + 10 m/s x 0.15 s"
        );
    }

    #[test]
    fn stamps_of_frames_never_opened_from_the_future_or_stale_are_inconsistent() {
        let free = ego_view();
        let check = TimeCheck { params: CheckParams::default() };
        let t = |claimed: u64, arrival: u64, known: Option<bool>| Claim {
            timings: vec![Timing {
                claimed_stamp_ns: claimed,
                arrival_ns: arrival,
                known_frame: known,
            }],
            ..Claim::default()
        };
        let ms = 1_000_000;
        assert!(!check.judge(&free, &t(1000 * ms, 1150 * ms, Some(true))).is_inconsistent());
        assert!(check.judge(&free, &t(1000 * ms, 1150 * ms, Some(false))).is_inconsistent());
        assert!(check.judge(&free, &t(1200 * ms, 1150 * ms, None)).is_inconsistent());
        assert!(check.judge(&free, &t(500 * ms, 1150 * ms, None)).is_inconsistent());
        assert_eq!(check.judge(&free, &Claim::default()), Verdict::Unknown);
    }
}
