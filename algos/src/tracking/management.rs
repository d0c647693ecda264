//! Track management outside the estimator, shared by every tracker:
//!
//! ```text
//!  detection nothing explains, score >= min_score, farther than birth_gate_m from every
//!  live track  -->  tentative track (hits = 1, a fresh id)
//!  tentative:  hit -> hits + 1; hits >= confirm_hits -> confirmed
//!              misses > max_missed_frames_tentative (consecutive) -> deleted
//!  confirmed:  misses > max_missed_frames (consecutive) -> deleted; a hit resets misses
//! ```
//!
//! IDs start at 1 (the MOTChallenge convention) and are never reused.

use super::{check_positive, check_range};
use serde::{Deserialize, Serialize};

/// The track life-cycle settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ManagementParams {
    /// Hits (frames with an associated detection, birth included) that confirm a track.
    pub confirm_hits: u32,
    /// Consecutive missed frames a confirmed track survives; one more deletes it.
    pub max_missed_frames: u32,
    /// Consecutive missed frames a tentative track survives; one more deletes it.
    pub max_missed_frames_tentative: u32,
    /// No track is born from a detection closer than this to a live track's centre [m].
    pub birth_gate_m: f64,
    /// Detections with a lower score are dropped before anything else [0, 1].
    pub min_score: f64,
}

impl Default for ManagementParams {
    fn default() -> Self {
        Self {
            confirm_hits: 3,
            max_missed_frames: 5,
            max_missed_frames_tentative: 1,
            birth_gate_m: 2.0,
            min_score: 0.3,
        }
    }
}

impl ManagementParams {
    pub fn validate(&self) -> Result<(), String> {
        if !(1..=1000).contains(&self.confirm_hits) {
            return Err(format!(
                "management.confirm_hits = {} is out of range: expected an integer in [1, 1000]",
                self.confirm_hits
            ));
        }
        for (field, v) in [
            ("management.max_missed_frames", self.max_missed_frames),
            ("management.max_missed_frames_tentative", self.max_missed_frames_tentative),
        ] {
            if v > 1000 {
                return Err(format!(
                    "{field} = {v} is out of range: expected an integer in [0, 1000]"
                ));
            }
        }
        check_positive("management.birth_gate_m", self.birth_gate_m, 1e3)?;
        check_range("management.min_score", self.min_score, 0.0, 1.0)
    }
}

/// Hits, misses and confirmation of one track.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lifecycle {
    pub id: u32,
    pub hits: u32,
    /// Consecutive frames without a detection.
    pub misses: u32,
    pub confirmed: bool,
}

impl Lifecycle {
    /// A tentative track born from one detection.
    pub fn born(id: u32, params: &ManagementParams) -> Self {
        Self { id, hits: 1, misses: 0, confirmed: params.confirm_hits <= 1 }
    }

    /// Records one frame: with an associated detection (`hit`) or without.
    pub fn record(&mut self, hit: bool, params: &ManagementParams) {
        if hit {
            self.hits = self.hits.saturating_add(1);
            self.misses = 0;
            self.confirmed |= self.hits >= params.confirm_hits;
        } else {
            self.misses = self.misses.saturating_add(1);
        }
    }

    /// Whether the track is to be deleted after its last record.
    pub fn expired(&self, params: &ManagementParams) -> bool {
        let limit = if self.confirmed {
            params.max_missed_frames
        } else {
            params.max_missed_frames_tentative
        };
        self.misses > limit
    }
}

/// Hands out track ids from 1, never the same twice (saturates at `u32::MAX`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IdAllocator {
    next: u32,
}

impl Default for IdAllocator {
    fn default() -> Self {
        Self { next: 1 }
    }
}

impl IdAllocator {
    pub fn next_id(&mut self) -> u32 {
        let id = self.next;
        self.next = self.next.saturating_add(1);
        id
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn confirms_after_hits_and_deletes_after_misses() {
        let p = ManagementParams::default();
        let mut life = Lifecycle::born(1, &p);
        life.record(true, &p);
        assert!(!life.confirmed);
        life.record(true, &p);
        assert!(life.confirmed);
        for _ in 0..p.max_missed_frames {
            life.record(false, &p);
            assert!(!life.expired(&p));
        }
        life.record(false, &p);
        assert!(life.expired(&p));
    }

    #[test]
    fn tentative_track_dies_on_its_second_consecutive_miss_by_default() {
        let p = ManagementParams::default();
        let mut life = Lifecycle::born(7, &p);
        life.record(false, &p);
        assert!(!life.expired(&p));
        life.record(false, &p);
        assert!(life.expired(&p));
    }

    #[test]
    fn ids_are_never_reused() {
        let mut ids = IdAllocator::default();
        let a: Vec<u32> = (0..5).map(|_| ids.next_id()).collect();
        assert_eq!(a, vec![1, 2, 3, 4, 5]);
    }

    #[test]
    fn validation_names_the_field() {
        let p = ManagementParams { birth_gate_m: -1.0, ..Default::default() };
        assert!(p.validate().unwrap_err().contains("management.birth_gate_m"));
        assert!(ManagementParams::default().validate().is_ok());
    }
}
