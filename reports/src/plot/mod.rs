//! Plots as PNG and SVG from the same drawing code (generic over the plotters backend).
//!
//! ```text
//!  Series (label, points with mean and spread) --> LinePlot --+
//!     (a) trade-off: metric vs bytes / CommVol, one line per policy, spread over seeds
//!     (b) a metric over time   (c) selected vehicles over time (steps)
//!  BevScene (points, GT boxes, detections, vehicles, links) ---+--> render --> stem.png
//!  tidy CSV --plot_from_csv--> group by `by` and x, mean / min / max --^      stem.svg
//! ```
//!
//! Text uses the system's sans-serif font through fontconfig (the `ttf` feature of plotters).
//! Output folders are created when missing.

mod bev;
mod csv_input;
mod lines;
mod series;
#[cfg(test)]
mod tests;

pub use bev::{plot_bev_snapshot, BevScene, BevVehicle};
pub use csv_input::{
    axis_label, plot_from_csv, plot_from_csv_summary, write_filtered_csv, CsvPlotSummary,
};
pub use lines::{
    plot_metric_over_time, plot_selected_vehicles, plot_tradeoff, plot_tradeoff_with_references,
    LinePlot, LineShape, SpreadStyle,
};
pub use series::{aggregate_rows, Series, SeriesPoint, Spread};

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors of plotting. All are fatal for the plot being drawn; files already written stay.
#[derive(Debug, Error)]
pub enum PlotError {
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    #[error("CSV error: {0}")]
    Csv(#[from] csv::Error),
    #[error("unknown column {column:?}; valid columns: {}", .valid.join(", "))]
    UnknownColumn { column: String, valid: Vec<String> },
    #[error("nothing to plot: {0}")]
    NoData(String),
    #[error("drawing failed: {0}")]
    Drawing(String),
}

/// Something that draws itself on any plotters backend.
pub trait Drawable {
    /// Image size in pixels (SVG user units).
    fn size(&self) -> (u32, u32) {
        (960, 640)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

pub(crate) fn draw_err<E: std::error::Error + Send + Sync>(
    e: DrawingAreaErrorKind<E>,
) -> PlotError {
    PlotError::Drawing(e.to_string())
}

fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_os_string();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Draws `item` into `<out_stem>.png` and `<out_stem>.svg`; returns both paths.
pub fn render<D: Drawable>(item: &D, out_stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    if let Some(dir) = out_stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let (png, svg) = (with_suffix(out_stem, "png"), with_suffix(out_stem, "svg"));
    {
        let root = BitMapBackend::new(&png, item.size()).into_drawing_area();
        item.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    {
        let root = SVGBackend::new(&svg, item.size()).into_drawing_area();
        item.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    Ok(vec![png, svg])
}

/// Ten well-separated line colours (the common "tab10" set).
pub(crate) fn palette(i: usize) -> RGBColor {
    const C: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    let (r, g, b) = C[i % C.len()];
    RGBColor(r, g, b)
}
