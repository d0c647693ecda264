//! Compact JSON schemas (encoding `jsonschema`) of the Foxglove messages the recorder writes,
//! built from the field definitions of the `foxglove.*` schemas: same field names, nesting,
//! numeric enum values and base64 byte fields. Descriptions are left out to keep them short.
//!
//! Foxglove picks its panels by schema name; the schema text lets generic readers check messages.

use serde_json::{json, Value};

/// A schema: its name (what Foxglove dispatches on) and a builder of its compact JSON text.
#[derive(Debug, Clone, Copy)]
pub struct SchemaDef {
    pub name: &'static str,
    pub text: fn() -> String,
}

pub const POINT_CLOUD: SchemaDef = SchemaDef { name: "foxglove.PointCloud", text: point_cloud };
pub const FRAME_TRANSFORM: SchemaDef =
    SchemaDef { name: "foxglove.FrameTransform", text: frame_transform };
pub const SCENE_UPDATE: SchemaDef = SchemaDef { name: "foxglove.SceneUpdate", text: scene_update };

/// Compact JSON schema text of `foxglove.PointCloud`.
pub fn point_cloud() -> String {
    let schema = object(
        "foxglove.PointCloud",
        json!({
            "timestamp": time(),
            "frame_id": string(),
            "pose": pose(),
            "point_stride": uint(),
            "fields": array(packed_element_field()),
            "data": bytes(),
        }),
    );
    schema.to_string()
}

/// Compact JSON schema text of `foxglove.FrameTransform`.
pub fn frame_transform() -> String {
    let schema = object(
        "foxglove.FrameTransform",
        json!({
            "timestamp": time(),
            "parent_frame_id": string(),
            "child_frame_id": string(),
            "translation": vector3("foxglove.Vector3"),
            "rotation": quaternion(),
        }),
    );
    schema.to_string()
}

/// Compact JSON schema text of `foxglove.SceneUpdate`.
pub fn scene_update() -> String {
    let deletion_type =
        enumeration("foxglove.SceneEntityDeletionType", &[("MATCHING_ID", 0), ("ALL", 1)]);
    let deletion = object(
        "foxglove.SceneEntityDeletion",
        json!({
            "timestamp": time(),
            "type": deletion_type,
            "id": string(),
        }),
    );
    let schema = object(
        "foxglove.SceneUpdate",
        json!({ "deletions": array(deletion), "entities": array(scene_entity()) }),
    );
    schema.to_string()
}

fn scene_entity() -> Value {
    let key_value = object("foxglove.KeyValuePair", json!({ "key": string(), "value": string() }));
    object(
        "foxglove.SceneEntity",
        json!({
            "timestamp": time(),
            "frame_id": string(),
            "id": string(),
            "lifetime": duration(),
            "frame_locked": boolean(),
            "metadata": array(key_value),
            "arrows": array(arrow()),
            "cubes": array(sized("foxglove.CubePrimitive")),
            "spheres": array(sized("foxglove.SpherePrimitive")),
            "cylinders": array(cylinder()),
            "lines": array(line()),
            "triangles": array(triangle_list()),
            "texts": array(text()),
            "models": array(model()),
        }),
    )
}

fn arrow() -> Value {
    object(
        "foxglove.ArrowPrimitive",
        json!({
            "pose": pose(),
            "shaft_length": number(),
            "shaft_diameter": number(),
            "head_length": number(),
            "head_diameter": number(),
            "color": color(),
        }),
    )
}

/// Cube and sphere primitives: a pose, full extents and a colour.
fn sized(title: &str) -> Value {
    object(title, json!({ "pose": pose(), "size": vector3("foxglove.Vector3"), "color": color() }))
}

fn cylinder() -> Value {
    object(
        "foxglove.CylinderPrimitive",
        json!({
            "pose": pose(),
            "size": vector3("foxglove.Vector3"),
            "bottom_scale": number(),
            "top_scale": number(),
            "color": color(),
        }),
    )
}

fn line() -> Value {
    let line_type =
        enumeration("foxglove.LineType", &[("LINE_STRIP", 0), ("LINE_LOOP", 1), ("LINE_LIST", 2)]);
    object(
        "foxglove.LinePrimitive",
        json!({
            "type": line_type,
            "pose": pose(),
            "thickness": number(),
            "scale_invariant": boolean(),
            "points": array(vector3("foxglove.Point3")),
            "color": color(),
            "colors": array(color()),
            "indices": array(uint()),
        }),
    )
}

fn triangle_list() -> Value {
    object(
        "foxglove.TriangleListPrimitive",
        json!({
            "pose": pose(),
            "points": array(vector3("foxglove.Point3")),
            "color": color(),
            "colors": array(color()),
            "indices": array(uint()),
        }),
    )
}

fn text() -> Value {
    object(
        "foxglove.TextPrimitive",
        json!({
            "pose": pose(),
            "billboard": boolean(),
            "font_size": number(),
            "scale_invariant": boolean(),
            "color": color(),
            "text": string(),
        }),
    )
}

fn model() -> Value {
    object(
        "foxglove.ModelPrimitive",
        json!({
            "pose": pose(),
            "scale": vector3("foxglove.Vector3"),
            "color": color(),
            "override_color": boolean(),
            "url": string(),
            "media_type": string(),
            "data": bytes(),
        }),
    )
}

fn packed_element_field() -> Value {
    let numeric = [
        ("UNKNOWN", 0),
        ("UINT8", 1),
        ("INT8", 2),
        ("UINT16", 3),
        ("INT16", 4),
        ("UINT32", 5),
        ("INT32", 6),
        ("FLOAT32", 7),
        ("FLOAT64", 8),
    ];
    object(
        "foxglove.PackedElementField",
        json!({
            "name": string(),
            "offset": uint(),
            "type": enumeration("foxglove.NumericType", &numeric),
        }),
    )
}

fn pose() -> Value {
    object(
        "foxglove.Pose",
        json!({ "position": vector3("foxglove.Vector3"), "orientation": quaternion() }),
    )
}

fn quaternion() -> Value {
    let n = number();
    object("foxglove.Quaternion", json!({ "x": n, "y": n, "z": n, "w": n }))
}

fn vector3(title: &str) -> Value {
    let n = number();
    object(title, json!({ "x": n, "y": n, "z": n }))
}

fn color() -> Value {
    let n = number();
    object("foxglove.Color", json!({ "r": n, "g": n, "b": n, "a": n }))
}

fn time() -> Value {
    let nsec = json!({ "type": "integer", "minimum": 0, "maximum": 999_999_999 });
    object("time", json!({ "sec": uint(), "nsec": nsec }))
}

fn duration() -> Value {
    let nsec = json!({ "type": "integer", "minimum": 0, "maximum": 999_999_999 });
    object("duration", json!({ "sec": { "type": "integer" }, "nsec": nsec }))
}

fn enumeration(title: &str, values: &[(&str, u8)]) -> Value {
    let one_of: Vec<Value> =
        values.iter().map(|(name, v)| json!({ "title": name, "const": v })).collect();
    json!({ "title": title, "oneOf": one_of })
}

fn object(title: &str, properties: Value) -> Value {
    json!({ "title": title, "type": "object", "properties": properties })
}

fn array(items: Value) -> Value {
    json!({ "type": "array", "items": items })
}

fn bytes() -> Value {
    json!({ "type": "string", "contentEncoding": "base64" })
}

fn string() -> Value {
    json!({ "type": "string" })
}

fn number() -> Value {
    json!({ "type": "number" })
}

fn uint() -> Value {
    json!({ "type": "integer", "minimum": 0 })
}

fn boolean() -> Value {
    json!({ "type": "boolean" })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every schema is valid JSON naming its message type in `title`.
    #[test]
    fn schemas_parse_and_carry_titles() {
        for def in [POINT_CLOUD, FRAME_TRANSFORM, SCENE_UPDATE] {
            let (name, text) = (def.name, (def.text)());
            let v: Value = serde_json::from_str(&text).unwrap_or(Value::Null);
            assert_eq!(v["title"], json!(name), "schema {name}");
            assert_eq!(v["type"], json!("object"), "schema {name}");
        }
    }

    #[test]
    fn numeric_type_float32_is_seven() {
        let v: Value = serde_json::from_str(&point_cloud()).unwrap_or(Value::Null);
        let one_of = &v["properties"]["fields"]["items"]["properties"]["type"]["oneOf"];
        let float32 = one_of
            .as_array()
            .and_then(|a| a.iter().find(|e| e["title"] == "FLOAT32"))
            .map(|e| e["const"].clone());
        assert_eq!(float32, Some(json!(7)));
    }
}
