//! Moving things as `foxglove.SceneEntity`s in frame `world`: vehicle boxes, communication links
//! between CAVs and detection outlines. Each update replaces the previous one of its topic.

use super::messages::{color, entity, line, point, xyz_yaw};
use super::params::RecordParams;
use super::static_viz::WORLD_FRAME;
use foxglove::schemas::line_primitive::Type as LineType;
use foxglove::schemas::{Color, CubePrimitive, KeyValuePair, SceneEntity, TextPrimitive, Vector3};
use slammot_algos::{Box3, OrientedBox};
use std::collections::BTreeMap;

/// One communication link to draw: a segment from sender to receiver with a label.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkViz {
    /// Name of the sending CAV (used in the entity id).
    pub from_name: String,
    /// Name of the receiving CAV.
    pub to_name: String,
    /// Sender position in the world frame [m].
    pub from_m: [f64; 3],
    /// Receiver position in the world frame [m].
    pub to_m: [f64; 3],
    /// Whether the message arrived (drawn in the delivered colour) or was dropped.
    pub delivered: bool,
    /// Text shown at the middle of the segment (e.g. payload size, latency).
    pub label: String,
}

/// One cube per box, with id = label (a repeated label gets `#2`, `#3`, ... appended).
pub fn vehicle_entities(t_ns: u64, boxes: &[(String, Box3, [f32; 4])]) -> Vec<SceneEntity> {
    let mut seen: BTreeMap<&str, u32> = BTreeMap::new();
    boxes
        .iter()
        .map(|(label, b, rgba)| {
            let n = seen.entry(label.as_str()).or_insert(0);
            *n += 1;
            let id = if *n == 1 { label.clone() } else { format!("{label}#{n}") };
            let mut e = entity(t_ns, WORLD_FRAME, id);
            e.metadata.push(KeyValuePair { key: "label".into(), value: label.clone() });
            e.cubes.push(cube(b, color(*rgba)));
            e
        })
        .collect()
}

/// A cube filling `b`: centred at half height above `z_min_m`, rotated by the box yaw.
fn cube(b: &Box3, color: Color) -> CubePrimitive {
    let z = b.z_min_m + 0.5 * b.height_m;
    CubePrimitive {
        pose: Some(xyz_yaw(b.bev.x_m, b.bev.y_m, z, b.bev.yaw_rad)),
        size: Some(Vector3 { x: b.bev.length_m, y: b.bev.width_m, z: b.height_m }),
        color: Some(color),
    }
}

/// One entity per link (id `link/{index}/{from}->{to}`): a segment and its label at the middle.
pub fn link_entities(t_ns: u64, links: &[LinkViz], params: &RecordParams) -> Vec<SceneEntity> {
    links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let id = format!("link/{i}/{}->{}", l.from_name, l.to_name);
            let mut e = entity(t_ns, WORLD_FRAME, id);
            let rgba = color(if l.delivered {
                params.link_delivered_rgba
            } else {
                params.link_dropped_rgba
            });
            let points = vec![point(l.from_m), point(l.to_m)];
            e.lines.push(line(LineType::LineList, points, params.link_thickness_m, rgba));
            let m = [
                0.5 * (l.from_m[0] + l.to_m[0]),
                0.5 * (l.from_m[1] + l.to_m[1]),
                0.5 * (l.from_m[2] + l.to_m[2]),
            ];
            e.texts.push(text(m, &l.label, rgba, params));
            let status = if l.delivered { "delivered" } else { "dropped" };
            e.metadata.push(KeyValuePair { key: "status".into(), value: status.into() });
            e
        })
        .collect()
}

/// One entity per detection (id `det/{index}`): its outline just above the ground and its score.
pub fn detection_entities(
    t_ns: u64,
    boxes: &[(OrientedBox, f64)],
    params: &RecordParams,
) -> Vec<SceneEntity> {
    let z = params.overlay_z_m;
    boxes
        .iter()
        .enumerate()
        .map(|(i, (b, score))| {
            let mut e = entity(t_ns, WORLD_FRAME, format!("det/{i}"));
            let outline = b.corners().iter().map(|c| point([c[0], c[1], z])).collect();
            let rgba = color(params.detection_rgba);
            e.lines.push(line(LineType::LineLoop, outline, params.link_thickness_m, rgba));
            let label = format!("{score:.2}");
            e.texts.push(text([b.x_m, b.y_m, z], &label, rgba, params));
            e.metadata.push(KeyValuePair { key: "score".into(), value: format!("{score:.4}") });
            e
        })
        .collect()
}

fn text(at: [f64; 3], text: &str, color: Color, params: &RecordParams) -> TextPrimitive {
    TextPrimitive {
        pose: Some(xyz_yaw(at[0], at[1], at[2], 0.0)),
        billboard: true,
        font_size: params.font_size_px,
        scale_invariant: true,
        color: Some(color),
        text: text.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeated_vehicle_labels_get_unique_ids() {
        let b =
            Box3 { bev: OrientedBox::new(1.0, 2.0, 0.3, 4.0, 2.0), z_min_m: 0.0, height_m: 1.5 };
        let boxes = vec![
            ("car".to_string(), b, [1.0; 4]),
            ("car".to_string(), b, [1.0; 4]),
            ("cav/a".to_string(), b, [1.0; 4]),
        ];
        let ids: Vec<String> = vehicle_entities(0, &boxes).into_iter().map(|e| e.id).collect();
        assert_eq!(ids, ["car", "car#2", "cav/a"]);
        let c = &vehicle_entities(0, &boxes)[0].cubes[0];
        let (pose, size) = (c.pose.unwrap_or_default(), c.size.unwrap_or_default());
        let z = pose.position.unwrap_or_default().z;
        assert_eq!((z, size.x, size.y, size.z), (0.75, 4.0, 2.0, 1.5));
    }

    #[test]
    fn link_colour_follows_delivery() {
        let p = RecordParams::default();
        let mk = |delivered| LinkViz {
            from_name: "a".into(),
            to_name: "b".into(),
            from_m: [0.0, 0.0, 1.0],
            to_m: [10.0, 0.0, 1.0],
            delivered,
            label: "1.2 kB".into(),
        };
        let es = link_entities(0, &[mk(true), mk(false)], &p);
        assert_eq!(es[0].lines[0].color, Some(color(p.link_delivered_rgba)));
        assert_eq!(es[1].lines[0].color, Some(color(p.link_dropped_rgba)));
        let middle = es[1].texts[0].pose.and_then(|p| p.position).unwrap_or_default();
        assert_eq!(middle.x, 5.0);
        assert_ne!(es[0].id, es[1].id);
    }
}
