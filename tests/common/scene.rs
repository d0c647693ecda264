//! Fixtures of the LiDAR tests: a static scene around the sensor and a parked car box.

use slammot::sensors::StaticIndex;
use slammot::world::scene::{DynamicBox, StaticObject, StaticScene};
use slammot_algos::{Box3, OrientedBox};

/// A 3.9 m x 1.6 m x 1.56 m car of vehicle `id` at `(x, y)`, heading 0.3 rad.
pub fn car(id: u32, x: f64, y: f64) -> DynamicBox {
    DynamicBox {
        vehicle_id: id,
        box3: Box3 { bev: OrientedBox::new(x, y, 0.3, 3.9, 1.6), z_min_m: 0.0, height_m: 1.56 },
        reflectivity: 0.6,
    }
}

/// The static index of `objects` on a flat ground at z = 0 of reflectivity 0.2.
pub fn scene(objects: Vec<StaticObject>) -> StaticIndex {
    let s = StaticScene { ground_z_m: 0.0, ground_reflectivity: 0.2, objects };
    StaticIndex::new(&s).unwrap_or_else(|e| panic!("scene: {e}"))
}
