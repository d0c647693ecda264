//! Sweep engine end to end with a fake deterministic runner: expansion, errors, determinism
//! across `jobs`, shards + merge, interruption and resume, failed runs.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use slammot::sweep::{
    apply_overrides, execute, merge, parse_shard, parse_sweep, scenario_hash, ExecOptions, Metrics,
    RunSpec, Runner, Shard, SweepError, SweepPlan, SweepSummary,
};

const SCENARIO: &str = r#"name = "t-junction"
[channel.phy]
mcs = 1
[traffic]
density = 0.5

[sweep]
seeds = { first = 1, count = 3 }
preset = ["slammot", "ce-c-slammot"]

[sweep.presets.slammot]
"perception.policy" = "none"

[sweep.presets.ce-c-slammot]
"perception.policy" = "ce"
"channel.phy.mcs" = 7

[sweep.grid]
"channel.phy.mcs" = [0, 2, 4]
traffic.density = [0.1, 0.2]
"#;

fn parse_doc(src: &str) -> toml::Table {
    match src.parse::<toml::Table>() {
        Ok(t) => t,
        Err(e) => panic!("test scenario does not parse: {e}"),
    }
}

fn plan_of(src: &str) -> Result<SweepPlan, SweepError> {
    let doc = parse_doc(src);
    let sweep = doc.get("sweep").and_then(|v| v.as_table()).cloned().unwrap_or_default();
    let spec = parse_sweep(&sweep, "t.toml", src)?;
    spec.plan("t-junction", &scenario_hash(&doc))
}

fn plan() -> SweepPlan {
    match plan_of(SCENARIO) {
        Ok(p) => p,
        Err(e) => panic!("test sweep does not expand: {e}"),
    }
}

fn spec_err(src: &str) -> String {
    match plan_of(src) {
        Ok(p) => format!("unexpectedly valid: {} runs", p.runs.len()),
        Err(e) => e.to_string(),
    }
}

/// Numeric value of an override (strings count their length), 0 when absent.
fn num(spec: &RunSpec, path: &str) -> f64 {
    match spec.overrides.iter().find(|(p, _)| p == path).map(|(_, v)| v) {
        Some(toml::Value::Integer(i)) => *i as f64,
        Some(toml::Value::Float(x)) => *x,
        Some(toml::Value::String(s)) => s.len() as f64,
        _ => 0.0,
    }
}

/// Fake runner: metrics are a deterministic function of the spec with some float work;
/// `fail` selects runs that return an error, `panic` runs that panic; `cancel_after` raises the
/// cancel flag once that many runs were called (an interruption after k runs).
#[derive(Default)]
struct FakeRunner {
    calls: AtomicUsize,
    fail: Option<fn(&RunSpec) -> bool>,
    panic: Option<fn(&RunSpec) -> bool>,
    cancel_after: Option<(usize, Arc<AtomicBool>)>,
    perturb: f64,
}

impl Runner for FakeRunner {
    fn run(&self, spec: &RunSpec, run_dir: &Path) -> Result<Metrics, String> {
        let n = self.calls.fetch_add(1, Ordering::SeqCst) + 1;
        if let Some((k, flag)) = &self.cancel_after {
            if n >= *k {
                flag.store(true, Ordering::SeqCst);
            }
        }
        if self.fail.is_some_and(|f| f(spec)) {
            return Err(format!("configured failure (seed {})", spec.seed));
        }
        if self.panic.is_some_and(|f| f(spec)) {
            panic!("configured panic (seed {})", spec.seed);
        }
        let (mcs, density) = (num(spec, "channel.phy.mcs"), num(spec, "traffic.density"));
        let mut x = spec.seed as f64 * 0.37 + mcs * 0.11 + density + self.perturb;
        let mut acc = 0.0;
        for i in 0..2000 {
            x = (x * 1.0001 + 0.1).sin() + 0.5 * (x * 0.7).cos();
            acc += x / (i + 1) as f64;
        }
        std::fs::write(run_dir.join("frames.csv"), format!("x\n{x}\n"))
            .map_err(|e| e.to_string())?;
        let mut m = Metrics::new();
        m.insert("score", acc);
        m.insert("bytes_sent", (mcs as i64 + 1) * 1000 + spec.seed as i64);
        if num(spec, "perception.policy") == 2.0 {
            m.insert("ce_ratio", 0.1 + 0.2 * density);
        }
        m.insert("policy_text", spec.labels.get("preset").cloned().unwrap_or_default());
        Ok(m)
    }
}

fn opts(jobs: usize) -> ExecOptions {
    ExecOptions { jobs, ..ExecOptions::default() }
}

fn run(plan: &SweepPlan, runner: &FakeRunner, out: &Path, o: &ExecOptions) -> SweepSummary {
    match execute(plan, runner, out, o) {
        Ok(s) => s,
        Err(e) => panic!("sweep failed: {e}"),
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap_or_else(|e| panic!("no temp dir: {e}"))
}

#[test]
fn expansion_order_counts_and_presets_before_grid() {
    let plan = plan();
    assert_eq!(plan.runs.len(), 2 * 3 * 2 * 3);
    assert_eq!(plan.label_columns, ["preset", "channel.phy.mcs", "traffic.density"]);
    let key = |r: &RunSpec| {
        let l = |c: &str| r.labels.get(c).cloned().unwrap_or_default();
        format!("{}/{}/{}/{}", l("preset"), l("channel.phy.mcs"), l("traffic.density"), r.seed)
    };
    let keys: Vec<String> = plan.runs.iter().map(key).collect();
    assert_eq!(keys[0], "slammot/0/0.1/1");
    assert_eq!(keys[1], "slammot/0/0.1/2", "seeds are innermost");
    assert_eq!(keys[3], "slammot/0/0.2/1", "last grid axis next");
    assert_eq!(keys[6], "slammot/2/0.1/1", "first grid axis slower");
    assert_eq!(keys[18], "ce-c-slammot/0/0.1/1", "presets outermost");
    assert!(plan.runs.iter().enumerate().all(|(i, r)| r.index == i));
    // The preset sets mcs = 7, the grid value applied after it wins.
    let ce = &plan.runs[18];
    let mut base = parse_doc(SCENARIO);
    base.remove("sweep");
    assert!(apply_overrides(&mut base, &ce.overrides).is_ok());
    let mcs = base.get("channel").and_then(|c| c.get("phy")).and_then(|p| p.get("mcs"));
    assert_eq!(mcs, Some(&toml::Value::Integer(0)));
    let policy = base.get("perception").and_then(|p| p.get("policy"));
    assert_eq!(policy.and_then(|v| v.as_str()), Some("ce"));
    // Run ids are unique, readable and independent of the run index.
    assert!(ce.run_id.starts_with("ce-c-slammot_mcs-0_density-0.1_s1_"), "{}", ce.run_id);
    assert_eq!(plan_of(SCENARIO).ok().map(|p| p.runs[18].run_id.clone()), Some(ce.run_id.clone()));
}

const SERIES: &str = r#"[sweep]
seeds = [5, 6]
[sweep.presets.ce]
"perception.policy" = "ce"
[[sweep.series]]
name = "no-sharing"
overrides = { "perception.policy" = "none" }
[[sweep.series]]
name = "ce-c-slammot"
preset = "ce"
axes = { "perception.ce.budget_bytes" = [1000, 2000] }
[[sweep.series]]
name = "where2comm"
overrides = { "perception.policy" = "w2c" }
[sweep.series.axes]
"perception.w2c.threshold" = [0.1, 0.3, 0.5]
[sweep.grid]
"channel.phy.mcs" = [0, 4]
[[sweep.zip]]
"channel.range_m" = [50.0, 70.0]
"channel.tx_power_dbm" = [20, 23]
"#;

#[test]
fn series_give_each_policy_its_own_budget_knob() {
    let plan = plan_of(SERIES).unwrap_or_else(|e| panic!("{e}"));
    // (1 + 2 + 3) series configurations x 2 mcs x 2 zip entries x 2 seeds.
    assert_eq!(plan.runs.len(), 6 * 2 * 2 * 2);
    assert_eq!(
        plan.label_columns,
        [
            "series",
            "perception.ce.budget_bytes",
            "perception.w2c.threshold",
            "channel.phy.mcs",
            "channel.range_m",
            "channel.tx_power_dbm"
        ]
    );
    let ce: Vec<&RunSpec> =
        plan.runs.iter().filter(|r| r.labels["series"] == "ce-c-slammot").collect();
    assert_eq!(ce.len(), 2 * 8);
    assert!(ce.iter().all(|r| !r.labels.contains_key("perception.w2c.threshold")));
    assert_eq!(ce[0].labels["perception.ce.budget_bytes"], "1000");
    assert_eq!(ce[8].labels["perception.ce.budget_bytes"], "2000");
    // Zip lists advance together: range 50 goes with 20 dBm, 70 with 23 dBm, never crossed.
    for r in &plan.runs {
        let pair =
            (r.labels["channel.range_m"].as_str(), r.labels["channel.tx_power_dbm"].as_str());
        assert!(pair == ("50.0", "20") || pair == ("70.0", "23"), "{pair:?} in {}", r.run_id);
    }
    let first = &plan.runs[0];
    assert_eq!((first.labels["series"].as_str(), first.seed), ("no-sharing", 5));
    assert_eq!(first.overrides[0], ("perception.policy".to_string(), "none".into()));
}

#[test]
fn bad_sweep_tables_name_file_line_column_and_key() {
    let cases: &[(&str, &str)] = &[
        ("[sweep]\nseeds = [1]\ngrids = 3\n", "t.toml:3:1: key 'sweep.grids': unknown key"),
        (
            "[sweep]\n[sweep.grid]\n\"channel.phy.mcs\" = []\n",
            "t.toml:3:1: key 'sweep.grid.channel.phy.mcs': empty list",
        ),
        ("[sweep]\nseeds = []\n", "t.toml:2:1: key 'sweep.seeds': empty list"),
        ("[sweep]\nseeds = [1, -2]\n", "t.toml:2:13: key 'sweep.seeds[1]': a seed must be"),
        ("[sweep]\nseeds = { first = 1 }\n", "key 'sweep.seeds': a seed range needs `count`"),
        (
            "[sweep]\n[sweep.grid]\na.b = [1, 1]\n",
            "t.toml:3:11: key 'sweep.grid.a.b[1]': duplicate value 1",
        ),
        (
            "[sweep]\n[sweep.grid]\nx = 3\n",
            "t.toml:3:1: key 'sweep.grid.x': expected a list of values",
        ),
        (
            "[sweep]\npreset = [\"nope\"]\n[sweep.presets.a]\nx = 1\n",
            "t.toml:2:11: key 'sweep.preset[0]': no preset 'nope' in [sweep.presets] nor among the \
             paper's systems; defined: a, slammot, c-slammot, ce-1, ce-2, ce-c-slammot",
        ),
        ("[sweep]\npresets = [\"a\"]\n", "key 'sweep.presets': `presets` holds the preset tables"),
        (
            "[sweep]\n[[sweep.series]]\nname = \"a\"\nbudget = 3\n",
            "t.toml:4:1: key 'sweep.series[0].budget': unknown key; the keys of a series are",
        ),
        (
            "[sweep]\n[[sweep.zip]]\na = [1, 2]\nb = [1]\n",
            "t.toml:4:1: key 'sweep.zip[0].b': list has 1 values but 'a' has 2",
        ),
        (
            "[sweep]\n[sweep.grid]\na = [1]\n[[sweep.zip]]\na = [2]\n",
            "t.toml:5:1: key 'sweep.zip[0].a': 'a' is swept twice",
        ),
    ];
    for (src, want) in cases {
        let got = spec_err(src);
        assert!(got.contains(want), "source:\n{src}\nwant: {want}\ngot:  {got}");
    }
}

#[test]
fn bad_shards_are_rejected_with_the_rule() {
    for text in ["0/8", "9/8", "1/0", "8", "x/8"] {
        let msg = parse_shard(text).map(|s| s.to_string()).unwrap_or_else(|e| e.to_string());
        assert!(msg.starts_with(&format!("bad shard '{text}'")), "{text}: {msg}");
    }
    assert_eq!(parse_shard("3/8").ok(), Some(Shard { k: 3, n: 8 }));
}

#[test]
fn jobs_do_not_change_results() {
    let plan = plan();
    let mut tables = Vec::new();
    for jobs in [1, 2, 4] {
        let dir = tmp();
        let runner = FakeRunner::default();
        let s = run(&plan, &runner, dir.path(), &opts(jobs));
        assert_eq!((s.executed, s.ok, runner.calls.load(Ordering::SeqCst)), (36, 36, 36));
        tables.push((jobs, read(&s.results_csv)));
    }
    for (jobs, t) in &tables[1..] {
        assert!(*t == tables[0].1, "results.csv with jobs={jobs} differs from jobs=1");
    }
    let header = tables[0].1.lines().next().unwrap_or_default().to_string();
    assert_eq!(
        header,
        "schema_version,run_index,run_id,scenario,scenario_hash,seed,status,error,preset,\
         channel.phy.mcs,traffic.density,score,bytes_sent,policy_text,ce_ratio"
    );
    assert_eq!(tables[0].1.lines().count(), 37);
}

fn sweep_dir(plan: &SweepPlan, shard: Option<Shard>) -> (tempfile::TempDir, SweepSummary) {
    let dir = tmp();
    let o = ExecOptions { jobs: 2, shard, ..ExecOptions::default() };
    let s = run(plan, &FakeRunner::default(), dir.path(), &o);
    (dir, s)
}

#[test]
fn merged_shards_equal_the_unsplit_sweep() {
    let plan = plan();
    let (whole, _) = sweep_dir(&plan, None);
    let want = read(&whole.path().join("results.csv"));
    for n in [2, 3, 5] {
        let shards: Vec<_> = (1..=n).map(|k| sweep_dir(&plan, Some(Shard { k, n }))).collect();
        let total: usize = shards.iter().map(|(_, s)| s.selected).sum();
        assert_eq!(total, 36, "shards of {n} must partition the runs");
        let dirs: Vec<PathBuf> = shards.iter().map(|(d, _)| d.path().to_path_buf()).collect();
        let out = tmp();
        let m = merge(&dirs, out.path()).unwrap_or_else(|e| panic!("merge of {n} shards: {e}"));
        assert_eq!((m.runs, m.ok, m.failed), (36, 36, 0));
        assert!(read(&m.results_csv) == want, "merged {n} shards differ from the unsplit sweep");
        let manifests =
            (read(&out.path().join("sweep.json")), read(&whole.path().join("sweep.json")));
        assert!(manifests.0 == manifests.1, "merged sweep.json differs");
    }
}

#[test]
fn merge_reports_missing_conflicting_and_foreign_shards() {
    let plan = plan();
    let (a, _) = sweep_dir(&plan, Some(Shard { k: 1, n: 2 }));
    let out = tmp();
    let msg = merge(&[a.path().to_path_buf()], out.path())
        .map(|_| String::new())
        .unwrap_or_else(|e| e.to_string());
    assert!(msg.contains("18 of 36 runs have no result") && msg.contains("(shard 2/2)"), "{msg}");

    let (whole, _) = sweep_dir(&plan, None);
    let other = tmp();
    let perturbed = FakeRunner { perturb: 1e-3, ..FakeRunner::default() };
    run(&plan, &perturbed, other.path(), &opts(2));
    let dirs = [whole.path().to_path_buf(), other.path().to_path_buf()];
    let msg = merge(&dirs, out.path()).map(|_| String::new()).unwrap_or_else(|e| e.to_string());
    assert!(msg.contains("has different results in"), "{msg}");

    let changed = plan_of(&SCENARIO.replace("density = 0.5", "density = 0.6"))
        .unwrap_or_else(|e| panic!("{e}"));
    let (b, _) = sweep_dir(&changed, Some(Shard { k: 2, n: 2 }));
    let dirs = [a.path().to_path_buf(), b.path().to_path_buf()];
    let msg = merge(&dirs, out.path()).map(|_| String::new()).unwrap_or_else(|e| e.to_string());
    assert!(msg.contains("shards of different scenarios cannot be merged"), "{msg}");
}

fn result_files(out: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(out.join("runs")) else {
        return 0;
    };
    entries.flatten().filter(|e| e.path().join("result.json").is_file()).count()
}

#[test]
fn interrupted_sweep_resumes_without_losing_or_redoing_runs() {
    let plan = plan();
    let (whole, _) = sweep_dir(&plan, None);
    let want = read(&whole.path().join("results.csv"));
    let dir = tmp();
    let k = 7;
    let flag = Arc::new(AtomicBool::new(false));
    let first = FakeRunner { cancel_after: Some((k, flag.clone())), ..FakeRunner::default() };
    let o = ExecOptions { jobs: 1, cancel: Some(flag), ..ExecOptions::default() };
    match execute(&plan, &first, dir.path(), &o) {
        Err(SweepError::Interrupted { finished, remaining }) => {
            assert_eq!((finished, remaining), (k, 36 - k))
        }
        other => panic!("expected an interruption, got {other:?}"),
    }
    assert_eq!(result_files(dir.path()), k);
    assert!(!dir.path().join("results.csv").exists(), "no table for an unfinished sweep");
    // A process killed inside run k+1 leaves a partial run folder and maybe a temporary record.
    let next = run_dir_of(dir.path(), &plan.runs[k]);
    std::fs::create_dir_all(&next).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(next.join("result.json.tmp"), "{\"trunc").unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(next.join("partial.bin"), "x").unwrap_or_else(|e| panic!("{e}"));

    let second = FakeRunner::default();
    let s = run(&plan, &second, dir.path(), &opts(2));
    assert_eq!(second.calls.load(Ordering::SeqCst), 36 - k, "finished runs must be skipped");
    assert_eq!((s.skipped, s.executed), (k, 36 - k));
    assert!(read(&s.results_csv) == want, "resumed results.csv differs from the uninterrupted one");
    assert!(!next.join("partial.bin").exists(), "leftovers of a killed run must be cleaned");

    let third = FakeRunner::default();
    let s = run(&plan, &third, dir.path(), &opts(2));
    assert_eq!((third.calls.load(Ordering::SeqCst), s.skipped), (0, 36));
    assert!(read(&s.results_csv) == want);
}

fn run_dir_of(out: &Path, spec: &RunSpec) -> PathBuf {
    out.join("runs").join(&spec.run_id)
}

#[test]
fn a_changed_base_scenario_reruns_everything() {
    let dir = tmp();
    run(&plan(), &FakeRunner::default(), dir.path(), &opts(2));
    let changed = plan_of(&SCENARIO.replace("density = 0.5", "density = 0.6"))
        .unwrap_or_else(|e| panic!("{e}"));
    let runner = FakeRunner::default();
    let s = run(&changed, &runner, dir.path(), &opts(2));
    assert_eq!((runner.calls.load(Ordering::SeqCst), s.skipped), (36, 0));
}

fn fails(spec: &RunSpec) -> bool {
    spec.seed == 2
        && spec.labels.get("channel.phy.mcs").is_some_and(|m| m == "4")
        && spec.labels.get("preset").is_some_and(|p| p == "slammot")
        && spec.labels.get("traffic.density").is_some_and(|d| d == "0.1")
}

fn panics(spec: &RunSpec) -> bool {
    spec.index == 20
}

#[test]
fn failed_runs_are_recorded_and_the_rest_complete() {
    let plan = plan();
    let dir = tmp();
    let runner = FakeRunner { fail: Some(fails), panic: Some(panics), ..FakeRunner::default() };
    let s = run(&plan, &runner, dir.path(), &opts(2));
    assert_eq!((s.ok, s.failures.len(), runner.calls.load(Ordering::SeqCst)), (34, 2, 36));
    let failed_idx: Vec<usize> = s.failures.iter().map(|f| f.index).collect();
    let want_fail = plan.runs.iter().find(|r| fails(r)).map(|r| r.index).unwrap_or(usize::MAX);
    assert_eq!(failed_idx, [want_fail, 20]);
    assert_eq!(s.failures[0].error, "configured failure (seed 2)");
    assert_eq!(
        s.failures[1].error,
        format!("panic: configured panic (seed {})", plan.runs[20].seed)
    );
    let table = read(&s.results_csv);
    let row = table.lines().nth(want_fail + 1).unwrap_or_default();
    assert!(row.contains(",2,failed,configured failure (seed 2),slammot,4,0.1,,,,"), "{row}");
    assert_eq!(table.matches(",ok,,").count(), 34);

    // Failed runs count as finished on a rerun, unless asked to retry them.
    let again = FakeRunner::default();
    run(&plan, &again, dir.path(), &opts(2));
    assert_eq!(again.calls.load(Ordering::SeqCst), 0);
    let retry = FakeRunner::default();
    let o = ExecOptions { jobs: 2, retry_failed: true, ..ExecOptions::default() };
    let s = run(&plan, &retry, dir.path(), &o);
    assert_eq!((retry.calls.load(Ordering::SeqCst), s.ok), (2, 36));
}

/// A runner whose runs of one seed form a group: records each group call and the runs in it, and
/// runs a group's runs one after the other.
struct GroupedRunner {
    inner: FakeRunner,
    events: std::sync::Mutex<Vec<String>>,
}

impl GroupedRunner {
    fn log(&self, e: String) {
        self.events.lock().unwrap_or_else(|e| e.into_inner()).push(e);
    }
}

impl Runner for GroupedRunner {
    fn run(&self, spec: &RunSpec, run_dir: &Path) -> Result<Metrics, String> {
        self.log(format!("run s{}", spec.seed));
        self.inner.run(spec, run_dir)
    }

    fn group_key(&self, spec: &RunSpec) -> Option<String> {
        Some(format!("s{}", spec.seed))
    }

    fn run_group(&self, runs: &[(&RunSpec, PathBuf)]) -> Vec<Result<Metrics, String>> {
        let key = runs.first().map(|(s, _)| format!("s{}", s.seed)).unwrap_or_default();
        self.log(format!("start {key}"));
        let out = runs.iter().map(|(spec, dir)| self.run(spec, dir)).collect();
        self.log(format!("done {key}"));
        out
    }
}

#[test]
fn grouped_runs_give_the_ungrouped_table_and_groups_run_one_at_a_time() {
    let plan = plan();
    let (whole, _) = sweep_dir(&plan, None);
    let want = read(&whole.path().join("results.csv"));
    let dir = tmp();
    let grouped = GroupedRunner { inner: FakeRunner::default(), events: Default::default() };
    let s = execute(&plan, &grouped, dir.path(), &opts(2)).unwrap_or_else(|e| panic!("{e}"));
    assert!(read(&s.results_csv) == want, "grouped results.csv differs from the ungrouped one");
    let events = grouped.events.into_inner().unwrap_or_else(|e| e.into_inner());
    // One call per group; only that group's runs inside it; every run in some group.
    let mut groups = std::collections::BTreeSet::new();
    let mut current: Option<&str> = None;
    let mut runs = 0;
    for e in &events {
        match e.split_once(' ') {
            Some(("start", k)) => {
                assert!(
                    current.is_none() && groups.insert(k),
                    "group {k} again or nested: {events:?}"
                );
                current = Some(k);
            }
            Some(("run", k)) => {
                assert_eq!(current, Some(k), "run outside its group: {events:?}");
                runs += 1;
            }
            Some(("done", k)) => {
                assert_eq!(current.take(), Some(k), "{events:?}");
            }
            _ => panic!("unexpected event {e}"),
        }
    }
    let seeds: std::collections::BTreeSet<u64> = plan.runs.iter().map(|r| r.seed).collect();
    assert_eq!((groups.len(), runs), (seeds.len(), plan.runs.len()), "{events:?}");
}
