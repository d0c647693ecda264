//! Global place-recognition descriptors (paper section III-B, "Sequence Descriptor based Place
//! Recognition"): one compact vector per keyframe (or per sliding window of keyframes) that the
//! ego sends to every neighbour to find the vehicle whose local map is most like its own.
//!
//! ```text
//!  KeyframeWindow (last N keyframes)  --points_around(keyframe)-->  points [x, y, z, i]
//!      |                                                                  |
//!      +--image_at(keyframe)--> BevImage (mean intensity, [0, 1])         |
//!      v                                                                  v
//!  PlaceView { image, points }  (the local map around one keyframe, in its sensor frame)
//!      |
//!      +-- scan-context     polar bins of the points, cell = max height      20 x 60 f32
//!      +-- intensity-iris   polar bins of the image, Log-Gabor along the     (2 scales x re/im + mask
//!      |                    sectors, response signs as bits                    x 20 rings) x 60 bits
//!      v
//!  Descriptor (one frame)  --SequenceDescriptor::describe_sequence(last L)-->  Descriptor (L frames)
//!      |
//!      v
//!  distance(a, b): per frame, the minimum over circular column (sector) shifts, so a yaw of
//!  the sensor costs nothing; mean over the frames of a sequence, aligned in order.
//!  Lower is more similar; a malformed or mismatched pair is at f64::INFINITY.
//! ```
//!
//! Registry: [`DescriptorKind`] (`scan-context`, `intensity-iris`, `sequence`) with
//! [`DescriptorKind::build`]. None is learned: they stand in for the paper's SeqVPR (a CNN and
//! transformer sequence descriptor) with published classical methods, each named for what it is.
//! - `scan-context` ([`ScanContext`]): Kim and Kim, "Scan Context: Egocentric Spatial
//!   Descriptor for Place Recognition within 3D Point Cloud Map", IROS 2018.
//! - `intensity-iris` ([`IntensityIris`]): after Wang et al., "LiDAR Iris for Loop-Closure
//!   Detection", IROS 2020, on the BEV intensity image instead of height bits.
//! - `sequence` ([`SequenceDescriptor`]): sequence matching in the role of SeqVPR, as SeqSLAM
//!   (Milford and Wyeth, ICRA 2012) matches a window of frames instead of one; the frames'
//!   descriptors are `intensity-iris` by default.
//!
//! How the simulator uses them, per keyframe of a CAV:
//! 1. push the keyframe (pose, deskewed points) into its [`KeyframeWindow`]; take
//!    `points = window.points_around(&pose)` and `image = window.image_at(&pose, &params)`;
//! 2. `frame = stage.describe(&PlaceView { image: &image, points: &points })`, kept in a
//!    history of the CAV's keyframes;
//! 3. for `sequence`, `seq.describe_sequence(&history)` stacks the last L frames (oldest
//!    first; `None` until a frame exists); a single-frame kind sends `frame` itself;
//! 4. the request carries [`crate::codec::encode_place`] of that descriptor (default sizes:
//!    `scan-context` 4 810 B, `intensity-iris` 760 B, `sequence` of 5 iris frames 3 760 B);
//!    a neighbour decodes it and ranks its own keyframes' descriptors of the same kind and
//!    frame count by `distance`.
//!
//! A sequence's distance is the mean of the frame distances, frame k against frame k, so two
//! sequences compare only when both have L frames.
//!
//! [`KeyframeWindow`]: crate::slam::bev::KeyframeWindow

mod iris;
mod polar;
mod scan_context;
mod sequence;

pub use iris::{IntensityIris, IrisParams};
pub use polar::polar_cell;
pub use scan_context::{ScanContext, ScanContextParams};
pub use sequence::{SequenceDescriptor, SequenceParams};

use crate::slam::bev::BevImage;
use serde::{Deserialize, Serialize};

/// What a descriptor sees of one keyframe: its local map in its sensor frame.
#[derive(Debug, Clone, Copy)]
pub struct PlaceView<'a> {
    /// The BEV intensity image of the local map, centred on the keyframe's sensor.
    pub image: &'a BevImage,
    /// The local map's points `[x_m, y_m, z_m, intensity]` in the keyframe's sensor frame.
    pub points: &'a [[f32; 4]],
}

/// A global descriptor: `frames` frames of `rows x cols` values each, frame-major then
/// row-major (`(frame * rows + row) * cols + col`). Columns are angular sectors: a yaw of the
/// sensor is a circular shift of the columns. `kind` is the single-frame method of every frame
/// (never [`DescriptorKind::Sequence`]); a single-frame descriptor has `frames == 1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Descriptor {
    pub kind: DescriptorKind,
    pub frames: usize,
    pub rows: usize,
    pub cols: usize,
    pub values: Vec<f32>,
}

impl Descriptor {
    /// Values of one frame.
    pub fn frame_len(&self) -> usize {
        self.rows * self.cols
    }

    /// Frame `k`'s values, `None` past the last frame or on a descriptor of the wrong length.
    pub fn frame(&self, k: usize) -> Option<&[f32]> {
        let n = self.frame_len();
        if k >= self.frames || !self.is_well_formed() {
            return None;
        }
        self.values.get(k * n..(k + 1) * n)
    }

    /// The shape matches the values, there is at least one frame and every value is finite.
    pub fn is_well_formed(&self) -> bool {
        let n = self.frames.checked_mul(self.rows).and_then(|v| v.checked_mul(self.cols));
        self.frames > 0
            && self.rows > 0
            && self.cols > 0
            && n == Some(self.values.len())
            && self.values.iter().all(|v| v.is_finite())
    }
}

/// A single-frame place descriptor stage.
///
/// Contract: `describe` is deterministic (the same view gives bit-identical values) and its
/// output is well formed; `distance` is finite, non-negative and symmetric for two well-formed
/// descriptors of this stage's kind and shape with the same number of frames, `0` (or the
/// method's minimum) for a descriptor and itself, and `f64::INFINITY`, never a panic, for
/// anything else. Descriptors of several frames are compared frame k against frame k, and the
/// frame distances averaged.
pub trait PlaceDescriptor: Send + Sync {
    fn name(&self) -> &'static str;
    /// The kind of the single-frame descriptors this stage makes.
    fn kind(&self) -> DescriptorKind;
    /// `(rows, cols)` of one frame.
    fn shape(&self) -> (usize, usize);
    fn describe(&self, view: &PlaceView) -> Descriptor;
    /// The distance of two frames of this stage's shape (both of `rows * cols` finite values).
    fn frame_distance(&self, a: &[f32], b: &[f32]) -> f64;

    /// Lower is more similar; see the trait's contract.
    fn distance(&self, a: &Descriptor, b: &Descriptor) -> f64 {
        mean_frame_distance(self.kind(), self.shape(), a, b, |x, y| self.frame_distance(x, y))
    }
}

/// The mean over aligned frames of `frame_distance`, after the checks of the trait's contract.
/// The pair is put in a canonical order first, so that the result is symmetric to the last bit.
pub(crate) fn mean_frame_distance(
    kind: DescriptorKind,
    (rows, cols): (usize, usize),
    a: &Descriptor,
    b: &Descriptor,
    frame_distance: impl Fn(&[f32], &[f32]) -> f64,
) -> f64 {
    let fits =
        |d: &Descriptor| d.kind == kind && d.rows == rows && d.cols == cols && d.is_well_formed();
    if !fits(a) || !fits(b) || a.frames != b.frames {
        return f64::INFINITY;
    }
    let (a, b) = if canonical_le(a, b) { (a, b) } else { (b, a) };
    let mut sum = 0.0;
    for k in 0..a.frames {
        match (a.frame(k), b.frame(k)) {
            (Some(x), Some(y)) => sum += frame_distance(x, y),
            _ => return f64::INFINITY,
        }
    }
    let d = sum / a.frames as f64;
    if d.is_finite() {
        d.max(0.0)
    } else {
        f64::INFINITY
    }
}

fn canonical_le(a: &Descriptor, b: &Descriptor) -> bool {
    for (x, y) in a.values.iter().zip(&b.values) {
        match x.total_cmp(y) {
            std::cmp::Ordering::Less => return true,
            std::cmp::Ordering::Greater => return false,
            std::cmp::Ordering::Equal => {}
        }
    }
    true
}

/// The registry of place descriptors, as a scenario names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DescriptorKind {
    /// Maximum height in 20 rings x 60 sectors of the points ([`ScanContext`]).
    ScanContext,
    /// Log-Gabor phase bits of the polar BEV intensity image ([`IntensityIris`]).
    IntensityIris,
    /// A window of 5 `intensity-iris` frames matched in order ([`SequenceDescriptor`]).
    #[default]
    Sequence,
}

impl DescriptorKind {
    pub const ALL: [DescriptorKind; 3] =
        [DescriptorKind::ScanContext, DescriptorKind::IntensityIris, DescriptorKind::Sequence];

    pub fn name(self) -> &'static str {
        match self {
            DescriptorKind::ScanContext => "scan-context",
            DescriptorKind::IntensityIris => "intensity-iris",
            DescriptorKind::Sequence => "sequence",
        }
    }

    /// The byte that names a frame kind in a message (see [`crate::codec::encode_place`]).
    pub fn code(self) -> u8 {
        match self {
            DescriptorKind::ScanContext => 1,
            DescriptorKind::IntensityIris => 2,
            DescriptorKind::Sequence => 3,
        }
    }

    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.code() == code)
    }

    /// The stage with its default parameters. For `sequence`, the stage's
    /// [`describe`](PlaceDescriptor::describe) gives the single frames that
    /// [`SequenceDescriptor::describe_sequence`] stacks; use [`DescriptorKind::build_sequence`]
    /// to reach that method.
    pub fn build(self) -> Box<dyn PlaceDescriptor> {
        match self {
            DescriptorKind::ScanContext => Box::new(ScanContext::new(ScanContextParams::default())),
            DescriptorKind::IntensityIris => Box::new(IntensityIris::new(IrisParams::default())),
            DescriptorKind::Sequence => {
                Box::new(SequenceDescriptor::new(SequenceParams::default()))
            }
        }
    }

    /// A sequence stage over this kind's single frames (`sequence` itself gives the default,
    /// `intensity-iris` frames), L frames as [`SequenceParams::default`].
    pub fn build_sequence(self) -> SequenceDescriptor {
        let inner = match self {
            DescriptorKind::Sequence => SequenceParams::default().inner,
            other => other,
        };
        SequenceDescriptor::new(SequenceParams { inner, ..SequenceParams::default() })
    }
}

#[cfg(test)]
mod tests;
