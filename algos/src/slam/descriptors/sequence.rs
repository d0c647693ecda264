//! Sequence matching in the role of SeqVPR: a place is the window of the last L keyframes, and
//! two windows are compared frame by frame in order, as SeqSLAM (Milford and Wyeth, ICRA 2012)
//! compares a sequence of frames instead of one. A moving object or an occlusion that spoils
//! one frame weighs 1/L of the distance.
//!
//! ```text
//!  keyframe k-L+1 .. k  --inner describe-->  L single-frame descriptors
//!      --describe_sequence--> one Descriptor of L frames (values concatenated, oldest first)
//!  distance = mean over k of inner frame distance(a_k, b_k)   (f64::INFINITY on any mismatch)
//! ```
//!
//! Departures from SeqSLAM: the two sequences are taken at the same rate (keyframes), so they
//! are aligned one to one, without SeqSLAM's search over relative velocities; no local contrast
//! normalisation of the difference matrix (the ego compares one query against each
//! neighbour's candidates, and the inner distances are already on a common scale).

use super::{Descriptor, DescriptorKind, PlaceDescriptor, PlaceView};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SequenceParams {
    /// The single-frame method of every frame (not `sequence`).
    pub inner: DescriptorKind,
    /// Frames L of a sequence.
    pub frames: usize,
}

impl Default for SequenceParams {
    /// L = 5 frames of `intensity-iris` (the paper's input is the BEV intensity image).
    fn default() -> Self {
        Self { inner: DescriptorKind::IntensityIris, frames: 5 }
    }
}

/// The `sequence` stage: single frames from the inner stage, sequences of them by
/// [`SequenceDescriptor::describe_sequence`].
pub struct SequenceDescriptor {
    params: SequenceParams,
    inner: Box<dyn PlaceDescriptor>,
}

impl SequenceDescriptor {
    /// An inner kind of `sequence` is taken as the default inner kind.
    pub fn new(params: SequenceParams) -> Self {
        let inner_kind = match params.inner {
            DescriptorKind::Sequence => SequenceParams::default().inner,
            k => k,
        };
        let params = SequenceParams { inner: inner_kind, frames: params.frames.max(1) };
        Self { params, inner: inner_kind.build() }
    }

    pub fn params(&self) -> &SequenceParams {
        &self.params
    }

    /// Frames L of a full sequence.
    pub fn frames(&self) -> usize {
        self.params.frames
    }

    /// The sequence of `frames` (single-frame descriptors of the inner kind, oldest first):
    /// the last L of them, or all when fewer (a distance is only finite between sequences of
    /// equal length). `None` when one is not a well-formed frame of the inner stage or there
    /// is none.
    pub fn describe_sequence(&self, frames: &[Descriptor]) -> Option<Descriptor> {
        let (rows, cols) = self.inner.shape();
        let last = &frames[frames.len().saturating_sub(self.params.frames)..];
        let fits = |d: &Descriptor| {
            d.kind == self.params.inner
                && d.frames == 1
                && d.rows == rows
                && d.cols == cols
                && d.is_well_formed()
        };
        if last.is_empty() || !last.iter().all(fits) {
            return None;
        }
        let values = last.iter().flat_map(|d| d.values.iter().copied()).collect();
        Some(Descriptor { kind: self.params.inner, frames: last.len(), rows, cols, values })
    }
}

impl PlaceDescriptor for SequenceDescriptor {
    fn name(&self) -> &'static str {
        DescriptorKind::Sequence.name()
    }

    /// The kind of its frames.
    fn kind(&self) -> DescriptorKind {
        self.params.inner
    }

    fn shape(&self) -> (usize, usize) {
        self.inner.shape()
    }

    /// One frame, by the inner stage.
    fn describe(&self, view: &PlaceView) -> Descriptor {
        self.inner.describe(view)
    }

    fn frame_distance(&self, a: &[f32], b: &[f32]) -> f64 {
        self.inner.frame_distance(a, b)
    }
}
