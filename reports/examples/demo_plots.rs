//! Writes one plot of each kind into the folder given as the first argument (default
//! `target/demo-plots`), from small made-up series, to look at the styling.
//!
//! `cargo run -p slammot-reports --example demo_plots -- /tmp/plots`

use slammot_algos::{OrientedBox, Pose2};
use slammot_reports::plot::*;
use std::path::PathBuf;

fn main() -> Result<(), PlotError> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "target/demo-plots".into()));
    let rows: Vec<(String, f64, f64)> = ["ce", "where2comm", "full"]
        .iter()
        .enumerate()
        .flat_map(|(k, p)| {
            (0..5).flat_map(move |i| {
                (0..3).map(move |seed| {
                    let x = 16.0 + 1.5 * i as f64 + k as f64;
                    let y = 0.5 + (0.07 - 0.015 * k as f64) * i as f64 + 0.01 * seed as f64;
                    (p.to_string(), x, y)
                })
            })
        })
        .collect();
    let series = aggregate_rows(&rows, Spread::MinMax);
    plot_tradeoff(
        "AP@0.5 vs CommVol",
        "CommVol [log2 bytes]",
        "AP@0.5",
        &series,
        &dir.join("tradeoff"),
    )?;
    let ate: Vec<(f64, f64)> =
        (0..100).map(|i| (i as f64 * 0.1, 0.2 + 0.1 * (i as f64 * 0.2).sin())).collect();
    let band = Series {
        label: "ego 0".into(),
        points: ate
            .iter()
            .map(|&(x, y)| SeriesPoint { x, y_mean: y, y_lo: y - 0.05, y_hi: y + 0.05, n: 3 })
            .collect(),
    };
    plot_metric_over_time("Position error over time", "error [m]", &[band], &dir.join("ate"))?;
    let sel = Series::from_xy(
        "ego 0",
        &(0..40).map(|i| (i as f64 * 0.25, ((i / 7) % 4) as f64)).collect::<Vec<_>>(),
    );
    plot_selected_vehicles("Selected vehicles", &[sel], &dir.join("selected"))?;
    let scene = BevScene {
        title: "BEV frame 12".into(),
        points_xy_m: (0..3000)
            .map(|i| [(i as f64 * 0.37).sin() * 40.0, (i as f64 * 0.011).cos() * 25.0])
            .collect(),
        ground_truth: vec![
            OrientedBox::new(10.0, 5.0, 0.3, 4.5, 1.8),
            OrientedBox::new(-12.0, -8.0, 1.6, 3.9, 1.6),
        ],
        detections: vec![OrientedBox::new(10.4, 5.2, 0.25, 4.2, 1.7)],
        vehicles: vec![
            BevVehicle { id: 0, pose: Pose2::new(0.0, 0.0, 0.0), is_ego: true },
            BevVehicle { id: 3, pose: Pose2::new(-20.0, 10.0, 1.0), is_ego: false },
            BevVehicle { id: 5, pose: Pose2::new(25.0, -15.0, 2.5), is_ego: false },
        ],
        links: vec![(3, 0), (5, 0)],
        view: None,
    };
    plot_bev_snapshot(&scene, &dir.join("bev"))?;
    let csv = dir.join("results.csv");
    let mut text = String::from("policy,seed,commvol_ego_log2,ap_50\n");
    for (x, y, p) in rows.iter().map(|(p, x, y)| (x, y, p)) {
        text.push_str(&format!("{p},0,{x},{y}\n"));
    }
    text.push_str("none,0,,0.4\nfull,1,23.04,n/a\n");
    std::fs::write(&csv, text)?;
    let s = plot_from_csv_summary(
        &csv,
        "commvol_ego_log2",
        "ap_50",
        Some("policy"),
        &dir.join("from_csv"),
    )?;
    println!("from_csv: {} rows used, {} skipped", s.rows_used, s.rows_skipped);
    Ok(())
}
