//! A table's rows from its sweeps' results.csv files, its tidy CSV and Markdown, and plots.

use super::published::{self, PublishedRow};
use super::spec::TableSpec;
use super::TablesError;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One of our values beside the paper's counterpart.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    pub scene: String,
    /// Our series.
    pub method: String,
    /// `channel.model` of the runs.
    pub radio: String,
    /// The paper's method it is the counterpart of (empty: none).
    pub counterpart: String,
    /// The paper's metric name.
    pub metric: String,
    /// Our result column.
    pub column: String,
    /// Mean over the seeds that reported it; `None`: no run reported it.
    pub ours: Option<f64>,
    /// Runs that reported it.
    pub runs: usize,
    /// The paper's value for the same scene (Tables 3, 5-7), on the ideal radio only.
    pub paper: Option<f64>,
}

/// A whole table: our rows and the paper's published rows.
#[derive(Debug, Clone, PartialEq)]
pub struct TableReport {
    pub number: u8,
    pub rows: Vec<TableRow>,
    pub published: Vec<PublishedRow>,
}

/// `(series, radio, column) -> values over seeds` of one results.csv.
type Values = BTreeMap<(String, String, String), Vec<f64>>;

fn read_results(path: &Path) -> Result<(Values, Vec<String>), TablesError> {
    let bad = |e: csv::Error| super::input(path, e);
    let mut r = csv::Reader::from_path(path).map_err(bad)?;
    let header = r.headers().map_err(bad)?.clone();
    let col = |name: &str| header.iter().position(|h| h == name);
    let (series_col, radio_col) = (col("series"), col("channel.model"));
    let mut out = Values::new();
    let mut radios = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(bad)?;
        let series = series_col.and_then(|i| rec.get(i)).unwrap_or_default().to_string();
        let radio = radio_col.and_then(|i| rec.get(i)).unwrap_or_default().to_string();
        if !radios.contains(&radio) {
            radios.push(radio.clone());
        }
        for (h, v) in header.iter().zip(rec.iter()) {
            if let Ok(x) = v.parse::<f64>() {
                if x.is_finite() {
                    let key = (series.clone(), radio.clone(), h.to_string());
                    out.entry(key).or_default().push(x);
                }
            }
        }
    }
    Ok((out, radios))
}

/// The rows of `spec` from `(scene, results.csv)` pairs.
pub fn collect(
    spec: &TableSpec,
    results: &[(String, PathBuf)],
) -> Result<TableReport, TablesError> {
    let published = published::parse(published::source(spec.number).unwrap_or_default());
    let mut rows = Vec::new();
    for (scene, csv) in results {
        let (values, radios) = read_results(csv)?;
        for radio in &radios {
            let paper_scene = published::paper_scene(scene)
                .filter(|_| spec.same_scenes && radio.as_str() == "ideal");
            for s in &spec.series {
                for m in &spec.metrics {
                    let column = m.ours.replace("{p}", &s.prefix);
                    let got = values.get(&(s.name.clone(), radio.clone(), column.clone()));
                    let runs = got.map_or(0, Vec::len);
                    let ours = got
                        .filter(|v| !v.is_empty())
                        .map(|v| v.iter().sum::<f64>() / v.len() as f64);
                    let paper = match (&paper_scene, &s.paper) {
                        (Some(ps), Some((method, keys))) => {
                            let keys: Vec<(&str, &str)> =
                                keys.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
                            published::lookup(&published, ps, method, &keys, m.paper)
                        }
                        _ => None,
                    };
                    rows.push(TableRow {
                        scene: scene.clone(),
                        method: s.name.clone(),
                        radio: radio.clone(),
                        counterpart: s.paper.as_ref().map(|(m, _)| m.clone()).unwrap_or_default(),
                        metric: m.paper.to_string(),
                        column,
                        ours,
                        runs,
                        paper,
                    });
                }
            }
        }
    }
    Ok(TableReport { number: spec.number, rows, published })
}

fn cell(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.3}"))
}

impl TableReport {
    /// The tidy CSV: one row per (scene, method, metric), ours and the paper's.
    pub fn csv(&self) -> String {
        let mut s =
            String::from("table,scene,method,radio,counterpart,metric,column,ours,runs,paper\n");
        for r in &self.rows {
            let f = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
            let _ = writeln!(
                s,
                "{},{},\"{}\",{},\"{}\",{},{},{},{},{}",
                self.number,
                r.scene,
                r.method,
                r.radio,
                r.counterpart,
                r.metric,
                r.column,
                f(r.ours),
                r.runs,
                f(r.paper)
            );
        }
        s
    }

    /// Markdown: ours (with the paper's value beside each where it has the scene), then the
    /// paper's own rows.
    pub fn markdown(&self, spec: &TableSpec) -> String {
        let mut s =
            format!("# Table {}: {}\n\n## Ours (simulated scenes)\n\n", spec.number, spec.title);
        let metrics: Vec<String> = spec.metrics.iter().map(|m| m.ours.clone()).collect();
        s.push_str("| scene | method | radio | paper's counterpart |");
        for m in &spec.metrics {
            let _ = write!(s, " {} |", m.ours.replace("{p}", ""));
            if spec.same_scenes {
                let _ = write!(s, " paper |");
            }
        }
        let per = if spec.same_scenes { 2 } else { 1 };
        let _ = writeln!(s, "\n|---|---|---|---|{}", "---|".repeat(per * metrics.len()));
        let mut radios: Vec<&str> = Vec::new();
        for r in &self.rows {
            if !radios.contains(&r.radio.as_str()) {
                radios.push(&r.radio);
            }
        }
        let mut keyed: BTreeMap<(usize, usize, usize), Vec<&TableRow>> = BTreeMap::new();
        let scene_order: Vec<&String> = {
            let mut v: Vec<&String> = Vec::new();
            for r in &self.rows {
                if !v.contains(&&r.scene) {
                    v.push(&r.scene);
                }
            }
            v
        };
        for r in &self.rows {
            let si = scene_order.iter().position(|x| **x == r.scene).unwrap_or(0);
            let mi = spec.series.iter().position(|x| x.name == r.method).unwrap_or(0);
            let ri = radios.iter().position(|x| *x == r.radio).unwrap_or(0);
            keyed.entry((si, mi, ri)).or_default().push(r);
        }
        for ((si, mi, ri), rs) in &keyed {
            let radio = radios[*ri];
            let counterpart = spec.series[*mi].paper.as_ref().map_or("", |(m, _)| m.as_str());
            let name = &spec.series[*mi].name;
            let _ = write!(s, "| {} | {name} | {radio} | {counterpart} |", scene_order[*si]);
            for r in rs {
                let _ = write!(s, " {} |", cell(r.ours));
                if spec.same_scenes {
                    let _ = write!(s, " {} |", cell(r.paper));
                }
            }
            s.push('\n');
        }
        s.push_str("\n## The paper's (its datasets and learned networks)\n\n");
        s.push_str(&published_markdown(&self.published));
        s
    }

    /// Writes `tableN.csv` and `tableN.md` under `out`.
    pub fn write(&self, spec: &TableSpec, out: &Path) -> Result<(), TablesError> {
        std::fs::create_dir_all(out)?;
        std::fs::write(out.join(format!("table{}.csv", self.number)), self.csv())?;
        std::fs::write(out.join(format!("table{}.md", self.number)), self.markdown(spec))?;
        Ok(())
    }
}

/// The paper's rows pivoted: one line per (scene, method, other keys), one column per metric.
fn published_markdown(rows: &[PublishedRow]) -> String {
    let mut metrics: Vec<&str> = Vec::new();
    let mut keys: Vec<&str> = Vec::new();
    for r in rows {
        if !metrics.contains(&r.metric.as_str()) {
            metrics.push(&r.metric);
        }
        for k in r.keys.keys() {
            if !keys.contains(&k.as_str()) {
                keys.push(k);
            }
        }
    }
    let mut lines: Vec<(Vec<String>, BTreeMap<&str, f64>)> = Vec::new();
    for r in rows {
        let mut id = vec![r.scene.clone(), r.method.clone()];
        id.extend(keys.iter().map(|k| r.keys.get(*k).cloned().unwrap_or_default()));
        match lines.iter_mut().find(|(i, _)| *i == id) {
            Some((_, m)) => {
                m.insert(&r.metric, r.value);
            }
            None => lines.push((id, BTreeMap::from([(r.metric.as_str(), r.value)]))),
        }
    }
    let mut s = format!("| scene | method | {} |", keys.join(" | "));
    if keys.is_empty() {
        s = "| scene | method |".to_string();
    }
    for m in &metrics {
        let _ = write!(s, " {m} |");
    }
    let _ = writeln!(s, "\n|{}", "---|".repeat(2 + keys.len() + metrics.len()));
    for (id, m) in &lines {
        let _ = write!(s, "| {} |", id.join(" | "));
        for k in &metrics {
            let _ = write!(s, " {} |", cell(m.get(k).copied()));
        }
        s.push('\n');
    }
    s
}

/// The radios of a results file, in order of first appearance; `None` when it has no
/// `channel.model` column (then one plot takes every row).
fn radios(csv: &Path) -> Result<Option<Vec<String>>, String> {
    let mut rdr = csv::Reader::from_path(csv).map_err(|e| e.to_string())?;
    let headers = rdr.headers().map_err(|e| e.to_string())?;
    let Some(col) = headers.iter().position(|c| c == "channel.model") else { return Ok(None) };
    let mut out: Vec<String> = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| e.to_string())?;
        if let Some(r) = rec.get(col).filter(|r| !out.iter().any(|o| o == r)) {
            out.push(r.to_string());
        }
    }
    Ok(Some(out))
}

/// The x column of a radio's plot: on the ideal radio what was offered (it is all delivered),
/// on a real one what reached the ego (`commvol_ego_log2` -> `commvol_ego_delivered_log2`).
fn x_for_radio(x: &str, radio: &str) -> String {
    match (radio, x.strip_suffix("_log2")) {
        ("ideal", _) | (_, None) => x.to_string(),
        (_, Some(stem)) if stem.ends_with("_delivered") => x.to_string(),
        (_, Some(stem)) => format!("{stem}_delivered_log2"),
    }
}

/// The trade-off plots of a scene (Tables 4 and 6): each y against the x column, one line per
/// series, one plot per radio (`table{N}_{scene}_{y}_{radio}`, the radio's rows written beside
/// it as `.csv`; a file without radios gives `table{N}_{scene}_{y}` over every row); a plot
/// that cannot be drawn is reported and skipped.
pub fn plot(spec: &TableSpec, scene: &str, csv: &Path, out: &Path) {
    let Some((x, ys)) = &spec.plot else { return };
    let radios = match radios(csv) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("table {} {scene}: plots skipped: {}: {e}", spec.number, csv.display());
            return;
        }
    };
    let groups: Vec<Option<String>> = match radios {
        Some(r) => r.into_iter().map(Some).collect(),
        None => vec![None],
    };
    for radio in groups {
        let x = radio.as_deref().map_or_else(|| x.to_string(), |r| x_for_radio(x, r));
        for y in ys {
            let suffix = radio.as_deref().map(|r| format!("_{r}")).unwrap_or_default();
            let stem = out.join(format!("table{}_{scene}_{y}{suffix}", spec.number));
            let source = match &radio {
                None => Ok(csv.to_path_buf()),
                Some(r) => {
                    let rows = PathBuf::from(format!("{}.csv", stem.display()));
                    let filter = BTreeMap::from([("channel.model".to_string(), r.clone())]);
                    slammot_reports::plot::write_filtered_csv(csv, &filter, &rows)
                }
            };
            let drawn = source.and_then(|rows| {
                slammot_reports::plot::plot_from_csv(&rows, &x, y, Some("series"), &stem)
                    .map_err(|e| e.to_string())
            });
            match drawn {
                Ok(files) => {
                    for f in files {
                        println!("plot: {}", f.display());
                    }
                }
                Err(e) => {
                    eprintln!("table {} {scene}{suffix}: plot of {y} skipped: {e}", spec.number)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tables::spec::table;

    #[test]
    fn a_real_radio_is_plotted_against_the_delivered_bytes() {
        assert_eq!(x_for_radio("commvol_ego_log2", "ideal"), "commvol_ego_log2");
        assert_eq!(x_for_radio("commvol_ego_log2", "80211p"), "commvol_ego_delivered_log2");
        assert_eq!(
            x_for_radio("commvol_ego_delivered_log2", "80211p"),
            "commvol_ego_delivered_log2"
        );
        assert_eq!(x_for_radio("budget", "80211p"), "budget");
    }

    #[test]
    fn a_results_file_without_radios_gives_one_plot_over_every_row() {
        let dir = tempfile::tempdir().expect("tmp");
        let csv = dir.path().join("results.csv");
        std::fs::write(
            &csv,
            "series,commvol_ego_log2,ap_50,mota,track_ego_ate_rmse_m\n\
             ce 0.1,14,0.8,0.9,0.03\n\
             full,23,0.75,0.85,0.02\n",
        )
        .expect("write");
        plot(&table(6).expect("table 6"), "intersection", &csv, dir.path());
        for y in ["ap_50", "mota", "track_ego_ate_rmse_m"] {
            let png = dir.path().join(format!("table6_intersection_{y}.png"));
            assert!(png.exists(), "{}", png.display());
        }
    }

    #[test]
    fn trade_off_plots_are_drawn_per_radio_from_that_radio_s_rows() {
        let dir = tempfile::tempdir().expect("tmp");
        let csv = dir.path().join("results.csv");
        std::fs::write(
            &csv,
            "series,channel.model,commvol_ego_log2,commvol_ego_delivered_log2,ap_50,mota,track_ego_ate_rmse_m\n\
             ce 0.1,ideal,14,14,0.8,0.9,0.03\n\
             ce 0.1,80211p,14,12,0.7,0.8,0.04\n\
             full,ideal,23,23,0.75,0.85,0.02\n\
             full,80211p,23,2,0.5,0.6,0.05\n",
        )
        .expect("write");
        let spec = table(6).expect("table 6");
        plot(&spec, "intersection", &csv, dir.path());
        for radio in ["ideal", "80211p"] {
            for y in ["ap_50", "mota", "track_ego_ate_rmse_m"] {
                let stem = format!("table6_intersection_{y}_{radio}");
                assert!(dir.path().join(format!("{stem}.png")).exists(), "{stem}.png");
                let rows = std::fs::read_to_string(dir.path().join(format!("{stem}.csv")))
                    .expect("the radio's rows");
                assert_eq!(rows.lines().count(), 3, "{stem}: header and two rows");
                assert!(rows.lines().skip(1).all(|l| l.contains(&format!(",{radio},"))));
            }
        }
    }

    #[test]
    fn rows_average_over_seeds_and_take_the_papers_value_of_the_same_scene() {
        let dir = tempfile::tempdir().expect("tmp");
        let csv = dir.path().join("results.csv");
        std::fs::write(
            &csv,
            "run_index,series,channel.model,odom_ate_mean_m,odom_ate_rmse_m\n\
             0,feature odometry (LeGO-LOAM recipe),ideal,1.0,2.0\n\
             1,feature odometry (LeGO-LOAM recipe),ideal,3.0,\n\
             2,feature odometry (LeGO-LOAM recipe),80211p,5.0,\n",
        )
        .expect("write");
        let spec = table(3).expect("table 3");
        let rep = collect(&spec, &[("t_junction".into(), csv)]).expect("collect");
        let r = &rep.rows[0];
        assert_eq!(
            (r.method.as_str(), r.metric.as_str()),
            ("feature odometry (LeGO-LOAM recipe)", "ate_mean_m")
        );
        assert_eq!((r.ours, r.runs), (Some(2.0), 2));
        let paper =
            published::lookup(&rep.published, "OPV2V t_junction", "LeGO-LOAM", &[], "ate_mean_m");
        assert!(paper.is_some() && r.paper == paper, "{:?} vs {paper:?}", r.paper);
        assert_eq!(rep.rows[1].runs, 1, "an empty cell is not a value");
        // A series no run reported has no value, and says so.
        let missing = rep.rows.iter().find(|r| r.method == "all-raw").expect("row");
        assert_eq!((missing.ours, missing.runs), (None, 0));
        let md = rep.markdown(&spec);
        let line =
            "| t_junction | feature odometry (LeGO-LOAM recipe) | ideal | LeGO-LOAM | 2.000 |";
        assert!(md.contains(line), "{md}");
        // The other radio's rows: their own mean, no paper value (the paper assumes ideal).
        let other = rep.rows.iter().find(|r| r.radio == "80211p").expect("802.11p row");
        assert_eq!((other.ours, other.paper), (Some(5.0), None));
        assert!(md.find("| ideal |") < md.find("| 80211p |"), "radios in the runs' order");
        assert!(md.contains("## The paper's"), "{md}");
        assert!(rep.csv().lines().count() == rep.rows.len() + 1);
    }
}
