//! What goes into a vehicle stack and what comes out of it. Nothing here is I/O: the run turns
//! outgoing messages into channel sends, timers into kernel events, and estimates into
//! evaluation and output-sink calls.

use crate::protocol::MessageKind;
use crate::sensors::{GnssFix, WheelOdometrySample};
use slammot_algos::perception::Detection;
use slammot_algos::slam::odometry::OdometryEstimate;
use slammot_algos::trust::{CheckKind, Verdict};
use slammot_algos::{PointCloud, Pose2};
use std::fmt;
use std::sync::Arc;

/// One LiDAR sweep of the CAV, handed over at its start.
#[derive(Debug, Clone)]
pub struct SweepInput {
    /// Start of the sweep [ns]: the stamp of everything derived from it.
    pub stamp_ns: u64,
    /// End of the sweep [ns] (its last point).
    pub end_ns: u64,
    /// The points, in the sensor frame at the sweep start, with per-point time.
    pub cloud: Arc<PointCloud>,
    /// The reference localization at the sweep start (exact, as an RTK-INS would give it): the
    /// input of the baseline pose sources. Stages read poses only through the
    /// [`PoseSource`](slammot_algos::localization::PoseSource).
    pub reference_pose: Pose2,
}

/// Sensor data of the CAV itself.
#[derive(Debug, Clone)]
pub enum SensorInput {
    Lidar(SweepInput),
    Gnss(GnssFix),
    WheelOdometry(WheelOdometrySample),
}

/// A deadline the stack sets for itself. Each names the frame (sweep stamp) it belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Timer {
    /// The single-vehicle front end of the frame is done (processing time elapsed).
    FrontEnd { stamp_ns: u64 },
    /// As ego: choose among the handshake replies of the frame.
    Select { stamp_ns: u64 },
    /// As ego: fuse what arrived for the frame.
    Fuse { stamp_ns: u64 },
    /// As cooperative SLAM ego: choose among the similarity replies of the query at the
    /// keyframe `stamp_ns`.
    SlamSelect { stamp_ns: u64 },
    /// The odometry has the whole sweep (its end): its pose estimate is out.
    Odometry { stamp_ns: u64 },
}

impl Timer {
    /// The event-log text of this timer of CAV `cav`.
    pub fn describe(&self, cav: usize, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Timer::FrontEnd { stamp_ns } => write!(f, "front-end cav{cav} sweep={stamp_ns}"),
            Timer::Select { stamp_ns } => write!(f, "select cav{cav} sweep={stamp_ns}"),
            Timer::Fuse { stamp_ns } => write!(f, "fuse cav{cav} sweep={stamp_ns}"),
            Timer::Odometry { stamp_ns } => write!(f, "odometry cav{cav} sweep={stamp_ns}"),
            Timer::SlamSelect { stamp_ns } => {
                write!(f, "slam-select cav{cav} keyframe={stamp_ns}")
            }
        }
    }
}

/// A message the stack wants sent (its sender is the stack's CAV).
#[derive(Debug, Clone)]
pub struct Outgoing {
    /// `None`: broadcast.
    pub to: Option<u32>,
    pub kind: MessageKind,
    /// The sensor time the content refers to [ns].
    pub stamp_ns: u64,
    pub payload: Vec<u8>,
    /// OPV2V shared-map cells (1.6 m) the carried feature cells cover, each once (for the
    /// OPV2V-equivalent volume).
    pub cells: u64,
}

/// Detections of one fused ego frame, in the ego's sensor frame at the sweep start.
#[derive(Debug, Clone)]
pub struct DetectionEstimate {
    pub stamp_ns: u64,
    pub detections: Vec<Detection>,
    /// Neighbours whose data was fused.
    pub fused_from: Vec<u32>,
    /// The frame's own sweep (for snapshots and recordings).
    pub cloud: Arc<PointCloud>,
    /// With `[defences]`: how each neighbour of the frame was judged.
    pub judgements: Vec<Judgement>,
}

/// How the ego's defences judged one neighbour in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Judgement {
    pub sender: u32,
    /// Every configured check's verdict.
    pub verdicts: Vec<(CheckKind, Verdict)>,
    /// The trust after this frame.
    pub trust: f64,
    /// Whether the trust is below the threshold (the neighbour is flagged).
    pub below_threshold: bool,
    /// Whether it was left out of the fusion (flagged, in `exclude` mode).
    pub excluded: bool,
    /// Whether data of it reached the frame (else only stray messages were judged).
    pub had_data: bool,
}

/// What the stack estimates, for evaluation (detections, the own pose, tracks).
#[derive(Debug, Clone)]
pub enum Estimate {
    Detections(DetectionEstimate),
    /// The odometry's pose of one sweep, in the CAV's own map frame (the sensor frame of its
    /// first sweep). Boxed: with its 6x6 covariance it is four times a detection estimate.
    Pose(Box<OdometryEstimate>),
    /// The cooperative SLAM back end's pose of one sweep, in the same map frame: the last
    /// keyframe's optimised pose and the odometry since (the online estimate, as the CAV
    /// believed it then). The other fields are the odometry's of the sweep.
    CooperativePose(Box<OdometryEstimate>),
    /// One inter-vehicle relative pose attempt of an ego (cooperative SLAM).
    InterVehicle(Box<InterVehicleEstimate>),
    /// A neighbour's descriptor distances of all its keyframes to one ego query (what its
    /// reply chose the best of), for the place-recognition metrics.
    PlaceDistances(Box<PlaceDistances>),
    /// The tracker's confirmed tracks and ego pose of one fused frame (map frame).
    Tracks(Box<super::tracking::TrackEstimate>),
}

/// The distances a neighbour computed for one descriptor query.
#[derive(Debug, Clone)]
pub struct PlaceDistances {
    pub ego: u32,
    pub query_stamp_ns: u64,
    /// `(keyframe stamp, distance)` of every keyframe of the neighbour that had a descriptor.
    pub candidates: Vec<(u64, f64)>,
}

/// An ego's attempt at the relative pose of a neighbour's keyframe, with what the evaluation
/// needs to judge it against the truth (keypoints and matches, both frames' stamps).
#[derive(Debug, Clone)]
pub struct InterVehicleEstimate {
    /// The ego's query keyframe [ns].
    pub ego_stamp_ns: u64,
    pub neighbour: u32,
    /// The neighbour's keyframe [ns].
    pub neighbour_stamp_ns: u64,
    /// Descriptor distance of the neighbour's similarity reply (descriptor exchanges only).
    pub distance: Option<f64>,
    /// Keypoint positions of the ego's and the neighbour's keyframes, each in its sensor frame
    /// [m].
    pub query_keypoints_m: Vec<[f64; 2]>,
    pub train_keypoints_m: Vec<[f64; 2]>,
    /// `(query, train)` keypoint indices of the matches.
    pub matches: Vec<(u32, u32)>,
    /// The accepted relative pose (neighbour keyframe in the ego keyframe) and its inliers, or
    /// why RANSAC rejected the matches.
    pub outcome: Result<(Pose2, usize), String>,
    /// Whether the constraint entered the ego's pose graph.
    pub in_graph: bool,
    /// Refused unmatched: the neighbour was below the perception defences' trust threshold
    /// (`[defences] mode = "exclude"`) when its keyframe arrived.
    pub distrusted: bool,
}

/// Everything one call into a stack produced, in the order it was produced.
#[derive(Debug, Default)]
pub struct StackOutput {
    pub messages: Vec<Outgoing>,
    /// `(at_ns, timer)`, scheduled by the run in this order.
    pub timers: Vec<(u64, Timer)>,
    pub estimates: Vec<Estimate>,
}

impl StackOutput {
    pub fn timer(&mut self, at_ns: u64, timer: Timer) {
        self.timers.push((at_ns, timer));
    }

    /// Appends everything `other` produced after what this holds.
    pub fn append(&mut self, mut other: StackOutput) {
        self.messages.append(&mut other.messages);
        self.timers.append(&mut other.timers);
        self.estimates.append(&mut other.estimates);
    }
}
