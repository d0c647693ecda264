//! Connects the perception stack to the run: front-end timing, deadlines, sending its
//! messages, handing it deliveries, and ground truth for its evaluation.

use super::driver::Sim;
use super::events::Event;
use super::handlers::Ctx;
use crate::kernel::{SimDuration, SimTime};
use crate::protocol::{Envelope, MessageKind};
use crate::stack::agent::AgentFrame;
use crate::stack::perception::Exchange;
use crate::stack::Outgoing;
use slammot_algos::perception::BevDetector;
use slammot_algos::OrientedBox;
use std::sync::Arc;

/// Ground-truth ids of parked cars start here (moving vehicles use their index).
pub const PARKED_ID_BASE: u32 = 1_000_000;

fn ms(v: f64) -> SimDuration {
    SimDuration::from_secs_f64(v * 1e-3)
}

impl Sim<'_> {
    fn send_outgoing(&mut self, now: SimTime, list: Vec<Outgoing>) {
        for o in list {
            let from = o.from as usize;
            let n = self.send(now, from, o.to.map(|t| t as usize), o.kind, o.stamp_ns, &o.payload);
            let to: Vec<u32> = match o.to {
                Some(t) => vec![t],
                None => (0..self.cavs.len() as u32).filter(|&c| c != o.from).collect(),
            };
            self.eval.sent(now.0, o.from, &to, n, o.cells);
        }
    }

    pub fn on_front_end(&mut self, ctx: &mut Ctx<'_>, now: SimTime, cav: usize, sweep_ns: u64) {
        let Some((stamp, true_pose, cloud)) = self.cavs[cav].pending_cloud.take() else { return };
        if stamp != sweep_ns {
            return;
        }
        let front_end = Arc::new(self.stack.detector.front_end(&cloud));
        let believed = self.belief.believed(cav, true_pose);
        let frame = AgentFrame { stamp_ns: stamp, believed, true_pose, cloud, front_end };
        let out = self.stack.on_front_end(cav as u32, frame);
        self.send_outgoing(now, out);
        if self.stack.is_ego[cav] {
            let cfg = &self.stack.cfg;
            if self.stack.exchange() == Exchange::Handshake {
                ctx.schedule_at(
                    now + ms(cfg.select_wait_ms),
                    Event::SelectDeadline { cav, sweep_ns },
                );
            }
            let fuse_at =
                SimTime(sweep_ns) + self.lidar.sweep_duration() + ms(cfg.fusion_deadline_ms);
            ctx.schedule_at(fuse_at.max(now), Event::FuseDeadline { cav, sweep_ns });
        }
    }

    pub fn on_select(&mut self, now: SimTime, cav: usize, sweep_ns: u64) {
        let out = self.stack.on_select(cav as u32, sweep_ns);
        self.send_outgoing(now, out);
    }

    pub fn on_fuse(&mut self, _now: SimTime, cav: usize, sweep_ns: u64) {
        let Some(fused) = self.stack.on_fuse(cav as u32, sweep_ns) else { return };
        let ego_vehicle = self.cavs[cav].vehicle;
        let t = SimTime(sweep_ns);
        let grid = self.stack.grid();
        let pose = fused.frame.true_pose;
        let parked = self.scn.world.parked_cars.iter().enumerate().map(|(i, p)| {
            let b = OrientedBox::new(
                p.position[0],
                p.position[1],
                p.heading_deg.to_radians(),
                p.length_m,
                p.width_m,
            );
            (PARKED_ID_BASE + i as u32, b)
        });
        let gt: Vec<(u32, OrientedBox)> = (0..self.world.vehicles().len())
            .filter(|&v| v != ego_vehicle)
            .filter_map(|v| self.world.box_at(v, t).map(|b| (v as u32, b)))
            .chain(parked)
            .filter(|(_, b)| {
                let p = pose.inverse_transform_point([b.x_m, b.y_m]);
                grid.cell_of(p[0], p[1]).is_some()
            })
            .collect();
        let dets = crate::stack::scored(&fused.detections);
        if let Some(r) = self.recorder.as_mut() {
            let world: Vec<(OrientedBox, f64)> =
                dets.iter().map(|(b, s)| (b.transformed(&pose), *s)).collect();
            let topic = format!("/cav/{}/detections", self.cavs[cav].name);
            if let Err(e) = r.detections(sweep_ns, &topic, &world) {
                self.log.record(t, u64::MAX, format!("recording failed: {e}"));
            }
        }
        self.eval.frame(cav as u32, sweep_ns, pose, &dets, gt, fused.fused_from);
        if self.stack.is_ego.iter().position(|&e| e) == Some(cav) {
            self.maybe_snapshot(cav, t, &fused.frame.cloud, &dets);
        }
    }

    /// A decoded delivery at `receiver`; returns a short verdict for the event log.
    pub fn deliver(&mut self, now: SimTime, receiver: usize, env: &Envelope) -> String {
        match env.kind {
            MessageKind::Beacon
            | MessageKind::DescriptorQuery
            | MessageKind::DescriptorReply
            | MessageKind::LocalFeatures => String::new(),
            MessageKind::RawCloud if !self.stack.cfg.cooperates() => String::new(),
            _ => match self.stack.on_message(receiver as u32, env) {
                Ok(out) => {
                    self.send_outgoing(now, out);
                    String::new()
                }
                Err(e) => {
                    self.outputs.rejected("undecodable");
                    format!("undecodable: {e}")
                }
            },
        }
    }
}
