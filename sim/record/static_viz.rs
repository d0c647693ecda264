//! The static scene as `foxglove.SceneEntity`s in frame `world`, all with lifetime zero
//! (shown until replaced): prisms as triangle meshes with a roof outline, cylinders and spheres as
//! their primitives, lanes as line strips just above the ground.

use super::mesh::prism_triangles;
use super::messages::{color, entity, identity_pose, line, xyz_yaw};
use super::params::RecordParams;
use crate::world::scene::{Shape, StaticKind, StaticObject, StaticScene};
use foxglove::schemas::line_primitive::Type as LineType;
use foxglove::schemas::{
    Color, CylinderPrimitive, KeyValuePair, Point3, SceneEntity, SpherePrimitive,
    TriangleListPrimitive, Vector3,
};

/// The frame every scene entity is drawn in.
pub const WORLD_FRAME: &str = "world";

/// One entity per static object (id `{kind}/{object id}`) and one per lane (`lane/{index}`).
pub fn static_entities(
    t_ns: u64,
    scene: &StaticScene,
    lanes: &[Vec<[f64; 2]>],
    params: &RecordParams,
) -> Vec<SceneEntity> {
    let objects = scene.objects.iter().map(|o| object_entity(t_ns, o, params));
    let lane_z_m = scene.ground_z_m + params.overlay_z_m;
    let lanes = lanes.iter().enumerate().map(|(i, lane)| {
        let mut e = entity(t_ns, WORLD_FRAME, format!("lane/{i}"));
        let points = lane.iter().map(|p| Point3 { x: p[0], y: p[1], z: lane_z_m }).collect();
        let rgba = color(params.lane_rgba);
        e.lines.push(line(LineType::LineStrip, points, params.lane_thickness_m, rgba));
        e
    });
    objects.chain(lanes).collect()
}

/// Name of a static kind in entity ids and metadata.
pub fn kind_name(kind: StaticKind) -> &'static str {
    match kind {
        StaticKind::Building => "building",
        StaticKind::Tree => "tree",
        StaticKind::Pole => "pole",
        StaticKind::ParkedCar => "parked_car",
    }
}

fn object_entity(t_ns: u64, obj: &StaticObject, params: &RecordParams) -> SceneEntity {
    let kind = kind_name(obj.kind);
    let mut e = entity(t_ns, WORLD_FRAME, format!("{kind}/{}", obj.id));
    e.metadata.push(KeyValuePair { key: "kind".into(), value: kind.into() });
    e.metadata.push(KeyValuePair {
        key: "reflectivity".into(),
        value: format!("{:.3}", obj.reflectivity),
    });
    let color = shape_color(obj, params);
    match &obj.shape {
        Shape::Prism { footprint, z_min_m, z_max_m } => {
            let points = prism_triangles(footprint, *z_min_m, *z_max_m);
            e.triangles.push(TriangleListPrimitive {
                pose: Some(identity_pose()),
                points,
                color: Some(color),
                colors: Vec::new(),
                indices: Vec::new(),
            });
            let roof = footprint.iter().map(|p| Point3 { x: p[0], y: p[1], z: *z_max_m }).collect();
            let edge = Color { r: 0.2, g: 0.2, b: 0.2, a: 1.0 };
            e.lines.push(line(LineType::LineLoop, roof, 0.1, edge));
        }
        Shape::Cylinder { center, radius_m, z_min_m, z_max_m } => {
            let z = 0.5 * (z_min_m + z_max_m);
            let d = 2.0 * radius_m;
            e.cylinders.push(CylinderPrimitive {
                pose: Some(xyz_yaw(center[0], center[1], z, 0.0)),
                size: Some(Vector3 { x: d, y: d, z: z_max_m - z_min_m }),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: Some(color),
            });
        }
        Shape::Sphere { center, radius_m } => {
            let d = 2.0 * radius_m;
            e.spheres.push(SpherePrimitive {
                pose: Some(xyz_yaw(center[0], center[1], center[2], 0.0)),
                size: Some(Vector3 { x: d, y: d, z: d }),
                color: Some(color),
            });
        }
    }
    e
}

/// Colour by kind; a tree's cylinder is its trunk and its sphere its crown.
fn shape_color(obj: &StaticObject, params: &RecordParams) -> Color {
    let rgba = match (obj.kind, &obj.shape) {
        (StaticKind::Building, _) => params.building_rgba,
        (StaticKind::Tree, Shape::Sphere { .. }) => params.tree_crown_rgba,
        (StaticKind::Tree, _) => params.tree_trunk_rgba,
        (StaticKind::Pole, _) => params.pole_rgba,
        (StaticKind::ParkedCar, _) => params.parked_car_rgba,
    };
    color(rgba)
}
