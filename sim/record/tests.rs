//! Unit tests of the recorder: messages decode back through the SDK's protobuf types, names are
//! checked, channels keep one schema, sequence numbers count per channel, a recorder without a
//! file keeps nothing.

use super::*;
use crate::world::scene::{Shape, StaticKind, StaticObject, StaticScene};
use foxglove::Decode;
use slammot_algos::{Box3, LidarPoint, OrientedBox, Pose3};
use std::io::Cursor;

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

/// Encodes `msg` with the SDK and decodes it back.
fn round_trip<M: Encode + Decode>(msg: &M) -> Option<M> {
    let mut buf = Vec::new();
    msg.encode(&mut buf).ok()?;
    M::decode(buf.as_slice()).ok()
}

/// Every kind of message survives protobuf encoding unchanged.
#[test]
fn messages_round_trip_through_protobuf() {
    let p = RecordParams::default();
    let pt = LidarPoint { x_m: 1.0, y_m: 2.0, z_m: 3.0, intensity: 0.4, time_offset_s: 0.05 };
    let cloud = slammot_algos::PointCloud { stamp_ns: 5, points: vec![pt; 3] };
    let pc = convert::point_cloud(5, "cav/a/lidar", &cloud, &p);
    assert_eq!(round_trip(&pc).as_ref(), Some(&pc));
    assert_eq!(pc.data.len(), 3 * convert::POINT_STRIDE_BYTES as usize);
    let tf = convert::frame_transform(5, "world", "cav/a/base", Pose3::default());
    assert_eq!(round_trip(&tf).as_ref(), Some(&tf));
    let lanes = vec![vec![[0.0, -5.0], [50.0, -5.0]]];
    let statics = static_viz::static_entities(0, &scene(), &lanes, &p);
    let update = SceneUpdate { deletions: vec![], entities: statics };
    assert_eq!(round_trip(&update).as_ref(), Some(&update));
    let b = Box3 { bev: OrientedBox::new(1.0, 2.0, 0.3, 4.0, 2.0), z_min_m: 0.0, height_m: 1.5 };
    let vehicles = dynamic_viz::vehicle_entities(5, &[("cav/a".into(), b, [1.0; 4])]);
    let update = messages::replace_all(5, vehicles);
    assert_eq!(round_trip(&update).as_ref(), Some(&update));
    let dets = dynamic_viz::detection_entities(5, &[(b.bev, 0.9)], &p);
    let update = messages::replace_all(5, dets);
    assert_eq!(round_trip(&update).as_ref(), Some(&update));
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

/// Sequence numbers count from 1 per channel; log and publish times are `t_ns`.
#[test]
fn sequences_count_per_channel() -> Result<(), Box<dyn std::error::Error>> {
    let mut rec = Recorder::new(Cursor::new(Vec::new()))?;
    for i in 0..3u64 {
        rec.transform(10 * i, "world", "cav/a/base", Pose3::default())?;
        rec.vehicles(10 * i + 1, &[])?;
    }
    rec.channel_event(40, false, "channel", "drop msg1 0->1 Collision")?;
    let (summary, out) = rec.finish_into_inner()?;
    assert_eq!(summary.message_count, 7);
    let bytes = out.into_inner();
    let mut seen: BTreeMap<String, Vec<(u32, u64, u64)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes)? {
        let m = m?;
        seen.entry(m.channel.topic.clone()).or_default().push((
            m.sequence,
            m.log_time,
            m.publish_time,
        ));
        if m.channel.topic == LOG_TOPIC {
            let log = Log::decode(&m.data[..])?;
            assert_eq!(log.level, foxglove::schemas::log::Level::Warning as i32);
            assert_eq!(
                (log.name.as_str(), log.message.as_str()),
                ("channel", "drop msg1 0->1 Collision")
            );
        }
    }
    assert_eq!(seen[TF_TOPIC], [(1, 0, 0), (2, 10, 10), (3, 20, 20)]);
    assert_eq!(seen[VEHICLES_TOPIC], [(1, 1, 1), (2, 11, 11), (3, 21, 21)]);
    assert_eq!(seen[LOG_TOPIC], [(1, 40, 40)]);
    Ok(())
}

/// Without a file nothing is written, the counts are still kept, and asking for the output
/// says there is none.
#[test]
fn recorder_without_file() -> Result<(), RecordError> {
    let mut rec: Recorder<Cursor<Vec<u8>>> = Recorder::without_file(RecordParams::default());
    rec.vehicles(0, &[])?;
    let err = rec.finish_into_inner();
    assert!(matches!(err, Err(RecordError::NoFile)), "{err:?}");
    let mut rec: Recorder<Cursor<Vec<u8>>> = Recorder::without_file(RecordParams::default());
    rec.vehicles(0, &[])?;
    assert_eq!(rec.finish()?.message_count, 1);
    Ok(())
}
