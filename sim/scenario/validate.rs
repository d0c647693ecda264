//! Raw to typed: `[scenario]`, `[traffic]` and `[sensors]`; `[world]` is in `validate_world`.

use super::lane::LaneGeom;
use super::problems::Checks;
use super::raw::*;
use super::raw_sensors::RawSensors;
use super::types::*;
use crate::sensors::{DriftParams, GnssParams, LidarParams, SensorParams, WheelOdometryParams};
use slammot_algos::localization::PoseSourceKind;
use slammot_algos::perception::selection::PolicyKind;
use slammot_algos::slam::collaboration::SlamExchange;

/// End of one lane and start of the next must be this close to connect [m], [deg].
pub const CONNECT_TOL_M: f64 = 0.5;
pub const CONNECT_TOL_DEG: f64 = 5.0;

/// Validates everything; problems go to `c`. The result is only meaningful if `c` is empty.
pub fn scenario(c: &mut Checks, r: &RawScenario, file_name: &str) -> Scenario {
    let (preset, with_preset) = super::preset::apply(c, r);
    let r = &with_preset;
    let meta = meta(c, &r.scenario);
    let (source, world, traffic) = match super::source::recorded(c, r, file_name) {
        None => {
            let world = super::validate_world::world(c, &r.world);
            let traffic = traffic(c, &r.traffic, &world, None);
            (None, world, traffic)
        }
        Some(rec) => {
            let ground_z_m = rec.as_ref().map_or(r.world.ground_z_m, |x| x.ground_z_m);
            let world = super::source::world_spec(c, &r.world, ground_z_m);
            let (spec, vehicles) = rec.map_or((None, Vec::new()), |x| (Some(x.spec), x.vehicles));
            (spec, world.clone(), traffic(c, &r.traffic, &world, Some(vehicles)))
        }
    };
    let s = Scenario {
        file_name: file_name.to_string(),
        preset,
        scenario: meta,
        source,
        world,
        traffic,
        sensors: sensors(c, &r.sensors),
        channel: section(c, crate::config::channel::channel(&r.channel)),
        messages: section(c, crate::config::MessagesConfig::from_table(&r.messages)),
        detector: section(c, crate::config::DetectorConfig::from_table(&r.detector)),
        perception: section(c, crate::config::PerceptionConfig::from_table(&r.perception)),
        output: section(c, crate::config::OutputConfig::from_table(&r.output)),
        slam: section(c, crate::config::SlamConfig::from_table(&r.slam)),
        cslam: section(c, crate::config::CslamConfig::from_table(&r.cslam)),
        tracking: section(c, crate::config::TrackingConfig::from_table(&r.tracking)),
        attacks: section(c, crate::config::AttacksConfig::from_table(&r.attacks)),
        defences: section(c, crate::config::DefencesConfig::from_table(&r.defences)),
        sweep: r.sweep.clone(),
    };
    if s.cslam.cooperates() && s.slam.odometry.is_none() {
        c.fail(
            "cslam.policy",
            format!(
                "'{}' needs every CAV's own odometry: set [slam] odometry (icp or feature)",
                s.cslam.policy.name()
            ),
        );
    }
    if s.tracking.is_on() && s.slam.odometry.is_none() {
        c.fail(
            "tracking.kind",
            "the tracker's ego poses and keyframes come from every CAV's own odometry: set \
             [slam] odometry (icp or feature)",
        );
    }
    let p = &s.perception;
    if p.pose == PoseSourceKind::Slam && s.slam.odometry.is_none() {
        c.fail(
            "perception.pose",
            "'slam' believes the CAV's own SLAM estimate: set [slam] odometry (icp or feature)",
        );
    }
    let descriptor = s.cslam.policy.exchange() == SlamExchange::Descriptor;
    if p.policy == PolicyKind::PrSelected && p.pr_selected.is_empty() && !descriptor {
        c.fail(
            "perception.pr_selected",
            format!(
                "empty: 'pr-selected' then asks the neighbours the cooperative SLAM chose by \
                 place recognition, which [cslam] policy '{}' does not choose; list CAV names, \
                 or set cslam.policy to pr-top1, pr-topk or random-1",
                s.cslam.policy.name()
            ),
        );
    }
    s
}

fn meta(c: &mut Checks, m: &RawMeta) -> ScenarioMeta {
    let name = match &m.name {
        Some(n) if !n.trim().is_empty() => n.clone(),
        Some(_) => {
            c.fail("scenario.name", "must not be empty");
            String::new()
        }
        None => {
            c.fail("scenario.name", "required: a name string in [scenario]");
            String::new()
        }
    };
    c.positive("scenario.duration_s", m.duration_s);
    c.at_most("scenario.duration_s", m.duration_s, 0.0, 3600.0, "s");
    ScenarioMeta {
        name,
        description: m.description.clone(),
        duration_s: m.duration_s,
        seed: m.seed,
    }
}

/// `[traffic]`; `recorded`: the vehicles of a `[source]` (then `[[traffic.vehicles]]` is
/// empty and not checked).
fn traffic(
    c: &mut Checks,
    t: &RawTraffic,
    world: &WorldSpec,
    recorded: Option<Vec<VehicleSpec>>,
) -> TrafficSpec {
    if !(1..=1000).contains(&t.step_ms) {
        c.fail("traffic.step_ms", format!("must be in [1, 1000], got {}", t.step_ms));
    }
    c.half_open("traffic.desired_speed_jitter_frac", t.desired_speed_jitter_frac, 0.0, 1.0);
    c.non_negative("traffic.start_time_jitter_s", t.start_time_jitter_s);
    c.at_most("traffic.start_time_jitter_s", t.start_time_jitter_s, 0.0, 60.0, "s");
    let i = &t.idm;
    c.positive("traffic.idm.accel_mps2", i.accel_mps2);
    c.positive("traffic.idm.comfort_decel_mps2", i.comfort_decel_mps2);
    c.positive("traffic.idm.max_decel_mps2", i.max_decel_mps2);
    if i.max_decel_mps2 < i.comfort_decel_mps2 {
        c.fail("traffic.idm.max_decel_mps2", "must be >= traffic.idm.comfort_decel_mps2");
    }
    c.positive("traffic.idm.min_gap_m", i.min_gap_m);
    c.non_negative("traffic.idm.time_headway_s", i.time_headway_s);
    c.positive("traffic.idm.exponent", i.exponent);
    c.positive("traffic.idm.max_lateral_accel_mps2", i.max_lateral_accel_mps2);
    for (key, v, hi, unit) in [
        ("traffic.idm.accel_mps2", i.accel_mps2, 10.0, "m/s^2"),
        ("traffic.idm.comfort_decel_mps2", i.comfort_decel_mps2, 10.0, "m/s^2"),
        ("traffic.idm.max_decel_mps2", i.max_decel_mps2, 15.0, "m/s^2"),
        ("traffic.idm.min_gap_m", i.min_gap_m, 50.0, "m"),
        ("traffic.idm.time_headway_s", i.time_headway_s, 10.0, "s"),
        ("traffic.idm.exponent", i.exponent, 10.0, ""),
        ("traffic.idm.max_lateral_accel_mps2", i.max_lateral_accel_mps2, 15.0, "m/s^2"),
    ] {
        c.at_most(key, v, 0.0, hi, unit);
    }
    let j = &t.junction;
    c.non_negative("traffic.junction.lateral_clearance_m", j.lateral_clearance_m);
    c.non_negative("traffic.junction.longitudinal_margin_m", j.longitudinal_margin_m);
    c.positive("traffic.junction.request_horizon_s", j.request_horizon_s);
    c.non_negative("traffic.junction.yield_gap_s", j.yield_gap_s);
    for (key, v, hi, unit) in [
        ("traffic.junction.lateral_clearance_m", j.lateral_clearance_m, 10.0, "m"),
        ("traffic.junction.longitudinal_margin_m", j.longitudinal_margin_m, 50.0, "m"),
        ("traffic.junction.request_horizon_s", j.request_horizon_s, 60.0, "s"),
        ("traffic.junction.yield_gap_s", j.yield_gap_s, 60.0, "s"),
    ] {
        c.at_most(key, v, 0.0, hi, unit);
    }
    let geoms: Vec<LaneGeom> = world.lanes.iter().map(LaneGeom::new).collect();
    let from_source = recorded.is_some();
    let vehicles: Vec<VehicleSpec> = recorded.unwrap_or_else(|| {
        t.vehicles.iter().enumerate().map(|(n, v)| vehicle(c, n, v, world, &geoms)).collect()
    });
    // A source's own problems are reported at `source.opv2v`.
    if !from_source && t.vehicles.is_empty() {
        c.fail("traffic.vehicles", "at least one vehicle is required ([[traffic.vehicles]])");
    } else if !from_source && !vehicles.iter().any(|v| v.is_cav) {
        c.fail("traffic.vehicles", "at least one vehicle must have is_cav = true");
    }
    for (n, v) in vehicles.iter().enumerate() {
        if vehicles[..n].iter().any(|o| o.name == v.name) {
            c.fail(format!("traffic.vehicles[{n}].name"), format!("duplicate name '{}'", v.name));
        }
    }
    TrafficSpec {
        step_ms: t.step_ms,
        desired_speed_jitter_frac: t.desired_speed_jitter_frac,
        start_time_jitter_s: t.start_time_jitter_s,
        idm: IdmParams {
            accel_mps2: i.accel_mps2,
            comfort_decel_mps2: i.comfort_decel_mps2,
            max_decel_mps2: i.max_decel_mps2,
            min_gap_m: i.min_gap_m,
            time_headway_s: i.time_headway_s,
            exponent: i.exponent,
            max_lateral_accel_mps2: i.max_lateral_accel_mps2,
        },
        junction: JunctionParams {
            lateral_clearance_m: j.lateral_clearance_m,
            longitudinal_margin_m: j.longitudinal_margin_m,
            request_horizon_s: j.request_horizon_s,
            yield_gap_s: j.yield_gap_s,
        },
        vehicles,
    }
}

fn vehicle(
    c: &mut Checks,
    n: usize,
    v: &RawVehicle,
    world: &WorldSpec,
    geoms: &[LaneGeom],
) -> VehicleSpec {
    let k = format!("traffic.vehicles[{n}]");
    if v.name.as_ref().is_some_and(|s| s.is_empty() || s.contains([',', '"', '\n'])) {
        c.fail(format!("{k}.name"), "must be non-empty without commas, quotes or newlines");
    }
    let [dl, dw, dh] = v.class.default_size_m();
    let (length_m, width_m, height_m) =
        (v.length_m.unwrap_or(dl), v.width_m.unwrap_or(dw), v.height_m.unwrap_or(dh));
    c.positive(&format!("{k}.length_m"), length_m);
    c.positive(&format!("{k}.width_m"), width_m);
    c.positive(&format!("{k}.height_m"), height_m);
    c.at_most(&format!("{k}.length_m"), length_m, 0.0, 30.0, "m");
    c.at_most(&format!("{k}.width_m"), width_m, 0.0, 5.0, "m");
    c.at_most(&format!("{k}.height_m"), height_m, 0.0, 6.0, "m");
    c.unit(&format!("{k}.reflectivity"), v.reflectivity);
    c.non_negative(&format!("{k}.desired_speed_mps"), v.desired_speed_mps);
    c.at_most(&format!("{k}.desired_speed_mps"), v.desired_speed_mps, 0.0, 70.0, "m/s");
    let initial_speed_mps = v.initial_speed_mps.unwrap_or(v.desired_speed_mps);
    if v.initial_speed_mps.is_some() {
        c.non_negative(&format!("{k}.initial_speed_mps"), initial_speed_mps);
        c.at_most(&format!("{k}.initial_speed_mps"), initial_speed_mps, 0.0, 70.0, "m/s");
    }
    c.non_negative(&format!("{k}.start_time_s"), v.start_time_s);
    c.at_most(&format!("{k}.start_time_s"), v.start_time_s, 0.0, 3600.0, "s");
    c.non_negative(&format!("{k}.offset_m"), v.offset_m);
    let route_lanes = route(c, &k, &v.route, world, geoms);
    if route_lanes.len() == v.route.len() && !route_lanes.is_empty() {
        let total: f64 = route_lanes.iter().map(|&l| geoms[l].length_m()).sum();
        if v.offset_m.is_finite() && v.offset_m >= total {
            c.fail(
                format!("{k}.offset_m"),
                format!("must be < the route length {total:.2} m, got {}", v.offset_m),
            );
        }
    }
    VehicleSpec {
        name: v.name.clone().unwrap_or_else(|| format!("vehicle{n}")),
        class: v.class,
        route: v.route.clone(),
        route_lanes,
        offset_m: v.offset_m,
        desired_speed_mps: v.desired_speed_mps,
        initial_speed_mps,
        is_cav: v.is_cav,
        start_time_s: v.start_time_s,
        length_m,
        width_m,
        height_m,
        reflectivity: v.reflectivity,
    }
}

fn route(
    c: &mut Checks,
    k: &str,
    ids: &[String],
    world: &WorldSpec,
    geoms: &[LaneGeom],
) -> Vec<usize> {
    if ids.is_empty() {
        c.fail(format!("{k}.route"), "required: a non-empty list of lane ids");
        return Vec::new();
    }
    let known: Vec<&str> = world.lanes.iter().map(|l| l.id.as_str()).collect();
    let mut lanes = Vec::new();
    for (i, id) in ids.iter().enumerate() {
        match known.iter().position(|k| k == id) {
            Some(l) if lanes.contains(&l) => {
                c.fail(format!("{k}.route[{i}]"), format!("lane '{id}' appears twice in the route"))
            }
            Some(l) => lanes.push(l),
            None => c.fail(
                format!("{k}.route[{i}]"),
                format!("unknown lane id '{id}'; valid: {}", known.join(", ")),
            ),
        }
    }
    if lanes.len() != ids.len() {
        return lanes;
    }
    for i in 1..lanes.len() {
        let (a, b) = (&geoms[lanes[i - 1]], &geoms[lanes[i]]);
        if !a.connects_to(b, CONNECT_TOL_M, CONNECT_TOL_DEG) {
            let (e, s) = (a.end_pose(), b.start_pose());
            c.fail(
                format!("{k}.route[{i}]"),
                format!(
                    "lane '{}' does not connect to '{}': end ({:.2}, {:.2}, {:.1} deg) vs start \
                     ({:.2}, {:.2}, {:.1} deg); must be within {CONNECT_TOL_M} m and \
                     {CONNECT_TOL_DEG} deg",
                    a.id,
                    b.id,
                    e.x_m,
                    e.y_m,
                    e.yaw_rad.to_degrees(),
                    s.x_m,
                    s.y_m,
                    s.yaw_rad.to_degrees()
                ),
            );
        }
    }
    lanes
}

fn sensors(c: &mut Checks, s: &RawSensors) -> SensorParams {
    let l = &s.lidar;
    if !(1..=1024).contains(&l.channels) {
        c.fail("sensors.lidar.channels", format!("must be in [1, 1024], got {}", l.channels));
    }
    c.closed("sensors.lidar.fov_upper_deg", l.fov_upper_deg, -90.0, 90.0);
    c.closed("sensors.lidar.fov_lower_deg", l.fov_lower_deg, -90.0, 90.0);
    if l.fov_lower_deg >= l.fov_upper_deg {
        c.fail("sensors.lidar.fov_lower_deg", "must be < sensors.lidar.fov_upper_deg");
    }
    c.positive("sensors.lidar.range_m", l.range_m);
    c.at_most("sensors.lidar.range_m", l.range_m, 0.0, 1000.0, "m");
    c.at_most("sensors.lidar.rotation_hz", l.rotation_hz, 0.0, 100.0, "Hz");
    c.at_most("sensors.lidar.frame_rate_hz", l.frame_rate_hz, 0.0, 100.0, "Hz");
    c.at_most("sensors.lidar.points_per_second", l.points_per_second, 0.0, 1e8, "points/s");
    c.at_most("sensors.lidar.range_noise_m", l.range_noise_m, 0.0, 10.0, "m");
    c.at_most("sensors.lidar.mount_height_m", l.mount_height_m, 0.0, 10.0, "m");
    c.positive("sensors.lidar.rotation_hz", l.rotation_hz);
    c.positive("sensors.lidar.frame_rate_hz", l.frame_rate_hz);
    let ratio = l.rotation_hz / l.frame_rate_hz;
    if l.frame_rate_hz > 0.0
        && l.rotation_hz > 0.0
        && (ratio < 0.999 || (ratio - ratio.round()).abs() > 1e-6)
    {
        c.fail(
            "sensors.lidar.frame_rate_hz",
            format!("must divide sensors.lidar.rotation_hz = {} evenly", l.rotation_hz),
        );
    }
    c.positive("sensors.lidar.points_per_second", l.points_per_second);
    c.non_negative("sensors.lidar.range_noise_m", l.range_noise_m);
    c.half_open("sensors.lidar.dropout", l.dropout, 0.0, 1.0);
    c.positive("sensors.lidar.mount_height_m", l.mount_height_m);
    let g = &s.gnss;
    c.positive("sensors.gnss.rate_hz", g.rate_hz);
    c.non_negative("sensors.gnss.sigma_m", g.sigma_m);
    if g.degraded_factor.is_finite() && g.degraded_factor < 1.0 {
        c.fail("sensors.gnss.degraded_factor", format!("must be >= 1, got {}", g.degraded_factor));
    }
    c.non_negative("sensors.gnss.degraded_within_m", g.degraded_within_m);
    c.at_most("sensors.gnss.rate_hz", g.rate_hz, 0.0, 100.0, "Hz");
    c.at_most("sensors.gnss.sigma_m", g.sigma_m, 0.0, 1000.0, "m");
    c.at_most("sensors.gnss.degraded_factor", g.degraded_factor, 1.0, 1000.0, "");
    c.at_most("sensors.gnss.degraded_within_m", g.degraded_within_m, 0.0, 10_000.0, "m");
    let o = &s.odometry;
    c.positive("sensors.odometry.rate_hz", o.rate_hz);
    c.non_negative("sensors.odometry.speed_noise_frac", o.speed_noise_frac);
    c.non_negative("sensors.odometry.yaw_rate_noise_rps", o.yaw_rate_noise_rps);
    c.non_negative("sensors.odometry.yaw_rate_bias_sigma_rps", o.yaw_rate_bias_sigma_rps);
    c.at_most("sensors.odometry.rate_hz", o.rate_hz, 0.0, 1000.0, "Hz");
    c.at_most("sensors.odometry.speed_noise_frac", o.speed_noise_frac, 0.0, 1.0, "");
    c.at_most("sensors.odometry.yaw_rate_noise_rps", o.yaw_rate_noise_rps, 0.0, 10.0, "rad/s");
    c.at_most(
        "sensors.odometry.yaw_rate_bias_sigma_rps",
        o.yaw_rate_bias_sigma_rps,
        0.0,
        1.0,
        "rad/s",
    );
    let drift = drift(c, &s.drift);
    SensorParams {
        lidar: LidarParams {
            channels: l.channels.clamp(0, i64::from(u32::MAX)) as u32,
            fov_upper_deg: l.fov_upper_deg,
            fov_lower_deg: l.fov_lower_deg,
            range_m: l.range_m,
            rotation_hz: l.rotation_hz,
            frame_rate_hz: l.frame_rate_hz,
            points_per_second: l.points_per_second,
            range_noise_m: l.range_noise_m,
            dropout: l.dropout,
            mount_height_m: l.mount_height_m,
        },
        gnss: GnssParams {
            rate_hz: g.rate_hz,
            sigma_m: g.sigma_m,
            degraded_factor: g.degraded_factor,
            degraded_within_m: g.degraded_within_m,
        },
        odometry: WheelOdometryParams {
            rate_hz: o.rate_hz,
            speed_noise_frac: o.speed_noise_frac,
            yaw_rate_noise_rps: o.yaw_rate_noise_rps,
            yaw_rate_bias_sigma_rps: o.yaw_rate_bias_sigma_rps,
        },
        drift,
    }
}

/// `[sensors.drift]`: every range is checked even when `enabled = false`, so that switching
/// it on never reveals a bad value.
fn drift(c: &mut Checks, d: &super::raw_sensors::RawDrift) -> DriftParams {
    let k = |name: &str| format!("sensors.drift.{name}");
    c.closed(&k("wheelbase_m"), d.wheelbase_m, 0.5, 10.0);
    c.closed(&k("track_width_m"), d.track_width_m, 0.5, 5.0);
    c.closed(&k("pitch_gradient_deg_per_g"), d.pitch_gradient_deg_per_g, 0.0, 20.0);
    c.closed(&k("roll_gradient_deg_per_g"), d.roll_gradient_deg_per_g, 0.0, 20.0);
    c.closed(&k("beam_divergence_mrad"), d.beam_divergence_mrad, 0.0, 50.0);
    c.closed(&k("echo_merge_gap_m"), d.echo_merge_gap_m, 0.0, 10.0);
    c.closed(&k("mount_translation_sigma_m"), d.mount_translation_sigma_m, 0.0, 0.5);
    c.closed(&k("mount_rotation_sigma_deg"), d.mount_rotation_sigma_deg, 0.0, 5.0);
    c.closed(&k("column_time_jitter_s"), d.column_time_jitter_s, 0.0, 0.01);
    c.closed(&k("sweep_stamp_sigma_s"), d.sweep_stamp_sigma_s, 0.0, 0.1);
    d.clone()
}

/// A section validated by its consumer; on error the problem is recorded and defaults used.
fn section<T: Default>(c: &mut Checks, r: Result<T, crate::config::SectionError>) -> T {
    r.unwrap_or_else(|e| {
        c.problems.push((e.key, e.message));
        T::default()
    })
}
