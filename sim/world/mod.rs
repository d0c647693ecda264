//! The simulated world: lane geometry, the static scene and precomputed traffic, queried by
//! time with interpolation.
//!
//! ```text
//!  Scenario --> lanes (arc-length centre lines) --> routes --> conflict zones (geometry)
//!      |                                                  \          |
//!      +--> StaticScene (buildings, trees, poles,          traffic: IDM + right of way,
//!      |     parked cars)                                  fixed step, all steps up front
//!      v                                                            |
//!  World::state(vehicle, t) / boxes_at(t)  <-- linear interpolation between steps
//! ```
//!
//! The traffic is a pure, deterministic function of the scenario: same scenario, same states,
//! bit for bit. A vehicle's reference point is the centre of its box on its lane centre line;
//! it appears at `start_time_s` (later if its place is taken) and leaves when its centre
//! reaches the end of its route.

mod conflict;
mod error;
mod gt_csv;
pub use crate::scenario::lane;
pub mod recorded;
pub mod route;
pub mod scene;
mod statics;
mod traffic;

pub use conflict::ZoneSide;
pub use error::WorldError;
pub use gt_csv::write_ground_truth_csv;
pub use recorded::{RecordedSweep, RecordedTrack, Sample};

use crate::kernel::{SimDuration, SimTime};
use crate::scenario::{Scenario, VehicleClass};
use crate::world::scene::{DynamicBox, StaticScene};
use lane::LaneGeom;
use route::Route;
use slammot_algos::{Box3, OrientedBox, Pose2};
use traffic::Track;

/// Fixed description of one vehicle; `id` is its index in [`World::vehicles`].
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleInfo {
    pub id: usize,
    pub name: String,
    pub class: VehicleClass,
    pub is_cav: bool,
    pub length_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    pub reflectivity: f64,
}

/// Ground-truth kinematic state of a vehicle at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// Centre of the box and heading.
    pub pose: Pose2,
    pub speed_mps: f64,
    pub yaw_rate_rps: f64,
    pub accel_mps2: f64,
    /// Route coordinate of the reference point [m] (distance driven along the route).
    pub route_s_m: f64,
}

/// The world of one scenario.
#[derive(Debug, Clone)]
pub struct World {
    lanes: Vec<LaneGeom>,
    routes: Vec<Route>,
    zones: Vec<ZoneSide>,
    vehicles: Vec<VehicleInfo>,
    tracks: Vec<Track>,
    static_scene: StaticScene,
    step_ns: u64,
    duration: SimDuration,
    ground_z_m: f64,
    /// Per vehicle: its recorded states, for a world of a recorded scene (then `tracks` and
    /// `routes` are empty); empty for a simulated world.
    recorded: Vec<RecordedTrack>,
    /// Per vehicle: its recorded LiDAR sweeps (empty for vehicles without).
    recorded_sweeps: Vec<Vec<RecordedSweep>>,
}

/// Step of [`World::step`] for a recorded world (no traffic integration) [ns].
const RECORDED_STEP_NS: u64 = 10_000_000;

impl World {
    /// Builds lanes, static scene and the whole traffic of a validated scenario; the traffic's
    /// random variation derives from the run's master `seed` (not from `scenario.seed`, which is
    /// only the default seed of a run).
    pub fn new(sc: &Scenario, seed: u64) -> Result<World, WorldError> {
        if let Some(source) = &sc.source {
            return crate::opv2v::import::world(sc, source);
        }
        let step_ns = sc.traffic.step_ms.saturating_mul(1_000_000);
        let duration = SimDuration::from_secs_f64(sc.scenario.duration_s);
        if step_ns == 0 || duration == SimDuration::ZERO {
            return Err(WorldError::BadTiming(format!(
                "step_ms = {}, duration_s = {}",
                sc.traffic.step_ms, sc.scenario.duration_s
            )));
        }
        let lanes: Vec<LaneGeom> = sc.world.lanes.iter().map(LaneGeom::new).collect();
        let mut routes = Vec::with_capacity(sc.traffic.vehicles.len());
        for v in &sc.traffic.vehicles {
            if let Some(&lane) = v.route_lanes.iter().find(|&&l| l >= lanes.len()) {
                return Err(WorldError::BadRoute { vehicle: v.name.clone(), lane });
            }
            if v.route_lanes.is_empty() {
                return Err(WorldError::EmptyRoute { vehicle: v.name.clone() });
            }
            routes.push(Route::new(&v.route_lanes, &lanes));
        }
        let w_max = sc.traffic.vehicles.iter().map(|v| v.width_m).fold(0.0, f64::max);
        let zones =
            conflict::conflict_zones(&lanes, w_max + sc.traffic.junction.lateral_clearance_m);
        let n_steps = (duration.as_nanos() / step_ns) as usize + 1;
        let dt_s = step_ns as f64 * 1e-9;
        let sc = &jittered(sc, seed);
        let tracks = traffic::simulate(sc, &lanes, &routes, &zones, n_steps, dt_s);
        let vehicles = sc
            .traffic
            .vehicles
            .iter()
            .enumerate()
            .map(|(id, v)| VehicleInfo {
                id,
                name: v.name.clone(),
                class: v.class,
                is_cav: v.is_cav,
                length_m: v.length_m,
                width_m: v.width_m,
                height_m: v.height_m,
                reflectivity: v.reflectivity,
            })
            .collect();
        Ok(World {
            lanes,
            routes,
            zones,
            vehicles,
            tracks,
            static_scene: statics::build_static_scene(&sc.world),
            step_ns,
            duration,
            ground_z_m: sc.world.ground_z_m,
            recorded: Vec::new(),
            recorded_sweeps: Vec::new(),
        })
    }

    /// A world of recorded vehicles (an imported scene): no lanes, an empty static scene (the
    /// flat ground), every vehicle moved by its track, CAVs with their recorded sweeps.
    pub fn from_recorded(
        vehicles: Vec<VehicleInfo>,
        tracks: Vec<RecordedTrack>,
        sweeps: Vec<Vec<RecordedSweep>>,
        duration: SimDuration,
        world: &crate::scenario::WorldSpec,
    ) -> World {
        World {
            lanes: Vec::new(),
            routes: Vec::new(),
            zones: Vec::new(),
            vehicles,
            tracks: Vec::new(),
            static_scene: statics::build_static_scene(world),
            step_ns: RECORDED_STEP_NS,
            duration,
            ground_z_m: world.ground_z_m,
            recorded: tracks,
            recorded_sweeps: sweeps,
        }
    }

    /// The recorded sweeps of `vehicle`; `None` in a simulated world.
    pub fn recorded_sweeps(&self, vehicle: usize) -> Option<&[RecordedSweep]> {
        if self.recorded.is_empty() {
            return None;
        }
        Some(self.recorded_sweeps.get(vehicle).map_or(&[], Vec::as_slice))
    }

    pub fn vehicles(&self) -> &[VehicleInfo] {
        &self.vehicles
    }

    pub fn cav_ids(&self) -> Vec<usize> {
        self.vehicles.iter().filter(|v| v.is_cav).map(|v| v.id).collect()
    }

    pub fn duration(&self) -> SimDuration {
        self.duration
    }

    /// The traffic integration step.
    pub fn step(&self) -> SimDuration {
        SimDuration(self.step_ns)
    }

    pub fn static_scene(&self) -> &StaticScene {
        &self.static_scene
    }

    pub fn lanes(&self) -> &[LaneGeom] {
        &self.lanes
    }

    /// Conflict zone sides between lanes (sides `2n` and `2n + 1` are partners).
    pub fn conflict_zones(&self) -> &[ZoneSide] {
        &self.zones
    }

    /// Lane centre lines as polylines with points every `step_m` [m].
    pub fn lane_polylines(&self, step_m: f64) -> Vec<Vec<[f64; 2]>> {
        self.lanes.iter().map(|l| l.polyline(step_m)).collect()
    }

    /// Length of `vehicle`'s route [m] (0 for an unknown id).
    pub fn route_length_m(&self, vehicle: usize) -> f64 {
        if let Some(r) = self.recorded.get(vehicle) {
            return r.length_m();
        }
        self.routes.get(vehicle).map_or(0.0, |r| r.length_m)
    }

    /// Whether `vehicle` reached the end of its route (and left) within the duration.
    pub fn route_completed(&self, vehicle: usize) -> bool {
        if let Some(r) = self.recorded.get(vehicle) {
            return r.end_ns().is_some_and(|end| end < self.duration.as_nanos());
        }
        self.tracks.get(vehicle).is_some_and(|t| t.completed)
    }

    /// Ground-truth state at `t`, linearly interpolated between traffic steps; None before the
    /// vehicle appears, after it left, after the duration, or for an unknown id.
    pub fn state(&self, vehicle: usize, t: SimTime) -> Option<VehicleState> {
        if t.as_nanos() > self.duration.as_nanos() {
            return None;
        }
        if !self.recorded.is_empty() {
            return self.recorded.get(vehicle)?.state(t.as_nanos());
        }
        let tr = self.tracks.get(vehicle)?;
        let spawn = tr.spawn_step?;
        let k = (t.as_nanos() / self.step_ns) as usize;
        let frac = (t.as_nanos() % self.step_ns) as f64 / self.step_ns as f64;
        let i = k.checked_sub(spawn)?;
        let (s0, v0) = (*tr.route_s_m.get(i)?, tr.speed_mps[i]);
        let (s, v) = match (tr.route_s_m.get(i + 1), tr.speed_mps.get(i + 1)) {
            (Some(s1), Some(v1)) => (s0 + frac * (s1 - s0), v0 + frac * (v1 - v0)),
            _ => (s0, v0),
        };
        let route = &self.routes[vehicle];
        Some(VehicleState {
            pose: route.pose_at(s, &self.lanes),
            speed_mps: v,
            yaw_rate_rps: v * route.curvature_at(s, &self.lanes),
            accel_mps2: tr.accel_mps2[i],
            route_s_m: s,
        })
    }

    /// The bird's-eye box of `vehicle` at `t`.
    pub fn box_at(&self, vehicle: usize, t: SimTime) -> Option<OrientedBox> {
        let st = self.state(vehicle, t)?;
        let v = &self.vehicles[vehicle];
        Some(OrientedBox::new(st.pose.x_m, st.pose.y_m, st.pose.yaw_rad, v.length_m, v.width_m))
    }

    /// Boxes of all vehicles present at `t`, in id order.
    pub fn boxes_at(&self, t: SimTime) -> Vec<DynamicBox> {
        (0..self.vehicles.len())
            .filter_map(|i| {
                let bev = self.box_at(i, t)?;
                let v = &self.vehicles[i];
                Some(DynamicBox {
                    vehicle_id: i as u32,
                    box3: Box3 { bev, z_min_m: self.ground_z_m, height_m: v.height_m },
                    reflectivity: v.reflectivity,
                })
            })
            .collect()
    }
}

/// The scenario with each vehicle's seeded desired-speed and start-time variation applied
/// (the only randomness of the traffic).
fn jittered(sc: &Scenario, seed: u64) -> Scenario {
    use rand::Rng;
    let streams = crate::kernel::RngStreams::new(seed);
    let mut out = sc.clone();
    let t = &sc.traffic;
    let duration_s = sc.scenario.duration_s;
    for (id, v) in out.traffic.vehicles.iter_mut().enumerate() {
        if t.desired_speed_jitter_frac > 0.0 {
            let f = t.desired_speed_jitter_frac;
            let u: f64 = streams.stream(id as u64, "traffic.desired_speed").gen_range(-f..=f);
            v.desired_speed_mps *= 1.0 + u;
            v.initial_speed_mps = v.initial_speed_mps.min(v.desired_speed_mps);
        }
        if v.start_time_s > 0.0 && t.start_time_jitter_s > 0.0 {
            let d: f64 = streams
                .stream(id as u64, "traffic.start_time")
                .gen_range(0.0..=t.start_time_jitter_s);
            v.start_time_s = (v.start_time_s + d).min(duration_s);
        }
    }
    out
}
