//! The cluster classifier: a learned score for the detector's clusters, in place of the
//! hand-written vehicle-likeness product. A small perceptron ([`Mlp`]) on sixteen features of a
//! cluster ([`cluster_features`]) gives the probability that the cluster's fitted box is a
//! vehicle at BEV IoU >= 0.5, trained on the simulator's own ground truth by `slammot train`
//! (seeds and scenes apart from the evaluation ones), its weights the versioned file
//! `algos/weights/cluster_mlp.json`, compiled in.
//!
//! ```text
//!  FeatureMap --find_objects--> clusters (cells, fitted box, heuristic score)
//!     cluster + its cells' pillar statistics --cluster_features--> x (16)
//!     x --standardise--> tanh layer (16) --> logistic --> P(vehicle), the cluster's score
//! ```
//!
//! It is a stand-in for a learned detection head, named for what it is: it rescores the
//! classical clusters and fits no boxes, so it cannot find a vehicle the clustering misses.

pub mod calibration;
pub mod features;
pub mod mlp;
pub mod train;

pub use calibration::{calibration, Calibration, ReliabilityBin};
pub use features::{cluster_features, FEATURE_NAMES, HEURISTIC_SCORE_FEATURE, NUM_FEATURES};
pub use mlp::{Mlp, MlpError, TrainingRecord};
pub use train::{train, Sample, TrainParams};

use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// How the detector scores its clusters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClusterScorer {
    /// The hand-written product of size, height, support and band ramps.
    #[default]
    Heuristic,
    /// The compiled-in trained perceptron ([`embedded`]).
    LearnedMlp,
}

impl ClusterScorer {
    /// Every scorer, with the name a scenario gives it.
    pub const ALL: [(&'static str, ClusterScorer); 2] =
        [("heuristic", ClusterScorer::Heuristic), ("learned-mlp", ClusterScorer::LearnedMlp)];

    /// The scenario name.
    pub fn name(self) -> &'static str {
        match self {
            ClusterScorer::Heuristic => "heuristic",
            ClusterScorer::LearnedMlp => "learned-mlp",
        }
    }
}

/// The weight file compiled into this build.
pub const EMBEDDED_WEIGHTS: &str = include_str!("../../../weights/cluster_mlp.json");

/// The compiled-in model. The file is checked by a unit test, so a build whose file does not fit
/// the features it computes fails its tests; should it still be malformed, every cluster scores
/// 0 rather than the run stopping.
pub fn embedded() -> Option<&'static Mlp> {
    static MODEL: OnceLock<Option<Mlp>> = OnceLock::new();
    MODEL.get_or_init(|| Mlp::from_json(EMBEDDED_WEIGHTS, &FEATURE_NAMES).ok()).as_ref()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_weights_fit_this_build() {
        let m = Mlp::from_json(EMBEDDED_WEIGHTS, &FEATURE_NAMES);
        let m = m.unwrap_or_else(|e| panic!("embedded weights: {e}"));
        assert_eq!(m.model, "cluster-mlp");
        assert!(m.training.samples > 0 && m.training.positives > 0, "untrained weights");
        assert!(embedded().is_some());
    }

    #[test]
    fn a_weight_file_with_other_features_is_refused_by_name() {
        let mut m = Mlp::from_json(EMBEDDED_WEIGHTS, &FEATURE_NAMES).expect("embedded");
        m.features[3] = "colour".into();
        let err = Mlp::from_json(&m.to_json(), &FEATURE_NAMES).unwrap_err();
        assert!(err.to_string().contains("feature 3 as \"colour\""), "{err}");
        m.w1[0].pop();
        assert!(matches!(
            Mlp::from_json(&m.to_json(), &FEATURE_NAMES),
            Err(MlpError::Shape { .. })
        ));
    }

    fn toy(n: usize) -> Vec<Sample> {
        // Positive when feature 0 + feature 5 > 1 (a boundary the tanh layer must bend to).
        (0..n)
            .map(|i| {
                let a = (i % 17) as f64 / 8.0;
                let b = (i % 13) as f64 / 6.0;
                let mut f = [0.0; NUM_FEATURES];
                f[0] = a;
                f[5] = b;
                f[9] = 3.0;
                Sample { features: f, positive: a * b > 0.5 }
            })
            .collect()
    }

    #[test]
    fn training_is_deterministic_learns_the_boundary_and_round_trips() {
        let s = toy(400);
        let p = TrainParams { iterations: 300, ..TrainParams::default() };
        let a = train(&s, &p, TrainingRecord::default());
        let b = train(&s, &p, TrainingRecord::default());
        assert_eq!(a, b);
        let correct = s.iter().filter(|x| (a.predict(&x.features) > 0.5) == x.positive).count();
        assert!(correct as f64 / s.len() as f64 > 0.95, "{correct} of {}", s.len());
        let back = Mlp::from_json(&a.to_json(), &FEATURE_NAMES).expect("round trip");
        assert_eq!(back, a);
        assert_eq!(a.training.samples, 400);
    }
}
