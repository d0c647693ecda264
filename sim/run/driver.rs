//! The run loop: co-simulates the kernel queue and the channel medium.

use super::cav::CavState;
use super::events::Event;
use super::messages::MessagesConfig;
use crate::sweep::Metrics;
use super::outputs::{Outputs, SensorLog};
use super::radio::RadioGeometry;
use super::section::SectionError;
use crate::kernel::{EventLog, EventQueue, EventRecord, RngStreams, SimDuration, SimTime};
use crate::protocol::{self, Beacon, MessageKind, BEACON_PATH_POINTS};
use crate::record::Recorder;
use crate::scenario::Scenario;
use crate::sensors::{self, StaticIndex};
use crate::world::World;
use rand::Rng;
use slammot_channel::{AccessCategory, ChannelConfig, ChannelEvent, Destination, Medium};
use std::path::PathBuf;
use std::sync::Arc;
use thiserror::Error;

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Overrides the scenario's seed.
    pub seed: Option<u64>,
    /// Folder for the outputs (nothing is written when `None`).
    pub out_dir: Option<PathBuf>,
    /// MCAP recording to write.
    pub record: Option<PathBuf>,
    /// Keep every event record (for naming the first difference between two runs).
    pub keep_event_records: bool,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub seed: u64,
    pub events: u64,
    pub event_digest: String,
    pub records: Option<Vec<EventRecord>>,
    pub metrics: Metrics,
}

#[derive(Debug, Error)]
pub enum RunError {
    #[error("{file}: {err}")]
    Section { file: String, err: SectionError },
    #[error("world: {0}")]
    World(String),
    #[error("sensors: {0}")]
    Sensors(String),
    #[error("{path}: {err}")]
    Io { path: PathBuf, err: std::io::Error },
    #[error("recording: {0}")]
    Record(String),
}

/// Runs a scenario to its end.
pub fn run(scn: &Scenario, opts: &RunOptions) -> Result<RunOutcome, RunError> {
    let seed = opts.seed.unwrap_or(scn.scenario.seed);
    let section_err = |err| RunError::Section { file: scn.file_name.clone(), err };
    let messages = MessagesConfig::from_table(&scn.messages).map_err(section_err)?;
    let channel_cfg = channel_config(&scn.channel).map_err(section_err)?;
    let world = World::new(scn).map_err(|e| RunError::World(e.to_string()))?;
    let index = StaticIndex::new(world.static_scene()).map_err(|e| RunError::Sensors(e.to_string()))?;
    let streams = RngStreams::new(seed);
    let cav_ids = world.cav_ids();
    let medium = Medium::new(&channel_cfg, cav_ids.len(), crate::kernel::stream_seed(seed, 0, "channel"))
        .map_err(|e| section_err(SectionError::new(format!("channel.{}", e.key), e.message)))?;
    let cavs: Vec<CavState> = cav_ids
        .iter()
        .map(|&v| CavState::new(&streams, v, world.vehicles()[v].name.clone()))
        .collect();
    let mut recorder = match &opts.record {
        Some(p) => Some(Recorder::create(p).map_err(|e| RunError::Record(e.to_string()))?),
        None => None,
    };
    if let Some(r) = recorder.as_mut() {
        r.static_scene(0, world.static_scene(), &world.lane_polylines(1.0))
            .map_err(|e| RunError::Record(e.to_string()))?;
    }
    let mut sim = Sim {
        scn,
        world: &world,
        index: &index,
        messages,
        medium,
        queue: EventQueue::new(),
        log: EventLog::new(opts.keep_event_records),
        vehicle_of_node: cav_ids.clone(),
        cavs,
        outputs: Outputs::new(),
        sensor_log: SensorLog::default(),
        recorder,
        end: SimTime::ZERO + SimDuration::from_secs_f64(scn.scenario.duration_s),
    };
    sim.schedule_initial(&streams);
    sim.run_loop(opts.progress)?;
    let metrics = sim.metrics();
    if let Some(dir) = &opts.out_dir {
        sim.write_outputs(dir, seed, &metrics)?;
    }
    if let Some(r) = sim.recorder.take() {
        r.finish().map_err(|e| RunError::Record(e.to_string()))?;
    }
    Ok(RunOutcome {
        seed,
        events: sim.log.count(),
        event_digest: sim.log.digest_hex(),
        records: sim.log.records().map(<[EventRecord]>::to_vec),
        metrics,
    })
}

fn channel_config(t: &toml::Table) -> Result<ChannelConfig, SectionError> {
    let c: ChannelConfig = super::section::from_section(t, "channel")?;
    c.validate().map_err(|e| SectionError::new(format!("channel.{}", e.key), e.message))?;
    Ok(c)
}

pub(super) struct Sim<'a> {
    pub scn: &'a Scenario,
    pub world: &'a World,
    pub index: &'a StaticIndex,
    pub messages: MessagesConfig,
    pub medium: Medium,
    pub queue: EventQueue<Event>,
    pub log: EventLog,
    pub vehicle_of_node: Vec<usize>,
    pub cavs: Vec<CavState>,
    pub outputs: Outputs,
    pub sensor_log: SensorLog,
    pub recorder: Option<Recorder<std::io::BufWriter<std::fs::File>>>,
    pub end: SimTime,
}

impl Sim<'_> {
    fn period(hz: f64) -> SimDuration {
        SimDuration::from_secs_f64(1.0 / hz)
    }

    /// First events: every periodic source of every CAV, each with its own phase so that
    /// LiDARs and radios of different CAVs are not aligned.
    fn schedule_initial(&mut self, streams: &RngStreams) {
        let p = &self.scn.sensors;
        for (cav, c) in self.cavs.iter().enumerate() {
            let mut phase_rng = streams.stream(c.vehicle as u64, "phase");
            let mut phase = |hz: f64| SimTime(phase_rng.gen_range(0..Self::period(hz).0.max(1)));
            self.queue.schedule(phase(p.lidar.frame_rate_hz), Event::LidarSweep { cav });
            self.queue.schedule(phase(p.gnss.rate_hz), Event::Gnss { cav });
            self.queue.schedule(phase(p.odometry.rate_hz), Event::Odometry { cav });
            if self.messages.beacons {
                self.queue.schedule(phase(self.messages.beacon_rate_hz), Event::Beacon { cav });
            }
        }
        self.queue.schedule(SimTime::ZERO, Event::GroundTruth);
    }

    fn run_loop(&mut self, progress: bool) -> Result<(), RunError> {
        let bar = crate::cli::progress::bar(progress, self.end.0 / 1_000_000, "ms simulated");
        loop {
            let tk = self.queue.peek_time().filter(|t| *t <= self.end);
            let tm = self.medium.next_wakeup_ns().map(SimTime).filter(|t| *t <= self.end);
            match (tk, tm) {
                (None, None) => break,
                (_, Some(m)) if tk.is_none_or(|k| m <= k) => self.advance_medium(m),
                _ => {
                    let Some(ev) = self.queue.pop() else { break };
                    bar.set_position(ev.time.0 / 1_000_000);
                    self.log.record(ev.time, ev.seq, ev.payload.to_string());
                    self.handle(ev.time, ev.payload)?;
                }
            }
        }
        bar.finish_and_clear();
        Ok(())
    }

    fn advance_medium(&mut self, until: SimTime) {
        let geom = RadioGeometry::new(self.world, self.index, &self.vehicle_of_node);
        let events = self.medium.advance(until.0, &geom);
        for e in events {
            self.on_channel_event(e);
        }
    }

    fn on_channel_event(&mut self, e: ChannelEvent) {
        match e {
            ChannelEvent::Delivered { msg, src, receiver, t_ns, payload, .. } => {
                let verdict = match protocol::decode(&payload) {
                    Ok(env) => {
                        self.outputs.delivered(env.kind, payload.len());
                        format!("ok {}", env.kind.name())
                    }
                    Err(err) => {
                        self.outputs.rejected(err.reason());
                        format!("rejected {}", err.reason())
                    }
                };
                let what = format!("rx msg{} {src}->{receiver} {verdict}", msg.0);
                self.log.record(SimTime(t_ns), u64::MAX, what);
            }
            ChannelEvent::Dropped { msg, src, receiver, t_ns, reason, .. } => {
                let to = receiver.map_or("*".to_string(), |r| r.to_string());
                self.log.record(SimTime(t_ns), u64::MAX, format!("drop msg{} {src}->{to} {reason:?}", msg.0));
            }
        }
    }

    fn handle(&mut self, now: SimTime, ev: Event) -> Result<(), RunError> {
        match ev {
            Event::LidarSweep { cav } => self.on_lidar(now, cav)?,
            Event::Gnss { cav } => self.on_gnss(now, cav),
            Event::Odometry { cav } => self.on_odometry(now, cav),
            Event::Beacon { cav } => self.on_beacon(now, cav),
            Event::RawShareReady { cav, sweep_ns } => self.on_raw_ready(now, cav, sweep_ns),
            Event::GroundTruth => self.on_ground_truth(now)?,
        }
        Ok(())
    }

    fn send(&mut self, now: SimTime, cav: usize, kind: MessageKind, stamp_ns: u64, payload: &[u8]) {
        let seq = self.cavs[cav].next_seq();
        let bytes = protocol::encode(kind, cav as u32, seq, stamp_ns, payload);
        self.outputs.offered(kind, bytes.len());
        let ac = if kind == MessageKind::Beacon { AccessCategory::Video } else { AccessCategory::BestEffort };
        self.medium.send(now.0, cav as u32, Destination::Broadcast, Arc::new(bytes), ac, kind as u64);
    }

    fn on_beacon(&mut self, now: SimTime, cav: usize) {
        self.queue.schedule(now + Self::period(self.messages.beacon_rate_hz), Event::Beacon { cav });
        let v = self.cavs[cav].vehicle;
        let Some(s) = self.world.state(v, now) else { return };
        let info = &self.world.vehicles()[v];
        let hist = &mut self.cavs[cav].path_history;
        let mut path = [[0f32; 2]; BEACON_PATH_POINTS];
        for (slot, p) in path.iter_mut().zip(hist.iter()) {
            *slot = [(p[0] - s.pose.x_m) as f32, (p[1] - s.pose.y_m) as f32];
        }
        hist.push_front([s.pose.x_m, s.pose.y_m]);
        hist.truncate(BEACON_PATH_POINTS);
        let beacon = Beacon {
            pose: s.pose,
            speed_mps: s.speed_mps as f32,
            yaw_rate_rps: s.yaw_rate_rps as f32,
            accel_mps2: s.accel_mps2 as f32,
            length_m: info.length_m as f32,
            width_m: info.width_m as f32,
            pose_cov: [0.0; 6],
            path_history: path,
        };
        self.send(now, cav, MessageKind::Beacon, now.0, &beacon.encode());
    }

    fn on_lidar(&mut self, now: SimTime, cav: usize) -> Result<(), RunError> {
        let lp = &self.scn.sensors.lidar;
        self.queue.schedule(now + Self::period(lp.frame_rate_hz), Event::LidarSweep { cav });
        let v = self.cavs[cav].vehicle;
        if self.world.state(v, now).is_none() {
            return Ok(());
        }
        let ctx = sensors::WorldSweepContext::new(self.world, v, lp.mount_height_m);
        let sweep = sensors::sweep(self.index, lp, &ctx, now, &mut self.cavs[cav].lidar_rng)
            .map_err(|e| RunError::Sensors(e.to_string()))?;
        self.sensor_log.lidar(now, cav, &sweep);
        if let Some(r) = self.recorder.as_mut() {
            let name = &self.cavs[cav].name;
            r.point_cloud(now.0, name, &sweep.cloud).map_err(|e| RunError::Record(e.to_string()))?;
        }
        if self.messages.raw_sharing {
            let payload = slammot_algos::codec::encode_point_cloud(&sweep.cloud);
            let ready = now
                + SimDuration::from_secs_f64(1.0 / lp.rotation_hz)
                + SimDuration::from_secs_f64(self.messages.raw_processing_ms * 1e-3);
            self.cavs[cav].pending_raw = Some((now.0, Arc::new(payload)));
            self.queue.schedule(ready, Event::RawShareReady { cav, sweep_ns: now.0 });
        }
        Ok(())
    }

    fn on_raw_ready(&mut self, now: SimTime, cav: usize, sweep_ns: u64) {
        if let Some((stamp, payload)) = self.cavs[cav].pending_raw.take() {
            if stamp == sweep_ns {
                self.send(now, cav, MessageKind::RawCloud, stamp, &payload);
            }
        }
    }

    fn on_gnss(&mut self, now: SimTime, cav: usize) {
        let gp = &self.scn.sensors.gnss;
        self.queue.schedule(now + Self::period(gp.rate_hz), Event::Gnss { cav });
        let v = self.cavs[cav].vehicle;
        let Some(s) = self.world.state(v, now) else { return };
        let fix = sensors::gnss_fix(gp, self.index, now, s.pose, &mut self.cavs[cav].gnss_rng);
        self.sensor_log.gnss(cav, s.pose, &fix);
    }

    fn on_odometry(&mut self, now: SimTime, cav: usize) {
        let op = &self.scn.sensors.odometry;
        self.queue.schedule(now + Self::period(op.rate_hz), Event::Odometry { cav });
        let v = self.cavs[cav].vehicle;
        let Some(s) = self.world.state(v, now) else { return };
        let truth = sensors::KinematicTruth { pose: s.pose, speed_mps: s.speed_mps, yaw_rate_rps: s.yaw_rate_rps };
        let sample = sensors::odometry_sample(op, now, &truth, &mut self.cavs[cav].odom_rng);
        self.sensor_log.odometry(cav, &truth, &sample);
    }

    fn on_ground_truth(&mut self, now: SimTime) -> Result<(), RunError> {
        self.queue.schedule(now + Self::period(self.scn.sensors.lidar.frame_rate_hz), Event::GroundTruth);
        self.outputs.ground_truth_times.push(now);
        if let Some(r) = self.recorder.as_mut() {
            super::outputs::record_frame(r, self.world, &self.vehicle_of_node, now)
                .map_err(|e| RunError::Record(e.to_string()))?;
        }
        Ok(())
    }
}
