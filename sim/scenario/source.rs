//! `[source]`: a recorded OPV2V-format scene in place of the simulated world and traffic
//! (`crate::opv2v::import`). The folder is resolved relative to the scenario file and read
//! whole (layout and annotations) at validation, so that a bad folder fails there, naming the
//! file inside it that is wrong.

use super::problems::Checks;
use super::raw::{RawScenario, RawWorld};
use super::types::{SourceSpec, VehicleSpec, WorldSpec};
use crate::opv2v::import;
use std::path::Path;

/// A validated `[source]`: the resolved folder, the vehicles it holds and its ground height.
pub(super) struct Recorded {
    pub spec: SourceSpec,
    pub vehicles: Vec<VehicleSpec>,
    pub ground_z_m: f64,
}

/// `None` without `[source] opv2v`; `Some(None)` when it is given but unreadable (the
/// problem is in `c`).
pub(super) fn recorded(
    c: &mut Checks,
    r: &RawScenario,
    file_name: &str,
) -> Option<Option<Recorded>> {
    let dir = r.source.opv2v.as_ref()?;
    forbid_simulated_world(c, &r.world);
    if !r.traffic.vehicles.is_empty() {
        c.fail(
            "traffic.vehicles",
            "[source] opv2v brings the vehicles: leave [[traffic.vehicles]] out",
        );
    }
    let base = Path::new(file_name).parent().unwrap_or(Path::new(""));
    let path = base.join(dir);
    let path = match std::fs::canonicalize(&path) {
        Ok(p) => p,
        Err(e) => {
            c.fail("source.opv2v", format!("{}: not a readable folder ({e})", path.display()));
            return Some(None);
        }
    };
    let spec = SourceSpec { opv2v: path.display().to_string() };
    match import::load(&spec) {
        Ok(scene) => {
            let vehicles = import::vehicle_specs(&import::recorded_vehicles(&scene));
            Some(Some(Recorded { spec, vehicles, ground_z_m: import::ground_z_m(&scene) }))
        }
        Err(e) => {
            c.fail("source.opv2v", format!("not a readable OPV2V scene: {e}"));
            Some(None)
        }
    }
}

fn forbid_simulated_world(c: &mut Checks, w: &RawWorld) {
    let given = [
        ("world.lanes", w.lanes.is_empty()),
        ("world.buildings", w.buildings.is_empty()),
        ("world.trees", w.trees.is_empty()),
        ("world.poles", w.poles.is_empty()),
        ("world.parked_cars", w.parked_cars.is_empty()),
    ];
    for (key, empty) in given {
        if !empty {
            c.fail(key, "[source] opv2v replaces the simulated world: leave it out");
        }
    }
}

/// The `[world]` of an imported scene: its ground height, the scenario's ground reflectivity,
/// no lanes or objects.
pub(super) fn world_spec(c: &mut Checks, w: &RawWorld, ground_z_m: f64) -> WorldSpec {
    c.unit("world.ground_reflectivity", w.ground_reflectivity);
    WorldSpec {
        ground_z_m,
        ground_reflectivity: w.ground_reflectivity,
        lanes: Vec::new(),
        buildings: Vec::new(),
        trees: Vec::new(),
        poles: Vec::new(),
        parked_cars: Vec::new(),
    }
}
