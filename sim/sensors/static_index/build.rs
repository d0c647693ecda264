//! Building the index: validates the scene, splits shapes into grid items, rasterises them.

use super::grid::Grid;
use super::{Circle, Edge, ObjectInfo, StaticIndex, CIRCLE_FLAG};
use crate::sensors::SensorError;
use crate::world::scene::{PointLabel, Shape, StaticObject, StaticScene};
use slammot_algos::geometry::polygon_area;

/// Largest number of cells along one axis; the cell size grows beyond it.
const MAX_CELLS_PER_AXIS: f64 = 4096.0;

pub(super) fn build(scene: &StaticScene, cell_m: f64) -> Result<StaticIndex, SensorError> {
    crate::sensors::error::check(
        cell_m.is_finite() && cell_m > 0.0,
        "cell_m",
        cell_m,
        "a positive cell size [m]",
    )?;
    crate::sensors::error::check(
        scene.ground_z_m.is_finite(),
        "ground_z_m",
        scene.ground_z_m,
        "a finite height [m]",
    )?;
    let mut index = StaticIndex {
        ground_z_m: scene.ground_z_m,
        ground_reflectivity: scene.ground_reflectivity.clamp(0.0, 1.0) as f32,
        objects: Vec::with_capacity(scene.objects.len()),
        edges: Vec::new(),
        circles: Vec::new(),
        grid: Grid::default(),
    };
    for obj in &scene.objects {
        add_object(&mut index, obj)?;
    }
    index.grid = rasterise(&index, cell_m);
    Ok(index)
}

fn invalid(obj: &StaticObject, reason: &'static str) -> SensorError {
    SensorError::InvalidObject { id: obj.id, reason }
}

fn add_object(index: &mut StaticIndex, obj: &StaticObject) -> Result<(), SensorError> {
    if !(0.0..=1.0).contains(&obj.reflectivity) {
        return Err(invalid(obj, "reflectivity must be in [0, 1]"));
    }
    let object = index.objects.len() as u32;
    let label = PointLabel::Static { id: obj.id, kind: obj.kind };
    let first_edge = index.edges.len() as u32;
    let (z_min_m, z_max_m, bounds) = match &obj.shape {
        Shape::Prism { footprint, z_min_m, z_max_m } => {
            add_prism_edges(index, obj, footprint, object)?;
            (*z_min_m, *z_max_m, bounds_of(footprint))
        }
        Shape::Cylinder { center, radius_m, z_min_m, z_max_m } => {
            let c = [center[0], center[1], 0.0];
            add_circle(index, obj, c, *radius_m, false, object)?;
            (*z_min_m, *z_max_m, circle_bounds(c, *radius_m))
        }
        Shape::Sphere { center, radius_m } => {
            add_circle(index, obj, *center, *radius_m, true, object)?;
            (center[2] - radius_m, center[2] + radius_m, circle_bounds(*center, *radius_m))
        }
    };
    if !(z_min_m.is_finite() && z_max_m.is_finite() && z_max_m > z_min_m) {
        return Err(invalid(obj, "height range must be finite with z_max_m > z_min_m"));
    }
    index.objects.push(ObjectInfo {
        label,
        kind: obj.kind,
        reflectivity: obj.reflectivity as f32,
        z_min_m,
        z_max_m,
        bounds,
        edges: first_edge..index.edges.len() as u32,
    });
    Ok(())
}

fn add_prism_edges(
    index: &mut StaticIndex,
    obj: &StaticObject,
    footprint: &[[f64; 2]],
    object: u32,
) -> Result<(), SensorError> {
    if footprint.len() < 3 || footprint.iter().flatten().any(|v| !v.is_finite()) {
        return Err(invalid(obj, "footprint needs at least 3 finite vertices"));
    }
    let area = polygon_area(footprint);
    if area.abs() < 1e-12 {
        return Err(invalid(obj, "footprint has zero area"));
    }
    // Clockwise input is accepted and reversed, so the interior is always on the left.
    let mut poly = footprint.to_vec();
    if area < 0.0 {
        poly.reverse();
    }
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if len > 0.0 {
            index.edges.push(Edge { a, b, inv_len: 1.0 / len, object });
        }
    }
    Ok(())
}

fn add_circle(
    index: &mut StaticIndex,
    obj: &StaticObject,
    center: [f64; 3],
    radius_m: f64,
    sphere: bool,
    object: u32,
) -> Result<(), SensorError> {
    if !(radius_m.is_finite() && radius_m > 0.0) || center.iter().any(|v| !v.is_finite()) {
        return Err(invalid(obj, "radius must be positive and the centre finite"));
    }
    index.circles.push(Circle { center, radius_m, sphere, object });
    Ok(())
}

fn bounds_of(poly: &[[f64; 2]]) -> [f64; 4] {
    poly.iter().fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |b, p| {
        [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])]
    })
}

fn circle_bounds(c: [f64; 3], r: f64) -> [f64; 4] {
    [c[0] - r, c[1] - r, c[0] + r, c[1] + r]
}

/// Lists every edge in the cells its segment touches and every circle in the cells of its
/// bounding square (conservative).
fn rasterise(index: &StaticIndex, cell_m: f64) -> Grid {
    if index.objects.is_empty() {
        return Grid::default();
    }
    let all = index.objects.iter().fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |b, o| {
        let p = o.bounds;
        [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[2]), b[3].max(p[3])]
    });
    let extent = (all[2] - all[0]).max(all[3] - all[1]);
    let cell_m = cell_m.max(extent / MAX_CELLS_PER_AXIS);
    let origin = [all[0] - cell_m, all[1] - cell_m];
    let nx = ((all[2] - origin[0]) / cell_m).floor() as usize + 2;
    let ny = ((all[3] - origin[1]) / cell_m).floor() as usize + 2;
    let mut grid = Grid { origin, cell_m, nx, ny, ..Grid::default() };
    let mut pairs = Vec::new();
    for (i, e) in index.edges.iter().enumerate() {
        let b = bounds_of(&[e.a, e.b]);
        for_cells(&grid, b, |ix, iy| {
            if segment_touches_cell(&grid, e.a, e.b, ix, iy) {
                pairs.push(((iy * nx + ix) as u32, i as u32));
            }
        });
    }
    for (i, c) in index.circles.iter().enumerate() {
        for_cells(&grid, circle_bounds(c.center, c.radius_m), |ix, iy| {
            pairs.push(((iy * nx + ix) as u32, i as u32 | CIRCLE_FLAG));
        });
    }
    grid = Grid::from_pairs(origin, cell_m, nx, ny, pairs);
    grid
}

fn for_cells(grid: &Grid, b: [f64; 4], mut f: impl FnMut(usize, usize)) {
    let clamp_x = |v: i64| v.clamp(0, grid.nx as i64 - 1) as usize;
    let clamp_y = |v: i64| v.clamp(0, grid.ny as i64 - 1) as usize;
    for iy in clamp_y(grid.row_of(b[1]))..=clamp_y(grid.row_of(b[3])) {
        for ix in clamp_x(grid.col_of(b[0]))..=clamp_x(grid.col_of(b[2])) {
            f(ix, iy);
        }
    }
}

/// Whether the line through `a`, `b` passes through the (closed) cell; together with the
/// segment's bounding box overlapping the cell this means the segment touches it.
fn segment_touches_cell(grid: &Grid, a: [f64; 2], b: [f64; 2], ix: usize, iy: usize) -> bool {
    let x0 = grid.origin[0] + ix as f64 * grid.cell_m;
    let y0 = grid.origin[1] + iy as f64 * grid.cell_m;
    let corners = [
        [x0, y0],
        [x0 + grid.cell_m, y0],
        [x0, y0 + grid.cell_m],
        [x0 + grid.cell_m, y0 + grid.cell_m],
    ];
    let side = |p: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    let pos = corners.iter().any(|&p| side(p) >= 0.0);
    let neg = corners.iter().any(|&p| side(p) <= 0.0);
    pos && neg
}
