//! Plots of one run, drawn into `plots/` of its output folder (PNG and SVG): the number of
//! neighbours each ego fused over time and the perception bytes sent to each ego over time (the
//! BEV snapshot is drawn by the `BevSnapshot` sink).

use super::driver::{RunError, Sim};
use slammot_reports::plot::{plot_metric_over_time, plot_selected_vehicles, Series};
use std::path::Path;

fn plot_err(dir: &Path, e: impl std::fmt::Display) -> RunError {
    RunError::Io { path: dir.to_path_buf(), err: std::io::Error::other(e.to_string()) }
}

impl Sim<'_> {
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
        Ok(())
    }
}
