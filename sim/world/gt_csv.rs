//! Ground-truth CSV: one row per vehicle present at each requested time, fixed precision.

use super::World;
use crate::kernel::SimTime;
use std::io::Write;

/// Column header of [`write_ground_truth_csv`].
pub const GT_HEADER: &str = "t_s,vehicle,name,class,is_cav,x_m,y_m,yaw_rad,speed_mps,\
yaw_rate_rps,length_m,width_m,height_m";

/// Writes the state of every vehicle present at each of `times` (4 decimals; times 6).
pub fn write_ground_truth_csv(
    world: &World,
    times: &[SimTime],
    mut w: impl Write,
) -> std::io::Result<()> {
    writeln!(w, "{GT_HEADER}")?;
    for &t in times {
        for v in world.vehicles() {
            let Some(s) = world.state(v.id, t) else { continue };
            writeln!(
                w,
                "{:.6},{},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
                t.as_secs_f64(),
                v.id,
                v.name,
                v.class.as_str(),
                u8::from(v.is_cav),
                s.pose.x_m,
                s.pose.y_m,
                s.pose.yaw_rad,
                s.speed_mps,
                s.yaw_rate_rps,
                v.length_m,
                v.width_m,
                v.height_m
            )?;
        }
    }
    Ok(())
}
