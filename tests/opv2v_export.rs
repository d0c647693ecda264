//! `--export-opv2v` on the golden test scene (2 s, 4 CAVs): the OPV2V layout (numeric CAV
//! folders with the same frames, a PCD and a YAML per frame), the PCDs parse back, the YAMLs
//! have OpenCOOD's keys, every listed vehicle's box lands on the ground truth after the
//! inverse of the documented conversion and holds returns of the cloud placed with
//! `lidar_pose` by OpenCOOD's `x_to_world` rule, and two exports are byte-identical.

use slammot::kernel::SimTime;
use slammot::opv2v::pcd::read_pcd;
use slammot::opv2v::scene::load_scene;
use slammot::opv2v::yaml::{parse, Yaml};
use slammot::opv2v::{pose_from_opv2v, FrameYaml, OpvPose};
use slammot::run::{run, RunOptions};
use slammot::scenario::load_scenario;
use slammot::world::World;
use slammot_algos::OrientedBox;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

type TestResult = Result<(), Box<dyn std::error::Error>>;

const SCENE: &str = "golden_sweep";

/// Ids of parked cars in `vehicles` (1000000 + index in `[[world.parked_cars]]`).
const PARKED_ID_BASE: usize = 1_000_000;

fn scenario_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden_sweep.toml")
}

fn export(dir: &Path) -> TestResult {
    let scn = load_scenario(&scenario_path())?;
    let opts = RunOptions { export_opv2v: Some(dir.to_path_buf()), ..RunOptions::default() };
    run(&scn, &opts)?;
    Ok(())
}

/// Every file under `dir`, relative path -> bytes.
fn files(dir: &Path) -> Result<BTreeMap<PathBuf, Vec<u8>>, std::io::Error> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d)? {
            let p = e?.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).map(Path::to_path_buf).unwrap_or_default();
                out.insert(rel, std::fs::read(&p)?);
            }
        }
    }
    Ok(out)
}

/// OpenCOOD's `x_to_world` (rotation and translation) applied to a point.
fn x_to_world(p: &OpvPose, q: [f64; 3]) -> [f64; 3] {
    let (r, y, pi) = (p[3].to_radians(), p[4].to_radians(), p[5].to_radians());
    let (cy, sy, cr, sr, cp, sp) = (y.cos(), y.sin(), r.cos(), r.sin(), pi.cos(), pi.sin());
    let m = [
        [cp * cy, cy * sp * sr - sy * cr, -cy * sp * cr - sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, -sy * sp * cr + cy * sr],
        [sp, -cp * sr, cp * cr],
    ];
    let row = |i: usize| m[i][0] * q[0] + m[i][1] * q[1] + m[i][2] * q[2] + p[i];
    [row(0), row(1), row(2)]
}

#[test]
fn an_export_is_an_opv2v_scene_that_agrees_with_the_ground_truth() -> TestResult {
    let tmp = tempfile::tempdir()?;
    export(tmp.path())?;
    let scene = tmp.path().join(SCENE);
    let scn = load_scenario(&scenario_path())?;
    let world = World::new(&scn, scn.scenario.seed)?;
    let names = parse(&std::fs::read_to_string(scene.join("cav_names.yaml"))?)?;
    let Yaml::Map(names) = names else { return Err("cav_names.yaml is not a map".into()) };
    assert_eq!(names.len(), world.cav_ids().len());
    let mut stems: Option<Vec<String>> = None;
    let (mut listed, mut frames) = (0, 0);
    for (id, name) in &names {
        let v: usize = id.parse()?;
        assert_eq!(Some(&Yaml::Str(world.vehicles()[v].name.clone())), Some(name));
        let dir = scene.join(id);
        let mut mine: Vec<String> = std::fs::read_dir(&dir)?
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter_map(|n| n.strip_suffix(".yaml").map(str::to_string))
            .collect();
        mine.sort();
        assert!(mine.len() >= 15, "CAV {id}: {} frames", mine.len());
        assert_eq!(stems.get_or_insert_with(|| mine.clone()), &mine, "CAV {id}: other frames");
        for stem in &mine {
            let frame = FrameYaml::from_yaml(&parse(&std::fs::read_to_string(
                dir.join(format!("{stem}.yaml")),
            )?)?)?;
            let points = read_pcd(&std::fs::read(dir.join(format!("{stem}.pcd")))?)?;
            assert!(points.len() > 10_000, "CAV {id} frame {stem}: {} points", points.len());
            let t = SimTime::from_secs_f64(frame.sweep_start_s.ok_or("no sweep_start_s")?);
            // The frame number is the sweep index at the LiDAR rate.
            assert_eq!(stem.parse::<u64>()?, t.0 / 100_000_000, "CAV {id} frame {stem}");
            let ego = world.state(v, t).ok_or("CAV absent at its own sweep")?;
            let back = pose_from_opv2v(&frame.true_ego_pos).planar();
            assert!((back.x_m - ego.pose.x_m).hypot(back.y_m - ego.pose.y_m) < 1e-3);
            let world_points: Vec<[f64; 3]> = points
                .iter()
                .map(|p| x_to_world(&frame.lidar_pose, [p[0] as f64, p[1] as f64, p[2] as f64]))
                .collect();
            frames += 1;
            for (vid, veh) in &frame.vehicles {
                listed += 1;
                let truth = match (*vid as usize).checked_sub(PARKED_ID_BASE) {
                    Some(i) => {
                        let p = &scn.world.parked_cars[i];
                        let yaw = p.heading_deg.to_radians();
                        OrientedBox::new(p.position[0], p.position[1], yaw, p.length_m, p.width_m)
                    }
                    None => world.box_at(*vid as usize, t).ok_or("listed vehicle absent")?,
                };
                // The inverse of the conversion: y and yaw negated back.
                let (x, y) =
                    (veh.location_m[0] + veh.center_m[0], -(veh.location_m[1] + veh.center_m[1]));
                assert!((x - truth.x_m).hypot(y - truth.y_m) < 1e-3, "vehicle {vid} at {t:?}");
                let dyaw = (-veh.angle_deg[1]).to_radians() - truth.yaw_rad;
                assert!(dyaw.sin().abs() < 1e-5 && dyaw.cos() > 0.0, "vehicle {vid} yaw");
                assert!((2.0 * veh.extent_m[0] - truth.length_m).abs() < 1e-5);
                // Some return lies in the box, in OPV2V's own frame and rule.
                let c = [veh.location_m[0], veh.location_m[1], veh.location_m[2] + veh.center_m[2]];
                let (s, co) = veh.angle_deg[1].to_radians().sin_cos();
                let m = 0.1 + 1e-3;
                let inside = world_points.iter().any(|p| {
                    let (dx, dy, dz) = (p[0] - c[0], p[1] - c[1], p[2] - c[2]);
                    (co * dx + s * dy).abs() <= veh.extent_m[0] + m
                        && (co * dy - s * dx).abs() <= veh.extent_m[1] + m
                        && dz.abs() <= veh.extent_m[2] + m
                });
                assert!(inside, "CAV {id} frame {stem}: no return in vehicle {vid}'s box");
            }
        }
    }
    assert!(listed > frames, "{listed} vehicles listed in {frames} frames");
    let meta = parse(&std::fs::read_to_string(scene.join("export.yaml"))?)?;
    assert_eq!(meta.get("coordinate_frame"), Some(&Yaml::Str("carla-left-handed".into())));
    loads_back(&scene, &world)
}

/// The scene loader reads the export: CAVs, names, frames, true poses, clouds mirrored back.
fn loads_back(scene: &Path, world: &World) -> TestResult {
    let rec = load_scene(scene)?;
    assert!((rec.frame_period_s - 0.1).abs() < 1e-12);
    let cavs: Vec<usize> = rec.cavs.iter().map(|c| c.id as usize).collect();
    assert_eq!(cavs, world.cav_ids());
    for cav in &rec.cavs {
        assert_eq!(cav.name, world.vehicles()[cav.id as usize].name);
        let f = &cav.frames[3];
        let cloud = f.cloud()?;
        let raw = read_pcd(&std::fs::read(&f.pcd)?)?;
        assert_eq!(cloud.points.len(), raw.len());
        assert!(cloud.points.iter().zip(&raw).all(|(p, r)| p.y_m == -r[1] && p.x_m == r[0]));
        let t = SimTime::from_secs_f64(f.start_s);
        let truth = world.state(cav.id as usize, t).ok_or("absent")?.pose;
        let back = pose_from_opv2v(&f.annotation.true_ego_pos).planar();
        assert!((back.yaw_rad - truth.yaw_rad).sin().abs() < 1e-6, "{back:?} vs {truth:?}");
    }
    Ok(())
}

#[test]
fn a_folder_that_is_not_an_opv2v_scene_is_refused_naming_the_file() -> TestResult {
    let tmp = tempfile::tempdir()?;
    let msg = |p: &Path| load_scene(p).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(msg(&tmp.path().join("absent")).contains("not a readable folder"));
    assert!(msg(tmp.path()).contains("no CAV folders"));
    let cav = tmp.path().join("7");
    std::fs::create_dir(&cav)?;
    assert!(msg(tmp.path()).contains("no frames"));
    std::fs::write(cav.join("000000.yaml"), "ego_speed: 1.0\n")?;
    let m = msg(tmp.path());
    assert!(m.contains("000000.pcd") && m.contains("missing"), "{m}");
    std::fs::write(cav.join("000000.pcd"), slammot::opv2v::pcd::write_pcd(&[]))?;
    let m = msg(tmp.path());
    assert!(m.contains("000000.yaml") && m.contains("vehicles"), "{m}");
    std::fs::create_dir(tmp.path().join("cams"))?;
    assert!(msg(tmp.path()).contains("not a CAV folder"));
    Ok(())
}

#[test]
fn two_exports_are_byte_identical_and_a_used_folder_is_refused() -> TestResult {
    let (a, b) = (tempfile::tempdir()?, tempfile::tempdir()?);
    export(a.path())?;
    export(b.path())?;
    let (fa, fb) = (files(a.path())?, files(b.path())?);
    assert!(fa.len() > 100, "{} files", fa.len());
    assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>());
    for (k, v) in &fa {
        assert!(fb.get(k) == Some(v), "{} differs", k.display());
    }
    let err = export(a.path()).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains(SCENE) && err.contains("not empty"), "{err}");
    Ok(())
}
