//! Output sinks: what the run reports as it goes (sweeps, vehicles, detections, the channel's
//! message events), received by the recorder and the KITTI scan export through one interface.
//! Every callback defaults to doing nothing (as ripgrep's `Sink`), so a sink implements only
//! what it writes.
//!
//! ```text
//!  run --sweep(t, cav, frames, cloud)-->  +--> RecordingSink (Foxglove SDK: MCAP file and/or
//!      --vehicles(t, world)----------->   |                  live WebSocket view)
//!      --frame(ego frame, evaluated)-->   +--> KittiScans (kitti/<cav>/<n>.bin, times, GT)
//!      --message(delivered / dropped)->   +--> BevSnapshot (plots/bev_snapshot)
//!      --finish()------------------->   +--> Opv2vExport (DIR/<scene>/<id>/%06d.pcd, .yaml;
//!                                       |                  crate::opv2v)
//!                                       +--> TapSink (RunOptions::frame_tap: the frames of
//!                                                     `slammot train`)
//! ```

use super::error::{rec_err, RunError};
use crate::kernel::SimTime;
use crate::record::{LinkViz, LiveOptions, RecordParams, Recorder};
use crate::world::World;
use slammot_algos::{OrientedBox, PointCloud, Pose2, Pose3, Se3};
use slammot_reports::export::{write_kitti_bin, write_kitti_poses};
use slammot_reports::plot::{plot_bev_snapshot, BevScene, BevVehicle};
use std::path::{Path, PathBuf};

/// A sweep of a CAV as the sinks see it.
pub struct SweepEvent<'a> {
    pub t: SimTime,
    /// CAV index and name.
    pub cav: usize,
    pub name: &'a str,
    /// The CAV's vehicle id and the world it drives in.
    pub vehicle: usize,
    pub world: &'a World,
    /// The vehicle base in the world and the LiDAR on the base, at the sweep start.
    pub base: Pose3,
    pub mount: Pose3,
    /// Where the LiDAR truly was at the sweep start (body attitude and mount error included;
    /// `base * mount` with drift off).
    pub sensor_truth: Se3,
    pub cloud: &'a PointCloud,
}

/// An evaluated ego frame as the sinks see it (world coordinates).
pub struct FrameEvent<'a> {
    pub t: SimTime,
    /// Ego CAV index and name.
    pub cav: usize,
    pub name: &'a str,
    /// The ego's true pose at the sweep start.
    pub ego_pose: Pose2,
    /// The frame's own sweep (ego sensor frame).
    pub cloud: &'a PointCloud,
    pub detections: &'a [(OrientedBox, f64)],
    pub ground_truth: &'a [OrientedBox],
    /// Neighbours whose data was fused.
    pub fused_from: &'a [u32],
    /// Every CAV present: index and true pose.
    pub cavs: &'a [(u32, Pose2)],
}

/// A message event of the channel as the sinks see it.
pub struct MessageEvent<'a> {
    pub t: SimTime,
    /// Whether the message reached `to` (false: dropped).
    pub delivered: bool,
    /// Sender name and antenna position in the world [m] (when it is in the scenario).
    pub from: (&'a str, Option<[f64; 3]>),
    /// Receiver name and antenna position; `None` for a drop at the sender.
    pub to: Option<(&'a str, Option<[f64; 3]>)>,
    /// Short label (size and latency, or the drop reason).
    pub label: &'a str,
    /// The event log's line for it.
    pub line: &'a str,
}

/// Receives the run's events for an output. Errors stop the run (outputs already written stay).
pub trait Sink: Send {
    fn sweep(&mut self, _e: &SweepEvent<'_>) -> Result<(), RunError> {
        Ok(())
    }
    /// Ground truth of every vehicle at a ground-truth instant.
    fn vehicles(&mut self, _t: SimTime, _world: &World) -> Result<(), RunError> {
        Ok(())
    }
    /// An evaluated ego frame.
    fn frame(&mut self, _e: &FrameEvent<'_>) -> Result<(), RunError> {
        Ok(())
    }
    /// A message of the channel was delivered or dropped.
    fn message(&mut self, _e: &MessageEvent<'_>) -> Result<(), RunError> {
        Ok(())
    }
    /// The run ended: flush and close.
    fn finish(self: Box<Self>) -> Result<(), RunError> {
        Ok(())
    }
}

/// Told of every evaluated ego frame, as [`Sink::frame`] is.
pub type FrameTap = std::sync::Arc<dyn Fn(&FrameEvent<'_>) + Send + Sync>;

/// The sink of [`crate::run::RunOptions::frame_tap`].
pub struct TapSink(pub FrameTap);

impl Sink for TapSink {
    fn frame(&mut self, e: &FrameEvent<'_>) -> Result<(), RunError> {
        (self.0)(e);
        Ok(())
    }
}

/// The recording of `--record FILE` and the live view of `--live`: one recorder, whose
/// Foxglove context feeds the MCAP file, the WebSocket server, or both.
pub struct RecordingSink {
    recorder: Recorder<std::io::BufWriter<std::fs::File>>,
    /// Links of the messages since the last ground-truth instant, drawn at the next one.
    links: Vec<LinkViz>,
    /// Whether `/links` last showed any link (an empty update then clears them).
    links_shown: bool,
}

impl RecordingSink {
    /// Creates the file (and its folder) and writes the static scene.
    pub fn create(path: &Path, world: &World) -> Result<Self, RunError> {
        Self::new(Some(path), None, world)
    }

    /// A recording into `path` (if any), served live as `live` says (if any); writes the
    /// static scene. The live view's address is printed on stderr.
    pub fn new(
        path: Option<&Path>,
        live: Option<&LiveOptions>,
        world: &World,
    ) -> Result<Self, RunError> {
        let mut recorder = match path {
            Some(path) => {
                // The recording may go into the output folder, which need not exist yet.
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir)
                        .map_err(|err| RunError::Io { path: dir.to_path_buf(), err })?;
                }
                Recorder::create(path).map_err(rec_err)?
            }
            None => Recorder::without_file(RecordParams::default()),
        };
        if let Some(opts) = live {
            let port = recorder.serve_live(opts).map_err(rec_err)?;
            eprintln!(
                "live view: ws://{}:{port} (Foxglove: open connection), pace {}",
                opts.host, opts.pace
            );
        }
        recorder
            .static_scene(0, world.static_scene(), &world.lane_polylines(1.0))
            .map_err(rec_err)?;
        Ok(Self { recorder, links: Vec::new(), links_shown: false })
    }
}

impl Sink for RecordingSink {
    fn sweep(&mut self, e: &SweepEvent<'_>) -> Result<(), RunError> {
        // The cloud's frame `cav/<name>/lidar`, placed at the sweep start, then the cloud.
        self.recorder.cav_frames(e.t.0, e.name, e.base, e.mount).map_err(rec_err)?;
        self.recorder.point_cloud(e.t.0, e.name, e.cloud).map_err(rec_err)
    }

    fn vehicles(&mut self, t: SimTime, world: &World) -> Result<(), RunError> {
        super::tallies::record_vehicles(&mut self.recorder, world, t).map_err(rec_err)?;
        if !self.links.is_empty() || self.links_shown {
            self.recorder.links(t.0, &self.links).map_err(rec_err)?;
            self.links_shown = !self.links.is_empty();
            self.links.clear();
        }
        Ok(())
    }

    fn frame(&mut self, e: &FrameEvent<'_>) -> Result<(), RunError> {
        let topic = format!("/cav/{}/detections", e.name);
        self.recorder.detections(e.t.0, &topic, e.detections).map_err(rec_err)
    }

    fn message(&mut self, e: &MessageEvent<'_>) -> Result<(), RunError> {
        self.recorder.channel_event(e.t.0, e.delivered, "channel", e.line).map_err(rec_err)?;
        if let (Some(from_m), Some((to_name, Some(to_m)))) = (e.from.1, e.to) {
            self.links.push(LinkViz {
                from_name: e.from.0.to_string(),
                to_name: to_name.to_string(),
                from_m,
                to_m,
                delivered: e.delivered,
                label: e.label.to_string(),
            });
        }
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<(), RunError> {
        self.recorder.finish().map(|_| ()).map_err(rec_err)
    }
}

/// Every sweep as `kitti/<cav>/<frame>.bin` (`[output] kitti_scans = true`), and at the end of
/// the run, per CAV, `kitti/<cav>/times.txt` (each scan's stamp, the sweep start, in seconds) and
/// `kitti/<cav>/gt_poses.txt` (the true sensor pose at each stamp in the world frame, KITTI
/// 3x4 rows): the layout of a KITTI odometry sequence, for `slammot odometry`, KISS-ICP, evo.
pub struct KittiScans {
    root: PathBuf,
    /// Per CAV: its name and `(stamp, true sensor pose)` of every scan written so far.
    scans: Vec<(String, Vec<(u64, Se3)>)>,
}

impl KittiScans {
    pub fn new(root: PathBuf) -> Self {
        Self { root, scans: Vec::new() }
    }
}

impl Sink for KittiScans {
    fn sweep(&mut self, e: &SweepEvent<'_>) -> Result<(), RunError> {
        let dir = self.root.join(e.name);
        std::fs::create_dir_all(&dir).map_err(|err| RunError::Io { path: dir.clone(), err })?;
        if self.scans.len() <= e.cav {
            self.scans.resize(e.cav + 1, (String::new(), Vec::new()));
        }
        let (name, scans) = &mut self.scans[e.cav];
        let n = scans.len();
        *name = e.name.to_string();
        scans.push((e.t.0, e.sensor_truth));
        let path = dir.join(format!("{n:06}.bin"));
        let mut buf = Vec::new();
        write_kitti_bin(&mut buf, e.cloud).map_err(|err| RunError::Io {
            path: path.clone(),
            err: std::io::Error::other(err.to_string()),
        })?;
        super::files::write_file_at(&path, &buf)
    }

    fn finish(self: Box<Self>) -> Result<(), RunError> {
        for (name, scans) in self.scans.iter().filter(|(_, s)| !s.is_empty()) {
            let dir = self.root.join(name);
            let times: String =
                scans.iter().map(|(t, _)| format!("{:.9}\n", *t as f64 * 1e-9)).collect();
            super::files::write_file_at(&dir.join("times.txt"), times.as_bytes())?;
            let poses: Vec<Se3> = scans.iter().map(|(_, p)| *p).collect();
            let path = dir.join("gt_poses.txt");
            let mut buf = Vec::new();
            write_kitti_poses(&mut buf, &poses).map_err(|err| RunError::Io {
                path: path.clone(),
                err: std::io::Error::other(err.to_string()),
            })?;
            super::files::write_file_at(&path, &buf)?;
        }
        Ok(())
    }
}

/// Every this many points of the ego sweep are drawn in the snapshot.
const SNAPSHOT_POINT_STRIDE: usize = 4;

/// `plots/bev_snapshot.{png,svg}`: the first frame of ego `cav` from `from` on (the middle of the
/// run): its points, ground truth, detections and the links it fused.
pub struct BevSnapshot {
    cav: usize,
    from: SimTime,
    plots_dir: PathBuf,
    scene: Option<BevScene>,
}

impl BevSnapshot {
    pub fn new(cav: usize, from: SimTime, plots_dir: PathBuf) -> Self {
        Self { cav, from, plots_dir, scene: None }
    }
}

impl Sink for BevSnapshot {
    fn frame(&mut self, e: &FrameEvent<'_>) -> Result<(), RunError> {
        if self.scene.is_some() || e.cav != self.cav || e.t < self.from {
            return Ok(());
        }
        let pose = e.ego_pose;
        let points_xy_m = (e.cloud.points.iter().step_by(SNAPSHOT_POINT_STRIDE))
            .map(|p| pose.transform_point([f64::from(p.x_m), f64::from(p.y_m)]))
            .collect();
        let vehicles = (e.cavs.iter())
            .map(|&(id, pose)| BevVehicle { id, pose, is_ego: id as usize == e.cav })
            .collect();
        self.scene = Some(BevScene {
            title: format!(
                "{} at t = {:.1} s ({} fused)",
                e.name,
                e.t.as_secs_f64(),
                e.fused_from.len()
            ),
            points_xy_m,
            ground_truth: e.ground_truth.to_vec(),
            detections: e.detections.iter().map(|(b, _)| *b).collect(),
            vehicles,
            links: e.fused_from.iter().map(|&n| (n, e.cav as u32)).collect(),
            view: Some(([pose.x_m, pose.y_m], 55.0)),
        });
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<(), RunError> {
        let Some(scene) = &self.scene else { return Ok(()) };
        let dir = &self.plots_dir;
        std::fs::create_dir_all(dir).map_err(|err| RunError::Io { path: dir.clone(), err })?;
        plot_bev_snapshot(scene, &dir.join("bev_snapshot")).map(|_| ()).map_err(|e| RunError::Io {
            path: dir.clone(),
            err: std::io::Error::other(e.to_string()),
        })
    }
}
