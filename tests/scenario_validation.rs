//! Bad scenario files give errors naming file:line:col, the key and what is valid; bundled
//! scenarios validate; no input panics.

use slammot::scenario::{
    load_scenario, parse_scenario, parse_scenario_with_overrides, resolved_toml, ScenarioError,
};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn files(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_bad_file_fails_with_its_expected_message() {
    let bad = files("tests/bad_scenarios");
    assert!(bad.len() >= 20, "only {} bad scenarios", bad.len());
    for path in bad {
        let src = std::fs::read_to_string(&path).expect("readable");
        let expect =
            src.lines().next().and_then(|l| l.strip_prefix("# expect: ")).unwrap_or_else(|| {
                panic!("{}: first line must be '# expect: ...'", path.display())
            });
        let name = format!(
            "tests/bad_scenarios/{}",
            path.file_name().and_then(|n| n.to_str()).unwrap_or("?")
        );
        let err = match parse_scenario(&src, &name) {
            Ok(_) => panic!("{name}: accepted, expected an error containing {expect:?}"),
            Err(e) => e,
        };
        let text = err.to_string();
        assert!(text.contains(expect), "{name}: error {text:?} lacks {expect:?}");
        let issues = err.issues();
        assert!(!issues.is_empty(), "{name}: no located issue");
        for i in &issues {
            let prefix = format!("{}:{}:{}: ", name, i.line, i.col);
            assert!(i.to_string().starts_with(&prefix), "{name}: {i} lacks {prefix}");
            let lines = src.lines().count();
            assert!(i.line >= 1 && i.line <= lines + 1, "{name}: line {} of {lines}", i.line);
        }
    }
}

#[test]
fn error_points_at_the_offending_line() {
    let path = root().join("tests/bad_scenarios/negative_speed.toml");
    let src = std::fs::read_to_string(&path).expect("readable");
    let err = parse_scenario(&src, "neg.toml").expect_err("must fail");
    let issue = &err.issues()[0];
    let line = src.lines().nth(issue.line - 1).expect("line exists");
    assert!(line.starts_with("desired_speed_mps = -3.0"), "points at {line:?}");
    assert_eq!(issue.col, "desired_speed_mps = ".len() + 1);
}

#[test]
fn several_problems_are_all_reported() {
    let src = std::fs::read_to_string(root().join("scenarios/t_junction.toml")).expect("file");
    let src = src.replacen("duration_s = 20.0", "duration_s = -1.0", 1).replacen(
        "desired_speed_mps = 10\n",
        "desired_speed_mps = -10\n",
        1,
    );
    let err = parse_scenario(&src, "t.toml").expect_err("must fail");
    let keys: Vec<String> = err.issues().into_iter().map(|i| i.key).collect();
    assert!(keys.contains(&"scenario.duration_s".to_string()), "{keys:?}");
    assert!(keys.iter().any(|k| k.ends_with("desired_speed_mps")), "{keys:?}");
}

#[test]
fn bundled_scenarios_validate_and_round_trip() {
    let all = files("scenarios");
    assert!(all.len() >= 3);
    for path in all {
        let s = load_scenario(&path).unwrap_or_else(|e| panic!("{e}"));
        let resolved = resolved_toml(&s);
        // The resolved configuration is itself a valid scenario that resolves to the same.
        let again = parse_scenario(&resolved, "resolved.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(resolved_toml(&again), resolved, "{}", path.display());
        assert_eq!(again.traffic, s.traffic);
        assert_eq!(again.world, s.world);
    }
}

#[test]
fn overrides_apply_and_unknown_override_keys_are_named() {
    let src = std::fs::read_to_string(root().join("scenarios/curved_road.toml")).expect("file");
    let ov = vec![
        ("traffic.idm.accel_mps2".to_string(), toml::Value::Float(2.5)),
        ("traffic.vehicles[1].desired_speed_mps".to_string(), toml::Value::Float(7.0)),
    ];
    let s = parse_scenario_with_overrides(&src, "c.toml", &ov).expect("valid overrides");
    assert_eq!(s.traffic.idm.accel_mps2, 2.5);
    assert_eq!(s.traffic.vehicles[1].desired_speed_mps, 7.0);
    let bad = vec![("traffic.idm.accel".to_string(), toml::Value::Float(2.5))];
    let err = parse_scenario_with_overrides(&src, "c.toml", &bad).expect_err("unknown key");
    let text = err.to_string();
    assert!(text.contains("override key 'traffic.idm.accel': unknown key 'accel'"), "{text}");
    assert!(text.contains("valid keys: accel_mps2"), "{text}");
    let neg = vec![("scenario.duration_s".to_string(), toml::Value::Float(-2.0))];
    let err = parse_scenario_with_overrides(&src, "c.toml", &neg).expect_err("negative");
    assert!(err.to_string().contains("override key 'scenario.duration_s': must be > 0"));
}

#[test]
fn missing_file_is_an_io_error() {
    let err = load_scenario(Path::new("/nonexistent/none.toml")).expect_err("no file");
    assert!(matches!(err, ScenarioError::Io { .. }));
}

#[test]
fn arbitrary_mutations_never_panic() {
    // Deterministic byte-level mutations of a bundled file: every result is Ok or Err.
    let src = std::fs::read_to_string(root().join("scenarios/t_junction.toml")).expect("file");
    let bytes = src.as_bytes();
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let junk = [b'"', b'[', b']', b'=', b'-', b'.', b'\n', b'{', b'}', b'9', b'x', b','];
    let mut errors = 0;
    for _ in 0..300 {
        let mut m = bytes.to_vec();
        for _ in 0..3 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let pos = (state >> 33) as usize % m.len();
            m[pos] = junk[(state >> 20) as usize % junk.len()];
        }
        let text = String::from_utf8_lossy(&m);
        if parse_scenario(&text, "mut.toml").is_err() {
            errors += 1;
        }
    }
    assert!(errors > 0, "no mutation was rejected");
}
