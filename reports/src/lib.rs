//! `slammot-reports`: the numbers, files and pictures a slammot run produces, computed with the
//! conventions of the field (OpenCOOD AP, py-motmetrics CLEAR-MOT, evo ATE/RPE, Where2comm
//! CommVol, TUM / g2o / KITTI / MOTChallenge formats). Every function is pure over explicit
//! inputs; nothing here knows the simulator.
//!
//! ```text
//!   per-frame boxes (world frame) ----> metrics::detection  --> AP@0.3/0.5/0.7, range buckets
//!   GT objects + track hypotheses ----> metrics::tracking   --> MOTA, MOTP, IDSW, Frag, IDF1, RMSE
//!   GT poses + estimated poses -------> metrics::trajectory --> ATE mean/RMSE, RPE
//!   descriptor distances, keypoints --> metrics::place_recognition --> Recall@k, PR-AUC, P/R
//!   bytes per link per frame ---------> metrics::comm       --> CommVol (ego, all links, OPV2V)
//!
//!   poses, tracks, boxes, clouds, graphs --> export --> TUM, MOT CSV, CSV, KITTI .bin, g2o
//!   series / tidy CSV / BEV scene -------> plot   --> PNG + SVG (same drawing code)
//! ```
//!
//! Where a definition differs from the reference implementation it imitates, the module doc of
//! that metric says so under "Differences from the reference".

pub mod export;
pub mod metrics;
pub mod plot;
