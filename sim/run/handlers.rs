//! Handlers of the world's periodic sources: every CAV's sensors (their data goes to its stack),
//! the radio workloads of `[messages]` (beacons, raw sharing), and ground-truth sampling.

use super::driver::{RunError, Sim};
use super::events::Event;
use super::sensing::WorldSweepContext;
use super::sinks::SweepEvent;
use crate::kernel::{Context, SimDuration, SimTime};

/// The kernel context handlers schedule their follow-up events through.
pub type Ctx<'a> = Context<'a, Event>;
use crate::protocol::{self, Beacon, MessageKind, BEACON_PATH_POINTS};
use crate::sensors::{KinematicTruth, LidarSweep};
use crate::vehicle::{SensorInput, SweepInput};
use slammot_algos::{Pose2, Pose3, Se3};
use slammot_channel::Destination;
use std::sync::Arc;

impl Sim<'_> {
    /// Wraps `payload` in the envelope and hands it to the radio; returns its encoded size
    /// [bytes] and the radio's message id.
    pub fn send(
        &mut self,
        now: SimTime,
        cav: usize,
        to: Option<usize>,
        kind: MessageKind,
        stamp_ns: u64,
        payload: &[u8],
    ) -> (usize, u64) {
        let seq = self.cavs[cav].next_seq();
        let bytes = protocol::encode(kind, cav as u32, seq, stamp_ns, payload);
        let n = bytes.len();
        let ac = kind.access_category();
        let dst = to.map_or(Destination::Broadcast, |t| Destination::Unicast(t as u32));
        let expected = if to.is_some() { 1 } else { self.receivers_in_range(cav, now) };
        let id = self.medium.send(now.0, cav as u32, dst, Arc::new(bytes), ac, kind as u64);
        self.outcomes.sent(id.0, kind as u64, expected, n);
        (n, id.0)
    }

    pub fn on_beacon(&mut self, ctx: &mut Ctx<'_>, now: SimTime, cav: usize) {
        ctx.schedule_at(
            now + Self::period(self.scn.messages.beacon_rate_hz),
            Event::Beacon { cav },
        );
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
        // An attacking CAV lies about its pose in its beacons too.
        let attack = self.scn.attacks.by_cav.get(&self.cavs[cav].name);
        let pose = match attack.and_then(|a| a.pose_offset_at(now.as_secs_f64())) {
            Some([dx, dy, dyaw]) => {
                Pose2::new(s.pose.x_m + dx, s.pose.y_m + dy, s.pose.yaw_rad + dyaw)
            }
            None => s.pose,
        };
        let beacon = Beacon {
            pose,
            speed_mps: s.speed_mps as f32,
            yaw_rate_rps: s.yaw_rate_rps as f32,
            accel_mps2: s.accel_mps2 as f32,
            length_m: info.length_m as f32,
            width_m: info.width_m as f32,
            pose_cov: [0.0; 6],
            path_history: path,
        };
        self.send(now, cav, None, MessageKind::Beacon, now.0, &beacon.encode());
    }

    pub fn on_lidar(
        &mut self,
        ctx: &mut Ctx<'_>,
        now: SimTime,
        cav: usize,
    ) -> Result<(), RunError> {
        let lp = &self.scn.sensors.lidar;
        ctx.schedule_at(now + Self::period(lp.frame_rate_hz), Event::LidarSweep { cav });
        let v = self.cavs[cav].vehicle;
        let Some(start) = self.world.state(v, now) else { return Ok(()) };
        let sweep_ctx = WorldSweepContext {
            world: self.world,
            vehicle: v,
            sensor_z_m: self.index.ground_z_m() + lp.mount_height_m,
            fallback: start.pose,
            drift: self.local.drift.get(cav).and_then(Option::as_ref),
            mount_height_m: lp.mount_height_m,
        };
        let (lidar, index) = (&self.lidar, self.index);
        let recorded = match self.world.recorded_sweeps(v) {
            None => None,
            Some(sweeps) => {
                let half_ns = Self::period(lp.frame_rate_hz).0 / 2;
                let near = sweeps.iter().find(|s| s.start_ns.abs_diff(now.0) <= half_ns);
                // No recorded sweep in this period: the CAV's LiDAR delivers nothing.
                let Some(near) = near else { return Ok(()) };
                Some(near)
            }
        };
        let mut load_err = None;
        let sweep = self
            .local
            .sweeps
            .get(cav, now.0, |r| {
                let mut out = LidarSweep::default();
                match recorded {
                    Some(rec) => {
                        match crate::opv2v::lidar::recorded_cloud(rec, lidar.pattern(), now.0) {
                            Ok(cloud) => out.cloud = cloud,
                            Err(e) => load_err = Some(e),
                        }
                    }
                    None => lidar.sweep_drifting(
                        index,
                        &sweep_ctx,
                        now,
                        &mut r.lidar,
                        &mut r.drift,
                        &mut out,
                    ),
                }
                out
            })
            .ok_or_else(|| {
                RunError::Sensors(format!("sweep of CAV {cav} at {} ns out of order", now.0))
            })?;
        if let Some(e) = load_err {
            return Err(RunError::World(e.to_string()));
        }
        self.sensor_log.lidar(now, cav, &sweep);
        if !self.sinks.is_empty() {
            let base = Pose3::new(start.pose, self.index.ground_z_m());
            let mount = Pose3::new(Pose2::IDENTITY, lp.mount_height_m);
            let nominal = Se3::from_pose3(&base) * Se3::from_pose3(&mount);
            let event = SweepEvent {
                t: now,
                cav,
                name: &self.cavs[cav].name,
                vehicle: v,
                world: self.world,
                base,
                mount,
                sensor_truth: (self.local.true_sensor_frame(cav, now, lp.mount_height_m))
                    .map_or(nominal, |f| f.to_se3()),
                cloud: &sweep.cloud,
            };
            for sink in &mut self.sinks {
                sink.sweep(&event)?;
            }
        }
        let sweep_end = now + self.lidar.sweep_duration();
        if self.scn.messages.raw_sharing {
            let ready =
                sweep_end + SimDuration::from_secs_f64(self.scn.messages.raw_processing_ms * 1e-3);
            self.cavs[cav].pending_raw =
                Some((now.0, Arc::new(slammot_algos::codec::encode_points(&sweep.cloud, 1))));
            ctx.schedule_at(ready, Event::RawShareReady { cav, sweep_ns: now.0 });
        }
        let input = SweepInput {
            stamp_ns: now.0,
            end_ns: sweep_end.0,
            cloud: sweep.cloud.clone(),
            reference_pose: start.pose,
        };
        let out = self.stacks[cav].on_sensor(SensorInput::Lidar(input));
        self.carry_out(ctx, cav, out);
        Ok(())
    }

    pub fn on_raw_ready(&mut self, now: SimTime, cav: usize, sweep_ns: u64) {
        if let Some((stamp, payload)) = self.cavs[cav].pending_raw.take() {
            if stamp == sweep_ns {
                self.send(now, cav, None, MessageKind::RawCloud, stamp, &payload);
            }
        }
    }

    pub fn on_gnss(&mut self, ctx: &mut Ctx<'_>, now: SimTime, cav: usize) {
        ctx.schedule_at(now + self.gnss.period(), Event::Gnss { cav });
        let v = self.cavs[cav].vehicle;
        let Some(s) = self.world.state(v, now) else { return };
        let fix =
            self.gnss.fix(self.index, now, [s.pose.x_m, s.pose.y_m], &mut self.cavs[cav].gnss_rng);
        self.sensor_log.gnss(cav, s.pose, &fix);
        let fixes = &mut self.sensor_log.gnss_fixes;
        fixes.resize(fixes.len().max(cav + 1), Vec::new());
        fixes[cav].push(super::exports::gnss_pose(now.0, fix.x_m, fix.y_m));
        let out = self.stacks[cav].on_sensor(SensorInput::Gnss(fix));
        self.carry_out(ctx, cav, out);
    }

    pub fn on_odometry(&mut self, ctx: &mut Ctx<'_>, now: SimTime, cav: usize) {
        ctx.schedule_at(now + self.odometry[cav].period(), Event::WheelOdometry { cav });
        let v = self.cavs[cav].vehicle;
        let Some(s) = self.world.state(v, now) else { return };
        let truth =
            KinematicTruth { pose: s.pose, speed_mps: s.speed_mps, yaw_rate_rps: s.yaw_rate_rps };
        let sample = self.odometry[cav].sample(now, &truth, &mut self.cavs[cav].odom_rng);
        self.sensor_log.odometry(cav, &truth, &sample);
        let out = self.stacks[cav].on_sensor(SensorInput::WheelOdometry(sample));
        self.carry_out(ctx, cav, out);
    }

    pub fn on_ground_truth(&mut self, ctx: &mut Ctx<'_>, now: SimTime) -> Result<(), RunError> {
        ctx.schedule_at(
            now + Self::period(self.scn.sensors.lidar.frame_rate_hz),
            Event::GroundTruth,
        );
        self.tallies.ground_truth_times.push(now);
        for sink in &mut self.sinks {
            sink.vehicles(now, self.world)?;
        }
        Ok(())
    }
}
