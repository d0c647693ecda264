//! What each of the paper's tables sweeps on our scenes, and which of our result columns is the
//! counterpart of which of its metrics. Counterparts are by role (our classical stage in the
//! place of its learned network), named in each series' label; the paper's values come from
//! its datasets (OPV2V, V2V4Real), not from our scenes.

/// One of our systems in a table: a sweep series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Our label (the sweep series' name).
    pub name: String,
    /// The paper's method this is the counterpart of, with the other key columns its row must
    /// match (`pose = perfect`, ...); `None`: no counterpart.
    pub paper: Option<(String, Vec<(String, String)>)>,
    /// Prefix of its result columns for metrics written `{p}...` (the odometry's `odom_` or
    /// the cooperative SLAM's `cslam_`).
    pub prefix: String,
    /// Dotted-path overrides, as TOML literals.
    pub overrides: Vec<(String, String)>,
}

/// One metric column: our result column (`{p}` replaced by the series' prefix) and the
/// paper's metric name.
#[derive(Debug, Clone, PartialEq)]
pub struct Metric {
    pub ours: String,
    pub paper: &'static str,
}

fn metric(ours: &str, paper: &'static str) -> Metric {
    Metric { ours: ours.to_string(), paper }
}

/// One table.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSpec {
    pub number: u8,
    pub title: &'static str,
    /// Bundled scenes it runs on.
    pub scenes: Vec<&'static str>,
    pub series: Vec<Series>,
    pub metrics: Vec<Metric>,
    /// For the trade-off tables: the plot's x column (`commvol_ego_log2`) and y metrics.
    pub plot: Option<(&'static str, Vec<&'static str>)>,
    /// Whether the paper's scenes are ours by name (Tables 3, 5-7); otherwise its values are
    /// printed apart.
    pub same_scenes: bool,
}

const SCENES: [&str; 4] = ["t_junction", "curved_road", "intersection", "turning_junction"];

fn series(name: &str, paper: Option<&str>, prefix: &str, ov: &[(&str, &str)]) -> Series {
    Series {
        name: name.to_string(),
        paper: paper.map(|m| (m.to_string(), Vec::new())),
        prefix: prefix.to_string(),
        overrides: ov.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect(),
    }
}

fn with_keys(mut s: Series, keys: &[(&str, &str)]) -> Series {
    if let Some((_, k)) = &mut s.paper {
        k.extend(keys.iter().map(|(a, b)| (a.to_string(), b.to_string())));
    }
    s
}

/// Place recognition by `pr-top1` with one descriptor.
fn descriptor(name: &str, paper: Option<&str>) -> Series {
    let d = format!("\"{name}\"");
    let ov = [("cslam.policy", "\"pr-top1\""), ("slam.place.descriptor", d.as_str())];
    series(name, paper, "cslam_", &ov)
}

fn table1() -> TableSpec {
    TableSpec {
        number: 1,
        title: "Place recognition (Recall@1, Recall@3, area under the Recall@N curve)",
        scenes: SCENES.to_vec(),
        series: vec![
            descriptor("scan-context", None),
            descriptor("intensity-iris", None),
            descriptor("sequence", Some("SeqVPR")),
        ],
        metrics: vec![
            metric("cslam_pr_recall_at_1", "recall_at_1"),
            metric("cslam_pr_recall_at_3", "recall_at_3"),
            metric("cslam_pr_recall_curve_auc", "auc"),
        ],
        plot: None,
        same_scenes: false,
    }
}

fn features(extractor: &str, matcher: &str, paper: Option<&str>) -> Series {
    let e = format!("\"{extractor}\"");
    let m = format!("\"{matcher}\"");
    let ov = [
        ("cslam.policy", "\"pr-top1\""),
        ("slam.place.descriptor", "\"scan-context\""),
        ("slam.place.local_features", e.as_str()),
        ("cslam.matcher.kind", m.as_str()),
    ];
    series(&format!("{extractor} + {matcher}"), paper, "cslam_", &ov)
}

fn table2() -> TableSpec {
    TableSpec {
        number: 2,
        title: "Local features on BEV images (match precision and recall within one cell)",
        scenes: SCENES.to_vec(),
        series: vec![
            features("orb", "brute-force", Some("ORB + brute_force")),
            features("sift", "brute-force", Some("SIFT + brute_force")),
            features("bvft", "geometric-consistency", Some("SuperPoint + SuperGlue")),
        ],
        metrics: vec![
            metric("cslam_match_precision_mean", "precision"),
            metric("cslam_match_recall_mean", "recall"),
        ],
        plot: None,
        same_scenes: false,
    }
}

fn table3() -> TableSpec {
    let none = [("cslam.policy", "\"none\"")];
    TableSpec {
        number: 3,
        title: "Ego pose (ATE mean and RMSE, every CAV as ego)",
        scenes: SCENES.to_vec(),
        series: vec![
            series(
                "feature odometry (LeGO-LOAM recipe)",
                Some("LeGO-LOAM"),
                "odom_",
                &[none[0], ("slam.odometry", "\"feature\"")],
            ),
            series(
                "icp odometry (KISS-ICP recipe)",
                None,
                "odom_",
                &[none[0], ("slam.odometry", "\"icp\"")],
            ),
            series(
                "all-raw",
                Some("Cooperative SLAM (all raw)"),
                "cslam_",
                &[("cslam.policy", "\"all-raw\"")],
            ),
            series(
                "pr-top1 + scan-context",
                Some("CE C-SLAM-1 (RDC)"),
                "cslam_",
                &[("cslam.policy", "\"pr-top1\""), ("slam.place.descriptor", "\"scan-context\"")],
            ),
            series(
                "pr-top1 + sequence",
                Some("CE C-SLAM-5 (SeqVPR)"),
                "cslam_",
                &[("cslam.policy", "\"pr-top1\"")],
            ),
            // The joint graph's ego pose, with the objects in the graph.
            series("c-slammot", Some("C-SLAMMOT"), "track_ego_", &[("preset", "\"c-slammot\"")]),
            series(
                "ce-c-slammot",
                Some("CE C-SLAMMOT"),
                "track_ego_",
                &[("preset", "\"ce-c-slammot\"")],
            ),
        ],
        metrics: vec![metric("{p}ate_mean_m", "ate_mean_m"), metric("{p}ate_rmse_m", "ate_rmse_m")],
        plot: None,
        same_scenes: true,
    }
}

/// A perception policy at one budget, alone on the perception side.
fn perception(name: &str, policy: &str, budget: Option<&str>, paper: Option<&str>) -> Series {
    let p = format!("\"{policy}\"");
    let mut ov = vec![("perception.policy", p.as_str()), ("cslam.policy", "\"none\"")];
    if let Some(b) = budget {
        ov.push(("perception.budget", b));
    }
    series(name, paper, "", &ov)
}

/// The perception policies of Tables 4-6 and their counterparts: `full` sends whole feature
/// maps to attention fusion (the CoBEVT role), `ce` the paper's selection (CE CoBEVT).
fn perception_series() -> Vec<Series> {
    vec![
        perception("when2com", "when2com", None, Some("When2com")),
        perception("where2comm 0.2", "where2comm", Some("0.2"), Some("Where2comm")),
        perception("where2comm 0.5", "where2comm", Some("0.5"), None),
        perception("full", "full", None, Some("CoBEVT")),
        perception("ce 0.1", "ce", Some("0.1"), None),
        perception("ce 0.2", "ce", Some("0.2"), Some("CE CoBEVT")),
        perception("ce 0.4", "ce", Some("0.4"), None),
    ]
}

fn table4() -> TableSpec {
    TableSpec {
        number: 4,
        title: "Detection AP against CommVol (log2 bytes a frame the ego receives)",
        scenes: SCENES.to_vec(),
        series: perception_series(),
        metrics: vec![
            metric("ap_30", "ap_30"),
            metric("ap_50", "ap_50"),
            metric("ap_70", "ap_70"),
            metric("commvol_ego_log2", "commvol_log2"),
        ],
        plot: Some(("commvol_ego_log2", vec!["ap_50", "ap_70"])),
        same_scenes: false,
    }
}

/// Table 5's three poses of one policy: perfect, Gaussian noise of the paper's sigma for the
/// scene (`None`: the paper has none; then 0.25 m), and the CAV's own SLAM estimate.
fn pose_series(base: &Series, sigma_m: &str) -> Vec<Series> {
    let mut out = Vec::new();
    for (pose, label, extra) in [
        ("perfect", "perfect", vec![("perception.pose", "\"perfect\"".to_string())]),
        (
            "sim_noisy",
            "noisy",
            vec![
                ("perception.pose", "\"noisy\"".to_string()),
                ("perception.pose_sigma_xy_m", sigma_m.to_string()),
            ],
        ),
        (
            "real_noisy",
            "slam",
            vec![
                ("perception.pose", "\"slam\"".to_string()),
                ("cslam.policy", "\"pr-top1\"".to_string()),
                ("slam.place.descriptor", "\"scan-context\"".to_string()),
            ],
        ),
    ] {
        let mut s = with_keys(base.clone(), &[("pose", pose)]);
        s.name = format!("{} / {label}", base.name);
        s.overrides.retain(|(k, _)| !extra.iter().any(|(e, _)| e == k));
        s.overrides.extend(extra.into_iter().map(|(k, v)| (k.to_string(), v)));
        out.push(s);
    }
    out
}

fn table5() -> TableSpec {
    let bases: Vec<Series> =
        perception_series().into_iter().filter(|s| s.paper.is_some()).collect();
    TableSpec {
        number: 5,
        title: "Detection AP@0.5 with localization error (perfect, Gaussian noise, own SLAM)",
        scenes: vec!["curved_road", "intersection"],
        series: bases.iter().flat_map(|b| pose_series(b, "{sigma}")).collect(),
        metrics: vec![metric("ap_50", "ap_50")],
        plot: None,
        same_scenes: true,
    }
}

/// A perception policy with the odometry and the joint tracker: Table 6's rows.
fn tracked(mut s: Series) -> Series {
    s.overrides.push(("tracking.kind".into(), "\"joint-graph\"".into()));
    s
}

fn table6() -> TableSpec {
    TableSpec {
        number: 6,
        title: "Detection AP@0.5, tracking MOTA and the joint graph's ego ATE against CommVol",
        scenes: vec!["curved_road", "intersection"],
        series: perception_series().into_iter().map(tracked).collect(),
        // The paper's Table 6 has no ATE column: ours is printed without a counterpart.
        metrics: vec![
            metric("ap_50", "ap_50"),
            metric("mota", "mota"),
            metric("track_ego_ate_rmse_m", "ego_ate_rmse_m"),
            metric("commvol_ego_log2", "commvol_log2"),
        ],
        plot: Some(("commvol_ego_log2", vec!["ap_50", "mota", "track_ego_ate_rmse_m"])),
        same_scenes: true,
    }
}

fn preset(name: &str, paper: &str) -> Series {
    let p = format!("\"{name}\"");
    series(name, Some(paper), "", &[("preset", p.as_str())])
}

/// The five systems of Tables 3 (last rows) and 7.
pub fn preset_series() -> Vec<Series> {
    vec![
        preset("slammot", "SLAMMOT"),
        preset("c-slammot", "C-SLAMMOT"),
        preset("ce-1", "CE C-SLAMMOT-1 (place recognition selection only)"),
        preset("ce-2", "CE C-SLAMMOT-2 (confidence map selection only)"),
        preset("ce-c-slammot", "CE C-SLAMMOT"),
    ]
}

fn table7() -> TableSpec {
    let mut metrics = Vec::new();
    for class in ["near", "mid", "far"] {
        for (quantity, paper) in [
            ("long_m", "rmse_long_m"),
            ("lat_m", "rmse_lat_m"),
            ("yaw_rad", "rmse_yaw_rad"),
            ("speed_mps", "rmse_speed_mps"),
        ] {
            metrics.push(metric(&format!("track_rmse_{class}_{quantity}"), paper));
        }
    }
    TableSpec {
        number: 7,
        title: "Per-object state RMSE of the five systems, near / middle / far from the ego",
        scenes: vec!["curved_road", "intersection"],
        series: preset_series(),
        metrics,
        plot: None,
        same_scenes: false,
    }
}

/// Table `n` (1-7).
pub fn table(n: u8) -> Option<TableSpec> {
    Some(match n {
        1 => table1(),
        2 => table2(),
        3 => table3(),
        4 => table4(),
        5 => table5(),
        6 => table6(),
        7 => table7(),
        _ => return None,
    })
}
