//! The OPV2V export sink (`slammot run --export-opv2v DIR`): every sweep of every CAV as a
//! PCD and an annotation file, the frames that not every CAV has removed at the end.

use super::convert::{opv2v_pose, point_to_opv2v};
use super::frame::{FrameYaml, VehicleYaml, KMH_PER_MPS};
use super::pcd::{write_pcd, PcdPoint};
use super::yaml::Yaml;
use crate::run::sinks::{Sink, SweepEvent};
use crate::run::RunError;
use crate::world::scene::DynamicBox;
use nalgebra::Vector3;
use slammot_algos::Se3;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A vehicle is listed in a CAV's frame when a return of its sweep lies within this margin of
/// the vehicle's box [m] (the returns carry 2 cm range noise and mixed pixels).
pub const HIT_MARGIN_M: f64 = 0.1;

/// Writes `DIR/<scene>/<vehicle id>/%06d.{pcd,yaml}` per sweep, then `cav_names.yaml` and
/// `export.yaml` in the scene folder.
pub struct Opv2vExport {
    scene_dir: PathBuf,
    /// The LiDAR period [ns]: frame `k` holds the sweeps starting in `[k T, (k+1) T)`.
    frame_ns: u64,
    /// Per CAV (vehicle id): its name and the frames written.
    cavs: BTreeMap<usize, (String, BTreeSet<u64>)>,
    /// The parked cars, listed as vehicles (CARLA's parked cars are vehicles too).
    parked: Vec<DynamicBox>,
}

fn io_err(path: &Path, message: String) -> RunError {
    RunError::Io { path: path.to_path_buf(), err: std::io::Error::other(message) }
}

impl Opv2vExport {
    /// An export of scene `scene` (its folder name: the scenario name, characters other than
    /// letters, digits, `-`, `_` and `.` replaced by `_`) into `root`, which must not hold a
    /// non-empty folder of that name. `parked`: the parked cars with their ids.
    pub fn new(
        root: &Path,
        scene: &str,
        frame_ns: u64,
        parked: Vec<DynamicBox>,
    ) -> Result<Self, RunError> {
        let name: String = scene
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() || "-_.".contains(c) { c } else { '_' })
            .collect();
        let scene_dir = root.join(if name.is_empty() { "scene".into() } else { name });
        let occupied = std::fs::read_dir(&scene_dir).is_ok_and(|mut d| d.next().is_some());
        if occupied {
            let msg = "exists and is not empty (export into a new folder)".to_string();
            return Err(io_err(&scene_dir, msg));
        }
        if frame_ns == 0 {
            return Err(io_err(&scene_dir, "LiDAR period is 0".into()));
        }
        Ok(Self { scene_dir, frame_ns, cavs: BTreeMap::new(), parked })
    }

    fn write(path: &Path, bytes: &[u8]) -> Result<(), RunError> {
        crate::run::files::write_file_at(path, bytes)
    }
}

impl Sink for Opv2vExport {
    fn sweep(&mut self, e: &SweepEvent<'_>) -> Result<(), RunError> {
        let k = e.t.0 / self.frame_ns;
        let dir = self.scene_dir.join(e.vehicle.to_string());
        std::fs::create_dir_all(&dir).map_err(|err| RunError::Io { path: dir.clone(), err })?;
        let (_, frames) =
            self.cavs.entry(e.vehicle).or_insert((e.name.to_string(), BTreeSet::new()));
        if !frames.insert(k) {
            return Err(io_err(&dir, format!("two sweeps of {} in frame {k}", e.name)));
        }
        let points: Vec<PcdPoint> = e
            .cloud
            .points
            .iter()
            .map(|p| {
                let [x, y, z] = point_to_opv2v([p.x_m, p.y_m, p.z_m]);
                [x, y, z, p.intensity]
            })
            .collect();
        Self::write(&dir.join(format!("{k:06}.pcd")), &write_pcd(&points))?;
        let text = frame_of(e, &self.parked).to_yaml().to_text();
        Self::write(&dir.join(format!("{k:06}.yaml")), text.as_bytes())
    }

    fn finish(self: Box<Self>) -> Result<(), RunError> {
        let Some(common) = self.cavs.values().map(|(_, f)| f.clone()).reduce(|a, b| &a & &b) else {
            return Ok(());
        };
        let mut dropped = Vec::new();
        for (id, (name, frames)) in &self.cavs {
            let dir = self.scene_dir.join(id.to_string());
            for k in frames.difference(&common) {
                for ext in ["pcd", "yaml"] {
                    let path = dir.join(format!("{k:06}.{ext}"));
                    std::fs::remove_file(&path).map_err(|err| RunError::Io { path, err })?;
                }
            }
            dropped.push((name.clone(), Yaml::Int((frames.len() - common.len()) as i64)));
        }
        let names =
            self.cavs.iter().map(|(id, (name, _))| (id.to_string(), Yaml::Str(name.clone())));
        let names = Yaml::Map(names.collect()).to_text();
        Self::write(&self.scene_dir.join("cav_names.yaml"), names.as_bytes())?;
        let frame = |k: Option<&u64>| Yaml::Int(k.map_or(-1, |&k| k as i64));
        let meta = Yaml::Map(vec![
            ("coordinate_frame".into(), Yaml::Str("carla-left-handed".into())),
            ("frame_period_s".into(), Yaml::Float(self.frame_ns as f64 * 1e-9)),
            ("frames".into(), Yaml::Int(common.len() as i64)),
            ("first_frame".into(), frame(common.first())),
            ("last_frame".into(), frame(common.last())),
            ("frames_dropped".into(), Yaml::Map(dropped)),
        ]);
        Self::write(&self.scene_dir.join("export.yaml"), meta.to_text().as_bytes())
    }
}

/// The annotation of a sweep: true poses at its start, the vehicles (and parked cars) its
/// returns hit.
fn frame_of(e: &SweepEvent<'_>, parked: &[DynamicBox]) -> FrameYaml {
    let speed_kmh = |v: usize| e.world.state(v, e.t).map_or(0.0, |s| s.speed_mps * KMH_PER_MPS);
    let world_points: Vec<Vector3<f64>> = e
        .cloud
        .points
        .iter()
        .map(|p| e.sensor_truth.transform_point(&Vector3::new(p.x_m, p.y_m, p.z_m).cast()))
        .collect();
    let moving = e.world.boxes_at(e.t);
    let n = moving.len();
    let vehicles = moving
        .iter()
        .chain(parked)
        .enumerate()
        .filter(|(_, b)| b.vehicle_id as usize != e.vehicle && is_hit(b, &world_points))
        .map(|(i, b)| {
            let speed = if i < n { speed_kmh(b.vehicle_id as usize) } else { 0.0 };
            (b.vehicle_id, vehicle_yaml(b, speed))
        })
        .collect();
    FrameYaml {
        ego_speed_kmh: speed_kmh(e.vehicle),
        lidar_pose: opv2v_pose(&e.sensor_truth),
        true_ego_pos: opv2v_pose(&Se3::from_pose3(&e.base)),
        sweep_start_s: Some(e.t.as_secs_f64()),
        vehicles,
    }
}

/// Whether a point lies in the box grown by [`HIT_MARGIN_M`].
fn is_hit(b: &DynamicBox, points: &[Vector3<f64>]) -> bool {
    let bev = &b.box3.bev;
    let (s, c) = bev.yaw_rad.sin_cos();
    let (hl, hw) = (bev.length_m / 2.0 + HIT_MARGIN_M, bev.width_m / 2.0 + HIT_MARGIN_M);
    let (z0, z1) = (b.box3.z_min_m - HIT_MARGIN_M, b.box3.z_min_m + b.box3.height_m + HIT_MARGIN_M);
    points.iter().any(|p| {
        let (dx, dy) = (p.x - bev.x_m, p.y - bev.y_m);
        (c * dx + s * dy).abs() <= hl && (c * dy - s * dx).abs() <= hw && p.z >= z0 && p.z <= z1
    })
}

/// A box of the world as OPV2V writes a vehicle (y and yaw mirrored).
pub fn vehicle_yaml(b: &DynamicBox, speed_kmh: f64) -> VehicleYaml {
    let (bev, h) = (&b.box3.bev, b.box3.height_m);
    VehicleYaml {
        location_m: [bev.x_m, -bev.y_m, b.box3.z_min_m],
        angle_deg: [0.0, -bev.yaw_rad.to_degrees(), 0.0],
        center_m: [0.0, 0.0, h / 2.0],
        extent_m: [bev.length_m / 2.0, bev.width_m / 2.0, h / 2.0],
        speed_kmh,
    }
}
