//! A recorded OPV2V-format scene as the world of a run (`[source] opv2v = "DIR"`): its vehicles
//! and their timed states from the annotations, the CAVs' sweeps from the PCDs.
//!
//! ```text
//!  scene.rs: RecordedScene --recorded_vehicles--> per vehicle id (sorted): name, CAV or not,
//!     |                                             size (extent), samples (t, x, y, yaw, v)
//!     |                                               |                 |
//!     |   scenario validation: [traffic] vehicles <---+                 v
//!     +--> World::from_recorded: RecordedTrack per vehicle, RecordedSweep per CAV frame
//! ```
//!
//! A vehicle's samples: a CAV's `true_ego_pos` and `ego_speed` at each of its frames, and every
//! `vehicles` entry about it in any CAV's frame (box centre `location + center`, yaw from
//! `angle`, `speed`), at the frame's sweep start. It is present from its first sample to its
//! last and interpolated in between. Vehicle index = rank of its OPV2V id.

use super::frame::KMH_PER_MPS;
use super::scene::{load_scene, RecordedScene, SceneError};
use super::{pose_from_opv2v, OpvPose};
use crate::kernel::SimDuration;
use crate::scenario::{Scenario, SourceSpec, VehicleClass, VehicleSpec, WorldSpec};
use crate::world::{RecordedSweep, RecordedTrack, Sample, VehicleInfo, World, WorldError};
use std::collections::BTreeMap;
use std::path::Path;

/// A recorded vehicle longer than this is a truck [m] (OPV2V's files name no class).
pub const TRUCK_LENGTH_M: f64 = 6.0;

fn class_of(size_m: [f64; 3]) -> VehicleClass {
    if size_m[0] > TRUCK_LENGTH_M {
        VehicleClass::Truck
    } else {
        VehicleClass::Car
    }
}

/// Reflectivity given to recorded vehicles (nothing is ray cast on them; the default of
/// `[[traffic.vehicles]]`).
pub const RECORDED_REFLECTIVITY: f64 = 0.5;

/// One vehicle of a recorded scene.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedVehicle {
    pub opv2v_id: u32,
    pub name: String,
    pub is_cav: bool,
    /// Length, width, height [m] (a CAV no other CAV saw: the class default).
    pub size_m: [f64; 3],
    pub samples: Vec<Sample>,
}

fn t_ns(s: f64) -> u64 {
    (s.max(0.0) * 1e9).round() as u64
}

fn sample(pose: &OpvPose, t_s: f64, speed_kmh: f64) -> Sample {
    Sample {
        t_ns: t_ns(t_s),
        pose: pose_from_opv2v(pose).planar(),
        speed_mps: speed_kmh / KMH_PER_MPS,
    }
}

/// Every vehicle of the scene, by OPV2V id.
pub fn recorded_vehicles(scene: &RecordedScene) -> Vec<RecordedVehicle> {
    let mut by_id: BTreeMap<u32, RecordedVehicle> = BTreeMap::new();
    let default = VehicleClass::Car.default_size_m();
    for cav in &scene.cavs {
        let v = by_id.entry(cav.id).or_insert_with(|| RecordedVehicle {
            opv2v_id: cav.id,
            name: cav.name.clone(),
            is_cav: true,
            size_m: default,
            samples: Vec::new(),
        });
        v.is_cav = true;
        v.name = cav.name.clone();
        for f in &cav.frames {
            let a = &f.annotation;
            v.samples.push(sample(&a.true_ego_pos, f.start_s, a.ego_speed_kmh));
        }
        extend(&mut v.samples, scene.frame_period_s);
    }
    let mut sized: Vec<u32> = Vec::new();
    for cav in &scene.cavs {
        for f in &cav.frames {
            for (id, o) in &f.annotation.vehicles {
                let v = by_id.entry(*id).or_insert_with(|| RecordedVehicle {
                    opv2v_id: *id,
                    name: format!("veh_{id}"),
                    is_cav: false,
                    size_m: default,
                    samples: Vec::new(),
                });
                if !sized.contains(id) {
                    sized.push(*id);
                    v.size_m = o.extent_m.map(|e| 2.0 * e);
                }
                let (l, c, a) = (o.location_m, o.center_m, o.angle_deg);
                let pose = [l[0] + c[0], l[1] + c[1], l[2] + c[2], a[0], a[1], a[2]];
                v.samples.push(sample(&pose, f.start_s, o.speed_kmh));
            }
        }
    }
    by_id.into_values().collect()
}

/// A CAV is driven for one frame period before its first frame and after its last, at
/// constant velocity, so that its GNSS, wheel odometry and radio run over the whole span of its
/// sweeps (a LiDAR period starts at the frame and the sensors have their own phases).
fn extend(samples: &mut Vec<Sample>, period_s: f64) {
    let dt_ns = t_ns(period_s);
    let moved = |s: &Sample, dt_s: f64| {
        let (sin, cos) = s.pose.yaw_rad.sin_cos();
        let d = s.speed_mps * dt_s;
        let pose =
            slammot_algos::Pose2::new(s.pose.x_m + d * cos, s.pose.y_m + d * sin, s.pose.yaw_rad);
        Sample { pose, ..*s }
    };
    let first = samples.iter().min_by_key(|s| s.t_ns).copied();
    let last = samples.iter().max_by_key(|s| s.t_ns).copied();
    if let (Some(a), Some(b)) = (first, last) {
        let back_ns = a.t_ns.min(dt_ns);
        let early = moved(&a, -(back_ns as f64) * 1e-9);
        samples.push(Sample { t_ns: a.t_ns - back_ns, ..early });
        samples.push(Sample { t_ns: b.t_ns + dt_ns, ..moved(&b, dt_ns as f64 * 1e-9) });
    }
}

/// The scene folder of `[source] opv2v`, read (layout and annotations).
pub fn load(source: &SourceSpec) -> Result<RecordedScene, SceneError> {
    load_scene(Path::new(&source.opv2v))
}

/// `[[traffic.vehicles]]` of an imported scene, in vehicle-index order.
pub fn vehicle_specs(vehicles: &[RecordedVehicle]) -> Vec<VehicleSpec> {
    vehicles
        .iter()
        .map(|v| VehicleSpec {
            name: v.name.clone(),
            class: class_of(v.size_m),
            route: Vec::new(),
            route_lanes: Vec::new(),
            offset_m: 0.0,
            desired_speed_mps: 0.0,
            initial_speed_mps: 0.0,
            is_cav: v.is_cav,
            start_time_s: v.samples.iter().map(|s| s.t_ns).min().unwrap_or(0) as f64 * 1e-9,
            length_m: v.size_m[0],
            width_m: v.size_m[1],
            height_m: v.size_m[2],
            reflectivity: RECORDED_REFLECTIVITY,
        })
        .collect()
}

/// The ground height of a scene: its first CAV's first `true_ego_pos` z [m].
pub fn ground_z_m(scene: &RecordedScene) -> f64 {
    scene.cavs.first().and_then(|c| c.frames.first()).map_or(0.0, |f| f.annotation.true_ego_pos[2])
}

/// The world of a scenario whose `[source]` names a recorded scene.
pub fn world(sc: &Scenario, source: &SourceSpec) -> Result<World, WorldError> {
    let scene = load(source).map_err(|e| WorldError::Recorded(e.to_string()))?;
    let vehicles = recorded_vehicles(&scene);
    let infos = vehicles
        .iter()
        .enumerate()
        .map(|(id, v)| VehicleInfo {
            id,
            name: v.name.clone(),
            class: class_of(v.size_m),
            is_cav: v.is_cav,
            length_m: v.size_m[0],
            width_m: v.size_m[1],
            height_m: v.size_m[2],
            reflectivity: RECORDED_REFLECTIVITY,
        })
        .collect();
    let sweeps = vehicles
        .iter()
        .map(|v| {
            let cav = scene.cavs.iter().find(|c| c.id == v.opv2v_id && v.is_cav);
            cav.map_or_else(Vec::new, |c| {
                let sweep = |f: &super::scene::RecordedFrame| RecordedSweep {
                    start_ns: t_ns(f.start_s),
                    pcd: f.pcd.clone(),
                };
                c.frames.iter().map(sweep).collect()
            })
        })
        .collect();
    let tracks = vehicles.into_iter().map(|v| RecordedTrack::new(v.samples)).collect();
    let duration = SimDuration::from_secs_f64(sc.scenario.duration_s);
    Ok(World::from_recorded(infos, tracks, sweeps, duration, &recorded_world_spec(&sc.world)))
}

/// The `[world]` of an imported scene: the flat ground of the scenario, no objects.
fn recorded_world_spec(w: &WorldSpec) -> WorldSpec {
    WorldSpec {
        lanes: Vec::new(),
        buildings: Vec::new(),
        trees: Vec::new(),
        poles: Vec::new(),
        parked_cars: Vec::new(),
        ..w.clone()
    }
}
