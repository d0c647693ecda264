//! Aggregation values and a smoke test of every plot kind: PNG + SVG written, non-empty, PNG
//! header with the expected size.

use super::*;
use slammot_algos::{OrientedBox, Pose2};
use std::path::Path;

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_default();
    assert!(bytes.len() > 24, "{} too short", path.display());
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", path.display());
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    (be(16), be(20))
}

fn check_outputs(files: &[std::path::PathBuf], size: (u32, u32)) {
    assert_eq!(files.len(), 2);
    assert_eq!(png_size(&files[0]), size);
    let svg = std::fs::read_to_string(&files[1]).unwrap_or_default();
    assert!(svg.contains("<svg") && svg.len() > 500, "{} not an SVG", files[1].display());
}

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap_or_else(|e| panic!("tempdir: {e}"))
}

fn ok<T>(r: Result<T, PlotError>) -> T {
    r.unwrap_or_else(|e| panic!("plot error: {e}"))
}

#[test]
fn aggregate_rows_mean_min_max_and_std() {
    let rows: Vec<(String, f64, f64)> =
        [("b", 2.0, 0.4), ("a", 1.0, 0.5), ("b", 2.0, 0.6), ("b", 1.0, 0.1)]
            .iter()
            .map(|&(l, x, y)| (l.to_string(), x, y))
            .collect();
    let s = aggregate_rows(&rows, Spread::MinMax);
    assert_eq!(s.iter().map(|s| s.label.as_str()).collect::<Vec<_>>(), vec!["b", "a"]);
    let b2 = s[0].points[1];
    assert_eq!((s[0].points[0].x, b2.x, b2.n), (1.0, 2.0, 2));
    assert!((b2.y_mean - 0.5).abs() < 1e-12 && b2.y_lo == 0.4 && b2.y_hi == 0.6);
    let sd = aggregate_rows(&rows, Spread::Std)[0].points[1];
    assert!((sd.y_lo - 0.4).abs() < 1e-12 && (sd.y_hi - 0.6).abs() < 1e-12, "{sd:?}");
}

#[test]
fn line_plots_write_png_and_svg() {
    let d = dir();
    let policy = |name: &str, k: f64| Series {
        label: name.into(),
        points: (0..5)
            .map(|i| {
                let x = 16.0 + 2.0 * i as f64;
                let y = 0.5 + k * 0.08 * i as f64;
                SeriesPoint { x, y_mean: y, y_lo: y - 0.02, y_hi: y + 0.03, n: 3 }
            })
            .collect(),
    };
    let series = vec![policy("ce", 1.0), policy("where2comm", 0.7), policy("full", 0.5)];
    let f = ok(plot_tradeoff(
        "AP@0.5 vs CommVol",
        "CommVol [log2 bytes]",
        "AP@0.5",
        &series,
        &d.path().join("tradeoff"),
    ));
    check_outputs(&f, (960, 640));
    let t = Series::from_xy("ego 0", &[(0.0, 0.2), (0.1, 0.3), (0.2, 0.25), (0.3, 0.4)]);
    let f = ok(plot_metric_over_time(
        "ATE over time",
        "position error [m]",
        &[t],
        &d.path().join("sub/ate"),
    ));
    check_outputs(&f, (960, 640));
    let n = Series::from_xy("ego 0", &[(0.0, 1.0), (0.1, 2.0), (0.2, 2.0), (0.3, 0.0)]);
    let f = ok(plot_selected_vehicles("Selected vehicles", &[n], &d.path().join("selected")));
    check_outputs(&f, (960, 640));
    assert!(matches!(
        plot_tradeoff("t", "x", "y", &[], &d.path().join("empty")),
        Err(PlotError::NoData(_))
    ));
}

#[test]
fn bev_snapshot_writes_png_and_svg() {
    let d = dir();
    let scene = BevScene {
        title: "frame 12".into(),
        points_xy_m: (0..400)
            .map(|i| [(i as f64 * 0.37).sin() * 30.0, (i as f64 * 0.11).cos() * 20.0])
            .collect(),
        ground_truth: vec![OrientedBox::new(10.0, 5.0, 0.3, 4.5, 1.8)],
        detections: vec![OrientedBox::new(10.4, 5.2, 0.25, 4.2, 1.7)],
        vehicles: vec![
            BevVehicle { id: 0, pose: Pose2::new(0.0, 0.0, 0.0), is_ego: true },
            BevVehicle { id: 3, pose: Pose2::new(-20.0, 10.0, 1.0), is_ego: false },
        ],
        links: vec![(3, 0), (7, 0)],
        view: None,
    };
    let f = ok(plot_bev_snapshot(&scene, &d.path().join("bev")));
    check_outputs(&f, (860, 900));
}

#[test]
fn plot_from_csv_groups_skips_and_names_columns() {
    let d = dir();
    let csv = d.path().join("results.csv");
    let text = "policy,seed,commvol_ego_log2,ap_50\n\
                ce,0,18.0,0.61\nce,1,18.0,0.65\nce,0,20.0,0.70\nfull,0,23.04,0.72\n\
                full,1,23.04,n/a\nfull,2,,0.7\nnone,0,,0.40\n";
    if let Err(e) = std::fs::write(&csv, text) {
        panic!("write csv: {e}");
    }
    let s = ok(plot_from_csv_summary(
        &csv,
        "commvol_ego_log2",
        "ap_50",
        Some("policy"),
        &d.path().join("p"),
    ));
    // full's rows without x are skipped; none (never an x) is a reference line at its mean.
    assert_eq!((s.rows_used, s.rows_skipped), (4, 2));
    assert_eq!(s.references, vec![("policy=none (no commvol_ego_log2)".to_string(), 0.40)]);
    assert_eq!(
        axis_label("commvol_ego_delivered_log2"),
        "commvol_ego_delivered_log2: log2 bytes per frame to the ego, delivered"
    );
    assert_eq!(
        axis_label("commvol_all_links_log2").split(": ").nth(1),
        Some("log2 bytes per frame on all links, offered")
    );
    assert_eq!(axis_label("ap_50"), "ap_50");
    check_outputs(&s.files, (960, 640));
    match plot_from_csv(&csv, "bytes", "ap_50", None, &d.path().join("q")) {
        Err(PlotError::UnknownColumn { column, valid }) => {
            assert_eq!(column, "bytes");
            assert_eq!(valid, vec!["policy", "seed", "commvol_ego_log2", "ap_50"]);
        }
        other => panic!("expected UnknownColumn, got {other:?}"),
    }
    let e = plot_from_csv(&csv, "seed", "ap_50", Some("polcy"), &d.path().join("r"));
    assert!(e.is_err_and(|e| e.to_string().contains("polcy") && e.to_string().contains("policy")));
}
