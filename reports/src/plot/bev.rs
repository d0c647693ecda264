//! (d) Bird's-eye-view snapshot: LiDAR points as dots, ground-truth boxes, detections, vehicles
//! and the communication links between them, with equal scales on both axes.

use super::{draw_err, render, Drawable, PlotError};
use plotters::coord::Shift;
use plotters::prelude::*;
use slammot_algos::{OrientedBox, Pose2};
use std::path::{Path, PathBuf};

/// A vehicle drawn as a heading arrow with its id.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BevVehicle {
    pub id: u32,
    pub pose: Pose2,
    pub is_ego: bool,
}

/// Everything of one BEV snapshot, in one frame (world or ego) [m]. Every point becomes one
/// SVG element: subsample large clouds (a full 65 000-point sweep gives a ~6 MB SVG).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BevScene {
    pub title: String,
    pub points_xy_m: Vec<[f64; 2]>,
    pub ground_truth: Vec<OrientedBox>,
    pub detections: Vec<OrientedBox>,
    pub vehicles: Vec<BevVehicle>,
    /// Links between vehicle ids; a link naming an unknown id is not drawn.
    pub links: Vec<(u32, u32)>,
    /// Square view `(centre, half side)` [m]; `None` fits everything.
    pub view: Option<([f64; 2], f64)>,
}

const GT_COLOR: RGBColor = RGBColor(34, 139, 34);
const DET_COLOR: RGBColor = RGBColor(214, 39, 40);
const LINK_COLOR: RGBColor = RGBColor(31, 119, 180);
const POINT_COLOR: RGBColor = RGBColor(110, 110, 110);

impl BevScene {
    /// Square view around everything drawn, 5 m margin.
    fn fit_view(&self) -> ([f64; 2], f64) {
        if let Some(v) = self.view {
            return v;
        }
        let boxes = self.ground_truth.iter().chain(&self.detections).flat_map(|b| b.corners());
        let vehicles = self.vehicles.iter().map(|v| [v.pose.x_m, v.pose.y_m]);
        let all = self
            .points_xy_m
            .iter()
            .copied()
            .chain(boxes)
            .chain(vehicles)
            .filter(|p| p[0].is_finite() && p[1].is_finite());
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in all {
            lo = [lo[0].min(p[0]), lo[1].min(p[1])];
            hi = [hi[0].max(p[0]), hi[1].max(p[1])];
        }
        if lo[0] > hi[0] {
            return ([0.0, 0.0], 50.0);
        }
        let half = 0.5 * (hi[0] - lo[0]).max(hi[1] - lo[1]) + 5.0;
        ([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])], half)
    }
}

fn outline(b: &OrientedBox) -> Vec<(f64, f64)> {
    let c = b.corners();
    c.iter().chain(std::iter::once(&c[0])).map(|p| (p[0], p[1])).collect()
}

impl Drawable for BevScene {
    fn size(&self) -> (u32, u32) {
        (860, 900)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (c, half) = self.fit_view();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(18)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(c[0] - half..c[0] + half, c[1] - half..c[1] + half)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .label_style(("sans-serif", 15))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(draw_err)?;
        let pts =
            self.points_xy_m.iter().map(|p| Circle::new((p[0], p[1]), 1, POINT_COLOR.filled()));
        chart.draw_series(pts).map_err(draw_err)?;
        let pos =
            |id: u32| self.vehicles.iter().find(|v| v.id == id).map(|v| (v.pose.x_m, v.pose.y_m));
        let links = self.links.iter().filter_map(|&(a, b)| Some(vec![pos(a)?, pos(b)?]));
        chart
            .draw_series(links.map(|l| PathElement::new(l, LINK_COLOR.stroke_width(2))))
            .map_err(draw_err)?
            .label("link")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], LINK_COLOR.stroke_width(2))
            });
        let gt = self
            .ground_truth
            .iter()
            .map(|b| PathElement::new(outline(b), GT_COLOR.stroke_width(2)));
        chart
            .draw_series(gt)
            .map_err(draw_err)?
            .label("ground truth")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], GT_COLOR.stroke_width(2)));
        let det =
            self.detections.iter().map(|b| PathElement::new(outline(b), DET_COLOR.stroke_width(2)));
        chart.draw_series(det).map_err(draw_err)?.label("detection").legend(|(x, y)| {
            PathElement::new(vec![(x, y), (x + 24, y)], DET_COLOR.stroke_width(2))
        });
        for v in &self.vehicles {
            let color = if v.is_ego { RGBColor(0, 0, 0) } else { LINK_COLOR };
            let head = v.pose.transform_point([5.0, 0.0]);
            let p = (v.pose.x_m, v.pose.y_m);
            chart
                .draw_series([PathElement::new(vec![p, (head[0], head[1])], color.stroke_width(3))])
                .map_err(draw_err)?;
            chart.draw_series([Circle::new(p, 6, color.filled())]).map_err(draw_err)?;
            let label = if v.is_ego { format!("ego {}", v.id) } else { format!("{}", v.id) };
            let text = EmptyElement::at(p) + Text::new(label, (8, -24), ("sans-serif", 17));
            chart.draw_series([text]).map_err(draw_err)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}

/// Draws the snapshot into `<out_stem>.png` and `<out_stem>.svg`.
pub fn plot_bev_snapshot(scene: &BevScene, out_stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    render(scene, out_stem)
}
