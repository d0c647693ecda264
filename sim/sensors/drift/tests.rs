use super::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn drift(p: &DriftParams, route_m: f64, seed: u64) -> VehicleDrift {
    let (mut a, mut b) = (ChaCha8Rng::seed_from_u64(seed), ChaCha8Rng::seed_from_u64(seed + 99));
    VehicleDrift::new(p, &LidarParams::default(), route_m, &mut a, &mut b)
        .unwrap_or_else(|| panic!("drift enabled"))
}

fn only_gradients() -> DriftParams {
    DriftParams {
        road_class: RoadClass::Off,
        mount_translation_sigma_m: 0.0,
        mount_rotation_sigma_deg: 0.0,
        ..DriftParams::default()
    }
}

#[test]
fn constant_acceleration_gives_the_gradients_pitch_and_roll() {
    let p = only_gradients();
    let d = drift(&p, 100.0, 1);
    // Braking at 0.3 g: the nose dives by 0.3 * gradient.
    let k = BodyKinematics { accel_mps2: -0.3 * G_MPS2, ..Default::default() };
    let a = d.attitude(&k);
    assert!((a.pitch_rad.to_degrees() - 0.3 * p.pitch_gradient_deg_per_g).abs() < 1e-12);
    assert_eq!((a.roll_rad, a.heave_m), (0.0, 0.0));
    // Accelerating: squat (nose up).
    let k = BodyKinematics { accel_mps2: 0.2 * G_MPS2, ..Default::default() };
    assert!(
        (d.attitude(&k).pitch_rad.to_degrees() + 0.2 * p.pitch_gradient_deg_per_g).abs() < 1e-12
    );
    // A left turn at 10 m/s and 0.294 rad/s (0.3 g): the body rolls to the right (left up).
    let k =
        BodyKinematics { speed_mps: 10.0, yaw_rate_rps: 0.3 * G_MPS2 / 10.0, ..Default::default() };
    assert!((d.attitude(&k).roll_rad.to_degrees() - 0.3 * p.roll_gradient_deg_per_g).abs() < 1e-12);
}

/// RMS of the road pitch sampled every 0.05 m over `len_m`.
fn pitch_rms(d: &VehicleDrift, len_m: f64) -> f64 {
    let n = (len_m / 0.05) as usize;
    let ms = (0..n).map(|i| d.road_attitude(i as f64 * 0.05).pitch_rad.powi(2)).sum::<f64>();
    (ms / n as f64).sqrt()
}

#[test]
fn road_class_b_pitches_more_than_a_both_near_the_iso_prediction() {
    let len_m = 2000.0;
    for seed in 1..4 {
        let mut rms = [0.0; 2];
        for (i, class) in [RoadClass::A, RoadClass::B].into_iter().enumerate() {
            let p = DriftParams { road_class: class, ..only_gradients() };
            rms[i] = pitch_rms(&drift(&p, len_m, seed), len_m);
            let want = road::predicted_pitch_rms_rad(class.gd_n0_m3(), p.wheelbase_m);
            // Band: +-20 % for the finite sum of sinusoids over a finite distance.
            assert!(
                (rms[i] / want - 1.0).abs() < 0.2,
                "seed {seed}, class {class:?}: pitch RMS {:.4} mrad, ISO 8608 predicts {:.4}",
                rms[i] * 1e3,
                want * 1e3
            );
        }
        assert!(rms[1] > 1.5 * rms[0], "seed {seed}: B {} vs A {}", rms[1], rms[0]);
    }
}

#[test]
fn drift_off_is_none_and_each_source_draws_only_its_own_stream() {
    let off = DriftParams::off();
    let (mut a, mut b) = (ChaCha8Rng::seed_from_u64(1), ChaCha8Rng::seed_from_u64(2));
    assert!(VehicleDrift::new(&off, &LidarParams::default(), 50.0, &mut a, &mut b).is_none());
    // The mount error does not depend on whether the road is on.
    let with_road = drift(&DriftParams::default(), 50.0, 7);
    let flat =
        drift(&DriftParams { road_class: RoadClass::Off, ..DriftParams::default() }, 50.0, 7);
    assert_eq!(with_road.mount_error(), flat.mount_error());
    assert!(!flat.is_ideal());
    let ideal = DriftParams {
        pitch_gradient_deg_per_g: 0.0,
        roll_gradient_deg_per_g: 0.0,
        ..only_gradients()
    };
    assert!(drift(&ideal, 50.0, 7).is_ideal());
}

#[test]
fn sensor_frame_composes_body_and_mount() {
    let p = DriftParams { mount_translation_sigma_m: 0.0, ..only_gradients() };
    let d = drift(&p, 50.0, 3);
    let pose = Pose2::new(5.0, -2.0, 0.4);
    let k = BodyKinematics { accel_mps2: -3.0, ..Default::default() };
    let f = d.sensor_frame(pose, 0.5, &k);
    let [r, pitch, y] = f.rpy_rad();
    let m = d.mount_error().rpy_rad;
    // Small angles: the mount's angles add to the body's to first order.
    let body_pitch = d.attitude(&k).pitch_rad;
    assert!((pitch - body_pitch - m[1]).abs() < 1e-4, "pitch {pitch} vs {body_pitch} + {}", m[1]);
    assert!((r - m[0]).abs() < 1e-4 && (y - 0.4 - m[2]).abs() < 1e-4);
    // The nose-down pitch moves the LiDAR forward by about height * pitch.
    let ahead = (f.position_m[0] - 5.0) * 0.4f64.cos() + (f.position_m[1] + 2.0) * 0.4f64.sin();
    assert!((ahead - 1.9 * body_pitch.sin()).abs() < 1e-9, "{ahead}");
}
