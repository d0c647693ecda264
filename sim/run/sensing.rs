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
