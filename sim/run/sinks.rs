//! Output sinks: what the run reports as it goes (sweeps, vehicles, detections), received by
//! the MCAP recorder and the KITTI scan export through one interface. Every callback defaults to
//! doing nothing (as ripgrep's `Sink`), so a sink implements only what it writes.
//!
//! ```text
//!  run --sweep(t, cav, frames, cloud)-->  +--> RecordingSink (foxglove MCAP)
//!      --vehicles(t, world)----------->   +--> KittiScans (kitti/<cav>/<n>.bin)
//!      --detections(t, cav, boxes)---->   +--> ...
//!      --finish()------------------->
//! ```

use super::error::{rec_err, RunError};
use crate::kernel::SimTime;
use crate::record::Recorder;
use crate::world::World;
use slammot_algos::{OrientedBox, PointCloud, Pose3};
use slammot_reports::export::write_kitti_bin;
use std::path::{Path, PathBuf};

/// A sweep of a CAV as the sinks see it.
pub struct SweepEvent<'a> {
    pub t: SimTime,
    /// CAV index and name.
    pub cav: usize,
    pub name: &'a str,
    /// The vehicle base in the world and the LiDAR on the base, at the sweep start.
    pub base: Pose3,
    pub mount: Pose3,
    pub cloud: &'a PointCloud,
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
    /// Detections of ego `name` in world coordinates, with scores.
    fn detections(
        &mut self,
        _t: SimTime,
        _name: &str,
        _boxes: &[(OrientedBox, f64)],
    ) -> Result<(), RunError> {
        Ok(())
    }
    /// The run ended: flush and close.
    fn finish(self: Box<Self>) -> Result<(), RunError> {
        Ok(())
    }
}

/// The MCAP recording of `--record FILE`.
pub struct RecordingSink {
    recorder: Recorder<std::io::BufWriter<std::fs::File>>,
}

impl RecordingSink {
    /// Creates the file (and its folder) and writes the static scene.
    pub fn create(path: &Path, world: &World) -> Result<Self, RunError> {
        // The recording may go into the output folder, which need not exist yet.
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|err| RunError::Io { path: dir.to_path_buf(), err })?;
        }
        let mut recorder = Recorder::create(path).map_err(rec_err)?;
        recorder
            .static_scene(0, world.static_scene(), &world.lane_polylines(1.0))
            .map_err(rec_err)?;
        Ok(Self { recorder })
    }
}

impl Sink for RecordingSink {
    fn sweep(&mut self, e: &SweepEvent<'_>) -> Result<(), RunError> {
        // The cloud's frame `cav/<name>/lidar`, placed at the sweep start, then the cloud.
        self.recorder.cav_frames(e.t.0, e.name, e.base, e.mount).map_err(rec_err)?;
        self.recorder.point_cloud(e.t.0, e.name, e.cloud).map_err(rec_err)
    }

    fn vehicles(&mut self, t: SimTime, world: &World) -> Result<(), RunError> {
        super::tallies::record_vehicles(&mut self.recorder, world, t).map_err(rec_err)
    }

    fn detections(
        &mut self,
        t: SimTime,
        name: &str,
        boxes: &[(OrientedBox, f64)],
    ) -> Result<(), RunError> {
        let topic = format!("/cav/{name}/detections");
        self.recorder.detections(t.0, &topic, boxes).map_err(rec_err)
    }

    fn finish(self: Box<Self>) -> Result<(), RunError> {
        self.recorder.finish().map(|_| ()).map_err(rec_err)
    }
}

/// Every sweep as `kitti/<cav>/<frame>.bin` (`[output] kitti_scans = true`).
pub struct KittiScans {
    root: PathBuf,
    /// Scans written so far, per CAV.
    written: Vec<u32>,
}

impl KittiScans {
    pub fn new(root: PathBuf) -> Self {
        Self { root, written: Vec::new() }
    }
}

impl Sink for KittiScans {
    fn sweep(&mut self, e: &SweepEvent<'_>) -> Result<(), RunError> {
        let dir = self.root.join(e.name);
        std::fs::create_dir_all(&dir).map_err(|err| RunError::Io { path: dir.clone(), err })?;
        if self.written.len() <= e.cav {
            self.written.resize(e.cav + 1, 0);
        }
        let n = self.written[e.cav];
        self.written[e.cav] += 1;
        let path = dir.join(format!("{n:06}.bin"));
        let mut buf = Vec::new();
        write_kitti_bin(&mut buf, e.cloud).map_err(|err| RunError::Io {
            path: path.clone(),
            err: std::io::Error::other(err.to_string()),
        })?;
        super::files::write_file_at(&path, &buf)
    }
}
