//! What a CAV's LiDAR sees of the world during a sweep.

use crate::kernel::SimTime;
use crate::sensors::SweepContext;
use crate::world::scene::DynamicBox;
use crate::world::World;
use slammot_algos::{Pose2, Pose3};

/// The sweep context of vehicle `vehicle`: its pose from the precomputed traffic, the others'
/// boxes at any instant of the sweep.
pub struct WorldSweepContext<'a> {
    pub world: &'a World,
    pub vehicle: usize,
    /// Height of the optical centre above the world origin [m].
    pub sensor_z_m: f64,
    /// Pose used when the vehicle has left the world during the sweep (its pose at the start).
    pub fallback: Pose2,
}

impl SweepContext for WorldSweepContext<'_> {
    fn sensor_pose(&self, t: SimTime) -> Pose3 {
        let pose = self.world.state(self.vehicle, t).map_or(self.fallback, |s| s.pose);
        Pose3::new(pose, self.sensor_z_m)
    }

    fn dynamic_boxes(&self, t: SimTime) -> Vec<DynamicBox> {
        self.world.boxes_at(t)
    }

    fn ego_vehicle_id(&self) -> Option<u32> {
        Some(self.vehicle as u32)
    }
}
