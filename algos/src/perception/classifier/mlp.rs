//! A one-hidden-layer perceptron (tanh hidden units, logistic output) on standardised features:
//! the cluster classifier's model, small enough to train in seconds and to version as a JSON
//! file of a few kilobytes.

use super::features::NUM_FEATURES;
use serde::{Deserialize, Serialize};

/// How the weights were obtained, written beside them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct TrainingRecord {
    /// What a positive is.
    pub label: String,
    /// Scenes and seeds the samples came from (disjoint from the evaluation seeds).
    pub scenes: Vec<String>,
    pub seeds: Vec<u64>,
    pub samples: usize,
    pub positives: usize,
    pub iterations: usize,
    /// Mean log loss on the training samples at the end.
    pub train_log_loss: f64,
}

/// The model: `p = sigmoid(w2 . tanh(W1 z + b1) + b2)`, `z = (x - mean) / std`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    /// Model name and format version.
    pub model: String,
    pub version: u32,
    /// Feature names, in input order.
    pub features: Vec<String>,
    pub mean: Vec<f64>,
    pub std: Vec<f64>,
    /// Hidden layer: one row of `NUM_FEATURES` weights per unit.
    pub w1: Vec<Vec<f64>>,
    pub b1: Vec<f64>,
    pub w2: Vec<f64>,
    pub b2: f64,
    pub training: TrainingRecord,
}

/// Why a weight file cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MlpError {
    #[error("not a cluster-classifier weight file: {0}")]
    Parse(String),
    #[error("weight file has {got} {what}, the model needs {want}")]
    Shape { what: &'static str, got: usize, want: usize },
    #[error("weight file lists feature {index} as {got:?}, the model computes {want:?}")]
    Feature { index: usize, got: String, want: String },
    #[error("weight file holds a non-finite number")]
    NotFinite,
}

pub(super) fn sigmoid(a: f64) -> f64 {
    1.0 / (1.0 + (-a).exp())
}

impl Mlp {
    /// Hidden units.
    pub fn hidden(&self) -> usize {
        self.b1.len()
    }

    /// The standardised input.
    pub(super) fn standardise(&self, x: &[f64; NUM_FEATURES]) -> [f64; NUM_FEATURES] {
        std::array::from_fn(|k| (x[k] - self.mean[k]) / self.std[k])
    }

    /// The probability that the cluster is a vehicle (see [`TrainingRecord::label`]).
    pub fn predict(&self, x: &[f64; NUM_FEATURES]) -> f64 {
        let z = self.standardise(x);
        let mut a = self.b2;
        for (j, row) in self.w1.iter().enumerate() {
            let h: f64 = self.b1[j] + row.iter().zip(&z).map(|(w, v)| w * v).sum::<f64>();
            a += self.w2[j] * h.tanh();
        }
        sigmoid(a)
    }

    /// Parses and checks a weight file against the features this build computes.
    pub fn from_json(text: &str, names: &[&str]) -> Result<Self, MlpError> {
        let m: Mlp = serde_json::from_str(text).map_err(|e| MlpError::Parse(e.to_string()))?;
        m.check(names)?;
        Ok(m)
    }

    fn check(&self, names: &[&str]) -> Result<(), MlpError> {
        let n = names.len();
        let shape = |what, got: usize, want| {
            if got == want {
                Ok(())
            } else {
                Err(MlpError::Shape { what, got, want })
            }
        };
        shape("features", self.features.len(), n)?;
        shape("means", self.mean.len(), n)?;
        shape("deviations", self.std.len(), n)?;
        shape("hidden biases", self.b1.len(), self.w1.len())?;
        shape("output weights", self.w2.len(), self.w1.len())?;
        for row in &self.w1 {
            shape("weights in a hidden row", row.len(), n)?;
        }
        for (index, (got, want)) in self.features.iter().zip(names).enumerate() {
            if got != want {
                let (got, want) = (got.clone(), (*want).to_string());
                return Err(MlpError::Feature { index, got, want });
            }
        }
        let all = (self.mean.iter().chain(&self.std).chain(&self.b1).chain(&self.w2))
            .chain(self.w1.iter().flatten())
            .chain(std::iter::once(&self.b2));
        if all.clone().any(|v| !v.is_finite()) || self.std.iter().any(|s| *s <= 0.0) {
            return Err(MlpError::NotFinite);
        }
        Ok(())
    }

    /// The weight file's text (pretty JSON; floats round-trip exactly).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }
}
