//! A small recording read back with the `mcap` crate's reader (independent of the recorder's
//! code): topics, schema names and encodings, message counts and times, the point cloud layout,
//! the summary section that lets Foxglove seek, and byte-identical output for identical input.

use base64::Engine;
use serde_json::Value;
use slammot::record::{LinkViz, RecordSummary, Recorder};
use slammot::world::scene::{Shape, StaticKind, StaticObject, StaticScene};
use slammot_algos::{Box3, LidarPoint, OrientedBox, PointCloud, Pose2, Pose3};
use std::collections::BTreeMap;
use std::io::Cursor;

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// A cloud of `n` points with distinct, exactly representable coordinates.
fn cloud(n: usize, stamp_ns: u64) -> PointCloud {
    let points = (0..n)
        .map(|i| LidarPoint {
            x_m: i as f32 * 0.5,
            y_m: -(i as f32) * 0.25,
            z_m: 1.0 + i as f32 * 0.125,
            intensity: (i % 8) as f32 / 8.0,
            time_offset_s: 0.0,
        })
        .collect();
    PointCloud { stamp_ns, points }
}

fn static_scene() -> StaticScene {
    let footprint = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [4.0, 4.0], [4.0, 8.0], [0.0, 8.0]];
    let obj = |id, kind, shape| StaticObject { id, kind, shape, reflectivity: 0.5 };
    StaticScene {
        ground_z_m: 0.0,
        ground_reflectivity: 0.2,
        objects: vec![
            obj(1, StaticKind::Building, Shape::Prism { footprint, z_min_m: 0.0, z_max_m: 12.0 }),
            obj(
                2,
                StaticKind::Pole,
                Shape::Cylinder { center: [20.0, 3.0], radius_m: 0.1, z_min_m: 0.0, z_max_m: 6.0 },
            ),
            obj(3, StaticKind::Tree, Shape::Sphere { center: [25.0, 3.0, 4.0], radius_m: 1.5 }),
        ],
    }
}

const CLOUD_SIZES: [usize; 2] = [100, 37];
const T0_NS: u64 = 100_000_000;
const T1_NS: u64 = 1_200_000_000;

/// Writes the fixed test recording: static scene at t = 0, then two frames with one cloud each.
fn record<W: std::io::Write + std::io::Seek>(
    rec: &mut Recorder<W>,
) -> Result<(), Box<dyn std::error::Error>> {
    let lanes =
        vec![vec![[-50.0, -3.0], [50.0, -3.0]], vec![[-50.0, 3.0], [0.0, 3.0], [5.0, 50.0]]];
    rec.static_scene(0, &static_scene(), &lanes)?;
    let mount = Pose3::new(Pose2::IDENTITY, 1.8);
    let bev = |x| OrientedBox::new(x, 0.0, 0.1, 4.5, 1.9);
    for (k, (t_ns, cav)) in [(T0_NS, "a"), (T1_NS, "b")].into_iter().enumerate() {
        let x = 10.0 * k as f64;
        rec.cav_frames(t_ns, cav, Pose3::new(Pose2::new(x, 0.0, 0.2), 0.0), mount)?;
        rec.point_cloud(t_ns, cav, &cloud(CLOUD_SIZES[k], t_ns))?;
        let boxes = vec![
            (
                "cav/a".to_string(),
                Box3 { bev: bev(x), z_min_m: 0.0, height_m: 1.6 },
                [0.0, 0.4, 1.0, 1.0],
            ),
            (
                "car/7".to_string(),
                Box3 { bev: bev(x + 8.0), z_min_m: 0.0, height_m: 1.5 },
                [1.0; 4],
            ),
        ];
        rec.vehicles(t_ns, &boxes)?;
        let link = LinkViz {
            from_name: "a".into(),
            to_name: "b".into(),
            from_m: [x, 0.0, 1.5],
            to_m: [x + 20.0, 0.0, 1.5],
            delivered: k == 0,
            label: format!("{} B", 1000 + k),
        };
        rec.links(t_ns, &[link])?;
        rec.detections(t_ns, "/cav/a/detections", &[(bev(x + 8.2), 0.87)])?;
    }
    Ok(())
}

fn record_to_vec() -> Result<(RecordSummary, Vec<u8>), Box<dyn std::error::Error>> {
    let mut rec = Recorder::new(Cursor::new(Vec::new()))?;
    record(&mut rec)?;
    let (summary, out) = rec.finish_into_inner()?;
    Ok((summary, out.into_inner()))
}

fn record_to_file() -> Result<(RecordSummary, Vec<u8>), Box<dyn std::error::Error>> {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("run.mcap");
    let mut rec = Recorder::create(&path)?;
    record(&mut rec)?;
    let summary = rec.finish()?;
    Ok((summary, std::fs::read(&path)?))
}

fn expected_counts() -> BTreeMap<String, u64> {
    [
        ("/static", 1),
        ("/tf", 4),
        ("/cav/a/lidar", 1),
        ("/cav/b/lidar", 1),
        ("/vehicles", 2),
        ("/links", 2),
        ("/cav/a/detections", 2),
    ]
    .into_iter()
    .map(|(t, n)| (t.to_string(), n))
    .collect()
}

#[test]
fn channels_schemas_and_counts() -> TestResult {
    let (summary, bytes) = record_to_file()?;
    assert_eq!(summary.messages_per_topic, expected_counts());
    assert_eq!(summary.message_count, 13);

    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    for msg in mcap::MessageStream::new(&bytes)? {
        let msg = msg?;
        let ch = &msg.channel;
        *counts.entry(ch.topic.clone()).or_default() += 1;
        assert_eq!(ch.message_encoding, "json", "topic {}", ch.topic);
        let schema = ch.schema.as_ref().ok_or("channel without schema")?;
        assert_eq!(schema.encoding, "jsonschema");
        let want = match ch.topic.as_str() {
            "/tf" => "foxglove.FrameTransform",
            t if t.ends_with("/lidar") => "foxglove.PointCloud",
            _ => "foxglove.SceneUpdate",
        };
        assert_eq!(schema.name, want, "topic {}", ch.topic);
        let schema_json: Value = serde_json::from_slice(&schema.data)?;
        assert_eq!(schema_json["title"], want);
        assert_eq!(msg.log_time, msg.publish_time);
        let json: Value = serde_json::from_slice(&msg.data)?;
        check_stamp(&json, msg.log_time, &ch.topic);
    }
    assert_eq!(counts, expected_counts());
    Ok(())
}

/// The message's own `{sec, nsec}` stamp equals its log time.
fn check_stamp(json: &Value, log_time_ns: u64, topic: &str) {
    let stamp = if json.get("entities").is_some() {
        &json["entities"][0]["timestamp"]
    } else {
        &json["timestamp"]
    };
    let (sec, nsec) = (stamp["sec"].as_u64(), stamp["nsec"].as_u64());
    let want = (log_time_ns / 1_000_000_000, log_time_ns % 1_000_000_000);
    assert_eq!((sec, nsec), (Some(want.0), Some(want.1)), "topic {topic}");
}

#[test]
fn point_clouds_decode() -> TestResult {
    let (_, bytes) = record_to_vec()?;
    let mut seen = Vec::new();
    for msg in mcap::MessageStream::new(&bytes)? {
        let msg = msg?;
        if !msg.channel.topic.ends_with("/lidar") {
            continue;
        }
        let json: Value = serde_json::from_slice(&msg.data)?;
        let k = seen.len();
        let cav = ["a", "b"][k];
        assert_eq!(msg.channel.topic, format!("/cav/{cav}/lidar"));
        assert_eq!(json["frame_id"], format!("cav/{cav}/lidar"));
        assert_eq!(json["point_stride"], 16);
        let fields: Vec<(String, u64, u64)> = json["fields"]
            .as_array()
            .ok_or("fields is not an array")?
            .iter()
            .map(|f| {
                let name = f["name"].as_str().unwrap_or("").to_string();
                (name, f["offset"].as_u64().unwrap_or(99), f["type"].as_u64().unwrap_or(99))
            })
            .collect();
        let want: Vec<(String, u64, u64)> = [("x", 0), ("y", 4), ("z", 8), ("intensity", 12)]
            .iter()
            .map(|(n, o)| (n.to_string(), *o, 7))
            .collect();
        assert_eq!(fields, want);
        let data = base64::engine::general_purpose::STANDARD
            .decode(json["data"].as_str().ok_or("data is not a string")?)?;
        assert_eq!(data.len(), 16 * CLOUD_SIZES[k]);
        let input = cloud(CLOUD_SIZES[k], 0);
        let last = &input.points[CLOUD_SIZES[k] - 1];
        let off = 16 * (CLOUD_SIZES[k] - 1);
        let f = |i: usize| f32::from_le_bytes([data[i], data[i + 1], data[i + 2], data[i + 3]]);
        assert_eq!(
            [f(off), f(off + 4), f(off + 8), f(off + 12)],
            [last.x_m, last.y_m, last.z_m, last.intensity]
        );
        seen.push(msg.log_time);
    }
    assert_eq!(seen, [T0_NS, T1_NS]);
    Ok(())
}

#[test]
fn transforms_and_scene_updates() -> TestResult {
    let (_, bytes) = record_to_vec()?;
    let mut tf_pairs = Vec::new();
    for msg in mcap::MessageStream::new(&bytes)? {
        let msg = msg?;
        let json: Value = serde_json::from_slice(&msg.data)?;
        match msg.channel.topic.as_str() {
            "/tf" => {
                let parent = json["parent_frame_id"].as_str().unwrap_or("").to_string();
                let child = json["child_frame_id"].as_str().unwrap_or("").to_string();
                if child.ends_with("/lidar") {
                    assert_eq!(json["translation"]["z"], 1.8);
                    assert_eq!(json["rotation"]["w"], 1.0);
                }
                tf_pairs.push((parent, child));
            }
            "/static" => {
                let entities = json["entities"].as_array().ok_or("no entities")?;
                assert_eq!(entities.len(), 3 + 2, "3 objects and 2 lanes");
                for e in entities {
                    assert_eq!(e["frame_id"], "world");
                    assert_eq!(e["lifetime"], serde_json::json!({ "sec": 0, "nsec": 0 }));
                }
                let building = &entities[0]["triangles"][0]["points"];
                assert_eq!(building.as_array().map(|a| a.len()), Some(3 * (2 * 6 + 4)));
                assert_eq!(entities[1]["cylinders"][0]["size"]["z"], 6.0);
                assert_eq!(entities[4]["lines"][0]["points"].as_array().map(|a| a.len()), Some(3));
            }
            "/vehicles" => {
                let ids: Vec<&str> = json["entities"]
                    .as_array()
                    .ok_or("no entities")?
                    .iter()
                    .filter_map(|e| e["id"].as_str())
                    .collect();
                assert_eq!(ids, ["cav/a", "car/7"]);
                assert_eq!(json["deletions"][0]["type"], 1, "delete ALL before redrawing");
            }
            "/links" => {
                let colour = &json["entities"][0]["lines"][0]["color"];
                let delivered = msg.log_time == T0_NS;
                assert_eq!(colour["g"].as_f64().map(|g| g > 0.5), Some(delivered));
            }
            _ => {}
        }
    }
    let frames = |p: &str, c: &str| (p.to_string(), c.to_string());
    assert_eq!(
        tf_pairs,
        [
            frames("world", "cav/a/base"),
            frames("cav/a/base", "cav/a/lidar"),
            frames("world", "cav/b/base"),
            frames("cav/b/base", "cav/b/lidar"),
        ]
    );
    Ok(())
}

/// The summary section (schemas, channels, statistics, chunk indexes) and summary offsets are
/// present, so readers can seek without scanning the file.
#[test]
fn summary_section_is_indexed() -> TestResult {
    let (_, bytes) = record_to_file()?;
    let footer = mcap::read::footer(&bytes)?;
    assert!(footer.summary_start > 0 && footer.summary_offset_start > footer.summary_start);
    let summary = mcap::Summary::read(&bytes)?.ok_or("no summary section")?;
    let stats = summary.stats.as_ref().ok_or("no statistics")?;
    assert_eq!(stats.message_count, 13);
    assert_eq!(stats.channel_count, 7);
    assert_eq!(stats.schema_count, 3);
    assert_eq!((stats.message_start_time, stats.message_end_time), (0, T1_NS));
    assert!(!summary.chunk_indexes.is_empty());
    let topics: Vec<String> = summary.channels.values().map(|c| c.topic.clone()).collect();
    let mut topics = topics;
    topics.sort();
    let want: Vec<String> = expected_counts().into_keys().collect();
    assert_eq!(topics, want);
    // Seek to one chunk through its index and read its messages.
    let chunk = &summary.chunk_indexes[0];
    let in_chunk = summary.stream_chunk(&bytes, chunk)?.count();
    assert!(in_chunk > 0);
    Ok(())
}

#[test]
fn same_input_same_bytes() -> TestResult {
    let (_, a) = record_to_vec()?;
    let (_, b) = record_to_vec()?;
    let (_, c) = record_to_file()?;
    assert_eq!(a.len(), b.len());
    assert!(a == b, "two in-memory recordings differ");
    assert!(a == c, "file and in-memory recordings differ");
    // For inspection with other readers (e.g. Foxglove, the `mcap` CLI or Python library).
    if let Some(path) = std::env::var_os("SLAMMOT_RECORD_SAMPLE") {
        std::fs::write(path, &a)?;
    }
    Ok(())
}
