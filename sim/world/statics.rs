//! The static scene from the scenario: buildings and parked cars as prisms, trees as a
//! cylinder trunk plus a sphere crown, poles as cylinders. Ids are assigned in that order.

use crate::scenario::WorldSpec;
use crate::world::scene::{Shape, StaticKind, StaticObject, StaticScene};
use slammot_algos::OrientedBox;

pub fn build_static_scene(w: &WorldSpec) -> StaticScene {
    let z0 = w.ground_z_m;
    let mut objects = Vec::new();
    let mut push = |kind, shape, reflectivity| {
        let id = objects.len() as u32;
        objects.push(StaticObject { id, kind, shape, reflectivity });
    };
    for b in &w.buildings {
        let shape =
            Shape::Prism { footprint: b.footprint.clone(), z_min_m: z0, z_max_m: z0 + b.height_m };
        push(StaticKind::Building, shape, b.reflectivity);
    }
    for t in &w.trees {
        let trunk = Shape::Cylinder {
            center: t.position,
            radius_m: t.trunk_radius_m,
            z_min_m: z0,
            z_max_m: z0 + t.trunk_height_m,
        };
        push(StaticKind::Tree, trunk, t.reflectivity);
        let crown = Shape::Sphere {
            center: [t.position[0], t.position[1], z0 + t.crown_center_height_m],
            radius_m: t.crown_radius_m,
        };
        push(StaticKind::Tree, crown, t.reflectivity);
    }
    for p in &w.poles {
        let shape = Shape::Cylinder {
            center: p.position,
            radius_m: p.radius_m,
            z_min_m: z0,
            z_max_m: z0 + p.height_m,
        };
        push(StaticKind::Pole, shape, p.reflectivity);
    }
    for c in &w.parked_cars {
        let bev = OrientedBox::new(
            c.position[0],
            c.position[1],
            c.heading_deg.to_radians(),
            c.length_m,
            c.width_m,
        );
        let shape = Shape::Prism {
            footprint: bev.corners().to_vec(),
            z_min_m: z0,
            z_max_m: z0 + c.height_m,
        };
        push(StaticKind::ParkedCar, shape, c.reflectivity);
    }
    StaticScene { ground_z_m: z0, ground_reflectivity: w.ground_reflectivity, objects }
}
