//! The live view: a Foxglove WebSocket client on loopback (`tungstenite`, subprotocol
//! `foxglove.sdk.v1`, the one the SDK's server negotiates) connects to a recorder serving live,
//! is advertised the cloud and static-scene topics, subscribes, and receives a protobuf cloud
//! (decoded with the SDK's type) and the static scene, which is repeated for viewers that join
//! after it was written. Bounded: the client gives up after 10 s.

use foxglove::schemas::{PointCloud as PbCloud, SceneUpdate};
use foxglove::Decode;
use serde_json::Value;
use slammot::record::{LiveOptions, LivePace, RecordParams, Recorder};
use slammot::world::scene::{Shape, StaticKind, StaticObject, StaticScene};
use slammot_algos::{LidarPoint, PointCloud};
use std::collections::BTreeMap;
use std::io::Cursor;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::{Message, WebSocket};

type TestResult = Result<(), Box<dyn std::error::Error>>;

const POINTS: usize = 64;
const DEADLINE: Duration = Duration::from_secs(10);

/// What the client saw: cloud point counts and static-scene entity counts received.
#[derive(Debug, Default)]
struct Seen {
    clouds: Vec<usize>,
    statics: Vec<usize>,
}

/// Connects, subscribes to the advertised `/cav/a/lidar` and `/static`, and reads until it got
/// a message of each (or the deadline passes).
fn client(port: u16) -> Result<Seen, String> {
    let mut req =
        format!("ws://127.0.0.1:{port}").into_client_request().map_err(|e| e.to_string())?;
    let protocol = "foxglove.sdk.v1".parse().map_err(|_| "header value")?;
    req.headers_mut().insert("sec-websocket-protocol", protocol);
    let (mut ws, _) = tungstenite::connect(req).map_err(|e| format!("connect: {e}"))?;
    set_timeout(&ws)?;
    let start = Instant::now();
    // Subscription id -> topic.
    let mut subscribed: BTreeMap<u32, String> = BTreeMap::new();
    let mut seen = Seen::default();
    while start.elapsed() < DEADLINE && (seen.clouds.is_empty() || seen.statics.is_empty()) {
        let msg = match ws.read() {
            Ok(m) => m,
            Err(tungstenite::Error::Io(e))
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                continue
            }
            Err(e) => return Err(format!("read: {e}")),
        };
        match msg {
            Message::Text(text) => {
                let json: Value = serde_json::from_str(text.as_str()).map_err(|e| e.to_string())?;
                if json["op"] != "advertise" {
                    continue;
                }
                let mut subs = Vec::new();
                for ch in json["channels"].as_array().into_iter().flatten() {
                    let topic = ch["topic"].as_str().unwrap_or_default();
                    if topic == "/cav/a/lidar" || topic == "/static" {
                        assert_eq!(ch["encoding"], "protobuf", "{topic}");
                        let id = subscribed.len() as u32 + 1;
                        subscribed.insert(id, topic.to_string());
                        subs.push(serde_json::json!({ "id": id, "channelId": ch["id"] }));
                    }
                }
                if !subs.is_empty() {
                    let sub = serde_json::json!({ "op": "subscribe", "subscriptions": subs });
                    ws.send(Message::text(sub.to_string())).map_err(|e| e.to_string())?;
                }
            }
            Message::Binary(data) => {
                // Opcode 1 (message data), subscription id u32, log time u64, payload.
                if data.len() < 13 || data[0] != 1 {
                    continue;
                }
                let sub = u32::from_le_bytes([data[1], data[2], data[3], data[4]]);
                let payload = &data[13..];
                match subscribed.get(&sub).map(String::as_str) {
                    Some("/cav/a/lidar") => {
                        let pc = PbCloud::decode(payload).map_err(|e| e.to_string())?;
                        seen.clouds.push(pc.data.len() / pc.point_stride.max(1) as usize);
                    }
                    Some("/static") => {
                        let update = SceneUpdate::decode(payload).map_err(|e| e.to_string())?;
                        seen.statics.push(update.entities.len());
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    let _ = ws.close(None);
    Ok(seen)
}

fn set_timeout(
    ws: &WebSocket<tungstenite::stream::MaybeTlsStream<std::net::TcpStream>>,
) -> Result<(), String> {
    if let tungstenite::stream::MaybeTlsStream::Plain(s) = ws.get_ref() {
        s.set_read_timeout(Some(Duration::from_millis(100))).map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn cloud(stamp_ns: u64) -> PointCloud {
    let p = LidarPoint { x_m: 1.0, y_m: 2.0, z_m: 0.5, intensity: 0.3, time_offset_s: 0.01 };
    PointCloud { stamp_ns, points: vec![p; POINTS] }
}

fn scene() -> StaticScene {
    let pole = Shape::Cylinder { center: [5.0, 0.0], radius_m: 0.1, z_min_m: 0.0, z_max_m: 5.0 };
    StaticScene {
        ground_z_m: 0.0,
        ground_reflectivity: 0.2,
        objects: vec![StaticObject {
            id: 1,
            kind: StaticKind::Pole,
            shape: pole,
            reflectivity: 0.5,
        }],
    }
}

#[test]
fn live_view_serves_clouds_and_the_static_scene() -> TestResult {
    let mut rec: Recorder<Cursor<Vec<u8>>> = Recorder::without_file(RecordParams::default());
    let opts = LiveOptions {
        port: 0,
        pace: LivePace::Fast,
        static_repeat_ns: 50_000_000,
        ..LiveOptions::default()
    };
    let port = rec.serve_live(&opts)?;
    assert_ne!(port, 0);
    // Written before any viewer connects: only the repeats can reach the client.
    rec.static_scene(0, &scene(), &[vec![[0.0, 0.0], [10.0, 0.0]]])?;
    let done = Arc::new(AtomicBool::new(false));
    let client_done = done.clone();
    let viewer = std::thread::spawn(move || {
        let seen = client(port);
        client_done.store(true, Ordering::SeqCst);
        seen
    });
    let start = Instant::now();
    let mut t_ns = 0;
    while !done.load(Ordering::SeqCst) && start.elapsed() < DEADLINE {
        rec.point_cloud(t_ns, "a", &cloud(t_ns))?;
        t_ns += 100_000_000;
        std::thread::sleep(Duration::from_millis(20));
    }
    let summary = rec.finish()?;
    let seen = viewer.join().map_err(|_| "client thread panicked")??;
    assert!(!seen.clouds.is_empty(), "no cloud received: {seen:?}");
    assert!(seen.clouds.iter().all(|&n| n == POINTS), "{seen:?}");
    assert_eq!(seen.statics.first(), Some(&2), "one pole and one lane: {seen:?}");
    assert_eq!(summary.messages_per_topic["/static"], 1, "the file's copy only");
    Ok(())
}
