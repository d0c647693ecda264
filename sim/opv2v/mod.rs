//! OPV2V-format scenes: a run written as OPV2V lays out a scene, for OpenCOOD-style loaders
//! and tools (export), and a recorded scene of that layout as the world of a run (import).
//!
//! ```text
//!  run --SweepEvent(t, cav, cloud, true sensor pose, world)--> Opv2vExport (export.rs)
//!        |                                                       |
//!        |   frame k = floor(t / LiDAR period)                   +--> DIR/<scene>/<id>/%06d.pcd
//!        |   cloud, y mirrored (convert.rs) ------ pcd.rs ------>|      binary PCD v0.7,
//!        |                                                       |      x y z intensity (f32)
//!        |   poses, boxes, speeds (convert.rs, frame.rs) ------->+--> DIR/<scene>/<id>/%06d.yaml
//!        |                                        yaml.rs        |      lidar_pose, true_ego_pos,
//!        v                                                       |      ego_speed, vehicles, ...
//!  finish: frames that not every CAV has are removed ----------->+--> DIR/<scene>/cav_names.yaml
//!                                                                      DIR/<scene>/export.yaml
//! ```
//!
//! Import (`[source] opv2v = "DIR"`):
//!
//! ```text
//!  DIR --scene.rs--> RecordedScene (frames, annotations) --import.rs--> vehicles and samples
//!        --> scenario [[traffic.vehicles]] (validation) and World::from_recorded (tracks)
//!  run: each CAV's LiDAR at its recorded sweep starts --lidar.rs--> PCD cloud, y back,
//!       time offsets from azimuth; GNSS, odometry, stack and channel as on a simulated scene
//! ```
//!
//! Conventions (the facts they rest on and the reasons: `docs/opv2v.md`):
//!
//! - **Frame**: OPV2V's world is CARLA's, left-handed (x forward, y right, z up); this
//!   simulator's is right-handed (y left). Every y (world and LiDAR points) is negated; a pose
//!   `R = Rz(yaw) Ry(pitch) Rx(roll)` is written `[x, -y, z, roll, -yaw, -pitch]` in degrees,
//!   which is the order and sign rule under which OpenCOOD's `x_to_world` rebuilds the mirrored
//!   rotation (tested in `convert.rs`).
//! - **Frames in time**: the CAVs' LiDARs fire at their own phases; the k-th sweep of every
//!   CAV (the one starting in `[k T, (k+1) T)`, `T` the LiDAR period) is frame `k`, and its true
//!   start is written as `sweep_start_s`.
//! - **Ids**: a CAV's folder and a vehicle's key in `vehicles` are its index in the scenario's
//!   vehicle list (a parked car: 1000000 + its index in `[[world.parked_cars]]`);
//!   `cav_names.yaml` maps the folder ids to the CAV names.
//! - **Units**: metres, degrees, km/h; `extent` half sizes; `location` the box's bottom centre,
//!   `center` the offset to the box centre.

mod convert;
mod export;
mod frame;
pub mod import;
pub mod lidar;
pub mod pcd;
pub mod scene;
pub mod yaml;

pub use convert::{opv2v_pose, point_to_opv2v, pose_from_opv2v, OpvPose};
pub use export::Opv2vExport;
pub use frame::{FrameYaml, VehicleYaml};
