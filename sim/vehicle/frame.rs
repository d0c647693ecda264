//! The recipe of a frame: every stage call of a CAV in order, as KISS-ICP's pipeline reads.
//!
//! ```text
//!  on_sensor(Wheel)   keep the sample (the odometry's motion prior, the detector's deskewing)
//!  on_sensor(Lidar)   0. local:   odometry of the sweep (every sweep, in order); its estimate
//!                                 out at the odometry timer, the sweep end
//!                     keep the sweep; front-end timer at sweep end + frontend_ms
//!  on_timer(Odometry) pose estimate of the sweep (map frame); 5. coop SLAM: a keyframe
//!                     joins the pose graph and may open an exchange; cooperative pose
//!  on_timer(SlamSelect) coop SLAM: choose among the similarity replies (messages)
//!  on_timer(FrontEnd) 1. local:   BEV front end F, C, D, N and single-vehicle boxes (of the
//!                                 deskewed sweep with [detector] deskew = "wheel")
//!                     2. pose:    the pose believed at the sweep start
//!                     3. coop:    open the policy's exchange (messages)
//!                     4. ego:     select timer (handshake) and fuse timer
//!  on_message         coop: answer requests, store replies and data
//!  on_timer(Select)   coop: choose among the replies (messages)
//!  on_timer(Fuse)     coop: defences judge each neighbour (trust), fuse and decode ->
//!                        detections estimate; the distrusted reach the coop SLAM
//!                     6. tracking: the fused detections, the sweep's odometry pose and the
//!                        cooperative SLAM's keyframe pose -> tracks estimate
//! ```

use super::io::{Estimate, SensorInput, StackOutput, Timer};
use super::perception::state::Frame;
use super::perception::Exchange;
use super::VehicleStack;
use crate::protocol::{Envelope, MessageKind};

fn ms_to_ns(ms: f64) -> u64 {
    crate::kernel::SimDuration::from_secs_f64(ms * 1e-3).0
}

impl VehicleStack {
    /// Sensor data of this CAV.
    pub fn on_sensor(&mut self, input: SensorInput) -> StackOutput {
        let mut out = StackOutput::default();
        match input {
            SensorInput::Lidar(sweep) => {
                // The map frame is the sensor frame of the first sweep: an estimating pose
                // source places it in the world by that sweep's reference (later ones ignored).
                if self.odometry.is_some() {
                    self.pose.on_map_origin(sweep.reference_pose);
                }
                // 0. Local: the odometry sees every sweep, whatever the perception does.
                if let Some(o) = &mut self.odometry {
                    if let Some(est) = o.on_sweep(sweep.stamp_ns, &sweep.cloud) {
                        out.timer(sweep.end_ns, Timer::Odometry { stamp_ns: sweep.stamp_ns });
                        // A keyframe's place front end works on the sweep now.
                        if let Some(c) = &mut self.cslam {
                            c.on_sweep(&est, &sweep.cloud);
                        }
                    }
                }
                if self.perception.needs_front_end() {
                    let ready = sweep.end_ns + ms_to_ns(self.perception.cfg.frontend_ms);
                    out.timer(ready, Timer::FrontEnd { stamp_ns: sweep.stamp_ns });
                    self.pending_sweep = Some(sweep);
                }
            }
            SensorInput::WheelOdometry(sample) => {
                self.local.on_wheel(sample);
                if let Some(o) = &mut self.odometry {
                    o.on_wheel(sample);
                }
            }
            // No stage reads GNSS yet (the pose graph's prior, to come).
            SensorInput::Gnss(_) => {}
        }
        out
    }

    /// One of this stack's own timers, due at `now_ns`.
    pub fn on_timer(&mut self, now_ns: u64, timer: Timer) -> StackOutput {
        match timer {
            Timer::FrontEnd { stamp_ns } => self.frame(now_ns, stamp_ns),
            Timer::Select { stamp_ns } => {
                StackOutput { messages: self.perception.select(stamp_ns), ..StackOutput::default() }
            }
            Timer::Odometry { stamp_ns } => self.odometry_out(now_ns, stamp_ns),
            Timer::SlamSelect { stamp_ns } => StackOutput {
                messages: self.cslam.as_mut().map(|c| c.select(stamp_ns)).unwrap_or_default(),
                ..StackOutput::default()
            },
            Timer::Fuse { stamp_ns } => self.fuse(stamp_ns),
        }
    }

    /// As ego: the fused detections of the frame `stamp_ns` and, 6. what the tracker makes of
    /// them.
    fn fuse(&mut self, stamp_ns: u64) -> StackOutput {
        let mut out = StackOutput::default();
        let Some(d) = self.perception.fuse_frame(stamp_ns) else { return out };
        // The trust reaches the SLAM back end: who the defences leave out gives no factor.
        if let Some(c) = &mut self.cslam {
            c.set_distrusted(self.perception.distrusted());
        }
        if let Some(t) = &mut self.tracking {
            let indirect = self.cslam.as_ref().and_then(|c| c.indirect_pose(stamp_ns));
            if let Some(tracks) = t.on_detections(&d, indirect) {
                out.estimates.push(Estimate::Tracks(Box::new(tracks)));
            }
        }
        out.estimates.insert(0, Estimate::Detections(d));
        out
    }

    /// The odometry estimates of sweeps up to `stamp_ns` (at its sweep's end), and what the
    /// cooperative SLAM makes of them.
    fn odometry_out(&mut self, now_ns: u64, stamp_ns: u64) -> StackOutput {
        let mut out = StackOutput::default();
        let estimates = self.odometry.as_mut().map(|o| o.take(stamp_ns)).unwrap_or_default();
        for e in estimates {
            self.pose.on_estimate(e.stamp_ns, e.pose.planar());
            if let Some(t) = &mut self.tracking {
                t.on_odometry(&e);
            }
            out.estimates.push(Estimate::Pose(Box::new(e)));
            if let Some(c) = &mut self.cslam {
                let more = c.on_odometry(now_ns, &e, &self.perception.state.last_fused_from);
                for m in &more.estimates {
                    if let Estimate::CooperativePose(p) = m {
                        self.pose.on_estimate(p.stamp_ns, p.pose.planar());
                    }
                }
                out.append(more);
            }
        }
        out
    }

    /// The frame of the sweep `stamp_ns`, once its front end is done.
    fn frame(&mut self, now_ns: u64, stamp_ns: u64) -> StackOutput {
        let mut out = StackOutput::default();
        let Some(sweep) = self.pending_sweep.take_if(|s| s.stamp_ns == stamp_ns) else {
            return out;
        };
        // 1. Local: the single-vehicle BEV front end of the sweep.
        let front_end = self.local.front_end(stamp_ns, sweep.end_ns, &sweep.cloud);
        // 2. Pose: what this CAV believes its pose was at the sweep start.
        let believed = self.pose.frame_pose(stamp_ns, sweep.reference_pose);
        let frame =
            Frame { stamp_ns, end_ns: sweep.end_ns, believed, cloud: sweep.cloud, front_end };
        // 3. Cooperative: the policy's first messages of this frame (CE-1: to the neighbours
        //    the cooperative SLAM chose).
        if self.perception.follows_slam() {
            self.perception.pr_targets =
                self.cslam.as_ref().map(|c| c.collaborators()).unwrap_or_default();
        }
        out.messages = self.perception.open(&frame);
        // 4. As ego: when to select among the replies, when to fuse.
        if self.perception.is_ego {
            let cfg = &self.perception.cfg;
            if self.perception.exchange() == Exchange::Handshake {
                out.timer(now_ns + ms_to_ns(cfg.select_wait_ms), Timer::Select { stamp_ns });
            }
            let fuse_at = (frame.end_ns + ms_to_ns(cfg.fusion_deadline_ms)).max(now_ns);
            out.timer(fuse_at, Timer::Fuse { stamp_ns });
        }
        out
    }

    /// A message delivered to this CAV at `now_ns` (already checked against its checksum).
    /// Kinds no stage of this stack reads are ignored; an undecodable body is an error for the
    /// run to count.
    pub fn on_message(&mut self, now_ns: u64, env: &Envelope) -> Result<StackOutput, String> {
        if env.kind == MessageKind::Beacon {
            // Beacons are read by the defences only (the neighbour's own track).
            if self.perception.defence.is_some() {
                let b =
                    crate::protocol::Beacon::decode(&env.payload).ok_or("undecodable beacon")?;
                self.perception.on_beacon(env.stamp_ns, env.sender, b);
            }
            return Ok(StackOutput::default());
        }
        if env.kind.is_slam() {
            return match &mut self.cslam {
                Some(c) => c.on_message(env),
                None => Ok(StackOutput::default()),
            };
        }
        let perception = matches!(
            env.kind,
            MessageKind::PerceptionRequest
                | MessageKind::PerceptionReply
                | MessageKind::Features
                | MessageKind::Boxes
        ) || (env.kind == MessageKind::RawCloud
            && self.perception.cfg.cooperates());
        if !perception {
            return Ok(StackOutput::default());
        }
        let messages = self.perception.on_message(now_ns, env, self.pose.as_ref())?;
        Ok(StackOutput { messages, ..StackOutput::default() })
    }
}
