//! Answers the channel's geometry questions from the world: where each CAV's antenna is, and
//! what lies on the line between two antennas (a building: NLOS; a vehicle: NLOSv).

use crate::kernel::SimTime;
use crate::sensors::{vehicles_on_segment, StaticIndex};
use crate::world::scene::DynamicBox;
use crate::world::World;
use slammot_channel::{Geometry, NodeId, Obstruction};
use std::cell::RefCell;

/// Height of the V2X antenna above the ground [m] (TR 37.885 uses 1.6 m for cars).
pub const ANTENNA_HEIGHT_M: f64 = 1.6;

pub struct RadioGeometry<'a> {
    pub world: &'a World,
    pub index: &'a StaticIndex,
    /// World vehicle id of each radio node.
    pub vehicle_of_node: &'a [usize],
    /// Vehicle boxes of the last instant asked for, reused while the time is the same.
    boxes: RefCell<(u64, Vec<DynamicBox>)>,
}

impl<'a> RadioGeometry<'a> {
    pub fn new(world: &'a World, index: &'a StaticIndex, vehicle_of_node: &'a [usize]) -> Self {
        Self { world, index, vehicle_of_node, boxes: RefCell::new((u64::MAX, Vec::new())) }
    }
}

impl Geometry for RadioGeometry<'_> {
    fn antenna_position(&self, node: NodeId, t_ns: u64) -> Option<[f64; 3]> {
        let v = *self.vehicle_of_node.get(node as usize)?;
        let s = self.world.state(v, SimTime(t_ns))?;
        Some([s.pose.x_m, s.pose.y_m, self.index.ground_z_m() + ANTENNA_HEIGHT_M])
    }

    fn obstruction(&self, a: NodeId, b: NodeId, t_ns: u64) -> Obstruction {
        let (Some(pa), Some(pb)) = (self.antenna_position(a, t_ns), self.antenna_position(b, t_ns))
        else {
            return Obstruction::Los;
        };
        if self.index.building_blocks(pa, pb) {
            return Obstruction::NlosBuilding;
        }
        let mut cache = self.boxes.borrow_mut();
        if cache.0 != t_ns {
            *cache = (t_ns, self.world.boxes_at(SimTime(t_ns)));
        }
        let exclude =
            [self.vehicle_of_node[a as usize] as u32, self.vehicle_of_node[b as usize] as u32];
        match vehicles_on_segment(pa, pb, &cache.1, &exclude) {
            Some(h) => Obstruction::NlosVehicle { blocker_height_m: h },
            None => Obstruction::Los,
        }
    }
}
