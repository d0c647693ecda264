//! Communication volume (CommVol) as the cooperative-perception papers plot it: log2 of message
//! bytes per frame, with the two readings of "links" reported separately and named, and each
//! twice: the bytes handed to the radio (offered) and the bytes the receivers got (delivered).
//!
//! ```text
//!  CommFrame { transfers: [LinkTransfer { from, to, bytes, cells_sent }] }  (one per frame,
//!     |                                                one list offered, one delivered)
//!     |  ego links: transfers with `to == ego`;  all links: every transfer
//!     v
//!  CommVolume: mean bytes per frame (ego / all links / OPV2V-equivalent) and their log2
//!     |  several egos: the mean of their bytes, then log2 (mean_over_egos)
//! ```
//!
//! - `comm_ego_bytes_per_frame`: bytes offered to the ego per frame (mean over the frames given).
//! - `comm_all_links_bytes_per_frame`: bytes offered on every directed link per frame.
//! - `comm_opv2v_equiv_*`: OPV2V shared-map cells covered by the cells sent x 256 channels x
//!   4 bytes (float32), the volume the same selection would have as OPV2V feature maps; labelled
//!   as an equivalent, not as bytes sent.
//! - `commvol_*_log2`: log2 of the matching mean; `None` when the mean is 0 bytes (log2 0 is
//!   undefined; CSV writers leave the cell empty and plots skip it, rather than inventing a
//!   value such as 0 that would read as 1 byte).
//! - The same names with `delivered` ([`Reading::Delivered`], e.g. `commvol_ego_delivered_log2`)
//!   count what arrived. On a lossless radio the two readings are equal; on a real radio the
//!   trade-off plots use the delivered one.
//!
//! A broadcast heard by several vehicles is given as one transfer per receiving link (this is
//! the `links` factor of the papers' plotting scripts); the caller lists the receivers in range
//! for the offered reading and the actual receivers for the delivered one. Frames without any
//! transfer must still be listed: they count as 0 bytes in the means.
//!
//! One full OPV2V feature map (48 x 176 cells x 256 channels x 4 bytes = 8 650 752 bytes) on one
//! link is 23.04 in log2.
//!
//! Differences from the reference: Where2comm and CoBEVT compute a communication rate (share of
//! cells) in code and convert it to log2 bytes in plotting scripts; here bytes are the real
//! encoded message sizes and the OPV2V-equivalent is derived from the cells sent.

#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

/// Cells of the shared OPV2V feature map: 48 x 176 cells of 1.6 m over the OPV2V detection area
/// (a quarter of the 192 x 704 pillar grid's resolution per axis).
pub const OPV2V_FEATURE_CELLS: u64 = 48 * 176;
/// Channels of the shared OPV2V feature map.
pub const OPV2V_FEATURE_CHANNELS: u64 = 256;
/// Bytes of one float32 value.
pub const FLOAT32_BYTES: u64 = 4;
/// Bytes of one full OPV2V feature map: 8 650 752.
pub const OPV2V_FULL_MAP_BYTES: u64 = OPV2V_FEATURE_CELLS * OPV2V_FEATURE_CHANNELS * FLOAT32_BYTES;

/// What one directed link carried in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct LinkTransfer {
    pub from: u32,
    pub to: u32,
    /// Encoded message bytes (headers included).
    pub bytes: u64,
    /// OPV2V shared-map cells (1.6 m, 48 x 176) that the carried feature cells cover, each
    /// counted once (0 for messages without feature cells).
    pub cells_sent: u64,
}

/// All transfers of one frame.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct CommFrame {
    pub frame: u32,
    pub transfers: Vec<LinkTransfer>,
}

/// Byte totals of one frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct FrameBytes {
    pub frame: u32,
    pub ego_bytes: u64,
    pub all_links_bytes: u64,
    pub opv2v_equiv_ego_bytes: u64,
    pub opv2v_equiv_all_links_bytes: u64,
}

/// Mean communication volume per frame and its log2, named by convention.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CommVolume {
    pub num_frames: usize,
    pub comm_ego_bytes_per_frame: f64,
    pub comm_all_links_bytes_per_frame: f64,
    pub comm_opv2v_equiv_ego_bytes_per_frame: f64,
    pub comm_opv2v_equiv_all_links_bytes_per_frame: f64,
    pub commvol_ego_log2: Option<f64>,
    pub commvol_all_links_log2: Option<f64>,
    /// OPV2V-equivalent volume on the links to the ego (the papers' per-ego CommVol).
    pub commvol_opv2v_equiv_log2: Option<f64>,
    pub commvol_opv2v_equiv_all_links_log2: Option<f64>,
}

/// Which bytes a [`CommVolume`] counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// Handed to the radio (a broadcast: once per CAV in range).
    Offered,
    /// Received (a broadcast: once per CAV that decoded it).
    Delivered,
}

const OFFERED_NAMES: [&str; 8] = [
    "comm_ego_bytes_per_frame",
    "comm_all_links_bytes_per_frame",
    "comm_opv2v_equiv_ego_bytes_per_frame",
    "comm_opv2v_equiv_all_links_bytes_per_frame",
    "commvol_ego_log2",
    "commvol_all_links_log2",
    "commvol_opv2v_equiv_log2",
    "commvol_opv2v_equiv_all_links_log2",
];

const DELIVERED_NAMES: [&str; 8] = [
    "comm_ego_delivered_bytes_per_frame",
    "comm_all_links_delivered_bytes_per_frame",
    "comm_opv2v_equiv_ego_delivered_bytes_per_frame",
    "comm_opv2v_equiv_all_links_delivered_bytes_per_frame",
    "commvol_ego_delivered_log2",
    "commvol_all_links_delivered_log2",
    "commvol_opv2v_equiv_delivered_log2",
    "commvol_opv2v_equiv_all_links_delivered_log2",
];

impl CommVolume {
    /// Tidy-table columns (offered: the field names; delivered: with `delivered` in the name);
    /// log2 columns are `None` for 0 bytes.
    pub fn named_values(&self, reading: Reading) -> Vec<(&'static str, Option<f64>)> {
        let names = match reading {
            Reading::Offered => OFFERED_NAMES,
            Reading::Delivered => DELIVERED_NAMES,
        };
        let values = [
            Some(self.comm_ego_bytes_per_frame),
            Some(self.comm_all_links_bytes_per_frame),
            Some(self.comm_opv2v_equiv_ego_bytes_per_frame),
            Some(self.comm_opv2v_equiv_all_links_bytes_per_frame),
            self.commvol_ego_log2,
            self.commvol_all_links_log2,
            self.commvol_opv2v_equiv_log2,
            self.commvol_opv2v_equiv_all_links_log2,
        ];
        names.into_iter().zip(values).collect()
    }

    fn from_means(num_frames: usize, ego: f64, all: f64, eq_ego: f64, eq_all: f64) -> Self {
        Self {
            num_frames,
            comm_ego_bytes_per_frame: ego,
            comm_all_links_bytes_per_frame: all,
            comm_opv2v_equiv_ego_bytes_per_frame: eq_ego,
            comm_opv2v_equiv_all_links_bytes_per_frame: eq_all,
            commvol_ego_log2: log2_bytes(ego),
            commvol_all_links_log2: log2_bytes(all),
            commvol_opv2v_equiv_log2: log2_bytes(eq_ego),
            commvol_opv2v_equiv_all_links_log2: log2_bytes(eq_all),
        }
    }
}

/// The volume of several egos: the mean of their bytes per frame, then log2 of that mean (never
/// the mean of their log2s). An ego that received nothing contributes 0 bytes to the mean; the
/// log2 is `None` only when every ego got 0 bytes. No egos: all zero.
pub fn mean_over_egos(volumes: &[CommVolume]) -> CommVolume {
    if volumes.is_empty() {
        return CommVolume::default();
    }
    let n = volumes.len() as f64;
    let mean = |f: fn(&CommVolume) -> f64| volumes.iter().map(f).sum::<f64>() / n;
    CommVolume::from_means(
        volumes.iter().map(|v| v.num_frames).max().unwrap_or(0),
        mean(|v| v.comm_ego_bytes_per_frame),
        mean(|v| v.comm_all_links_bytes_per_frame),
        mean(|v| v.comm_opv2v_equiv_ego_bytes_per_frame),
        mean(|v| v.comm_opv2v_equiv_all_links_bytes_per_frame),
    )
}

/// log2 of a byte count; `None` for 0 (or a negative / non-finite input).
pub fn log2_bytes(bytes: f64) -> Option<f64> {
    (bytes.is_finite() && bytes > 0.0).then(|| bytes.log2())
}

/// OPV2V-equivalent bytes of `cells` feature cells: cells x 256 x 4 (saturating).
pub fn opv2v_equiv_bytes(cells: u64) -> u64 {
    cells.saturating_mul(OPV2V_FEATURE_CHANNELS * FLOAT32_BYTES)
}

/// Byte totals of one frame for the given ego (saturating sums).
pub fn frame_bytes(frame: &CommFrame, ego: u32) -> FrameBytes {
    let mut out = FrameBytes { frame: frame.frame, ..Default::default() };
    for t in &frame.transfers {
        let equiv = opv2v_equiv_bytes(t.cells_sent);
        out.all_links_bytes = out.all_links_bytes.saturating_add(t.bytes);
        out.opv2v_equiv_all_links_bytes = out.opv2v_equiv_all_links_bytes.saturating_add(equiv);
        if t.to == ego {
            out.ego_bytes = out.ego_bytes.saturating_add(t.bytes);
            out.opv2v_equiv_ego_bytes = out.opv2v_equiv_ego_bytes.saturating_add(equiv);
        }
    }
    out
}

/// Mean per-frame volume over `frames` for the given ego; all zero (log2 `None`) without frames.
pub fn comm_volume(frames: &[CommFrame], ego: u32) -> CommVolume {
    if frames.is_empty() {
        return CommVolume::default();
    }
    let n = frames.len() as f64;
    let per: Vec<FrameBytes> = frames.iter().map(|f| frame_bytes(f, ego)).collect();
    let mean = |f: fn(&FrameBytes) -> u64| per.iter().map(|p| f(p) as f64).sum::<f64>() / n;
    CommVolume::from_means(
        frames.len(),
        mean(|p| p.ego_bytes),
        mean(|p| p.all_links_bytes),
        mean(|p| p.opv2v_equiv_ego_bytes),
        mean(|p| p.opv2v_equiv_all_links_bytes),
    )
}
