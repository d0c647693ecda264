//! End-to-end runs of the bundled scenarios through the library (`slammot::run::run`), each
//! shortened to a second or two of simulated time by overrides: the output files and their
//! contents, byte-identical outputs for one seed, the MCAP recording read back with the `mcap`
//! crate's own reader (protobuf messages decoded with the Foxglove SDK's types), matched against
//! `lidar.csv` and byte-identical when recorded twice, and `config.toml` re-validating.

use foxglove::schemas::{FrameTransform, PointCloud};
use foxglove::Decode;
use slammot::run::{run, RunOptions, RunOutcome};
use slammot::scenario::{parse_scenario, resolved_toml, Scenario};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod common;
use common::{bundled, scenario_files, shortened};

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// Files every run with an out dir writes.
const OUTPUT_FILES: [&str; 8] = [
    "config.toml",
    "ground_truth.csv",
    "lidar.csv",
    "sensors.csv",
    "channel_links.csv",
    "channel_overall.csv",
    "metrics.csv",
    "events.csv",
];

/// Runs `scn` with `seed`, writing into `dir` (and an MCAP file when `record` is given).
fn run_into(
    scn: &Scenario,
    seed: u64,
    dir: &Path,
    record: Option<PathBuf>,
) -> Result<RunOutcome, Box<dyn std::error::Error>> {
    let opts = RunOptions {
        seed: Some(seed),
        out_dir: Some(dir.to_path_buf()),
        record,
        ..RunOptions::default()
    };
    Ok(run(scn, &opts)?)
}

/// Rows of a CSV file as maps column -> text.
fn read_csv(path: &Path) -> Result<Vec<BTreeMap<String, String>>, Box<dyn std::error::Error>> {
    let mut rd = csv::Reader::from_path(path)?;
    let headers = rd.headers()?.clone();
    let mut rows = Vec::new();
    for rec in rd.records() {
        let rec = rec?;
        rows.push(headers.iter().zip(rec.iter()).map(|(h, v)| (h.into(), v.into())).collect());
    }
    Ok(rows)
}

fn field<T: std::str::FromStr>(
    row: &BTreeMap<String, String>,
    col: &str,
) -> Result<T, Box<dyn std::error::Error>> {
    let text = row.get(col).ok_or_else(|| format!("no column {col} in {row:?}"))?;
    text.parse::<T>().map_err(|_| format!("column {col}: cannot parse '{text}'").into())
}

/// CAV index (as in `lidar.csv`) -> name, from `sensors.csv`.
fn cav_names(dir: &Path) -> Result<BTreeMap<usize, String>, Box<dyn std::error::Error>> {
    read_csv(&dir.join("sensors.csv"))?
        .iter()
        .map(|r| Ok((field::<usize>(r, "cav")?, field::<String>(r, "name")?)))
        .collect()
}

/// Checks `lidar.csv` against the scenario's LiDAR: full sweeps (rays = channels * columns),
/// most rays returning a point in these urban scenes, one sweep per frame period per CAV.
fn check_lidar_csv(scn: &Scenario, dir: &Path, file: &str) -> TestResult {
    let lp = &scn.sensors.lidar;
    let columns = (lp.points_per_second / (lp.rotation_hz * f64::from(lp.channels))).round();
    let want_rays = u64::from(lp.channels) * columns as u64;
    let rows = read_csv(&dir.join("lidar.csv"))?;
    let mut per_cav: BTreeMap<usize, usize> = BTreeMap::new();
    for r in &rows {
        let rays: u64 = field(r, "rays")?;
        let points: u64 = field(r, "points")?;
        let dropped: u64 = field(r, "dropped")?;
        let labelled: u64 = field::<u64>(r, "ground_hits")?
            + field::<u64>(r, "static_hits")?
            + field::<u64>(r, "vehicle_hits")?;
        assert_eq!(rays, want_rays, "{file}: rays of {r:?}");
        assert!(points + dropped <= rays, "{file}: points + dropped > rays in {r:?}");
        assert_eq!(labelled, points, "{file}: labels do not add up to points in {r:?}");
        // Ground under the sensor plus buildings: at least half of the rays return a point.
        assert!(2 * points >= rays, "{file}: only {points} of {rays} rays returned");
        if lp.channels >= 64 {
            assert!(points > 30_000, "{file}: {points} points from a 64-channel sweep");
        }
        *per_cav.entry(field(r, "cav")?).or_default() += 1;
    }
    let names = cav_names(dir)?;
    let frames = (scn.scenario.duration_s * lp.frame_rate_hz).floor() as usize;
    assert_eq!(per_cav.len(), names.len(), "{file}: sweeps per CAV {per_cav:?}");
    for (cav, n) in &per_cav {
        assert!((frames..=frames + 1).contains(n), "{file}: CAV {cav} swept {n} times");
    }
    Ok(())
}

#[test]
fn every_bundled_scenario_runs_and_writes_its_outputs() -> TestResult {
    let files = scenario_files()?;
    assert!(files.len() >= 3, "bundled scenarios: {files:?}");
    for path in files {
        let file = path.display().to_string();
        let scn = shortened(&path, 1.5, &[])?;
        let dir = tempfile::tempdir()?;
        let out = run_into(&scn, scn.scenario.seed, dir.path(), None)?;
        assert!(out.events > 0, "{file}: no events");
        for name in OUTPUT_FILES {
            let len = std::fs::metadata(dir.path().join(name))?.len();
            assert!(len > 0, "{file}: {name} is empty");
        }
        check_lidar_csv(&scn, dir.path(), &file)?;
        let metrics = read_csv(&dir.path().join("metrics.csv"))?;
        let ratio = metrics
            .iter()
            .find(|r| r.get("metric").is_some_and(|m| m == "beacon_delivery_ratio"))
            .ok_or_else(|| format!("{file}: no beacon_delivery_ratio in metrics.csv"))?;
        let ratio: f64 = field(ratio, "value")?;
        assert!((0.0..=1.0).contains(&ratio), "{file}: beacon_delivery_ratio {ratio}");
        let truth = read_csv(&dir.path().join("ground_truth.csv"))?;
        assert!(truth.len() >= scn.traffic.vehicles.len(), "{file}: {} truth rows", truth.len());
    }
    Ok(())
}

/// Paths of the files under `dir` (subfolders included, such as `plots/`), relative, sorted.
fn file_names(dir: &Path) -> Result<Vec<String>, Box<dyn std::error::Error>> {
    let mut names = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d)? {
            let path = e?.path();
            if path.is_dir() {
                todo.push(path);
            } else {
                names.push(path.strip_prefix(dir)?.to_string_lossy().into_owned());
            }
        }
    }
    names.sort();
    Ok(names)
}

/// The first file whose bytes differ between `a` and `b` (both hold the same file names).
fn first_difference(a: &Path, b: &Path) -> Result<Option<String>, Box<dyn std::error::Error>> {
    let names = file_names(a)?;
    assert_eq!(names, file_names(b)?, "output file names differ");
    for n in names {
        if std::fs::read(a.join(&n))? != std::fs::read(b.join(&n))? {
            return Ok(Some(n));
        }
    }
    Ok(None)
}

#[test]
fn same_seed_gives_byte_identical_outputs_and_another_seed_does_not() -> TestResult {
    let scn = shortened(&bundled("intersection.toml"), 1.5, &[])?;
    let (seed, other) = (7, 8);
    let (a, b, c) = (tempfile::tempdir()?, tempfile::tempdir()?, tempfile::tempdir()?);
    let ra = run_into(&scn, seed, a.path(), None)?;
    let rb = run_into(&scn, seed, b.path(), None)?;
    let rc = run_into(&scn, other, c.path(), None)?;
    let diff = first_difference(a.path(), b.path())?;
    assert_eq!(diff, None, "seed {seed}: two runs differ in this output file");
    let names = file_names(a.path())?;
    for want in OUTPUT_FILES {
        assert!(names.iter().any(|n| n == want), "{want} not among the outputs {names:?}");
    }
    assert_eq!(ra.event_digest, rb.event_digest, "seed {seed}: event digests differ");
    assert_eq!(ra.events, rb.events, "seed {seed}");
    assert_ne!(ra.event_digest, rc.event_digest, "seeds {seed} and {other}: same event digest");
    let differs = |name: &str| -> Result<bool, std::io::Error> {
        Ok(std::fs::read(a.path().join(name))? != std::fs::read(c.path().join(name))?)
    };
    assert!(
        differs("ground_truth.csv")? || differs("lidar.csv")?,
        "seeds {seed} and {other}: identical ground truth and LiDAR outputs"
    );
    Ok(())
}

/// One LiDAR message of the recording: log time [ns] and number of points.
struct CloudMsg {
    t_ns: u64,
    points: usize,
}

/// Checks a point cloud's layout (x, y, z, intensity, time as f32) and returns its number of
/// points.
fn cloud_points(pc: &PointCloud, topic: &str) -> usize {
    assert_eq!(pc.point_stride, 20, "{topic}");
    let names: Vec<&str> = pc.fields.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["x", "y", "z", "intensity", "time"], "{topic}");
    assert_eq!(pc.data.len() % 20, 0, "{topic}: {} data bytes", pc.data.len());
    pc.data.len() / 20
}

#[test]
fn recording_of_a_run_reads_back_and_matches_lidar_csv() -> TestResult {
    let scn = shortened(&bundled("intersection.toml"), 1.0, &[])?;
    let seed = scn.scenario.seed;
    let dir = tempfile::tempdir()?;
    let mcap_path = dir.path().join("run.mcap");
    let out_dir = dir.path().join("out");
    run_into(&scn, seed, &out_dir, Some(mcap_path.clone()))?;
    let bytes = std::fs::read(&mcap_path)?;

    let mut schemas: BTreeMap<String, String> = BTreeMap::new();
    let mut clouds: BTreeMap<String, Vec<CloudMsg>> = BTreeMap::new();
    let mut tf_edges: std::collections::BTreeSet<(String, String)> = Default::default();
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    for msg in mcap::MessageStream::new(&bytes)? {
        let msg = msg?;
        let topic = msg.channel.topic.clone();
        let schema = msg.channel.schema.as_ref().ok_or("channel without schema")?;
        schemas.insert(topic.clone(), schema.name.clone());
        assert_eq!(msg.channel.message_encoding, "protobuf", "{topic}");
        *counts.entry(topic.clone()).or_default() += 1;
        if topic == "/tf" {
            let tf = FrameTransform::decode(&msg.data[..])?;
            tf_edges.insert((tf.parent_frame_id, tf.child_frame_id));
        }
        if topic.ends_with("/lidar") {
            let points = cloud_points(&PointCloud::decode(&msg.data[..])?, &topic);
            clouds.entry(topic).or_default().push(CloudMsg { t_ns: msg.log_time, points });
        }
    }
    let names: Vec<String> =
        scn.traffic.vehicles.iter().filter(|v| v.is_cav).map(|v| v.name.clone()).collect();
    let mut want: Vec<(String, &str)> = vec![
        ("/tf".into(), "foxglove.FrameTransform"),
        ("/vehicles".into(), "foxglove.SceneUpdate"),
        ("/static".into(), "foxglove.SceneUpdate"),
        ("/links".into(), "foxglove.SceneUpdate"),
        ("/channel/events".into(), "foxglove.Log"),
    ];
    want.extend(names.iter().map(|n| (format!("/cav/{n}/lidar"), "foxglove.PointCloud")));
    for (topic, schema) in &want {
        assert_eq!(schemas.get(topic).map(String::as_str), Some(*schema), "seed {seed}: {topic}");
    }
    // Every cloud's frame is placed: world -> cav/<name>/base -> cav/<name>/lidar.
    for n in &names {
        let (base, lidar) = (format!("cav/{n}/base"), format!("cav/{n}/lidar"));
        assert!(tf_edges.contains(&("world".into(), base.clone())), "no world -> {base}");
        assert!(tf_edges.contains(&(base.clone(), lidar.clone())), "no {base} -> {lidar}");
    }

    let csv_names = cav_names(&out_dir)?;
    let rows = read_csv(&out_dir.join("lidar.csv"))?;
    let total: usize = clouds.values().map(Vec::len).sum();
    assert_eq!(total, rows.len(), "seed {seed}: point-cloud messages vs lidar.csv rows");
    let mut next: BTreeMap<String, usize> = BTreeMap::new();
    for r in &rows {
        let name = csv_names.get(&field::<usize>(r, "cav")?).ok_or("lidar.csv: unknown cav")?;
        let topic = format!("/cav/{name}/lidar");
        let k = next.entry(topic.clone()).or_default();
        let msg = clouds.get(&topic).and_then(|c| c.get(*k)).ok_or("missing cloud message")?;
        *k += 1;
        let t_s: f64 = field(r, "t_s")?;
        let dt_s = (msg.t_ns as f64 * 1e-9 - t_s).abs();
        assert!(dt_s <= 1e-6, "seed {seed}: {topic} message {k} at {} ns vs {t_s} s", msg.t_ns);
        assert_eq!(msg.points, field::<usize>(r, "points")?, "seed {seed}: {topic} at {t_s} s");
    }
    assert_eq!(counts["/static"], 1, "the static scene once");
    // The same run recorded again gives the same bytes (no wall-clock time in the file).
    let again = dir.path().join("again.mcap");
    run_into(&scn, seed, &dir.path().join("out2"), Some(again.clone()))?;
    assert!(std::fs::read(&again)? == bytes, "seed {seed}: two recordings of one run differ");
    Ok(())
}

#[test]
fn written_config_revalidates_with_provenance() -> TestResult {
    let scn = shortened(&bundled("intersection.toml"), 1.0, &[])?;
    let dir = tempfile::tempdir()?;
    run_into(&scn, 3, dir.path(), None)?;
    let text = std::fs::read_to_string(dir.path().join("config.toml"))?;
    let again = parse_scenario(&text, "config.toml")?;
    assert_eq!(resolved_toml(&again), resolved_toml(&scn), "config.toml resolves differently");
    let table: toml::Table = toml::from_str(&text)?;
    let prov = table.get("provenance").and_then(|p| p.as_table()).ok_or("no [provenance]")?;
    let rev = prov.get("git_rev").and_then(|v| v.as_str()).ok_or("no git_rev")?;
    assert!(!rev.is_empty(), "empty git_rev");
    let hash = prov.get("scenario_sha256_16").and_then(|v| v.as_str()).ok_or("no hash")?;
    assert_eq!(hash, slammot::provenance::scenario_hash(&scn), "scenario_sha256_16");
    assert_eq!(hash.len(), 16, "scenario_sha256_16 '{hash}'");
    assert_eq!(prov.get("run_seed").and_then(|v| v.as_integer()), Some(3));
    Ok(())
}
