//! Recordings of a run that Foxglove opens, through the Foxglove SDK: LiDAR clouds, frame
//! transforms, vehicle boxes, the static scene, communication links, detections and the
//! channel's message events, as protobuf-encoded Foxglove well-known messages, written into an
//! MCAP file (zstd chunks) and/or served live over the Foxglove WebSocket protocol.
//!
//! ```text
//!  call           topic                schema                  frame / note
//!  point_cloud    /cav/{name}/lidar    foxglove.PointCloud     cav/{name}/lidar; x y z
//!                                                              intensity time (f32, 20 B)
//!  transform      /tf                  foxglove.FrameTransform world -> cav/{name}/base
//!   (cav_frames)                                              cav/{name}/base -> .../lidar
//!  vehicles       /vehicles            foxglove.SceneUpdate    world, replaces earlier boxes
//!  static_scene   /static              foxglove.SceneUpdate    world, lifetime 0 (forever)
//!  links          /links               foxglove.SceneUpdate    world, replaces earlier links
//!  detections     caller's topic       foxglove.SceneUpdate    world, replaces earlier boxes
//!  channel_event  /channel/events      foxglove.Log            one line per delivery / drop
//!        |
//!        v  foxglove::Context: one channel per topic, made on first use; log time = t_ns
//!  +-> foxglove MCAP writer: zstd chunks, message indexes, summary section, footer
//!  +-> foxglove WebSocket server (`serve_live`): the same channels, paced (see `live`)
//! ```
//!
//! Each recorder has a context of its own, so recordings made at the same time (tests, sweeps)
//! never mix. Messages carry `log_time = publish_time = t_ns` and a per-channel sequence number
//! counting from 1 (the SDK's). The file holds no wall-clock time: its header names the SDK and
//! the `mcap` crate with fixed version strings, chunks are compressed single-threaded, and
//! channels, schemas and chunks follow the order of the calls, so the same calls give the same
//! bytes.
//!
//! Write errors of single messages are not returned by the SDK's logging call; they end the
//! file, and [`Recorder::finish`] reports them.

pub mod convert;
pub mod dynamic_viz;
pub mod live;
mod mesh;
pub mod messages;
pub mod params;
pub mod static_viz;

pub use dynamic_viz::LinkViz;
pub use live::{LiveOptions, LivePace};
pub use params::RecordParams;
pub use static_viz::WORLD_FRAME;

use foxglove::schemas::{Log, SceneUpdate};
use foxglove::{Context, Encode, McapWriterHandle, PartialMetadata, RawChannel};
use std::collections::btree_map::{BTreeMap, Entry};
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// MCAP message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "protobuf";
/// MCAP schema encoding of every schema (a serialized protobuf `FileDescriptorSet`).
pub const SCHEMA_ENCODING: &str = "protobuf";

/// Topic of the static scene, written once (and repeated for live viewers, see [`live`]).
pub const STATIC_TOPIC: &str = "/static";
/// Topic of the vehicle boxes.
pub const VEHICLES_TOPIC: &str = "/vehicles";
/// Topic of the communication links.
pub const LINKS_TOPIC: &str = "/links";
/// Topic of all frame transforms.
pub const TF_TOPIC: &str = "/tf";
/// Topic of the channel's message events (`foxglove.Log`).
pub const LOG_TOPIC: &str = "/channel/events";

/// Schema names of the messages written.
pub const POINT_CLOUD_SCHEMA: &str = "foxglove.PointCloud";
pub const FRAME_TRANSFORM_SCHEMA: &str = "foxglove.FrameTransform";
pub const SCENE_UPDATE_SCHEMA: &str = "foxglove.SceneUpdate";
pub const LOG_SCHEMA: &str = "foxglove.Log";

/// zstd level of the MCAP chunks (about 7 % smaller clouds than the default 3, still fast).
pub const ZSTD_LEVEL: u32 = 9;

/// Channel metadata key naming the only sink a channel is for (`mcap` or `live`); channels
/// without it go to both.
const SINK_KEY: &str = "slammot.sink";

/// Why a recording could not be written. Every variant ends the recording: the file is
/// incomplete unless [`Recorder::finish`] succeeds.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("cannot create recording {path}: {source}")]
    Create { path: PathBuf, source: std::io::Error },
    #[error("cannot write the recording: {0}")]
    Io(#[from] std::io::Error),
    #[error("Foxglove SDK failed: {0}")]
    Foxglove(#[from] foxglove::FoxgloveError),
    #[error("cannot encode a {schema} message: {why}")]
    Encode { schema: &'static str, why: String },
    #[error("cannot serve the live view on {host}:{port}: {why}")]
    Live { host: String, port: u16, why: String },
    #[error("this recorder writes no file")]
    NoFile,
    #[error("invalid {what} {name:?}: {why}")]
    InvalidName { what: &'static str, name: String, why: &'static str },
    #[error("topic {topic} already carries {existing}, cannot also carry {requested}")]
    SchemaMismatch { topic: String, existing: &'static str, requested: &'static str },
}

/// What a finished recording holds.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RecordSummary {
    /// Messages written per topic.
    pub messages_per_topic: BTreeMap<String, u64>,
    /// Messages written in all.
    pub message_count: u64,
}

/// A channel made on first use: the SDK's channel, its schema name and message count.
struct Topic {
    channel: Arc<RawChannel>,
    schema_name: &'static str,
    count: u64,
}

/// The frame of a CAV's body: `cav/{name}/base`.
pub fn cav_base_frame(cav_name: &str) -> String {
    format!("cav/{cav_name}/base")
}

/// The frame of a CAV's LiDAR: `cav/{name}/lidar`.
pub fn cav_lidar_frame(cav_name: &str) -> String {
    format!("cav/{cav_name}/lidar")
}

/// Writes one recording (an MCAP file, a live view, or both); call [`Recorder::finish`] to
/// complete it.
pub struct Recorder<W: Write + Seek + Send + 'static> {
    context: Arc<Context>,
    mcap: Option<McapWriterHandle<W>>,
    live: Option<live::LiveState>,
    params: RecordParams,
    topics: BTreeMap<String, Topic>,
    /// The static scene, for live viewers that join later.
    static_update: Option<SceneUpdate>,
    /// Reused encoding buffer.
    buf: Vec<u8>,
}

impl Recorder<BufWriter<std::fs::File>> {
    /// Creates (or truncates) the file at `path` and starts a recording with default settings.
    pub fn create(path: &Path) -> Result<Self, RecordError> {
        Recorder::create_with_params(path, RecordParams::default())
    }

    /// As [`Recorder::create`], with `params`.
    pub fn create_with_params(path: &Path, params: RecordParams) -> Result<Self, RecordError> {
        let file = std::fs::File::create(path)
            .map_err(|source| RecordError::Create { path: path.to_path_buf(), source })?;
        Recorder::with_params(BufWriter::new(file), params)
    }
}

impl<W: Write + Seek + Send + 'static> Recorder<W> {
    /// Starts a recording into `w` with default settings.
    pub fn new(w: W) -> Result<Self, RecordError> {
        Recorder::with_params(w, RecordParams::default())
    }

    /// Starts a recording into `w`.
    pub fn with_params(w: W, params: RecordParams) -> Result<Self, RecordError> {
        let mut rec = Recorder::without_file(params);
        let options = foxglove::McapWriteOptions::new()
            .compression(Some(foxglove::McapCompression::Zstd))
            .compression_level(ZSTD_LEVEL)
            // Single-threaded: the bytes do not depend on the machine's core count.
            .compression_threads(0)
            .profile("")
            .chunk_size(Some(rec.params.chunk_size_bytes.max(1)));
        let writer = (rec.context.mcap_writer_with_options(options))
            .channel_filter_fn(|c| c.metadata().get(SINK_KEY).is_none_or(|s| s != "live"));
        rec.mcap = Some(writer.create(w)?);
        Ok(rec)
    }

    /// A recorder with no file: nothing is kept until [`Recorder::serve_live`] adds a viewer.
    pub fn without_file(params: RecordParams) -> Self {
        Recorder {
            context: Context::new(),
            mcap: None,
            live: None,
            params,
            topics: BTreeMap::new(),
            static_update: None,
            buf: Vec::new(),
        }
    }

    /// Serves every topic over the Foxglove WebSocket protocol on `opts.host:opts.port` (port 0:
    /// any free port) from now on, paced as `opts.pace` says; returns the port. Topics written
    /// before this call are advertised from their next message on.
    pub fn serve_live(&mut self, opts: &LiveOptions) -> Result<u16, RecordError> {
        let mut state = live::LiveState::start(&self.context, opts)?;
        if let Some(update) = &self.static_update {
            state.keep_static(&self.context, update)?;
        }
        let port = state.port();
        self.live = Some(state);
        Ok(port)
    }

    /// `foxglove.PointCloud` on `/cav/{name}/lidar` in frame `cav/{name}/lidar`: fields x, y, z,
    /// intensity, time as FLOAT32 at offsets 0, 4, 8, 12, 16, point stride 20 bytes; positions
    /// and intensities rounded as [`RecordParams::point_grid_m`] and
    /// [`RecordParams::intensity_step`] say, the time offset from the cloud's stamp exact [s].
    pub fn point_cloud(
        &mut self,
        t_ns: u64,
        cav_name: &str,
        cloud: &slammot_algos::PointCloud,
    ) -> Result<(), RecordError> {
        check_name("CAV name", cav_name)?;
        let msg = convert::point_cloud(t_ns, &cav_lidar_frame(cav_name), cloud, &self.params);
        self.write(&format!("/cav/{cav_name}/lidar"), POINT_CLOUD_SCHEMA, t_ns, &msg)
    }

    /// `foxglove.FrameTransform` on `/tf`: `child` at `pose` in `parent`.
    pub fn transform(
        &mut self,
        t_ns: u64,
        parent: &str,
        child: &str,
        pose: slammot_algos::Pose3,
    ) -> Result<(), RecordError> {
        check_name("parent frame", parent)?;
        check_name("child frame", child)?;
        let msg = convert::frame_transform(t_ns, parent, child, pose);
        self.write(TF_TOPIC, FRAME_TRANSFORM_SCHEMA, t_ns, &msg)
    }

    /// Both transforms of a CAV: `world -> cav/{name}/base` at `base_pose` and
    /// `cav/{name}/base -> cav/{name}/lidar` at `lidar_mount` (e.g. the mount height).
    pub fn cav_frames(
        &mut self,
        t_ns: u64,
        cav_name: &str,
        base_pose: slammot_algos::Pose3,
        lidar_mount: slammot_algos::Pose3,
    ) -> Result<(), RecordError> {
        check_name("CAV name", cav_name)?;
        let base = cav_base_frame(cav_name);
        self.transform(t_ns, WORLD_FRAME, &base, base_pose)?;
        self.transform(t_ns, &base, &cav_lidar_frame(cav_name), lidar_mount)
    }

    /// `foxglove.SceneUpdate` on `/vehicles` replacing all earlier boxes: one cube entity per
    /// `(label, box, rgba)`, id = label, frame `world`.
    pub fn vehicles(
        &mut self,
        t_ns: u64,
        boxes: &[(String, slammot_algos::Box3, [f32; 4])],
    ) -> Result<(), RecordError> {
        let update = messages::replace_all(t_ns, dynamic_viz::vehicle_entities(t_ns, boxes));
        self.write(VEHICLES_TOPIC, SCENE_UPDATE_SCHEMA, t_ns, &update)
    }

    /// `foxglove.SceneUpdate` on `/static`: buildings and parked cars (prism meshes), trees and
    /// poles (cylinders, spheres) and lanes (line strips), all shown forever (lifetime 0).
    pub fn static_scene(
        &mut self,
        t_ns: u64,
        scene: &crate::world::scene::StaticScene,
        lanes: &[Vec<[f64; 2]>],
    ) -> Result<(), RecordError> {
        let entities = static_viz::static_entities(t_ns, scene, lanes, &self.params);
        let update = SceneUpdate { deletions: Vec::new(), entities };
        // The file's copy; live viewers get theirs, repeated, on a channel of their own.
        self.write_on(STATIC_TOPIC, SCENE_UPDATE_SCHEMA, t_ns, &update, Some("mcap"))?;
        if let Some(live) = &mut self.live {
            live.keep_static(&self.context, &update)?;
        }
        self.static_update = Some(update);
        Ok(())
    }

    /// `foxglove.SceneUpdate` on `/links` replacing earlier links: a segment per link coloured
    /// by delivered / dropped, with its label at the middle.
    pub fn links(&mut self, t_ns: u64, links: &[LinkViz]) -> Result<(), RecordError> {
        let entities = dynamic_viz::link_entities(t_ns, links, &self.params);
        let update = messages::replace_all(t_ns, entities);
        self.write(LINKS_TOPIC, SCENE_UPDATE_SCHEMA, t_ns, &update)
    }

    /// `foxglove.SceneUpdate` on `topic` (e.g. `/cav/a/detections`) replacing earlier ones:
    /// each box as an outline in frame `world` with its score as text.
    pub fn detections(
        &mut self,
        t_ns: u64,
        topic: &str,
        boxes: &[(slammot_algos::OrientedBox, f64)],
    ) -> Result<(), RecordError> {
        if !topic.starts_with('/') || topic.len() < 2 {
            let why = "a topic starts with '/' and has a name";
            return Err(RecordError::InvalidName { what: "topic", name: topic.into(), why });
        }
        let entities = dynamic_viz::detection_entities(t_ns, boxes, &self.params);
        let update = messages::replace_all(t_ns, entities);
        self.write(topic, SCENE_UPDATE_SCHEMA, t_ns, &update)
    }

    /// `foxglove.Log` on `/channel/events`: one line about a message of the channel, at level
    /// INFO when it was delivered and WARNING when it was dropped; `name` is the logger
    /// (e.g. `channel`).
    pub fn channel_event(
        &mut self,
        t_ns: u64,
        delivered: bool,
        name: &str,
        text: &str,
    ) -> Result<(), RecordError> {
        use foxglove::schemas::log::Level;
        let level = if delivered { Level::Info } else { Level::Warning };
        let msg = Log {
            timestamp: Some(messages::time(t_ns)),
            level: level as i32,
            message: text.to_string(),
            name: name.to_string(),
            file: String::new(),
            line: 0,
        };
        self.write(LOG_TOPIC, LOG_SCHEMA, t_ns, &msg)
    }

    /// Writes the summary section (schemas, channels, statistics, chunk indexes) and the footer,
    /// flushes the output, stops the live view and says how many messages each topic got.
    pub fn finish(self) -> Result<RecordSummary, RecordError> {
        self.close().map(|(summary, _)| summary)
    }

    /// As [`Recorder::finish`], also handing back the flushed output; a recorder made by
    /// [`Recorder::without_file`] has none and gives [`RecordError::NoFile`] (after finishing).
    pub fn finish_into_inner(self) -> Result<(RecordSummary, W), RecordError> {
        let (summary, inner) = self.close()?;
        Ok((summary, inner.ok_or(RecordError::NoFile)?))
    }

    fn close(self) -> Result<(RecordSummary, Option<W>), RecordError> {
        let Recorder { mcap, live, topics, .. } = self;
        if let Some(live) = live {
            live.stop();
        }
        let inner = match mcap {
            Some(handle) => {
                let mut inner = handle.close()?;
                inner.flush()?;
                Some(inner)
            }
            None => None,
        };
        let messages_per_topic: BTreeMap<String, u64> =
            topics.into_iter().map(|(topic, t)| (topic, t.count)).collect();
        let message_count = messages_per_topic.values().sum();
        Ok((RecordSummary { messages_per_topic, message_count }, inner))
    }

    /// Encodes `msg` (protobuf) and logs it on `topic` at `t_ns`, making the channel first.
    fn write<M: Encode>(
        &mut self,
        topic: &str,
        schema: &'static str,
        t_ns: u64,
        msg: &M,
    ) -> Result<(), RecordError> {
        self.write_on(topic, schema, t_ns, msg, None)
    }

    /// As [`Recorder::write`]; a channel made here for one sink only (`only`: `mcap` or `live`)
    /// carries that in its metadata.
    fn write_on<M: Encode>(
        &mut self,
        topic: &str,
        schema: &'static str,
        t_ns: u64,
        msg: &M,
        only: Option<&str>,
    ) -> Result<(), RecordError> {
        let mut buf = std::mem::take(&mut self.buf);
        buf.clear();
        msg.encode(&mut buf).map_err(|e| RecordError::Encode { schema, why: e.to_string() })?;
        if let Some(live) = &mut self.live {
            live.pace(t_ns);
            live.repeat_static(t_ns);
        }
        let topic = self.topic::<M>(topic, schema, only)?;
        topic.count += 1;
        topic.channel.log_with_meta(&buf, PartialMetadata { log_time: Some(t_ns) });
        self.buf = buf;
        Ok(())
    }

    /// The channel of `topic`, made on first use with the schema of `M`.
    fn topic<M: Encode>(
        &mut self,
        topic: &str,
        schema: &'static str,
        only: Option<&str>,
    ) -> Result<&mut Topic, RecordError> {
        let state = match self.topics.entry(topic.to_string()) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(v) => {
                let mut builder = self.context.channel_builder(topic);
                if let Some(sink) = only {
                    builder = builder.add_metadata(SINK_KEY, sink);
                }
                let channel = builder.build::<M>().into_inner();
                v.insert(Topic { channel, schema_name: schema, count: 0 })
            }
        };
        if state.schema_name != schema {
            return Err(RecordError::SchemaMismatch {
                topic: topic.to_string(),
                existing: state.schema_name,
                requested: schema,
            });
        }
        Ok(state)
    }
}

/// Frame and CAV names must be non-empty and free of whitespace.
fn check_name(what: &'static str, name: &str) -> Result<(), RecordError> {
    if name.is_empty() || name.chars().any(char::is_whitespace) {
        let why = "must be non-empty and contain no whitespace";
        return Err(RecordError::InvalidName { what, name: name.to_string(), why });
    }
    Ok(())
}

#[cfg(test)]
mod tests;
