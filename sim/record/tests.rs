//! Unit tests of the recorder: messages match the embedded schemas field for field, names are
//! checked, channels keep one schema, sequence numbers count per channel.

use super::*;
use crate::world::scene::{Shape, StaticKind, StaticObject, StaticScene};
use serde_json::Value;
use slammot_algos::{Box3, LidarPoint, OrientedBox, Pose2, Pose3};
use std::io::Cursor;

/// Paths where `msg` and `schema` disagree: a message key the schema lacks, a schema property
/// the message lacks, a JSON type the schema does not allow, or an enum value not in `oneOf`.
fn mismatches(msg: &Value, schema: &Value, path: &str, out: &mut Vec<String>) {
    if let Some(one_of) = schema.get("oneOf").and_then(Value::as_array) {
        if !one_of.iter().any(|o| o.get("const") == Some(msg)) {
            out.push(format!("{path}: {msg} not an allowed enum value"));
        }
        return;
    }
    let ty = schema.get("type").and_then(Value::as_str).unwrap_or("");
    match (ty, msg) {
        ("object", Value::Object(fields)) => {
            let props = schema.get("properties").and_then(Value::as_object);
            let Some(props) = props else { return out.push(format!("{path}: no properties")) };
            for (k, v) in fields {
                match props.get(k) {
                    Some(s) => mismatches(v, s, &format!("{path}.{k}"), out),
                    None => out.push(format!("{path}.{k}: not in schema")),
                }
            }
            for k in props.keys().filter(|k| !fields.contains_key(*k)) {
                out.push(format!("{path}.{k}: missing in message"));
            }
        }
        ("array", Value::Array(items)) => {
            for (i, v) in items.iter().enumerate() {
                mismatches(v, &schema["items"], &format!("{path}[{i}]"), out);
            }
        }
        ("string", Value::String(_))
        | ("boolean", Value::Bool(_))
        | ("number", Value::Number(_)) => {}
        ("integer", Value::Number(n)) if n.is_u64() || n.is_i64() => {}
        _ => out.push(format!("{path}: {msg} is not of type {ty:?}")),
    }
}

fn check_against(msg: &impl serde::Serialize, def: schemas::SchemaDef) {
    let msg = serde_json::to_value(msg).unwrap_or(Value::Null);
    let schema: Value = serde_json::from_str(&(def.text)()).unwrap_or(Value::Null);
    let mut out = Vec::new();
    mismatches(&msg, &schema, def.name, &mut out);
    assert!(out.is_empty(), "{} mismatches:\n{}", def.name, out.join("\n"));
}

fn scene() -> StaticScene {
    let footprint = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [4.0, 4.0], [4.0, 8.0], [0.0, 8.0]];
    let obj = |id, kind, shape| StaticObject { id, kind, shape, reflectivity: 0.5 };
    StaticScene {
        ground_z_m: 0.0,
        ground_reflectivity: 0.2,
        objects: vec![
            obj(1, StaticKind::Building, Shape::Prism { footprint, z_min_m: 0.0, z_max_m: 12.0 }),
            obj(
                2,
                StaticKind::Tree,
                Shape::Cylinder { center: [20.0, 3.0], radius_m: 0.3, z_min_m: 0.0, z_max_m: 3.0 },
            ),
            obj(3, StaticKind::Tree, Shape::Sphere { center: [20.0, 3.0, 4.0], radius_m: 1.5 }),
        ],
    }
}

#[test]
fn every_message_matches_its_schema() {
    let p = RecordParams::default();
    let pt = LidarPoint { x_m: 1.0, y_m: 2.0, z_m: 3.0, intensity: 0.4, time_offset_s: 0.0 };
    let cloud = slammot_algos::PointCloud { stamp_ns: 5, points: vec![pt; 3] };
    check_against(&convert::point_cloud(5, "cav/a/lidar", &cloud), schemas::POINT_CLOUD);
    let pose = Pose3::new(Pose2::new(1.0, 2.0, 0.3), 0.5);
    let tf = convert::frame_transform(5, "world", "cav/a/base", pose);
    check_against(&tf, schemas::FRAME_TRANSFORM);
    let lanes = vec![vec![[0.0, -5.0], [50.0, -5.0]]];
    let statics = static_viz::static_entities(0, &scene(), &lanes, &p);
    check_against(
        &foxglove::SceneUpdate { deletions: vec![], entities: statics },
        schemas::SCENE_UPDATE,
    );
    let b = Box3 { bev: OrientedBox::new(1.0, 2.0, 0.3, 4.0, 2.0), z_min_m: 0.0, height_m: 1.5 };
    let vehicles = dynamic_viz::vehicle_entities(5, &[("cav/a".into(), b, [1.0; 4])]);
    check_against(&foxglove::SceneUpdate::replace_all(5, vehicles), schemas::SCENE_UPDATE);
    let link = LinkViz {
        from_name: "a".into(),
        to_name: "b".into(),
        from_m: [0.0; 3],
        to_m: [1.0; 3],
        delivered: false,
        label: "x".into(),
    };
    let links = dynamic_viz::link_entities(5, &[link], &p);
    check_against(&foxglove::SceneUpdate::replace_all(5, links), schemas::SCENE_UPDATE);
    let dets = dynamic_viz::detection_entities(5, &[(b.bev, 0.9)], &p);
    check_against(&foxglove::SceneUpdate::replace_all(5, dets), schemas::SCENE_UPDATE);
}

/// The checker itself flags a misspelt field and a wrong enum value.
#[test]
fn schema_checker_catches_mismatches() {
    let schema: Value = serde_json::from_str(&schemas::point_cloud()).unwrap_or(Value::Null);
    let mut msg = serde_json::to_value(convert::point_cloud(0, "f", &Default::default()))
        .unwrap_or(Value::Null);
    msg["frame"] = Value::from("f");
    msg["fields"] = serde_json::json!([{ "name": "x", "offset": 0, "type": 9 }]);
    let mut out = Vec::new();
    mismatches(&msg, &schema, "pc", &mut out);
    assert_eq!(out.len(), 2, "{out:?}");
}

#[test]
fn bad_names_and_topics_are_rejected() -> Result<(), RecordError> {
    let mut rec = Recorder::new(Cursor::new(Vec::new()))?;
    let cloud = slammot_algos::PointCloud::default();
    let err = rec.point_cloud(0, "", &cloud);
    assert!(matches!(err, Err(RecordError::InvalidName { .. })), "{err:?}");
    let err = rec.transform(0, "world", "cav a", Pose3::default());
    assert!(matches!(err, Err(RecordError::InvalidName { .. })), "{err:?}");
    let err = rec.detections(0, "detections", &[]);
    assert!(matches!(err, Err(RecordError::InvalidName { .. })), "{err:?}");
    rec.transform(0, "world", "cav/a/base", Pose3::default())?;
    let err = rec.detections(0, TF_TOPIC, &[]);
    assert!(matches!(err, Err(RecordError::SchemaMismatch { .. })), "{err:?}");
    Ok(())
}

/// Sequence numbers count from 0 per channel; log and publish times are `t_ns`.
#[test]
fn sequences_count_per_channel() -> Result<(), Box<dyn std::error::Error>> {
    let mut rec = Recorder::new(Cursor::new(Vec::new()))?;
    for i in 0..3u64 {
        rec.transform(10 * i, "world", "cav/a/base", Pose3::default())?;
        rec.vehicles(10 * i + 1, &[])?;
    }
    let (summary, out) = rec.finish_into_inner()?;
    assert_eq!(summary.message_count, 6);
    let bytes = out.into_inner();
    let mut seen: BTreeMap<String, Vec<(u32, u64, u64)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes)? {
        let m = m?;
        seen.entry(m.channel.topic.clone()).or_default().push((
            m.sequence,
            m.log_time,
            m.publish_time,
        ));
    }
    assert_eq!(seen[TF_TOPIC], [(0, 0, 0), (1, 10, 10), (2, 20, 20)]);
    assert_eq!(seen[VEHICLES_TOPIC], [(0, 1, 1), (1, 11, 11), (2, 21, 21)]);
    Ok(())
}
