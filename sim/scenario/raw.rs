//! Raw scenario structs: exactly the shape of the TOML file, every key optional with its
//! default, unknown keys rejected (`deny_unknown_fields`). Validation turns these into the typed
//! structs of [`super::types`].

use super::types::VehicleClass;
use serde::Deserialize;

/// The whole file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawScenario {
    pub scenario: RawMeta,
    pub world: RawWorld,
    pub traffic: RawTraffic,
    pub source: RawSource,
    pub sensors: super::raw_sensors::RawSensors,
    pub channel: toml::Table,
    pub messages: toml::Table,
    pub detector: toml::Table,
    pub perception: toml::Table,
    pub slam: toml::Table,
    pub cslam: toml::Table,
    pub tracking: toml::Table,
    pub attacks: toml::Table,
    pub defences: toml::Table,
    pub sweep: toml::Table,
    pub output: toml::Table,
    /// Written by runs next to their resolved configuration; ignored when read back.
    pub provenance: toml::Table,
    /// `preset = "..."`: one of the paper's systems (`crate::config::preset`).
    pub preset: Option<String>,
}

/// `[source]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawSource {
    /// A recorded OPV2V-format scene folder, relative to the scenario file.
    pub opv2v: Option<String>,
}

/// `[scenario]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawMeta {
    pub name: Option<String>,
    pub description: String,
    pub duration_s: f64,
    pub seed: u64,
}

impl Default for RawMeta {
    fn default() -> Self {
        Self { name: None, description: String::new(), duration_s: 20.0, seed: 1 }
    }
}

/// `[world]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawWorld {
    pub ground_z_m: f64,
    pub ground_reflectivity: f64,
    pub lanes: Vec<RawLane>,
    pub buildings: Vec<RawBuilding>,
    pub trees: Vec<RawTree>,
    pub poles: Vec<RawPole>,
    pub parked_cars: Vec<RawParkedCar>,
}

impl Default for RawWorld {
    fn default() -> Self {
        Self {
            ground_z_m: 0.0,
            ground_reflectivity: 0.15,
            lanes: Vec::new(),
            buildings: Vec::new(),
            trees: Vec::new(),
            poles: Vec::new(),
            parked_cars: Vec::new(),
        }
    }
}

/// `[[world.lanes]]`: a centre line from `start` with `heading_deg`, then segments.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawLane {
    pub id: Option<String>,
    pub start: Vec<f64>,
    pub heading_deg: f64,
    pub priority: i32,
    pub segments: Vec<RawSegment>,
}

impl Default for RawLane {
    fn default() -> Self {
        Self {
            id: None,
            start: vec![0.0, 0.0],
            heading_deg: 0.0,
            priority: 0,
            segments: Vec::new(),
        }
    }
}

/// One segment: either `{ straight_m }` or `{ arc_radius_m, arc_angle_deg }`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawSegment {
    pub straight_m: Option<f64>,
    pub arc_radius_m: Option<f64>,
    pub arc_angle_deg: Option<f64>,
}

/// `[[world.buildings]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawBuilding {
    pub footprint: Vec<Vec<f64>>,
    pub height_m: f64,
    pub reflectivity: f64,
}

impl Default for RawBuilding {
    fn default() -> Self {
        Self { footprint: Vec::new(), height_m: 10.0, reflectivity: 0.5 }
    }
}

/// `[[world.trees]]`: a cylinder trunk and a sphere crown.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawTree {
    pub position: Option<Vec<f64>>,
    pub trunk_radius_m: f64,
    pub trunk_height_m: f64,
    pub crown_radius_m: f64,
    pub crown_center_height_m: f64,
    pub reflectivity: f64,
}

impl Default for RawTree {
    fn default() -> Self {
        Self {
            position: None,
            trunk_radius_m: 0.25,
            trunk_height_m: 2.5,
            crown_radius_m: 2.0,
            crown_center_height_m: 4.0,
            reflectivity: 0.3,
        }
    }
}

/// `[[world.poles]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawPole {
    pub position: Option<Vec<f64>>,
    pub radius_m: f64,
    pub height_m: f64,
    pub reflectivity: f64,
}

impl Default for RawPole {
    fn default() -> Self {
        Self { position: None, radius_m: 0.15, height_m: 6.0, reflectivity: 0.6 }
    }
}

/// `[[world.parked_cars]]`: a box standing still.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawParkedCar {
    pub position: Option<Vec<f64>>,
    pub heading_deg: f64,
    pub length_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    pub reflectivity: f64,
}

impl Default for RawParkedCar {
    fn default() -> Self {
        Self {
            position: None,
            heading_deg: 0.0,
            length_m: 4.5,
            width_m: 1.9,
            height_m: 1.5,
            reflectivity: 0.7,
        }
    }
}

/// `[traffic]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawTraffic {
    pub step_ms: u64,
    pub desired_speed_jitter_frac: f64,
    pub start_time_jitter_s: f64,
    pub idm: RawIdm,
    pub junction: RawJunction,
    pub vehicles: Vec<RawVehicle>,
}

impl Default for RawTraffic {
    fn default() -> Self {
        Self {
            step_ms: 10,
            desired_speed_jitter_frac: 0.05,
            start_time_jitter_s: 0.5,
            idm: RawIdm::default(),
            junction: RawJunction::default(),
            vehicles: Vec::new(),
        }
    }
}

/// `[traffic.idm]`: Intelligent Driver Model parameters shared by all vehicles.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawIdm {
    pub accel_mps2: f64,
    pub comfort_decel_mps2: f64,
    pub max_decel_mps2: f64,
    pub min_gap_m: f64,
    pub time_headway_s: f64,
    pub exponent: f64,
    pub max_lateral_accel_mps2: f64,
}

impl Default for RawIdm {
    fn default() -> Self {
        Self {
            accel_mps2: 1.5,
            comfort_decel_mps2: 2.0,
            max_decel_mps2: 8.0,
            min_gap_m: 2.0,
            time_headway_s: 1.2,
            exponent: 4.0,
            max_lateral_accel_mps2: 3.0,
        }
    }
}

/// `[traffic.junction]`: right-of-way rule at conflict zones.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawJunction {
    pub lateral_clearance_m: f64,
    pub longitudinal_margin_m: f64,
    pub request_horizon_s: f64,
    pub yield_gap_s: f64,
}

impl Default for RawJunction {
    fn default() -> Self {
        Self {
            lateral_clearance_m: 0.8,
            longitudinal_margin_m: 1.0,
            request_horizon_s: 4.0,
            yield_gap_s: 5.0,
        }
    }
}

/// `[[traffic.vehicles]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawVehicle {
    pub name: Option<String>,
    pub class: VehicleClass,
    pub route: Vec<String>,
    pub offset_m: f64,
    pub desired_speed_mps: f64,
    pub initial_speed_mps: Option<f64>,
    pub is_cav: bool,
    pub start_time_s: f64,
    pub length_m: Option<f64>,
    pub width_m: Option<f64>,
    pub height_m: Option<f64>,
    pub reflectivity: f64,
}

impl Default for RawVehicle {
    fn default() -> Self {
        Self {
            name: None,
            class: VehicleClass::Car,
            route: Vec::new(),
            offset_m: 0.0,
            desired_speed_mps: 10.0,
            initial_speed_mps: None,
            is_cav: false,
            start_time_s: 0.0,
            length_m: None,
            width_m: None,
            height_m: None,
            reflectivity: 0.6,
        }
    }
}
