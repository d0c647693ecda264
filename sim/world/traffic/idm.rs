//! Intelligent Driver Model acceleration and a stop-safe integration step.

use crate::scenario::IdmParams;

/// IDM acceleration [m/s^2] at speed `v`, desired speed `v0`, with a leader `gap_m` ahead
/// moving at `v_lead` (or none), clamped to `[-max_decel, accel]`.
pub fn idm_accel(p: &IdmParams, v: f64, v0: f64, lead: Option<(f64, f64)>) -> f64 {
    let free = if v0 > 0.01 {
        1.0 - (v / v0).powf(p.exponent)
    } else if v > 0.0 {
        -p.comfort_decel_mps2 / p.accel_mps2
    } else {
        0.0
    };
    let interaction = match lead {
        Some((gap_m, v_lead)) => {
            let dyn_gap = v * p.time_headway_s
                + v * (v - v_lead) / (2.0 * (p.accel_mps2 * p.comfort_decel_mps2).sqrt());
            let s_star = p.min_gap_m + dyn_gap.max(0.0);
            let s = gap_m.max(0.01);
            (s_star / s).powi(2)
        }
        None => 0.0,
    };
    (p.accel_mps2 * (free - interaction)).clamp(-p.max_decel_mps2, p.accel_mps2)
}

/// Advances (position, speed) by `dt` under constant `a`, never reversing: returns (ds, v').
pub fn step(v: f64, a: f64, dt: f64) -> (f64, f64) {
    let v1 = v + a * dt;
    if v1 >= 0.0 {
        (0.5 * (v + v1) * dt, v1)
    } else {
        (if a < 0.0 { v * v / (2.0 * -a) } else { 0.0 }, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> IdmParams {
        IdmParams {
            accel_mps2: 1.5,
            comfort_decel_mps2: 2.0,
            max_decel_mps2: 8.0,
            min_gap_m: 2.0,
            time_headway_s: 1.2,
            exponent: 4.0,
            max_lateral_accel_mps2: 3.0,
        }
    }

    #[test]
    fn free_road_and_equilibrium() {
        assert!((idm_accel(&p(), 0.0, 10.0, None) - 1.5).abs() < 1e-12);
        assert!(idm_accel(&p(), 10.0, 10.0, None).abs() < 1e-12);
        // Equilibrium gap at 10 m/s behind a leader at 10 m/s is s* / sqrt(1 - (v/v0)^4).
        let v0 = 15.0;
        let s_star = 2.0 + 10.0 * 1.2;
        let s_eq = s_star / (1.0 - (10.0f64 / v0).powi(4)).sqrt();
        assert!(idm_accel(&p(), 10.0, v0, Some((s_eq, 10.0))).abs() < 1e-9);
        assert_eq!(idm_accel(&p(), 10.0, 10.0, Some((0.1, 0.0))), -8.0);
    }

    #[test]
    fn step_never_reverses() {
        let (ds, v) = step(1.0, -8.0, 0.5);
        assert_eq!(v, 0.0);
        assert!((ds - 1.0 / 16.0).abs() < 1e-12);
    }
}
