//! Local products: what a CAV computes from its own sensors alone (its LiDAR sweeps, the
//! single-vehicle front end of each, its odometry), and the world they are computed in. They are a pure
//! function of the scenario without its policy, budget and channel keys, the seed and the CAV
//! ([`LocalKey`]), so the runs of a sweep that share a key share them.
//!
//! ```text
//!  scenario (minus [perception] [channel] [messages] [output] [sweep]) + seed --> LocalKey
//!                                                                                   |
//!  LocalProducts { world, index, sweeps: per CAV, in stamp order; front ends: per (CAV, stamp);
//!                  odometry: one stage per CAV, fed in stamp order;
//!                  place: keyframe BEV images, descriptors, local features per CAV, in order }
//!      ^ shared (Arc) by every run of the key              computed once, on first demand
//! ```
//!
//! Memoized products are byte-identical to fresh ones: sweeps of a CAV are produced in stamp
//! order with that CAV's own LiDAR stream whichever run asks first, and front ends are pure
//! functions of their sweep. With `retain = false` (a single run, `sweep --no-reuse`) nothing is
//! kept: each product is computed when asked and handed over.

mod key;
mod memo;
mod odometry;
mod place;

pub use key::{local_key, local_key_of, LOCAL_KEY_HEX, NON_LOCAL_SECTIONS};
pub use memo::{FrontEndMemo, SweepMemo, SweepProduct, SweepRngs};
#[cfg(test)]
pub(crate) use odometry::test_layout;
pub use odometry::OdometryMemo;
pub use place::{KeyframeData, KeyframeProduct, PlaceMemo, PlaceStages};

use crate::kernel::RngStreams;
use crate::kernel::SimTime;
use crate::scenario::Scenario;
use crate::sensors::drift::nominal_sensor_frame;
use crate::sensors::{BodyKinematics, SensorError, SensorFrame, StaticIndex, VehicleDrift};
use crate::world::{VehicleState, World, WorldError};
use slammot_algos::slam::odometry::LidarLayout;
use std::sync::Arc;

/// The local products of one key, shared by the runs that have it.
pub struct LocalProducts {
    /// The run seed they were computed for.
    pub seed: u64,
    pub world: World,
    pub index: StaticIndex,
    pub sweeps: SweepMemo,
    pub front_ends: Arc<FrontEndMemo>,
    /// Per CAV (CAV order): its road profiles and LiDAR mount error, `None` with drift off.
    pub drift: Vec<Option<VehicleDrift>>,
    /// Every CAV's odometry, when `[slam] odometry` names one.
    pub odometry: Option<Arc<OdometryMemo>>,
    /// Every CAV's place front end at its keyframes (with odometry; computed only when a run
    /// asks, i.e. when its `[cslam]` policy exchanges keyframe data).
    pub place: Option<Arc<PlaceMemo>>,
}

/// Why local products could not be built.
#[derive(Debug, thiserror::Error)]
pub enum LocalError {
    #[error("world: {0}")]
    World(#[from] WorldError),
    #[error("sensors: {0}")]
    Sensors(#[from] SensorError),
}

/// The scenario's LiDAR as an odometry stage may know it.
pub fn lidar_layout(scn: &Scenario) -> Result<LidarLayout, SensorError> {
    let p = &scn.sensors.lidar;
    let columns = crate::sensors::Lidar::new(p.clone())?.pattern().columns();
    Ok(LidarLayout {
        channels: p.channels as usize,
        fov_lower_deg: p.fov_lower_deg,
        fov_upper_deg: p.fov_upper_deg,
        columns,
        range_m: p.range_m,
        mount_height_m: p.mount_height_m,
    })
}

impl LocalProducts {
    /// World, static index and empty memos of `scn` at `seed`; `retain` keeps every product
    /// for the other runs of the key.
    pub fn new(scn: &Scenario, seed: u64, retain: bool) -> Result<Self, LocalError> {
        let world = World::new(scn, seed)?;
        let index = StaticIndex::new(world.static_scene())?;
        let streams = RngStreams::new(seed);
        let sweeps = SweepMemo::new(&streams, &world.cav_ids(), retain);
        let drift = world
            .cav_ids()
            .into_iter()
            .map(|v| {
                // A recorded scene's sweeps carry whatever attitude the recording had.
                if world.recorded_sweeps(v).is_some() {
                    return None;
                }
                let (mut road, mut mount) = (
                    streams.stream(v as u64, "drift.road"),
                    streams.stream(v as u64, "drift.mount"),
                );
                let s = &scn.sensors;
                VehicleDrift::new(
                    &s.drift,
                    &s.lidar,
                    world.route_length_m(v),
                    &mut road,
                    &mut mount,
                )
            })
            .collect();
        let front_ends = Arc::new(FrontEndMemo::new(retain));
        let cavs = world.cav_ids().len();
        let layout = lidar_layout(scn)?;
        let odometry =
            scn.slam.odometry.map(|kind| Arc::new(OdometryMemo::new(kind, cavs, &layout, retain)));
        let place =
            odometry.as_ref().map(|_| Arc::new(PlaceMemo::new(&scn.slam.place, cavs, retain)));
        Ok(Self { seed, world, index, sweeps, front_ends, drift, odometry, place })
    }

    /// The true LiDAR frame of CAV `cav` (CAV order) at `t`: the ground truth of its sensor
    /// pose, body attitude and mount error included (the nominal frame with drift off);
    /// `None` when the CAV is unknown or not in the world at `t`. `mount_height_m` is the
    /// LiDAR's nominal mount height (`sensors.lidar.mount_height_m`).
    pub fn true_sensor_frame(
        &self,
        cav: usize,
        t: SimTime,
        mount_height_m: f64,
    ) -> Option<SensorFrame> {
        let v = *self.world.cav_ids().get(cav)?;
        let s = self.world.state(v, t)?;
        let ground = self.index.ground_z_m();
        Some(match self.drift.get(cav).and_then(Option::as_ref) {
            Some(d) => d.sensor_frame(s.pose, ground, &body_kinematics(&s)),
            None => nominal_sensor_frame(s.pose, ground, mount_height_m),
        })
    }

    /// Drops the products of sweeps that start before `before_ns`.
    pub fn evict_before(&self, before_ns: u64) {
        self.sweeps.evict_before(before_ns);
        self.front_ends.evict_before(before_ns);
        if let Some(o) = &self.odometry {
            o.evict_before(before_ns);
        }
        if let Some(p) = &self.place {
            p.evict_before(before_ns);
        }
    }

    /// Bytes held by the memoized products (clouds and front ends).
    pub fn retained_bytes(&self) -> usize {
        self.sweeps.retained_bytes()
            + self.front_ends.retained_bytes()
            + self.odometry.as_ref().map_or(0, |o| o.retained_bytes())
            + self.place.as_ref().map_or(0, |p| p.retained_bytes())
    }
}

/// What the body attitude reads of a vehicle state.
pub fn body_kinematics(s: &VehicleState) -> BodyKinematics {
    BodyKinematics {
        route_s_m: s.route_s_m,
        speed_mps: s.speed_mps,
        yaw_rate_rps: s.yaw_rate_rps,
        accel_mps2: s.accel_mps2,
    }
}
