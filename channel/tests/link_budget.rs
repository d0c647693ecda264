//! Link budget rows and formatting.

use slammot_channel::ChannelConfig;
use slammot_channel::{format_link_budget_csv, format_link_budget_table, link_budget};

/// Default config (urban, 5.9 GHz, 23 dBm, 2 x 3 dBi, NF 9 dB, 10 MHz -> noise -95 dBm):
/// LOS at 100 m: PL = 38.77 + 33.4 + 18.2 log10(5.9) = 86.20 dB, SNR = 29 - 86.20 + 95
/// = 37.80 dB (tolerance 0.01 dB); NLOSv adds the mean blockage (5 dB at 100 m); NLOS at
/// 1000 m is far below the MCS 2 threshold (PER ~ 1, goodput ~ 0).
#[test]
fn rows_match_hand_computation() {
    let cfg = ChannelConfig::default();
    let rows = link_budget(&cfg, &[100.0, 1000.0]);
    assert_eq!(rows.len(), 6);
    let pl = 38.77 + 16.7 * 2.0 + 18.2 * 5.9f64.log10();
    let los = &rows[0];
    assert_eq!(los.state, "los");
    assert!((los.path_loss_db - pl).abs() < 0.01, "{los:?}");
    assert!((los.snr_db - (29.0 - pl + 95.0)).abs() < 0.01, "{los:?}");
    assert!(los.per < 1e-6 && (los.goodput_mbps - 5.16).abs() < 0.01, "{los:?}");
    assert!((rows[1].path_loss_db - pl - 5.0).abs() < 0.01, "nlosv {:?}", rows[1]);
    let nlos_far = &rows[5];
    assert_eq!(nlos_far.state, "nlos");
    assert!(nlos_far.per > 0.999 && nlos_far.goodput_mbps < 0.01, "{nlos_far:?}");
    assert!(!nlos_far.in_range, "1000 m is beyond the 70 m gate");
    let csv = format_link_budget_csv(&rows);
    assert!(csv.starts_with("distance_m,state,path_loss_db"));
    assert!(csv.contains("100.0,los,86.20,37.80"), "{csv}");
    assert_eq!(csv.lines().count(), 7);
    assert_eq!(format_link_budget_table(&rows).lines().count(), 7);
}
