//! Line plots: trade-off curves, metrics over time, selected vehicles over time.

use super::{draw_err, palette, render, Drawable, PlotError, Series};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// How points are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineShape {
    #[default]
    Straight,
    /// Horizontal then vertical (a value holds until the next sample).
    Steps,
}

/// How the spread of each point is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpreadStyle {
    /// A translucent band between `y_lo` and `y_hi`.
    #[default]
    Band,
    /// A vertical error bar at each point.
    ErrorBars,
    None,
}

/// A titled x-y plot of several series.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub shape: LineShape,
    pub spread: SpreadStyle,
    /// Draw a marker at every point.
    pub markers: bool,
    /// Label the y axis at whole numbers only (counts).
    pub integer_y: bool,
    /// Horizontal reference lines `(label, y)` across the whole x range, dashed (e.g. the
    /// single-vehicle `none`, which has no CommVol to place it on the x axis).
    pub references: Vec<(String, f64)>,
}

impl LinePlot {
    pub fn new(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            shape: LineShape::Straight,
            spread: SpreadStyle::Band,
            markers: true,
            integer_y: false,
            references: Vec::new(),
        }
    }

    /// Axis ranges with 5 % padding; a degenerate range is widened to +-0.5 (or +-5 %).
    fn ranges(&self) -> Result<[Range; 2], PlotError> {
        let pts = self.series.iter().flat_map(|s| s.points.iter());
        let finite = pts.filter(|p| p.x.is_finite() && p.y_lo.is_finite() && p.y_hi.is_finite());
        let (mut x, mut y) =
            ((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
        for p in finite {
            x = (x.0.min(p.x), x.1.max(p.x));
            y = (y.0.min(p.y_lo.min(p.y_mean)), y.1.max(p.y_hi.max(p.y_mean)));
        }
        if x.0 > x.1 {
            return Err(PlotError::NoData(format!("no finite point in {:?}", self.title)));
        }
        for (_, r) in self.references.iter().filter(|r| r.1.is_finite()) {
            y = (y.0.min(*r), y.1.max(*r));
        }
        Ok([pad(x), pad(y)])
    }
}

/// An axis range `(min, max)`.
type Range = (f64, f64);

fn pad((lo, hi): Range) -> Range {
    let span = hi - lo;
    if span <= 0.0 {
        let d = (0.05 * lo.abs()).max(0.5);
        (lo - d, hi + d)
    } else {
        (lo - 0.05 * span, hi + 0.05 * span)
    }
}

fn joined(points: &[(f64, f64)], shape: LineShape) -> Vec<(f64, f64)> {
    match shape {
        LineShape::Straight => points.to_vec(),
        LineShape::Steps => {
            let mut out = Vec::with_capacity(2 * points.len());
            for (i, &p) in points.iter().enumerate() {
                if i > 0 {
                    out.push((p.0, points[i - 1].1));
                }
                out.push(p);
            }
            out
        }
    }
}

impl Drawable for LinePlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let [(x0, x1), (y0, y1)] = self.ranges()?;
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(18)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        let whole = |v: &f64| if v.fract() == 0.0 { format!("{v:.0}") } else { String::new() };
        let y_labels =
            if self.integer_y { ((y1 - y0).ceil() as usize + 1).clamp(2, 12) } else { 10 };
        // Ticks at the precision of their spacing (no float noise such as 0.42000000000000004).
        let step = ((y1 - y0) / y_labels as f64).abs();
        let decimals =
            if step >= 1.0 || step <= 0.0 { 0 } else { ((-step.log10()).ceil() as usize).min(9) };
        let plain = move |v: &f64| format!("{v:.decimals$}");
        let y_fmt: &dyn Fn(&f64) -> String = if self.integer_y { &whole } else { &plain };
        chart
            .configure_mesh()
            .y_labels(y_labels)
            .y_label_formatter(y_fmt)
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(draw_err)?;
        for (i, s) in self.series.iter().enumerate() {
            let color = palette(i);
            let pts: Vec<_> = s
                .points
                .iter()
                .filter(|p| p.x.is_finite() && p.y_mean.is_finite())
                .copied()
                .collect();
            match self.spread {
                SpreadStyle::Band if pts.iter().any(|p| p.y_hi > p.y_lo) => {
                    let upper: Vec<(f64, f64)> = pts.iter().map(|p| (p.x, p.y_hi)).collect();
                    let lower: Vec<(f64, f64)> = pts.iter().map(|p| (p.x, p.y_lo)).collect();
                    let mut band = joined(&upper, self.shape);
                    band.extend(joined(&lower, self.shape).into_iter().rev());
                    chart
                        .draw_series(std::iter::once(Polygon::new(band, color.mix(0.18))))
                        .map_err(draw_err)?;
                }
                SpreadStyle::ErrorBars => {
                    let bars = pts.iter().map(|p| {
                        PathElement::new(vec![(p.x, p.y_lo), (p.x, p.y_hi)], color.stroke_width(2))
                    });
                    chart.draw_series(bars).map_err(draw_err)?;
                    let caps = pts.iter().flat_map(|p| [(p.x, p.y_lo), (p.x, p.y_hi)]).map(|c| {
                        EmptyElement::at(c)
                            + PathElement::new(vec![(-6, 0), (6, 0)], color.stroke_width(2))
                    });
                    chart.draw_series(caps).map_err(draw_err)?;
                }
                _ => {}
            }
            let line = joined(&pts.iter().map(|p| (p.x, p.y_mean)).collect::<Vec<_>>(), self.shape);
            chart
                .draw_series(LineSeries::new(line, color.stroke_width(2)))
                .map_err(draw_err)?
                .label(s.label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
                });
            if self.markers {
                chart
                    .draw_series(
                        pts.iter().map(|p| Circle::new((p.x, p.y_mean), 4, color.filled())),
                    )
                    .map_err(draw_err)?;
            }
        }
        for (k, (label, y)) in self.references.iter().filter(|r| r.1.is_finite()).enumerate() {
            let color = palette(self.series.len() + k);
            let style = color.stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new([(x0, *y), (x1, *y)], 10, 6, style))
                .map_err(draw_err)?
                .label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}

/// (a) Trade-off curve: a metric (y) against bytes or CommVol (x), one series per policy with
/// error bars for the spread over seeds (see [`super::aggregate_rows`]).
pub fn plot_tradeoff(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    out_stem: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    plot_tradeoff_with_references(title, x_label, y_label, series, &[], out_stem)
}

/// [`plot_tradeoff`] with horizontal reference lines `(label, y)`.
pub fn plot_tradeoff_with_references(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    references: &[(String, f64)],
    out_stem: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let plot = LinePlot {
        spread: SpreadStyle::ErrorBars,
        references: references.to_vec(),
        ..LinePlot::new(title, x_label, y_label, series.to_vec())
    };
    render(&plot, out_stem)
}

/// (b) A metric over time [s], one series per vehicle or policy, spread as a band.
pub fn plot_metric_over_time(
    title: &str,
    y_label: &str,
    series: &[Series],
    out_stem: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let plot =
        LinePlot { markers: false, ..LinePlot::new(title, "time [s]", y_label, series.to_vec()) };
    render(&plot, out_stem)
}

/// (c) Number of selected collaborating vehicles over time [s], drawn as steps.
pub fn plot_selected_vehicles(
    title: &str,
    series: &[Series],
    out_stem: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let plot = LinePlot {
        shape: LineShape::Steps,
        markers: false,
        integer_y: true,
        ..LinePlot::new(title, "time [s]", "selected vehicles", series.to_vec())
    };
    render(&plot, out_stem)
}
