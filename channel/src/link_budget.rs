//! Link budget table for the `slammot channel` command: median path loss, SNR, PER of a
//! `max_payload_bytes` frame and single-sender saturated goodput per distance and state.
//!
//! No shadowing; NLOSv uses the mean of the vehicle-blockage loss (car blocker, 1.6 m).

use crate::config::ChannelConfig;
use crate::mac::{aifs_ns, mean_backoff_ns};
use crate::phy::{self, Mcs};
use crate::propagation::blockage::blockage_mean_std_db;
use crate::propagation::los::CAR_HEIGHT_M;
use crate::propagation::{LinkState, Propagation};
use crate::types::AccessCategory;
use std::fmt::Write;

/// One row of the link budget.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkBudgetRow {
    /// Distance between the antennas [m].
    pub distance_m: f64,
    /// `"los"`, `"nlosv"` or `"nlos"`.
    pub state: &'static str,
    /// Median path loss (+ mean blockage for NLOSv) [dB].
    pub path_loss_db: f64,
    /// Received power over noise [dB].
    pub snr_db: f64,
    /// Frame error probability of a `max_payload_bytes` frame.
    pub per: f64,
    /// `(1 - per) * payload bits / (AIFS + mean backoff + airtime)` of best effort [Mbit/s].
    pub goodput_mbps: f64,
    /// False when the hard range gate would drop the receiver.
    pub in_range: bool,
}

/// Three rows (LOS, NLOSv, NLOS) per distance, for a configuration that passed `validate`
/// (an invalid MCS falls back to MCS 2).
pub fn link_budget(config: &ChannelConfig, distances_m: &[f64]) -> Vec<LinkBudgetRow> {
    let prop = Propagation::from_config(config);
    let mcs = Mcs::from_index(config.phy.mcs).or(Mcs::from_index(2));
    let Some(mcs) = mcs else { return Vec::new() };
    let error = phy::error_model_from_config(config);
    let a = &config.antennas;
    let noise_dbm = phy::noise_dbm(a.bandwidth_mhz, a.noise_figure_db);
    let payload = config.mac.max_payload_bytes;
    let mpdu = payload + config.mac.mpdu_overhead_bytes;
    let ac = AccessCategory::BestEffort;
    let cycle_s = (aifs_ns(ac) as f64 + mean_backoff_ns(ac) + mcs.airtime_ns(mpdu) as f64) * 1e-9;
    let h = a.antenna_height_m;
    let mut rows = Vec::with_capacity(3 * distances_m.len());
    for &d in distances_m {
        let los = prop.median_loss_db(LinkState::Los, d);
        let blockage = blockage_mean_std_db(d, h, h, CAR_HEIGHT_M).map_or(0.0, |(m, _)| m);
        let states = [
            ("los", los),
            ("nlosv", los + blockage),
            ("nlos", prop.median_loss_db(LinkState::Nlos, d)),
        ];
        for (state, pl) in states {
            let snr_db = a.tx_power_dbm + 2.0 * a.antenna_gain_dbi - pl - noise_dbm;
            let per = error.frame_error_probability(&mcs, snr_db, mpdu);
            rows.push(LinkBudgetRow {
                distance_m: d,
                state,
                path_loss_db: pl,
                snr_db,
                per,
                goodput_mbps: (1.0 - per) * f64::from(payload) * 8.0 / cycle_s / 1e6,
                in_range: prop.gate.params.range_m >= d || !prop.gate.params.enabled,
            });
        }
    }
    rows
}

/// CSV with a header and fixed precision.
pub fn format_link_budget_csv(rows: &[LinkBudgetRow]) -> String {
    let mut s = String::from("distance_m,state,path_loss_db,snr_db,per,goodput_mbps,in_range\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{:.1},{},{:.2},{:.2},{:.6},{:.3},{}",
            r.distance_m, r.state, r.path_loss_db, r.snr_db, r.per, r.goodput_mbps, r.in_range
        );
    }
    s
}

/// Aligned text table.
pub fn format_link_budget_table(rows: &[LinkBudgetRow]) -> String {
    let mut s = format!(
        "{:>10} {:>6} {:>10} {:>8} {:>10} {:>13} {:>8}\n",
        "dist[m]", "state", "PL[dB]", "SNR[dB]", "PER", "goodput[Mb/s]", "in_range"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:>10.1} {:>6} {:>10.2} {:>8.2} {:>10.6} {:>13.3} {:>8}",
            r.distance_m, r.state, r.path_loss_db, r.snr_db, r.per, r.goodput_mbps, r.in_range
        );
    }
    s
}
