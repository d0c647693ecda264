//! Runs the `incremental-lm` back end on a g2o file, for `scripts/gtsam_crosscheck.sh`.
//!
//! ```text
//!  optimize_g2o generate FILE [POSES]   write the deterministic test graph (default 300 poses)
//!  optimize_g2o FILE [OUT]              optimise FILE, print the costs, write the result to OUT
//! ```
//!
//! The test graph: a car driving laps of a 10 m x 10 m block, 1 m between keyframes; noisy
//! odometry (sigma 0.05 m, 0.05 m, 0.01 rad); a loop closure to the pose one lap back at every
//! corner (same noise); a prior on pose 0 (sigma 1e-3); an inter-vehicle factor on every 25th
//! pose (sigma 0.3 m, 0.3 m, 0.02 rad, noisy truth); the initial estimate is dead reckoning.
//! Seeded: the same file every time. Read as GTSAM reads it: without robust kernels.
//!
//! A file without unary factors gets a prior on its first pose at the initial estimate, sigma
//! 1e-3 on each axis, as the cross-check script adds in GTSAM.

use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use slammot_algos::geometry::lie::LieGroup;
use slammot_algos::geometry::Pose2;
use slammot_algos::slam::backend::g2o::{read_g2o, write_g2o};
use slammot_algos::slam::backend::{
    BetweenFactor, Factor, IncrementalLm, Information, InterVehicleFactor, LmParams, PoseGraph,
    PoseGraphBackend, PriorFactor,
};
use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::process::ExitCode;
use std::time::Instant;

const LAP: usize = 40;
const PRIOR_SIGMA: f64 = 1e-3;

fn info(sigma: [f64; 3]) -> Information {
    Matrix3::from_diagonal(&Vector3::from_fn(|i, _| 1.0 / (sigma[i] * sigma[i])))
}

fn sample(noise: &[Normal<f64>; 3], rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::from_fn(|i, _| noise[i].sample(rng))
}

fn test_graph(poses: usize) -> Result<PoseGraph, String> {
    let normal = |s: f64| Normal::new(0.0, s).map_err(|e| e.to_string());
    let odom_sigma = [0.05, 0.05, 0.01];
    let odom_noise = [normal(0.05)?, normal(0.05)?, normal(0.01)?];
    let iv_sigma = [0.3, 0.3, 0.02];
    let iv_noise = [normal(0.3)?, normal(0.3)?, normal(0.02)?];
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut truth = vec![Pose2::IDENTITY];
    for k in 1..poses {
        let turn = if k.is_multiple_of(LAP / 4) { std::f64::consts::FRAC_PI_2 } else { 0.0 };
        truth.push(truth[k - 1].compose(&Pose2::new(1.0, 0.0, turn)));
    }
    let mut g = PoseGraph::new();
    let mut estimate = truth[0];
    g.add_variable(estimate);
    let mut factors: Vec<Factor> =
        vec![PriorFactor::new(0, truth[0], info([PRIOR_SIGMA; 3])).into()];
    for k in 1..poses {
        let z = truth[k - 1].between(&truth[k]).plus(&sample(&odom_noise, &mut rng));
        estimate = estimate.compose(&z);
        g.add_variable(estimate);
        factors.push(BetweenFactor::new(k as u32 - 1, k as u32, z, info(odom_sigma)).into());
        if k >= LAP && k.is_multiple_of(LAP / 4) {
            let z = truth[k].between(&truth[k - LAP]).plus(&sample(&odom_noise, &mut rng));
            factors
                .push(BetweenFactor::new(k as u32, (k - LAP) as u32, z, info(odom_sigma)).into());
        }
        if k.is_multiple_of(25) {
            let x_en = truth[k].plus(&sample(&iv_noise, &mut rng));
            factors.push(InterVehicleFactor::new(k as u32, x_en, info(iv_sigma)).into());
        }
    }
    for f in factors {
        g.add_factor(f).map_err(|e| e.to_string())?;
    }
    Ok(g)
}

fn generate(path: &str, poses: usize) -> Result<(), String> {
    let g = test_graph(poses)?;
    let file = File::create(path).map_err(|e| format!("{path}: {e}"))?;
    write_g2o(BufWriter::new(file), &g).map_err(|e| format!("{path}: {e}"))?;
    println!("wrote {path}: {} poses, {} factors", g.len(), g.factors().len());
    Ok(())
}

fn optimize(path: &str, out: Option<&str>) -> Result<(), String> {
    let file = File::open(path).map_err(|e| format!("{path}: {e}"))?;
    let read = read_g2o(BufReader::new(file)).map_err(|e| format!("{path}: {e}"))?;
    let mut graph = read.graph;
    if !graph.is_empty() && graph.factors().iter().all(|f| f.keys().1.is_some()) {
        let prior = PriorFactor::new(0, graph.poses()[0], info([PRIOR_SIGMA; 3]));
        graph.add_factor(prior).map_err(|e| e.to_string())?;
        println!("added a prior on vertex {} (sigma {PRIOR_SIGMA})", read.ids[0]);
    }
    let params = LmParams {
        max_iterations: 200,
        relative_tolerance: 1e-14,
        absolute_tolerance: 1e-14,
        ..LmParams::default()
    };
    let mut lm = IncrementalLm::from_graph(params, graph);
    let start = Instant::now();
    let report = lm.update();
    let elapsed_ms = start.elapsed().as_secs_f64() * 1e3;
    println!("poses {} factors {}", lm.graph().len(), lm.graph().factors().len());
    println!("initial_cost {:.12e}", report.initial_cost);
    println!("final_cost {:.12e}", report.final_cost);
    println!(
        "iterations {} converged {} time_ms {elapsed_ms:.1}",
        report.iterations, report.converged
    );
    if let Some(out) = out {
        let file = File::create(out).map_err(|e| format!("{out}: {e}"))?;
        let mut w = BufWriter::new(file);
        for (id, p) in read.ids.iter().zip(lm.graph().poses()) {
            use std::io::Write;
            writeln!(w, "VERTEX_SE2 {id} {} {} {}", p.x_m, p.y_m, p.yaw_rad)
                .map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["generate", path] => generate(path, 300),
        ["generate", path, n] => match n.parse() {
            Ok(n) if n > 0 => generate(path, n),
            _ => Err(format!("POSES must be a positive integer, got '{n}'")),
        },
        [path] => optimize(path, None),
        [path, out] => optimize(path, Some(out)),
        _ => Err("usage: optimize_g2o generate FILE [POSES] | optimize_g2o FILE [OUT]".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("optimize_g2o: {e}");
            ExitCode::FAILURE
        }
    }
}
