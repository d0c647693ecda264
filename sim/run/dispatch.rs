//! Carries out what a vehicle stack returns: its messages go to the radio, its timers into the
//! kernel queue, its estimates to the evaluation (with ground truth, which only the run has) and
//! the output sinks. Deliveries go to the receiver's stack.

use super::driver::Sim;
use super::evaluation::scored;
use super::events::Event;
use super::handlers::Ctx;
use super::sinks::FrameEvent;
use crate::kernel::SimTime;
use crate::protocol::Envelope;
use crate::vehicle::{DetectionEstimate, Estimate, StackOutput};
use crate::world::scene::DynamicBox;
use slammot_algos::{Box3, OrientedBox, Pose2};

/// Ground-truth ids of parked cars start here (moving vehicles use their index).
pub const PARKED_ID_BASE: u32 = 1_000_000;

/// The parked cars of a scenario as boxes with their ground-truth ids.
pub(super) fn parked_boxes(scn: &crate::scenario::Scenario) -> Vec<DynamicBox> {
    let w = &scn.world;
    let parked = w.parked_cars.iter().enumerate();
    parked
        .map(|(i, p)| DynamicBox {
            vehicle_id: PARKED_ID_BASE + i as u32,
            box3: Box3 { bev: parked_box(p), z_min_m: w.ground_z_m, height_m: p.height_m },
            reflectivity: p.reflectivity,
        })
        .collect()
}

fn parked_box(p: &crate::scenario::ParkedCarSpec) -> OrientedBox {
    OrientedBox::new(
        p.position[0],
        p.position[1],
        p.heading_deg.to_radians(),
        p.length_m,
        p.width_m,
    )
}

impl Sim<'_> {
    /// Sends the messages of `out` from CAV `cav`, schedules its timers (in their order), and
    /// evaluates its estimates.
    pub fn carry_out(&mut self, ctx: &mut Ctx<'_>, cav: usize, out: StackOutput) {
        let now = ctx.now();
        for o in out.messages {
            let (n, msg) =
                self.send(now, cav, o.to.map(|t| t as usize), o.kind, o.stamp_ns, &o.payload);
            // Perception's communication volume counts perception messages only; the SLAM
            // kinds have their own byte counts. A broadcast is offered to the CAVs in range.
            if !o.kind.is_slam() {
                let to: Vec<u32> = match o.to {
                    Some(t) => vec![t],
                    None => self.cavs_in_range(cav, now).into_iter().map(|c| c as u32).collect(),
                };
                self.eval.sent(msg, now.0, cav as u32, &to, n, o.cells);
            }
        }
        for (at_ns, timer) in out.timers {
            ctx.schedule_at(SimTime(at_ns), Event::Stack { cav, timer });
        }
        for e in out.estimates {
            match e {
                Estimate::Detections(d) => self.evaluate_detections(cav, d),
                Estimate::Pose(p) => self.odometry_log.record(cav, *p),
                Estimate::CooperativePose(p) => self.cslam_log.record(cav, *p),
                Estimate::InterVehicle(e) => self.evaluate_inter_vehicle(cav, *e),
                Estimate::PlaceDistances(d) => self.inter_vehicle_log.place.push((cav, *d)),
                Estimate::Tracks(t) => self.evaluate_tracks(cav, *t),
            }
        }
    }

    /// A decoded delivery at `receiver`; returns a short verdict for the event log.
    pub fn deliver(&mut self, ctx: &mut Ctx<'_>, receiver: usize, env: &Envelope) -> String {
        match self.stacks[receiver].on_message(ctx.now().0, env) {
            Ok(out) => {
                self.carry_out(ctx, receiver, out);
                String::new()
            }
            Err(e) => {
                self.tallies.rejected("undecodable");
                format!("undecodable: {e}")
            }
        }
    }

    /// The ground truth ego `cav` is judged against at `t`: every other vehicle and parked car
    /// inside its detection area, in world coordinates.
    pub(super) fn ground_truth_boxes(
        &self,
        cav: usize,
        t: SimTime,
        ego_pose: Pose2,
    ) -> Vec<(u32, OrientedBox)> {
        let ego_vehicle = self.cavs[cav].vehicle;
        let grid = self.stacks[cav].detection_area();
        let parked = (self.scn.world.parked_cars.iter().enumerate())
            .map(|(i, p)| (PARKED_ID_BASE + i as u32, parked_box(p)));
        (0..self.world.vehicles().len())
            .filter(|&v| v != ego_vehicle)
            .filter_map(|v| self.world.box_at(v, t).map(|b| (v as u32, b)))
            .chain(parked)
            .filter(|(_, b)| {
                let p = ego_pose.inverse_transform_point([b.x_m, b.y_m]);
                grid.cell_of(p[0], p[1]).is_some()
            })
            .collect()
    }

    /// Judges the detections of ego `cav`'s frame against ground truth and hands the frame to the
    /// output sinks.
    fn evaluate_detections(&mut self, cav: usize, mut est: DetectionEstimate) {
        let judgements = std::mem::take(&mut est.judgements);
        self.record_judgements(cav, est.stamp_ns, judgements);
        let t = SimTime(est.stamp_ns);
        let Some(pose) = self.world.state(self.cavs[cav].vehicle, t).map(|s| s.pose) else {
            return;
        };
        let gt = self.ground_truth_boxes(cav, t, pose);
        let dets = scored(&est.detections);
        if !self.sinks.is_empty() {
            let world: Vec<(OrientedBox, f64)> =
                dets.iter().map(|(b, s)| (b.transformed(&pose), *s)).collect();
            let ground_truth: Vec<OrientedBox> = gt.iter().map(|(_, b)| *b).collect();
            let cavs: Vec<(u32, Pose2)> = (self.cavs.iter().enumerate())
                .filter_map(|(i, c)| Some((i as u32, self.world.state(c.vehicle, t)?.pose)))
                .collect();
            let event = FrameEvent {
                t,
                cav,
                name: &self.cavs[cav].name,
                ego_pose: pose,
                cloud: &est.cloud,
                detections: &world,
                ground_truth: &ground_truth,
                fused_from: &est.fused_from,
                cavs: &cavs,
            };
            for sink in &mut self.sinks {
                if let Err(e) = sink.frame(&event) {
                    self.log.record(t, u64::MAX, format!("recording failed: {e}"));
                }
            }
        }
        self.eval.frame(cav as u32, est.stamp_ns, pose, &dets, gt, est.fused_from);
    }
}
