//! CLEAR-MOT and identity metrics of a committed fixture pair against py-motmetrics.
//!
//! `tests/data/mot_small_{gt,hyp}.txt` is the synthetic case of
//! `scripts/motmetrics_crosscheck.sh --generate DIR --seed 7 --objects 4 --frames 30`
//! (crossing tracks, switches, fragments, false tracks, missing frames). The expected values
//! below are py-motmetrics' output on that pair (motmetrics 1.4, `MOTAccumulator.update` with
//! the BEV centre distance `sqrt(norm2squared_matrix(gt, hyp, max_d2 = 2^2))`), produced by
//! `scripts/motmetrics_crosscheck.sh reports/tests/data/mot_small_gt.txt
//! reports/tests/data/mot_small_hyp.txt --gate-m 2.0`.

use slammot_reports::export::{mot_frames, read_mot_tracks, TrackRow};
use slammot_reports::metrics::tracking::{clear_mot, identity_metrics, ClearMotParams};

fn rows(name: &str) -> Vec<TrackRow> {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    read_mot_tracks(file).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn assert_close(name: &str, ours: Option<f64>, theirs: f64) {
    let ours = ours.unwrap_or_else(|| panic!("{name}: undefined"));
    assert!((ours - theirs).abs() < 1e-9, "{name}: ours {ours}, py-motmetrics {theirs}");
}

#[test]
fn small_fixture_matches_py_motmetrics() {
    let frames = mot_frames(&rows("mot_small_gt.txt"), &rows("mot_small_hyp.txt"));
    let mot = clear_mot(&frames, &ClearMotParams::default()).expect("clear_mot");
    let id = identity_metrics(&frames, 2.0).expect("identity_metrics");

    // py-motmetrics' output on the fixture.
    const MOTA: f64 = 0.3728813559322034;
    const MOTP_M: f64 = 0.46789430898761664;
    const NUM_SWITCHES: usize = 3;
    const NUM_FALSE_POSITIVES: usize = 9;
    const NUM_MISSES: usize = 25;
    const IDF1: f64 = 0.5294117647058824;
    const IDP: f64 = 0.627906976744186;
    const IDR: f64 = 0.4576271186440678;
    const IDTP: usize = 27;
    const IDFP: usize = 16;
    const IDFN: usize = 32;
    const NUM_OBJECTS: usize = 59; // ground-truth object-frames
    const NUM_PREDICTIONS: usize = 43;
    const NUM_FRAMES: usize = 19;

    assert_eq!(frames.len(), NUM_FRAMES);
    assert_close("mota", mot.mota, MOTA);
    assert_close("motp_m", mot.motp_m, MOTP_M);
    assert_eq!(
        (mot.num_switches, mot.num_false_positives, mot.num_misses, mot.num_gt),
        (NUM_SWITCHES, NUM_FALSE_POSITIVES, NUM_MISSES, NUM_OBJECTS)
    );
    assert_close("idf1", id.idf1, IDF1);
    assert_close("idp", id.idp, IDP);
    assert_close("idr", id.idr, IDR);
    assert_eq!(
        (id.idtp, id.idfp, id.idfn, id.num_gt, id.num_hyp),
        (IDTP, IDFP, IDFN, NUM_OBJECTS, NUM_PREDICTIONS)
    );
}
