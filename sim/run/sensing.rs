//! What a CAV's LiDAR sees of the world during a sweep, from where the LiDAR truly is.

use crate::kernel::SimTime;
use crate::local::body_kinematics as kinematics;
use crate::sensors::drift::rot::Mat3;
use crate::sensors::{SweepContext, VehicleDrift};
use crate::world::scene::DynamicBox;
use crate::world::{VehicleState, World};
use slammot_algos::{Pose2, Pose3};

/// The sweep context of vehicle `vehicle`: its pose from the precomputed traffic, the others'
/// boxes at any instant of the sweep, and its drift (body attitude, mount error) if any.
pub struct WorldSweepContext<'a> {
    pub world: &'a World,
    pub vehicle: usize,
    /// Height of the optical centre above the world origin on the nominal mount [m].
    pub sensor_z_m: f64,
    /// Pose used when the vehicle has left the world during the sweep (its pose at the start).
    pub fallback: Pose2,
    /// The vehicle's drift; `None`: the level sensor on its nominal mount.
    pub drift: Option<&'a VehicleDrift>,
    /// Mount height of the LiDAR above the ground [m].
    pub mount_height_m: f64,
}

impl WorldSweepContext<'_> {
    fn state(&self, t: SimTime) -> Option<VehicleState> {
        self.world.state(self.vehicle, t)
    }
}

impl SweepContext for WorldSweepContext<'_> {
    fn sensor_pose(&self, t: SimTime) -> Pose3 {
        self.sensor_frame(t).0
    }

    fn sensor_frame(&self, t: SimTime) -> (Pose3, Option<Mat3>) {
        let state = self.state(t);
        let pose = state.map_or(self.fallback, |s| s.pose);
        match (self.drift.filter(|d| !d.is_ideal()), state) {
            (Some(d), Some(s)) => {
                let (p, tilt) =
                    d.sweep_frame(pose, self.sensor_z_m - self.mount_height_m, &kinematics(&s));
                (p, Some(tilt))
            }
            _ => (Pose3::new(pose, self.sensor_z_m), None),
        }
    }

    fn dynamic_boxes(&self, t: SimTime) -> Vec<DynamicBox> {
        self.world.boxes_at(t)
    }

    fn ego_vehicle_id(&self) -> Option<u32> {
        Some(self.vehicle as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::local::LocalProducts;
    use crate::sensors::drift::rot;

    /// The frame the LiDAR fires from is the ground truth the run exposes, at every instant.
    #[test]
    fn the_lidar_fires_from_the_exposed_true_frame() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden_sweep.toml");
        let scn = crate::scenario::load_scenario(std::path::Path::new(path))
            .unwrap_or_else(|e| panic!("{e}"));
        let local = LocalProducts::new(&scn, 1, false).unwrap_or_else(|e| panic!("{e}"));
        let h = scn.sensors.lidar.mount_height_m;
        let v = local.world.cav_ids()[0];
        let ctx = WorldSweepContext {
            world: &local.world,
            vehicle: v,
            sensor_z_m: local.index.ground_z_m() + h,
            fallback: Pose2::IDENTITY,
            drift: local.drift[0].as_ref(),
            mount_height_m: h,
        };
        let mut tilted = 0;
        for k in 0..40 {
            let t = SimTime(k * 50_000_000);
            let Some(truth) = local.true_sensor_frame(0, t, h) else { continue };
            let (pose, tilt) = ctx.sensor_frame(t);
            let r = rot::mul(&rot::rot_z(pose.pose2.yaw_rad), &tilt.unwrap_or(rot::IDENTITY));
            let p = [pose.pose2.x_m, pose.pose2.y_m, pose.z_m];
            for (i, row) in r.iter().enumerate() {
                assert!((p[i] - truth.position_m[i]).abs() < 1e-12, "t {t:?}: {p:?} vs truth");
                for (x, y) in row.iter().zip(&truth.rotation[i]) {
                    assert!((x - y).abs() < 1e-12, "t {t:?}: {r:?} vs {:?}", truth.rotation);
                }
            }
            // Defaults are on: the sensor is not level.
            let [roll, pitch, _] = truth.rpy_rad();
            tilted += usize::from(roll != 0.0 && pitch != 0.0);
        }
        assert!(tilted > 10, "only {tilted} tilted instants");
    }
}
