//! The run loop: co-simulates the kernel queue and the channel medium.

use super::cav::CavState;
pub use super::error::RunError;
use super::evaluation::Evaluation;
use super::events::Event;
use super::outcomes::Outcomes;
use super::radio::RadioGeometry;
use super::sinks::{BevSnapshot, FrameTap, KittiScans, MessageEvent, RecordingSink, Sink, TapSink};
use super::tallies::{OdometryLog, SensorLog, Tallies};
use crate::config::SectionError;
use crate::kernel::{
    Context, EventLog, EventQueue, EventRecord, Handler, RngStreams, SimDuration, SimTime,
};
use crate::local::LocalProducts;
use crate::scenario::Scenario;
use crate::sensors::{Gnss, Lidar, StaticIndex, WheelOdometry};
use crate::sweep::Metrics;
use crate::vehicle::{build_stacks, CavSpec, VehicleStack};
use crate::world::World;
use rand::Rng;
use slammot_channel::config::ModelKind;
use slammot_channel::{ChannelEvent, Medium};
use std::path::PathBuf;
use std::sync::Arc;

/// Called as a run goes with (simulated ms done, simulated ms in all); a CLI draws a bar with it.
pub type ProgressFn = Arc<dyn Fn(u64, u64) + Send + Sync>;

/// How to run.
#[derive(Clone, Default)]
pub struct RunOptions {
    /// Overrides the scenario's seed.
    pub seed: Option<u64>,
    /// Folder for the outputs (nothing is written when `None`).
    pub out_dir: Option<PathBuf>,
    /// MCAP recording to write.
    pub record: Option<PathBuf>,
    /// Write the run as an OPV2V-format scene into this folder (`crate::opv2v`).
    pub export_opv2v: Option<PathBuf>,
    /// Serve the recorder's topics live over the Foxglove WebSocket protocol.
    pub live: Option<crate::record::LiveOptions>,
    /// Keep every event record (for naming the first difference between two runs).
    pub keep_event_records: bool,
    /// Told of the simulated time done (nothing is drawn by the library itself).
    pub progress: Option<ProgressFn>,
    /// Told of every evaluated ego frame (the training-data collector of `slammot train`).
    pub frame_tap: Option<FrameTap>,
}

impl std::fmt::Debug for RunOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("seed", &self.seed)
            .field("out_dir", &self.out_dir)
            .field("record", &self.record)
            .field("live", &self.live)
            .field("export_opv2v", &self.export_opv2v)
            .field("keep_event_records", &self.keep_event_records)
            .field("progress", &self.progress.is_some())
            .field("frame_tap", &self.frame_tap.is_some())
            .finish()
    }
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

/// Runs a scenario to its end, computing its local products as it goes (nothing retained).
pub fn run(scn: &Scenario, opts: &RunOptions) -> Result<RunOutcome, RunError> {
    let seed = opts.seed.unwrap_or(scn.scenario.seed);
    run_with(scn, opts, &LocalProducts::new(scn, seed, false)?)
}

/// Runs a scenario with local products shared with other runs of the same local key (see
/// [`crate::local`]); the outputs are byte-identical to [`run`]'s.
pub fn run_with(
    scn: &Scenario,
    opts: &RunOptions,
    local: &LocalProducts,
) -> Result<RunOutcome, RunError> {
    let mut r = SteppedRun::start(scn, opts, local)?;
    r.advance_until(r.end())?;
    r.finish()
}

/// A run advanced in steps of simulated time, so that the runs sharing local products can move
/// in lockstep and the products behind all of them be dropped. Stepping changes nothing: the
/// events are processed in the same order as by [`run`].
pub struct SteppedRun<'a> {
    sim: Sim<'a>,
    queue: EventQueue<Event>,
    seed: u64,
    out_dir: Option<PathBuf>,
    progress: Option<ProgressFn>,
    told_ms: u64,
}

impl<'a> SteppedRun<'a> {
    /// Builds the run and schedules its first events.
    pub fn start(
        scn: &'a Scenario,
        opts: &RunOptions,
        local: &'a LocalProducts,
    ) -> Result<Self, RunError> {
        let seed = opts.seed.unwrap_or(scn.scenario.seed);
        if local.seed != seed {
            return Err(RunError::LocalSeed { built: local.seed, run: seed });
        }
        let sim = Sim::new(scn, local, seed, opts)?;
        let mut queue = EventQueue::new();
        sim.schedule_initial(&mut queue, &RngStreams::new(seed));
        let (out_dir, progress) = (opts.out_dir.clone(), opts.progress.clone());
        Ok(Self { sim, queue, seed, out_dir, progress, told_ms: u64::MAX })
    }

    /// The end of the run.
    pub fn end(&self) -> SimTime {
        self.sim.end
    }

    /// Processes every event up to `limit` (and the run's end).
    pub fn advance_until(&mut self, limit: SimTime) -> Result<(), RunError> {
        let limit = limit.min(self.sim.end);
        let total_ms = self.sim.end.0 / 1_000_000;
        let sim = &mut self.sim;
        loop {
            if let Some(err) = sim.failure.take() {
                return Err(err);
            }
            let tk = self.queue.peek_time().filter(|t| *t <= limit);
            let tm = sim.medium.next_wakeup_ns().map(SimTime).filter(|t| *t <= limit);
            match (tk, tm) {
                (None, None) => break,
                (_, Some(m)) if tk.is_none_or(|k| m <= k) => sim.advance_medium(m, &mut self.queue),
                _ => {
                    let Some(ev) = self.queue.pop() else { break };
                    let done_ms = ev.time.0 / 1_000_000;
                    if let Some(tell) =
                        self.progress.as_ref().filter(|_| done_ms / 100 != self.told_ms / 100)
                    {
                        self.told_ms = done_ms;
                        tell(done_ms, total_ms);
                    }
                    sim.log.record(ev.time, ev.seq, ev.payload.to_string());
                    sim.handle(&ev.payload, &mut Context::new(ev.time, &mut self.queue));
                }
            }
        }
        sim.failure.take().map_or(Ok(()), Err)
    }

    /// Metrics, output folder and sinks of the finished run.
    pub fn finish(mut self) -> Result<RunOutcome, RunError> {
        let sim = &mut self.sim;
        let metrics = sim.metrics();
        if let Some(dir) = &self.out_dir {
            sim.write_outputs(dir, self.seed, &metrics)?;
        }
        for sink in std::mem::take(&mut sim.sinks) {
            sink.finish()?;
        }
        Ok(RunOutcome {
            seed: self.seed,
            events: sim.log.count(),
            event_digest: sim.log.digest_hex(),
            records: sim.log.records().map(<[EventRecord]>::to_vec),
            metrics,
        })
    }
}

pub(super) struct Sim<'a> {
    pub scn: &'a Scenario,
    pub world: &'a World,
    pub index: &'a StaticIndex,
    pub local: &'a LocalProducts,
    pub medium: Medium,
    pub log: EventLog,
    pub vehicle_of_node: Vec<usize>,
    pub cavs: Vec<CavState>,
    pub lidar: Lidar,
    pub gnss: Gnss,
    pub odometry: Vec<WheelOdometry>,
    /// One algorithm stack per CAV, in CAV order.
    pub stacks: Vec<VehicleStack>,
    pub eval: Evaluation,
    pub tallies: Tallies,
    pub outcomes: Outcomes,
    pub sensor_log: SensorLog,
    /// The CAVs' odometry estimates (judged in `trajectory.rs`).
    pub odometry_log: OdometryLog,
    /// The cooperative SLAM back end's pose estimates (same frames as the odometry's).
    pub cslam_log: OdometryLog,
    /// Every inter-vehicle attempt of the cooperative SLAM egos, judged.
    pub inter_vehicle_log: super::cslam_eval::InterVehicleLog,
    /// The tracker's ego poses (same frames as the odometry's).
    pub track_log: OdometryLog,
    /// The tracks of every tracking ego's frame against ground truth.
    pub tracking: super::tracking_eval::TrackingLog,
    /// The defences' judgements, labelled with the attacks (see [`super::trust_eval`]).
    pub trust_log: super::trust_eval::TrustLog,
    /// Recording and scan exports (see [`super::sinks`]).
    pub sinks: Vec<Box<dyn Sink>>,
    pub end: SimTime,
    /// The first error a handler met; the loop stops on it.
    pub failure: Option<RunError>,
}

impl<'a> Sim<'a> {
    fn new(
        scn: &'a Scenario,
        local: &'a LocalProducts,
        seed: u64,
        opts: &RunOptions,
    ) -> Result<Self, RunError> {
        let (world, index) = (&local.world, &local.index);
        let section_err = |err| RunError::Section { file: scn.file_name.clone(), err };
        let sensor_err = |e: crate::sensors::SensorError| RunError::Sensors(e.to_string());
        let streams = RngStreams::new(seed);
        let cav_ids = world.cav_ids();
        let medium = Medium::new(&scn.channel, cav_ids.len(), streams.family(0, "channel").seed())
            .map_err(|e| section_err(SectionError::new(format!("channel.{}", e.key), e.message)))?;
        let mut cavs: Vec<CavState> = cav_ids
            .iter()
            .map(|&v| CavState::new(&streams, v, world.vehicles()[v].name.clone()))
            .collect();
        let odometry = cavs
            .iter_mut()
            .map(|c| WheelOdometry::new(scn.sensors.odometry.clone(), &mut c.odom_rng))
            .collect::<Result<Vec<_>, _>>()
            .map_err(sensor_err)?;
        let specs: Vec<CavSpec> = cav_ids
            .iter()
            .map(|&v| {
                let info = &world.vehicles()[v];
                CavSpec {
                    name: info.name.clone(),
                    vehicle: v,
                    size_m: [info.length_m, info.width_m],
                }
            })
            .collect();
        let stacks = build_stacks(scn, &specs, &streams, local);
        let egos: Vec<u32> = stacks.iter().filter(|s| s.is_ego()).map(|s| s.id).collect();
        let frame_ns = SimDuration::from_secs_f64(1.0 / scn.sensors.lidar.frame_rate_hz).0;
        let mut sinks: Vec<Box<dyn Sink>> = Vec::new();
        if opts.record.is_some() || opts.live.is_some() {
            let sink = RecordingSink::new(opts.record.as_deref(), opts.live.as_ref(), world)?;
            sinks.push(Box::new(sink));
        }
        if let Some(dir) = opts.out_dir.as_ref().filter(|_| scn.output.kitti_scans) {
            sinks.push(Box::new(KittiScans::new(dir.join("kitti"))));
        }
        if let Some(dir) = &opts.export_opv2v {
            let parked = super::dispatch::parked_boxes(scn);
            let export = crate::opv2v::Opv2vExport::new(dir, &scn.scenario.name, frame_ns, parked)?;
            sinks.push(Box::new(export));
        }
        if let Some(tap) = &opts.frame_tap {
            sinks.push(Box::new(TapSink(tap.clone())));
        }
        let first_ego = stacks.iter().position(|s| s.is_ego());
        if let (Some(dir), Some(ego)) =
            (opts.out_dir.as_ref().filter(|_| scn.output.run_plots), first_ego)
        {
            let middle = SimTime(SimDuration::from_secs_f64(scn.scenario.duration_s).0 / 2);
            sinks.push(Box::new(BevSnapshot::new(ego, middle, dir.join("plots"))));
        }
        let sim = Sim {
            scn,
            world,
            index,
            local,
            medium,
            log: EventLog::new(opts.keep_event_records),
            vehicle_of_node: cav_ids.clone(),
            lidar: Lidar::new(scn.sensors.lidar.clone())
                .map_err(sensor_err)?
                .with_drift(&scn.sensors.drift),
            gnss: Gnss::new(scn.sensors.gnss.clone()).map_err(sensor_err)?,
            odometry,
            eval: Evaluation::new(frame_ns, egos),
            stacks,
            cavs,
            tallies: Tallies::default(),
            outcomes: Outcomes::default(),
            sensor_log: SensorLog::default(),
            odometry_log: OdometryLog::default(),
            cslam_log: OdometryLog::default(),
            inter_vehicle_log: Default::default(),
            track_log: OdometryLog::default(),
            tracking: Default::default(),
            trust_log: Default::default(),
            sinks,
            end: SimTime::ZERO + SimDuration::from_secs_f64(scn.scenario.duration_s),
            failure: None,
        };
        Ok(sim)
    }

    pub fn period(hz: f64) -> SimDuration {
        SimDuration::from_secs_f64(1.0 / hz)
    }

    /// First events: every periodic source of every CAV, each with its own phase so that
    /// LiDARs and radios of different CAVs are not aligned.
    fn schedule_initial(&self, queue: &mut EventQueue<Event>, streams: &RngStreams) {
        let p = &self.scn.sensors;
        for (cav, c) in self.cavs.iter().enumerate() {
            let mut phase_rng = streams.stream(c.vehicle as u64, "phase");
            let mut phase = |hz: f64| SimTime(phase_rng.gen_range(0..Self::period(hz).0.max(1)));
            let lidar_phase = phase(p.lidar.frame_rate_hz);
            // A recorded scene's LiDAR fires when its first recorded sweep started.
            let recorded = self.world.recorded_sweeps(c.vehicle).and_then(|s| s.first());
            let lidar_phase = recorded.map_or(lidar_phase, |s| SimTime(s.start_ns));
            queue.schedule(lidar_phase, Event::LidarSweep { cav });
            queue.schedule(phase(p.gnss.rate_hz), Event::Gnss { cav });
            queue.schedule(phase(p.odometry.rate_hz), Event::WheelOdometry { cav });
            if self.scn.messages.beacons {
                queue.schedule(phase(self.scn.messages.beacon_rate_hz), Event::Beacon { cav });
            }
        }
        queue.schedule(SimTime::ZERO, Event::GroundTruth);
    }

    fn advance_medium(&mut self, until: SimTime, queue: &mut EventQueue<Event>) {
        let geom = RadioGeometry::new(self.world, self.index, &self.vehicle_of_node);
        let events = self.medium.advance(until.0, &geom);
        for e in events {
            self.on_channel_event(e, queue);
        }
    }

    fn on_channel_event(&mut self, e: ChannelEvent, queue: &mut EventQueue<Event>) {
        match e {
            ChannelEvent::Delivered { msg, src, receiver, t_ns, latency_ns, payload, tag } => {
                let (ok, what) = match crate::protocol::decode(&payload) {
                    Ok(env) => {
                        self.outcomes.delivered(msg.0, tag, latency_ns, payload.len());
                        self.eval.delivered(msg.0, t_ns, src, receiver, payload.len());
                        let mut ctx = Context::new(SimTime(t_ns), queue);
                        let verdict = self.deliver(&mut ctx, receiver as usize, &env);
                        (true, format!("ok {} {verdict}", env.kind.name()))
                    }
                    Err(err) => {
                        self.tallies.rejected(err.reason());
                        self.outcomes.lost(msg.0, tag, 1);
                        (false, format!("rejected {}", err.reason()))
                    }
                };
                let line = format!("rx msg{} {src}->{receiver} {what}", msg.0);
                let label = format!("{} B, {:.1} ms", payload.len(), latency_ns as f64 * 1e-6);
                self.tell_sinks_message(t_ns, ok, src, Some(receiver), &label, &line);
                self.log.record(SimTime(t_ns), u64::MAX, line);
            }
            ChannelEvent::Dropped { msg, src, receiver, t_ns, reason, tag } => {
                let absent = |r: u32| {
                    self.world.state(self.vehicle_of_node[r as usize], SimTime(t_ns)).is_none()
                };
                let lost = match receiver {
                    Some(_) if reason == slammot_channel::DropReason::OutOfRange => 0,
                    // A receiver that has left the scenario is not a lost delivery.
                    Some(r) if reason == slammot_channel::DropReason::NodeDown && absent(r) => 0,
                    Some(_) => 1,
                    None => self.receivers_in_range(src as usize, SimTime(t_ns)),
                };
                if receiver.is_some() && lost == 0 {
                    self.outcomes.excused(msg.0);
                } else {
                    self.outcomes.lost(msg.0, tag, lost);
                }
                let to = receiver.map_or("*".to_string(), |r| r.to_string());
                let line = format!("drop msg{} {src}->{to} {reason:?}", msg.0);
                let label = format!("{reason:?}");
                self.tell_sinks_message(t_ns, false, src, receiver, &label, &line);
                self.log.record(SimTime(t_ns), u64::MAX, line);
            }
        }
    }

    /// Hands a message event to the sinks (names and antenna positions of its nodes); the first
    /// sink error stops the run.
    fn tell_sinks_message(
        &mut self,
        t_ns: u64,
        delivered: bool,
        src: u32,
        receiver: Option<u32>,
        label: &str,
        line: &str,
    ) {
        if self.sinks.is_empty() {
            return;
        }
        let t = SimTime(t_ns);
        let node = |n: u32| {
            let cav = self.cavs.get(n as usize)?;
            let at = self.world.state(cav.vehicle, t).map(|s| {
                [s.pose.x_m, s.pose.y_m, self.index.ground_z_m() + super::radio::ANTENNA_HEIGHT_M]
            });
            Some((cav.name.as_str(), at))
        };
        let Some(from) = node(src) else { return };
        let event = MessageEvent { t, delivered, from, to: receiver.and_then(node), label, line };
        for sink in &mut self.sinks {
            if let Err(e) = sink.message(&event) {
                self.failure.get_or_insert(e);
                return;
            }
        }
    }

    /// Other CAVs within the configured communication range of `cav` at `t`.
    pub fn receivers_in_range(&self, cav: usize, t: SimTime) -> u64 {
        self.cavs_within(cav, t, self.scn.channel.range_m).len() as u64
    }

    /// The CAVs a broadcast of `cav` at `t` is offered to: those within the channel's range, or
    /// on the `ideal` radio without its range gate every CAV present (it reaches them all).
    pub fn cavs_in_range(&self, cav: usize, t: SimTime) -> Vec<usize> {
        let ch = &self.scn.channel;
        let unbounded = ch.model == ModelKind::Ideal && !ch.ideal.apply_range_gate;
        self.cavs_within(cav, t, if unbounded { f64::INFINITY } else { ch.range_m })
    }

    /// The other CAVs present at `t` within `range_m` of `cav`, ascending.
    fn cavs_within(&self, cav: usize, t: SimTime, range_m: f64) -> Vec<usize> {
        let pos = |c: usize| self.world.state(self.cavs[c].vehicle, t).map(|s| s.pose);
        let Some(me) = pos(cav) else { return Vec::new() };
        (0..self.cavs.len())
            .filter(|&c| c != cav)
            .filter(|&c| pos(c).is_some_and(|p| (p.x_m - me.x_m).hypot(p.y_m - me.y_m) <= range_m))
            .collect()
    }
}

/// Every CAV's stack and the world's periodic sources, as one kernel handler.
impl Handler<Event> for Sim<'_> {
    fn handle(&mut self, ev: &Event, ctx: &mut Context<'_, Event>) {
        let now = ctx.now();
        let result = match *ev {
            Event::LidarSweep { cav } => self.on_lidar(ctx, now, cav),
            Event::GroundTruth => self.on_ground_truth(ctx, now),
            Event::Gnss { cav } => {
                self.on_gnss(ctx, now, cav);
                Ok(())
            }
            Event::WheelOdometry { cav } => {
                self.on_odometry(ctx, now, cav);
                Ok(())
            }
            Event::Beacon { cav } => {
                self.on_beacon(ctx, now, cav);
                Ok(())
            }
            Event::RawShareReady { cav, sweep_ns } => {
                self.on_raw_ready(now, cav, sweep_ns);
                Ok(())
            }
            Event::Stack { cav, timer } => {
                let out = self.stacks[cav].on_timer(now.0, timer);
                self.carry_out(ctx, cav, out);
                Ok(())
            }
        };
        if let Err(e) = result {
            self.failure.get_or_insert(e);
        }
    }
}
