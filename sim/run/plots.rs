//! Plots of one run, drawn into `plots/` of its output folder (PNG and SVG): the number of
//! neighbours each ego fused over time, the perception bytes sent to each ego over time, and a
//! BEV snapshot of the first ego's frame in the middle of the run (points, ground truth,
//! detections, the links it fused).

use super::driver::{RunError, Sim};
use crate::kernel::SimTime;
use slammot_algos::OrientedBox;
use slammot_reports::plot::{
    plot_bev_snapshot, plot_metric_over_time, plot_selected_vehicles, BevScene, BevVehicle, Series,
};
use std::path::Path;

/// Every this many points of the ego sweep are drawn in the snapshot.
const SNAPSHOT_POINT_STRIDE: usize = 4;

fn plot_err(dir: &Path, e: impl std::fmt::Display) -> RunError {
    RunError::Io { path: dir.to_path_buf(), err: std::io::Error::other(e.to_string()) }
}

impl Sim<'_> {
    /// Keeps the BEV snapshot of ego `cav`'s frame at `t` if it is the first evaluated frame
    /// past the middle of the run.
    pub fn maybe_snapshot(
        &mut self,
        cav: usize,
        t: SimTime,
        cloud: &slammot_algos::PointCloud,
        dets: &[(OrientedBox, f64)],
    ) {
        if self.snapshot.is_some() || t.0 < self.end.0 / 2 {
            return;
        }
        let Some(f) = self.eval.frames.last() else { return };
        let pose = f.boxes.ego_pose;
        let points_xy_m = cloud
            .points
            .iter()
            .step_by(SNAPSHOT_POINT_STRIDE)
            .map(|p| pose.transform_point([f64::from(p.x_m), f64::from(p.y_m)]))
            .collect();
        let vehicles = self
            .cavs
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                let s = self.world.state(c.vehicle, t)?;
                Some(BevVehicle { id: i as u32, pose: s.pose, is_ego: i == cav })
            })
            .collect();
        self.snapshot = Some(BevScene {
            title: format!(
                "{} at t = {:.1} s ({} fused)",
                self.cavs[cav].name,
                t.as_secs_f64(),
                f.fused_from.len()
            ),
            points_xy_m,
            ground_truth: f.boxes.ground_truth.iter().map(|g| g.bbox).collect(),
            detections: dets.iter().map(|(b, _)| b.transformed(&pose)).collect(),
            vehicles,
            links: f.fused_from.iter().map(|&n| (n, cav as u32)).collect(),
            view: Some(([pose.x_m, pose.y_m], 55.0)),
        });
    }

    pub fn write_plots(&self, dir: &Path) -> Result<(), RunError> {
        let plots = dir.join("plots");
        std::fs::create_dir_all(&plots).map_err(|err| RunError::Io { path: plots.clone(), err })?;
        let mut fused = Vec::new();
        let mut bytes = Vec::new();
        for &ego in &self.eval.egos {
            let name = &self.cavs[ego as usize].name;
            let xy: Vec<(f64, f64)> = self
                .eval
                .frames
                .iter()
                .filter(|f| f.ego == ego)
                .map(|f| (f.stamp_ns as f64 * 1e-9, f.fused_from.len() as f64))
                .collect();
            fused.push(Series::from_xy(name, &xy));
            bytes.push(Series::from_xy(name, &self.eval.ego_bytes_over_time(ego)));
        }
        if fused.iter().any(|s| !s.points.is_empty()) {
            plot_selected_vehicles(
                "neighbours fused per ego frame",
                &fused,
                &plots.join("fused_neighbours"),
            )
            .map_err(|e| plot_err(&plots, e))?;
        }
        // Nothing is sent to the ego without cooperation (policy `none`): no bytes plot.
        if bytes.iter().any(|s| !s.points.is_empty()) {
            plot_metric_over_time(
                "perception bytes sent to the ego per frame",
                "bytes",
                &bytes,
                &plots.join("ego_bytes_over_time"),
            )
            .map_err(|e| plot_err(&plots, e))?;
        }
        if let Some(scene) = &self.snapshot {
            plot_bev_snapshot(scene, &plots.join("bev_snapshot"))
                .map_err(|e| plot_err(&plots, e))?;
        }
        Ok(())
    }
}
