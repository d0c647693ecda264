//! CommVol reference values. Tolerance 1e-9 unless stated.

use super::*;

fn link(from: u32, to: u32, bytes: u64, cells_sent: u64) -> LinkTransfer {
    LinkTransfer { from, to, bytes, cells_sent }
}

#[test]
fn one_full_opv2v_map_on_one_link_is_23_04() {
    assert_eq!(OPV2V_FULL_MAP_BYTES, 8_650_752);
    let frames = [CommFrame { frame: 0, transfers: vec![link(1, 0, 1000, OPV2V_FEATURE_CELLS)] }];
    let v = comm_volume(&frames, 0);
    let log2 = v.commvol_opv2v_equiv_log2.unwrap_or(f64::NAN);
    // log2(8 650 752) = 10 + 13 + log2(1.03125) = 23.044394...
    assert!((log2 - (23.0 + 1.03125f64.log2())).abs() < 1e-9, "{log2}");
    assert!((log2 - 23.04).abs() < 0.005, "{log2}");
    assert!(v.commvol_ego_log2.is_some_and(|l| (l - 1000f64.log2()).abs() < 1e-9));
}

#[test]
fn ego_and_all_links_are_separate() {
    // Frame 0: 1 -> 0 (ego) 1024 B, 2 -> 1 3072 B. Frame 1: nothing.
    let frames = [
        CommFrame { frame: 0, transfers: vec![link(1, 0, 1024, 2), link(2, 1, 3072, 6)] },
        CommFrame { frame: 1, transfers: vec![] },
    ];
    let v = comm_volume(&frames, 0);
    assert_eq!(v.num_frames, 2);
    assert_eq!(v.comm_ego_bytes_per_frame, 512.0);
    assert_eq!(v.comm_all_links_bytes_per_frame, 2048.0);
    assert_eq!(v.commvol_ego_log2, Some(9.0));
    assert_eq!(v.commvol_all_links_log2, Some(11.0));
    assert_eq!(v.comm_opv2v_equiv_ego_bytes_per_frame, 1024.0); // 2 cells x 1024 B / 2 frames
    assert_eq!(v.commvol_opv2v_equiv_all_links_log2, Some(12.0)); // 8 x 1024 / 2
    let named = v.named_values(Reading::Offered);
    assert_eq!(named[4], ("commvol_ego_log2", Some(9.0)));
    assert_eq!(named.len(), 8);
    let delivered = v.named_values(Reading::Delivered);
    assert_eq!(delivered[4], ("commvol_ego_delivered_log2", Some(9.0)));
    assert_eq!(delivered[0].0, "comm_ego_delivered_bytes_per_frame");
    let f0 = frame_bytes(&frames[0], 0);
    assert_eq!((f0.ego_bytes, f0.all_links_bytes), (1024, 4096));
}

#[test]
fn zero_bytes_has_no_log2() {
    let frames = [CommFrame { frame: 0, transfers: vec![link(1, 2, 100, 0)] }];
    let v = comm_volume(&frames, 0);
    assert_eq!((v.comm_ego_bytes_per_frame, v.commvol_ego_log2), (0.0, None));
    assert_eq!(v.commvol_opv2v_equiv_log2, None);
    assert_eq!(comm_volume(&[], 0), CommVolume::default());
    assert_eq!(log2_bytes(0.0), None);
    assert_eq!(log2_bytes(1.0), Some(0.0));
}

#[test]
fn several_egos_take_log2_of_the_mean_bytes() {
    // Ego 0 gets 1024 B a frame, ego 1 nothing: the mean is 512 B, log2 9 (the mean of the
    // logs would be undefined, and the old rule gave NaN).
    let frames = [CommFrame { frame: 0, transfers: vec![link(2, 0, 1024, 1)] }];
    let both = [comm_volume(&frames, 0), comm_volume(&frames, 1)];
    let v = mean_over_egos(&both);
    assert_eq!(v.comm_ego_bytes_per_frame, 512.0);
    assert_eq!(v.commvol_ego_log2, Some(9.0));
    assert_eq!(v.commvol_all_links_log2, Some(10.0));
    // 1024 and 4096 B: log2 of the mean 2560, not the mean of the logs 11.
    let f2 = [CommFrame { frame: 0, transfers: vec![link(2, 0, 1024, 0), link(2, 1, 4096, 0)] }];
    let v = mean_over_egos(&[comm_volume(&f2, 0), comm_volume(&f2, 1)]);
    assert!(v.commvol_ego_log2.is_some_and(|l| (l - 2560f64.log2()).abs() < 1e-12));
    // Nobody got anything: no log2; no egos: all zero.
    let silent = [CommFrame { frame: 0, transfers: vec![] }];
    let v = mean_over_egos(&[comm_volume(&silent, 0), comm_volume(&silent, 1)]);
    assert_eq!((v.comm_ego_bytes_per_frame, v.commvol_ego_log2), (0.0, None));
    assert_eq!(mean_over_egos(&[]), CommVolume::default());
}
