//! Validated, fully resolved scenario: every default filled in, every reference resolved.
//! Serialising a [`Scenario`] gives the resolved configuration in the file's own schema.

use crate::sensors::SensorParams;
use serde::{Deserialize, Serialize};

/// A validated scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scenario {
    /// File the scenario came from (not part of the resolved configuration).
    #[serde(skip)]
    pub file_name: String,
    /// `preset`: the paper's system whose keys were written into the sections (they show in
    /// the sections themselves; the name is kept for the outputs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<crate::config::Preset>,
    pub scenario: ScenarioMeta,
    /// `[source]`: a recorded scene in place of the simulated world and traffic.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<SourceSpec>,
    pub world: WorldSpec,
    pub traffic: TrafficSpec,
    pub sensors: SensorParams,
    /// `[channel]`: the radio (validated by `slammot_channel`).
    pub channel: slammot_channel::ChannelConfig,
    /// `[messages]`: beacons and raw sharing.
    pub messages: crate::config::MessagesConfig,
    /// `[detector]`: how the single-vehicle detector scores its clusters.
    pub detector: crate::config::DetectorConfig,
    /// `[perception]`: the cooperative-perception policy.
    pub perception: crate::config::PerceptionConfig,
    /// `[output]`: plots of sweeps.
    pub output: crate::config::OutputConfig,
    /// `[slam]`: the local SLAM stages (odometry, place recognition front end).
    pub slam: crate::config::SlamConfig,
    /// `[cslam]`: cooperative SLAM on the ego side (policy, exchange, back end noise).
    pub cslam: crate::config::CslamConfig,
    /// `[tracking]`: the tracker (no keys yet).
    pub tracking: crate::config::TrackingConfig,
    /// `[attacks]`: collaborators that lie (none by default).
    #[serde(skip_serializing_if = "crate::config::AttacksConfig::is_empty")]
    pub attacks: crate::config::AttacksConfig,
    /// `[defences]`: the egos' consistency checks and trust scores (none by default).
    #[serde(skip_serializing_if = "crate::config::DefencesConfig::is_default")]
    pub defences: crate::config::DefencesConfig,
    /// `[sweep]`: passed through, validated by the sweep engine.
    pub sweep: toml::Table,
}

/// `[scenario]`.
/// `[source]`: where the vehicles, their poses and the LiDAR sweeps come from when they are not
/// simulated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SourceSpec {
    /// A recorded OPV2V-format scene folder (`crate::opv2v`), absolute once resolved.
    pub opv2v: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioMeta {
    pub name: String,
    pub description: String,
    /// Simulated duration [s], > 0.
    pub duration_s: f64,
    /// Master seed of all random streams.
    pub seed: u64,
}

/// `[world]`: road centre lines and static obstacles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorldSpec {
    pub ground_z_m: f64,
    pub ground_reflectivity: f64,
    pub lanes: Vec<LaneSpec>,
    pub buildings: Vec<BuildingSpec>,
    pub trees: Vec<TreeSpec>,
    pub poles: Vec<PoleSpec>,
    pub parked_cars: Vec<ParkedCarSpec>,
}

/// A lane centre line: a start pose, then straight and arc segments.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LaneSpec {
    pub id: String,
    /// Start point [m].
    pub start: [f64; 2],
    /// Heading at the start [deg], counter-clockwise from +x.
    pub heading_deg: f64,
    /// Right of way at conflict zones: higher goes first; equal is first come, first served.
    pub priority: i32,
    pub segments: Vec<Segment>,
}

/// One segment of a lane centre line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Segment {
    /// Straight piece of `straight_m` [m].
    Straight { straight_m: f64 },
    /// Circular arc of radius `arc_radius_m` [m] turning `arc_angle_deg` (positive = left).
    Arc { arc_radius_m: f64, arc_angle_deg: f64 },
}

/// A building: a vertical prism over a simple counter-clockwise footprint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BuildingSpec {
    pub footprint: Vec<[f64; 2]>,
    pub height_m: f64,
    pub reflectivity: f64,
}

/// A tree: cylinder trunk and spherical crown.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TreeSpec {
    pub position: [f64; 2],
    pub trunk_radius_m: f64,
    pub trunk_height_m: f64,
    pub crown_radius_m: f64,
    pub crown_center_height_m: f64,
    pub reflectivity: f64,
}

/// A pole (street light, sign): a cylinder.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleSpec {
    pub position: [f64; 2],
    pub radius_m: f64,
    pub height_m: f64,
    pub reflectivity: f64,
}

/// A parked car: a box that never moves.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParkedCarSpec {
    pub position: [f64; 2],
    pub heading_deg: f64,
    pub length_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    pub reflectivity: f64,
}

/// `[traffic]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrafficSpec {
    /// Fixed integration step of the traffic model [ms].
    pub step_ms: u64,
    /// Each vehicle's desired speed is scaled by `1 + u`, `u` uniform in [-frac, frac], drawn
    /// from the seeded stream `(vehicle id, "traffic.desired_speed")`.
    pub desired_speed_jitter_frac: f64,
    /// Vehicles with `start_time_s > 0` appear up to this much later, uniform, drawn from the
    /// stream `(vehicle id, "traffic.start_time")` [s].
    pub start_time_jitter_s: f64,
    pub idm: IdmParams,
    pub junction: JunctionParams,
    pub vehicles: Vec<VehicleSpec>,
}

/// Intelligent Driver Model parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IdmParams {
    /// Maximum acceleration a [m/s^2].
    pub accel_mps2: f64,
    /// Comfortable deceleration b [m/s^2].
    pub comfort_decel_mps2: f64,
    /// Physical braking limit; the IDM output is clamped to it [m/s^2].
    pub max_decel_mps2: f64,
    /// Jam distance s0 [m].
    pub min_gap_m: f64,
    /// Safe time headway T [s].
    pub time_headway_s: f64,
    /// Acceleration exponent delta.
    pub exponent: f64,
    /// Curves are taken no faster than sqrt(max_lateral_accel / curvature) [m/s^2].
    pub max_lateral_accel_mps2: f64,
}

/// Right-of-way rule at conflict zones (see `crate::world`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JunctionParams {
    /// Lanes conflict where their centre lines come closer than the widest vehicle plus this [m].
    pub lateral_clearance_m: f64,
    /// Extra length kept clear before and after a conflict zone [m].
    pub longitudinal_margin_m: f64,
    /// A vehicle asks for a zone this long before reaching it at its current speed [s].
    pub request_horizon_s: f64,
    /// Lower-priority vehicles yield to a higher-priority one arriving within this time [s].
    pub yield_gap_s: f64,
}

/// Vehicle class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleClass {
    Car,
    Truck,
}

impl VehicleClass {
    /// Default (length, width, height) [m].
    pub fn default_size_m(self) -> [f64; 3] {
        match self {
            VehicleClass::Car => [4.5, 1.9, 1.6],
            VehicleClass::Truck => [8.0, 2.5, 3.2],
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            VehicleClass::Car => "car",
            VehicleClass::Truck => "truck",
        }
    }
}

/// A vehicle driving a route of connected lanes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleSpec {
    pub name: String,
    pub class: VehicleClass,
    /// Lane ids, in driving order.
    pub route: Vec<String>,
    /// Indices into `world.lanes` of `route` (resolved).
    #[serde(skip)]
    pub route_lanes: Vec<usize>,
    /// Initial position of the vehicle centre along the route [m].
    pub offset_m: f64,
    pub desired_speed_mps: f64,
    pub initial_speed_mps: f64,
    pub is_cav: bool,
    /// Time the vehicle appears [s] (later if its spawn place is occupied).
    pub start_time_s: f64,
    pub length_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    pub reflectivity: f64,
}
