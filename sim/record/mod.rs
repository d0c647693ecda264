//! MCAP recordings of a run that Foxglove opens: LiDAR clouds, frame transforms, vehicle boxes,
//! the static scene, communication links and detections, as JSON-encoded Foxglove messages.
//!
//! ```text
//!  call          topic                schema                  frame / note
//!  point_cloud   /cav/{name}/lidar    foxglove.PointCloud     cav/{name}/lidar
//!  transform     /tf                  foxglove.FrameTransform world -> cav/{name}/base
//!   (cav_frames)                                              cav/{name}/base -> .../lidar
//!  vehicles      /vehicles            foxglove.SceneUpdate    world, replaces earlier boxes
//!  static_scene  /static              foxglove.SceneUpdate    world, lifetime 0 (forever)
//!  links         /links               foxglove.SceneUpdate    world, replaces earlier links
//!  detections    caller's topic       foxglove.SceneUpdate    world, replaces earlier boxes
//!        |
//!        v  JSON (serde) -> lazily added schema + channel -> message (seq, log = publish = t_ns)
//!  mcap::Writer: chunks (no compression), message indexes, summary section, footer
//! ```
//!
//! Every topic gets its channel (message encoding `json`) and schema (encoding `jsonschema`,
//! the compact schema text of [`schemas`]) when it is first written. Messages carry
//! `log_time = publish_time = t_ns` and a per-channel sequence number counting from 0.
//! The file holds no wall-clock time and the header names this crate with a fixed string, so the
//! same calls give the same bytes. Non-finite numbers are written as JSON `null`.

pub mod convert;
pub mod dynamic_viz;
pub mod foxglove;
mod mesh;
pub mod params;
pub mod schemas;
pub mod static_viz;

pub use dynamic_viz::LinkViz;
pub use params::RecordParams;
pub use static_viz::WORLD_FRAME;

use schemas::SchemaDef;
use serde::Serialize;
use std::collections::btree_map::{BTreeMap, Entry};
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

/// MCAP message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// MCAP schema encoding of every schema.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Header `library` field (fixed, so recordings are byte-for-byte reproducible).
pub const LIBRARY: &str = concat!("slammot-record/", env!("CARGO_PKG_VERSION"));

/// Topic of the static scene, written once.
pub const STATIC_TOPIC: &str = "/static";
/// Topic of the vehicle boxes.
pub const VEHICLES_TOPIC: &str = "/vehicles";
/// Topic of the communication links.
pub const LINKS_TOPIC: &str = "/links";
/// Topic of all frame transforms.
pub const TF_TOPIC: &str = "/tf";

/// Why a recording could not be written. Every variant ends the recording: the file is
/// incomplete unless [`Recorder::finish`] succeeds.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("cannot create recording {path}: {source}")]
    Create { path: PathBuf, source: std::io::Error },
    #[error("cannot write the recording: {0}")]
    Io(#[from] std::io::Error),
    #[error("MCAP writer failed: {0}")]
    Mcap(#[from] mcap::McapError),
    #[error("cannot encode a message as JSON: {0}")]
    Json(#[from] serde_json::Error),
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

/// A lazily registered channel: its MCAP id, schema name and next sequence number.
struct ChannelState {
    id: u16,
    schema_name: &'static str,
    next_sequence: u32,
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

/// Writes one MCAP recording; call [`Recorder::finish`] to complete the file.
pub struct Recorder<W: Write + Seek> {
    writer: mcap::Writer<W>,
    params: RecordParams,
    schema_ids: BTreeMap<&'static str, u16>,
    channels: BTreeMap<String, ChannelState>,
}

impl Recorder<BufWriter<std::fs::File>> {
    /// Creates (or truncates) the file at `path` and starts a recording with default settings.
    pub fn create(path: &Path) -> Result<Self, RecordError> {
        let file = std::fs::File::create(path)
            .map_err(|source| RecordError::Create { path: path.to_path_buf(), source })?;
        Recorder::new(BufWriter::new(file))
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// Starts a recording into `w` with default settings.
    pub fn new(w: W) -> Result<Self, RecordError> {
        Recorder::with_params(w, RecordParams::default())
    }

    /// Starts a recording into `w`.
    pub fn with_params(w: W, params: RecordParams) -> Result<Self, RecordError> {
        let options = mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            .library(LIBRARY)
            .chunk_size(Some(params.chunk_size_bytes.max(1)));
        let writer = options.create(w)?;
        Ok(Recorder { writer, params, schema_ids: BTreeMap::new(), channels: BTreeMap::new() })
    }

    /// `foxglove.PointCloud` on `/cav/{name}/lidar` in frame `cav/{name}/lidar`: fields x, y, z,
    /// intensity as FLOAT32 at offsets 0, 4, 8, 12, point stride 16 bytes.
    pub fn point_cloud(
        &mut self,
        t_ns: u64,
        cav_name: &str,
        cloud: &slammot_algos::PointCloud,
    ) -> Result<(), RecordError> {
        check_name("CAV name", cav_name)?;
        let msg = convert::point_cloud(t_ns, &cav_lidar_frame(cav_name), cloud);
        self.write(&format!("/cav/{cav_name}/lidar"), schemas::POINT_CLOUD, t_ns, &msg)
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
        self.write(TF_TOPIC, schemas::FRAME_TRANSFORM, t_ns, &msg)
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
        let update =
            foxglove::SceneUpdate::replace_all(t_ns, dynamic_viz::vehicle_entities(t_ns, boxes));
        self.write(VEHICLES_TOPIC, schemas::SCENE_UPDATE, t_ns, &update)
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
        let update = foxglove::SceneUpdate { deletions: Vec::new(), entities };
        self.write(STATIC_TOPIC, schemas::SCENE_UPDATE, t_ns, &update)
    }

    /// `foxglove.SceneUpdate` on `/links` replacing earlier links: a segment per link coloured
    /// by delivered / dropped, with its label at the middle.
    pub fn links(&mut self, t_ns: u64, links: &[LinkViz]) -> Result<(), RecordError> {
        let entities = dynamic_viz::link_entities(t_ns, links, &self.params);
        let update = foxglove::SceneUpdate::replace_all(t_ns, entities);
        self.write(LINKS_TOPIC, schemas::SCENE_UPDATE, t_ns, &update)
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
        let update = foxglove::SceneUpdate::replace_all(t_ns, entities);
        self.write(topic, schemas::SCENE_UPDATE, t_ns, &update)
    }

    /// Writes the summary section (schemas, channels, statistics, chunk indexes) and the footer,
    /// flushes the output and says how many messages each topic got.
    pub fn finish(self) -> Result<RecordSummary, RecordError> {
        self.finish_into_inner().map(|(summary, _)| summary)
    }

    /// As [`Recorder::finish`], also handing back the flushed output.
    pub fn finish_into_inner(self) -> Result<(RecordSummary, W), RecordError> {
        let Recorder { mut writer, channels, .. } = self;
        writer.finish()?;
        let mut inner = writer.into_inner();
        inner.flush()?;
        let messages_per_topic: BTreeMap<String, u64> =
            channels.into_iter().map(|(topic, c)| (topic, c.count)).collect();
        let message_count = messages_per_topic.values().sum();
        Ok((RecordSummary { messages_per_topic, message_count }, inner))
    }

    /// Encodes `msg` as JSON and writes it on `topic`, registering schema and channel first.
    fn write<M: Serialize>(
        &mut self,
        topic: &str,
        schema: SchemaDef,
        t_ns: u64,
        msg: &M,
    ) -> Result<(), RecordError> {
        let data = serde_json::to_vec(msg)?;
        let channel = self.channel(topic, schema)?;
        let header = mcap::records::MessageHeader {
            channel_id: channel.id,
            sequence: channel.next_sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        channel.next_sequence = channel.next_sequence.wrapping_add(1);
        channel.count += 1;
        self.writer.write_to_known_channel(&header, &data)?;
        Ok(())
    }

    /// The channel of `topic`, added (with its schema, once per schema) on first use.
    fn channel(
        &mut self,
        topic: &str,
        schema: SchemaDef,
    ) -> Result<&mut ChannelState, RecordError> {
        let channel = match self.channels.entry(topic.to_string()) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(v) => {
                let schema_id = match self.schema_ids.entry(schema.name) {
                    Entry::Occupied(e) => *e.get(),
                    Entry::Vacant(e) => {
                        let text = (schema.text)();
                        *e.insert(self.writer.add_schema(
                            schema.name,
                            SCHEMA_ENCODING,
                            text.as_bytes(),
                        )?)
                    }
                };
                let no_metadata = BTreeMap::new();
                let id =
                    self.writer.add_channel(schema_id, topic, MESSAGE_ENCODING, &no_metadata)?;
                v.insert(ChannelState { id, schema_name: schema.name, next_sequence: 0, count: 0 })
            }
        };
        if channel.schema_name != schema.name {
            return Err(RecordError::SchemaMismatch {
                topic: topic.to_string(),
                existing: channel.schema_name,
                requested: schema.name,
            });
        }
        Ok(channel)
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
