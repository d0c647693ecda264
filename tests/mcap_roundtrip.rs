//! A small recording read back with the `mcap` crate's reader (independent of the recorder's
//! code): topics, schema names and encodings, message counts and times, protobuf point clouds
//! decoded (the SDK's `PointCloud` type, and its bytes parsed by hand), the summary section that
//! lets Foxglove seek, zstd chunks, and byte-identical output for identical input.

use foxglove::schemas::{FrameTransform, Log, PointCloud as PbCloud, SceneUpdate};
use foxglove::Decode;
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
            time_offset_s: i as f32 / 1024.0,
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
fn record<W: std::io::Write + std::io::Seek + Send + 'static>(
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
        rec.channel_event(t_ns, k == 0, "channel", &format!("rx msg{k} 0->1 ok"))?;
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
        ("/channel/events", 2),
    ]
    .into_iter()
    .map(|(t, n)| (t.to_string(), n))
    .collect()
}

#[test]
fn channels_schemas_and_counts() -> TestResult {
    let (summary, bytes) = record_to_file()?;
    assert_eq!(summary.messages_per_topic, expected_counts());
    assert_eq!(summary.message_count, 15);

    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    for msg in mcap::MessageStream::new(&bytes)? {
        let msg = msg?;
        let ch = &msg.channel;
        *counts.entry(ch.topic.clone()).or_default() += 1;
        assert_eq!(ch.message_encoding, "protobuf", "topic {}", ch.topic);
        let schema = ch.schema.as_ref().ok_or("channel without schema")?;
        assert_eq!(schema.encoding, "protobuf");
        let want = match ch.topic.as_str() {
            "/tf" => "foxglove.FrameTransform",
            "/channel/events" => "foxglove.Log",
            t if t.ends_with("/lidar") => "foxglove.PointCloud",
            _ => "foxglove.SceneUpdate",
        };
        assert_eq!(schema.name, want, "topic {}", ch.topic);
        // The schema is a FileDescriptorSet naming the message's .proto file.
        let proto = format!("foxglove/{}.proto", want.trim_start_matches("foxglove."));
        assert!(contains(&schema.data, proto.as_bytes()), "{} lacks {proto}", ch.topic);
        assert_eq!(msg.log_time, msg.publish_time);
        check_stamp(&msg.data, &ch.topic, msg.log_time)?;
    }
    assert_eq!(counts, expected_counts());
    Ok(())
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

/// The message's own timestamp equals its log time.
fn check_stamp(data: &[u8], topic: &str, log_time_ns: u64) -> TestResult {
    let stamp = match topic {
        "/tf" => FrameTransform::decode(data)?.timestamp,
        "/channel/events" => Log::decode(data)?.timestamp,
        t if t.ends_with("/lidar") => PbCloud::decode(data)?.timestamp,
        _ => {
            let update = SceneUpdate::decode(data)?;
            update.entities.first().and_then(|e| e.timestamp)
        }
    };
    let stamp = stamp.ok_or_else(|| format!("{topic}: no timestamp"))?;
    let want = (log_time_ns / 1_000_000_000, log_time_ns % 1_000_000_000);
    assert_eq!((u64::from(stamp.sec()), u64::from(stamp.nsec())), want, "topic {topic}");
    Ok(())
}

/// Reads a protobuf varint at `*i`.
fn varint(b: &[u8], i: &mut usize) -> Result<u64, String> {
    let mut v = 0u64;
    for shift in (0..64).step_by(7) {
        let byte = *b.get(*i).ok_or("truncated varint")?;
        *i += 1;
        v |= u64::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            return Ok(v);
        }
    }
    Err("varint too long".into())
}

/// The top-level fields of a protobuf message as (field number, wire type, bytes or value).
fn pb_fields(b: &[u8]) -> Result<Vec<(u64, u64, Vec<u8>)>, String> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let key = varint(b, &mut i)?;
        let (field, wire) = (key >> 3, key & 7);
        let value = match wire {
            0 => varint(b, &mut i)?.to_le_bytes().to_vec(),
            1 | 5 => {
                let n = if wire == 1 { 8 } else { 4 };
                let v = b.get(i..i + n).ok_or("truncated fixed field")?.to_vec();
                i += n;
                v
            }
            2 => {
                let n = usize::try_from(varint(b, &mut i)?).map_err(|e| e.to_string())?;
                let v = b.get(i..i + n).ok_or("truncated bytes field")?.to_vec();
                i += n;
                v
            }
            w => return Err(format!("wire type {w}")),
        };
        out.push((field, wire, value));
    }
    Ok(out)
}

/// A `foxglove.PointCloud` parsed by hand from its protobuf bytes (field numbers of
/// foxglove/PointCloud.proto: 2 frame_id, 4 point_stride fixed32, 5 fields, 6 data):
/// (frame_id, point_stride, [(name, offset, type)], data).
type HandCloud = (String, u32, Vec<(String, u64, u64)>, Vec<u8>);

fn parse_cloud(b: &[u8]) -> Result<HandCloud, String> {
    let (mut frame, mut stride, mut fields, mut data) = (String::new(), 0, Vec::new(), Vec::new());
    for (field, _, v) in pb_fields(b)? {
        match field {
            2 => frame = String::from_utf8(v).map_err(|e| e.to_string())?,
            4 => stride = u32::from_le_bytes(v.try_into().map_err(|_| "stride is not fixed32")?),
            5 => {
                let (mut name, mut offset, mut ty) = (String::new(), 0, 0);
                for (f, _, w) in pb_fields(&v)? {
                    // A varint (8 bytes here) or a fixed32 (`offset`), little-endian.
                    let num = || w.iter().rev().fold(0u64, |acc, &b| (acc << 8) | u64::from(b));
                    match f {
                        1 => name = String::from_utf8(w.clone()).map_err(|e| e.to_string())?,
                        2 => offset = num(),
                        3 => ty = num(),
                        _ => {}
                    }
                }
                fields.push((name, offset, ty));
            }
            6 => data = v,
            _ => {}
        }
    }
    Ok((frame, stride, fields, data))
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
        let k = seen.len();
        let cav = ["a", "b"][k];
        assert_eq!(msg.channel.topic, format!("/cav/{cav}/lidar"));
        // By hand, from the protobuf wire format.
        let (frame, stride, fields, data) = parse_cloud(&msg.data)?;
        assert_eq!(frame, format!("cav/{cav}/lidar"));
        assert_eq!(stride, 20);
        let want: Vec<(String, u64, u64)> =
            [("x", 0), ("y", 4), ("z", 8), ("intensity", 12), ("time", 16)]
                .iter()
                .map(|(n, o)| (n.to_string(), *o, 7))
                .collect();
        assert_eq!(fields, want, "FLOAT32 (7) fields");
        assert_eq!(data.len(), 20 * CLOUD_SIZES[k], "point count");
        // With the SDK's own type: the same layout.
        let pc = PbCloud::decode(&msg.data[..])?;
        assert_eq!(pc.data.as_ref(), data.as_slice());
        assert_eq!(pc.fields.len(), 5);
        let input = cloud(CLOUD_SIZES[k], 0);
        let last = &input.points[CLOUD_SIZES[k] - 1];
        let off = 20 * (CLOUD_SIZES[k] - 1);
        let f = |i: usize| f32::from_le_bytes([data[i], data[i + 1], data[i + 2], data[i + 3]]);
        assert_eq!(
            [f(off), f(off + 4), f(off + 8), f(off + 12), f(off + 16)],
            [last.x_m, last.y_m, last.z_m, last.intensity, last.time_offset_s]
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
        match msg.channel.topic.as_str() {
            "/tf" => {
                let tf = FrameTransform::decode(&msg.data[..])?;
                if tf.child_frame_id.ends_with("/lidar") {
                    assert_eq!(tf.translation.map(|t| t.z), Some(1.8));
                    assert_eq!(tf.rotation.map(|q| q.w), Some(1.0));
                }
                tf_pairs.push((tf.parent_frame_id, tf.child_frame_id));
            }
            "/static" => {
                let update = SceneUpdate::decode(&msg.data[..])?;
                let entities = &update.entities;
                assert_eq!(entities.len(), 3 + 2, "3 objects and 2 lanes");
                for e in entities {
                    assert_eq!(e.frame_id, "world");
                    let life = e.lifetime.ok_or("no lifetime")?;
                    assert_eq!((life.sec(), life.nsec()), (0, 0));
                }
                assert_eq!(entities[0].triangles[0].points.len(), 3 * (2 * 6 + 4));
                assert_eq!(entities[1].cylinders[0].size.map(|s| s.z), Some(6.0));
                assert_eq!(entities[4].lines[0].points.len(), 3);
            }
            "/vehicles" => {
                let update = SceneUpdate::decode(&msg.data[..])?;
                let ids: Vec<&str> = update.entities.iter().map(|e| e.id.as_str()).collect();
                assert_eq!(ids, ["cav/a", "car/7"]);
                assert_eq!(update.deletions[0].r#type, 1, "delete ALL before redrawing");
            }
            "/links" => {
                let update = SceneUpdate::decode(&msg.data[..])?;
                let colour = update.entities[0].lines[0].color.ok_or("no colour")?;
                let delivered = msg.log_time == T0_NS;
                assert_eq!(colour.g > 0.5, delivered);
            }
            "/channel/events" => {
                let log = Log::decode(&msg.data[..])?;
                let delivered = msg.log_time == T0_NS;
                assert_eq!(log.level, if delivered { 2 } else { 3 }, "INFO or WARNING");
                assert_eq!(log.name, "channel");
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
    assert_eq!(stats.message_count, 15);
    assert_eq!(stats.channel_count, 8);
    assert_eq!(stats.schema_count, 4);
    assert_eq!((stats.message_start_time, stats.message_end_time), (0, T1_NS));
    assert!(!summary.chunk_indexes.is_empty());
    assert!(summary.chunk_indexes.iter().all(|c| c.compression == "zstd"), "zstd chunks");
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

/// Messages per topic of any recording, read with the `mcap` crate from its summary section and
/// counted again by streaming every message: `SLAMMOT_RECORDING=run.mcap cargo test --test
/// mcap_roundtrip -- --ignored --nocapture`.
#[test]
#[ignore = "reads the recording named by SLAMMOT_RECORDING"]
fn messages_per_topic_of_a_recording() -> TestResult {
    let path = std::env::var_os("SLAMMOT_RECORDING").ok_or("SLAMMOT_RECORDING is not set")?;
    let bytes = std::fs::read(&path)?;
    let summary = mcap::Summary::read(&bytes)?.ok_or("no summary section")?;
    let stats = summary.stats.as_ref().ok_or("no statistics")?;
    let mut from_summary: BTreeMap<String, u64> = BTreeMap::new();
    for (id, n) in &stats.channel_message_counts {
        let topic = summary.channels.get(id).map_or("?".to_string(), |c| c.topic.clone());
        *from_summary.entry(topic).or_default() += n;
    }
    let mut streamed: BTreeMap<String, u64> = BTreeMap::new();
    for msg in mcap::MessageStream::new(&bytes)? {
        *streamed.entry(msg?.channel.topic.clone()).or_default() += 1;
    }
    assert_eq!(streamed, from_summary);
    println!("{} bytes, {} messages", bytes.len(), stats.message_count);
    for (topic, n) in &streamed {
        println!("{topic}\t{n}");
    }
    Ok(())
}
