//! Validation of `[world]`: lanes, buildings, trees, poles, parked cars.

use super::problems::Checks;
use super::raw::{RawLane, RawWorld};
use super::types::*;

pub fn world(c: &mut Checks, w: &RawWorld) -> WorldSpec {
    c.point("world.ground_z_m", [w.ground_z_m, 0.0]);
    c.within("world.ground_z_m", w.ground_z_m, -10_000.0, 10_000.0, "m");
    c.unit("world.ground_reflectivity", w.ground_reflectivity);
    if w.lanes.is_empty() {
        c.fail(
            "world.lanes",
            "at least one lane is required ([[world.lanes]] with id and segments)",
        );
    }
    let lanes: Vec<LaneSpec> = w.lanes.iter().enumerate().map(|(i, l)| lane(c, i, l)).collect();
    for (i, l) in lanes.iter().enumerate() {
        if lanes[..i].iter().any(|o| o.id == l.id) {
            c.fail(format!("world.lanes[{i}].id"), format!("duplicate lane id '{}'", l.id));
        }
    }
    WorldSpec {
        ground_z_m: w.ground_z_m,
        ground_reflectivity: w.ground_reflectivity,
        lanes,
        buildings: w.buildings.iter().enumerate().map(|(i, b)| building(c, i, b)).collect(),
        trees: w.trees.iter().enumerate().map(|(i, t)| tree(c, i, t)).collect(),
        poles: w.poles.iter().enumerate().map(|(i, p)| pole(c, i, p)).collect(),
        parked_cars: w.parked_cars.iter().enumerate().map(|(i, p)| parked(c, i, p)).collect(),
    }
}

fn lane(c: &mut Checks, i: usize, l: &RawLane) -> LaneSpec {
    let k = format!("world.lanes[{i}]");
    let id = l.id.clone().unwrap_or_else(|| {
        c.fail(format!("{k}.id"), "required: a unique lane id string");
        format!("lane{i}")
    });
    let start = c.xy(&format!("{k}.start"), &l.start);
    c.point(&format!("{k}.heading_deg"), [l.heading_deg, 0.0]);
    if l.segments.is_empty() {
        c.fail(format!("{k}.segments"), "at least one segment is required");
    }
    let mut segments = Vec::new();
    for (j, s) in l.segments.iter().enumerate() {
        let sk = format!("{k}.segments[{j}]");
        match (s.straight_m, s.arc_radius_m, s.arc_angle_deg) {
            (Some(len), None, None) => {
                c.positive(&format!("{sk}.straight_m"), len);
                c.at_most(&format!("{sk}.straight_m"), len, 0.0, 10_000.0, "m");
                segments.push(Segment::Straight { straight_m: len });
            }
            (None, Some(r), Some(a)) => {
                c.positive(&format!("{sk}.arc_radius_m"), r);
                c.at_most(&format!("{sk}.arc_radius_m"), r, 0.0, 10_000.0, "m");
                if !(a.is_finite() && a != 0.0 && a.abs() <= 360.0) {
                    c.fail(
                        format!("{sk}.arc_angle_deg"),
                        format!("must be in [-360, 0) or (0, 360], got {a}"),
                    );
                }
                segments.push(Segment::Arc { arc_radius_m: r, arc_angle_deg: a });
            }
            _ => c.fail(
                sk,
                "a segment is either { straight_m = L } or { arc_radius_m = R, arc_angle_deg = A }",
            ),
        }
    }
    LaneSpec { id, start, heading_deg: l.heading_deg, priority: l.priority, segments }
}

fn building(c: &mut Checks, i: usize, b: &super::raw::RawBuilding) -> BuildingSpec {
    let k = format!("world.buildings[{i}]");
    c.positive(&format!("{k}.height_m"), b.height_m);
    c.at_most(&format!("{k}.height_m"), b.height_m, 0.0, 1000.0, "m");
    c.unit(&format!("{k}.reflectivity"), b.reflectivity);
    let n_bad = c.problems.len();
    let mut footprint: Vec<[f64; 2]> = b
        .footprint
        .iter()
        .enumerate()
        .map(|(j, p)| c.xy(&format!("{k}.footprint[{j}]"), p))
        .collect();
    let fk = format!("{k}.footprint");
    if c.problems.len() > n_bad {
        // Corner problems already reported.
    } else if footprint.len() < 3 {
        c.fail(fk, format!("needs at least 3 corners [[x, y], ...], got {}", footprint.len()));
    } else if let Some((a, b)) = super::polygon::first_self_intersection(&footprint) {
        c.fail(fk, format!("polygon must be simple: edge {a} crosses edge {b}"));
    } else {
        let area = slammot_algos::geometry::polygon_area(&footprint);
        if area.abs() < 1e-6 {
            c.fail(fk, "polygon has zero area");
        } else if area < 0.0 {
            footprint.reverse();
        }
    }
    BuildingSpec { footprint, height_m: b.height_m, reflectivity: b.reflectivity }
}

fn required_position(c: &mut Checks, k: &str, p: &Option<Vec<f64>>) -> [f64; 2] {
    match p {
        Some(p) => c.xy(&format!("{k}.position"), p),
        None => {
            c.fail(format!("{k}.position"), "required: [x, y] in metres");
            [0.0, 0.0]
        }
    }
}

fn tree(c: &mut Checks, i: usize, t: &super::raw::RawTree) -> TreeSpec {
    let k = format!("world.trees[{i}]");
    let position = required_position(c, &k, &t.position);
    c.positive(&format!("{k}.trunk_radius_m"), t.trunk_radius_m);
    c.positive(&format!("{k}.trunk_height_m"), t.trunk_height_m);
    c.positive(&format!("{k}.crown_radius_m"), t.crown_radius_m);
    c.positive(&format!("{k}.crown_center_height_m"), t.crown_center_height_m);
    for (name, v) in [
        ("trunk_radius_m", t.trunk_radius_m),
        ("trunk_height_m", t.trunk_height_m),
        ("crown_radius_m", t.crown_radius_m),
        ("crown_center_height_m", t.crown_center_height_m),
    ] {
        c.at_most(&format!("{k}.{name}"), v, 0.0, 100.0, "m");
    }
    c.unit(&format!("{k}.reflectivity"), t.reflectivity);
    TreeSpec {
        position,
        trunk_radius_m: t.trunk_radius_m,
        trunk_height_m: t.trunk_height_m,
        crown_radius_m: t.crown_radius_m,
        crown_center_height_m: t.crown_center_height_m,
        reflectivity: t.reflectivity,
    }
}

fn pole(c: &mut Checks, i: usize, p: &super::raw::RawPole) -> PoleSpec {
    let k = format!("world.poles[{i}]");
    let position = required_position(c, &k, &p.position);
    c.positive(&format!("{k}.radius_m"), p.radius_m);
    c.positive(&format!("{k}.height_m"), p.height_m);
    c.at_most(&format!("{k}.radius_m"), p.radius_m, 0.0, 10.0, "m");
    c.at_most(&format!("{k}.height_m"), p.height_m, 0.0, 100.0, "m");
    c.unit(&format!("{k}.reflectivity"), p.reflectivity);
    PoleSpec { position, radius_m: p.radius_m, height_m: p.height_m, reflectivity: p.reflectivity }
}

fn parked(c: &mut Checks, i: usize, p: &super::raw::RawParkedCar) -> ParkedCarSpec {
    let k = format!("world.parked_cars[{i}]");
    let position = required_position(c, &k, &p.position);
    c.point(&format!("{k}.heading_deg"), [p.heading_deg, 0.0]);
    c.positive(&format!("{k}.length_m"), p.length_m);
    c.positive(&format!("{k}.width_m"), p.width_m);
    c.positive(&format!("{k}.height_m"), p.height_m);
    c.at_most(&format!("{k}.length_m"), p.length_m, 0.0, 30.0, "m");
    c.at_most(&format!("{k}.width_m"), p.width_m, 0.0, 5.0, "m");
    c.at_most(&format!("{k}.height_m"), p.height_m, 0.0, 6.0, "m");
    c.unit(&format!("{k}.reflectivity"), p.reflectivity);
    ParkedCarSpec {
        position,
        heading_deg: p.heading_deg,
        length_m: p.length_m,
        width_m: p.width_m,
        height_m: p.height_m,
        reflectivity: p.reflectivity,
    }
}
