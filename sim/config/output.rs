//! `[output]`: what a run or sweep writes besides its fixed files.

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One plot drawn from `results.csv` after a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    /// Column on the x axis (e.g. `commvol_ego_log2`).
    pub x: String,
    /// Column on the y axis (e.g. `ap_50`).
    pub y: String,
    /// Column whose values give one line each (e.g. `series`).
    #[serde(default)]
    pub by: Option<String>,
    /// Only rows whose columns have these values (e.g. `{ "channel.model" = "ideal" }`).
    #[serde(default, rename = "where")]
    pub filter: BTreeMap<String, String>,
}

impl PlotSpec {
    pub fn file_stem(&self) -> String {
        let mut s = match &self.by {
            Some(b) => format!("{}_vs_{}_by_{}", self.y, self.x, b),
            None => format!("{}_vs_{}", self.y, self.x),
        };
        for (k, v) in &self.filter {
            s.push_str(&format!("_{k}-{v}"));
        }
        s.chars()
            .map(|c| if c.is_ascii_alphanumeric() || "-_".contains(c) { c } else { '-' })
            .collect()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OutputConfig {
    /// Plots drawn after a sweep from its results.csv.
    pub plots: Vec<PlotSpec>,
    /// Write every delivered sweep as `kitti/<cav>/<n>.bin` (float32 x, y, z, intensity) in the
    /// run's output folder, with `kitti/<cav>/times.txt` and `kitti/<cav>/gt_poses.txt` (stamps
    /// and true sensor poses of the scans).
    pub kitti_scans: bool,
    /// Draw the plots of every run into its `plots/` folder (fused neighbours and bytes over
    /// time, a BEV snapshot).
    pub run_plots: bool,
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self { plots: Vec::new(), kitti_scans: false, run_plots: true }
    }
}

impl OutputConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        let c: OutputConfig = from_section(t, "output")?;
        for (i, p) in c.plots.iter().enumerate() {
            if p.x.is_empty() || p.y.is_empty() {
                return Err(SectionError::new(
                    format!("output.plots[{i}]"),
                    "x and y must name columns",
                ));
            }
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_stems_are_distinct_per_filter_and_carry_no_extension_dot() {
        let spec = |v: &str| PlotSpec {
            x: "commvol_ego_log2".into(),
            y: "ap_50".into(),
            by: Some("series".into()),
            filter: BTreeMap::from([("channel.model".to_string(), v.to_string())]),
        };
        let (a, b) = (spec("ideal").file_stem(), spec("80211p").file_stem());
        assert_ne!(a, b);
        assert!(!a.contains('.') && !b.contains('.'), "{a} {b}");
        assert_eq!(a, "ap_50_vs_commvol_ego_log2_by_series_channel-model-ideal");
    }
}
