//! Cooperative perception (paper section III-C, CE CoBEVT) with classical stand-ins for the
//! learned parts: a hand-crafted pillar encoder in place of PointPillars, a cluster-and-fit
//! detector in place of the detection head, and confidence-weighted axial attention without
//! learned weights in place of CoBEVT's fused axial attention.
//!
//! ```text
//!  PointCloud (sensor frame) --encode_pillars--> F (H x W x 10)
//!        F --confidence_map--> C in [0,1] --> D = C > 0.2, N = 1 - C
//!        F, C, D, N --selection policy--> whom to ask, which cells (M = f2(C_n . N_e))
//!        F_e + warp(F_n) --fusion (attention | max | mean)--> fused F
//!        fused F --decode_boxes--> Detection (oriented box, score), NMS 0.15, <= 100
//!   (clusters scored by the heuristic product or the trained cluster classifier, `classifier`)
//! ```
//!
//! Every function takes explicit inputs (maps, poses, params) and knows nothing of the
//! simulator: it runs on recorded sweeps as well.

pub mod classifier;
pub mod confidence;
pub mod decoder;
pub mod detection;
pub mod detector;
pub mod encoder;
pub mod fusion;
pub mod grid;
pub mod nms;
pub mod objects;
pub mod selection;
pub mod synthetic;

pub use classifier::ClusterScorer;
pub use confidence::{confidence_map, dynamic_mask, request_map, ConfidenceParams};
pub use decoder::{decode_boxes, postprocess, DecoderParams, Detection};
pub use detector::{BevDetector, ClassicalBevDetector, DetectorParams, FrontEnd};
pub use encoder::{encode_pillars, PillarParams, NUM_CHANNELS};
pub use grid::{BevGrid, BinaryMask, FeatureMap};
pub use nms::rotated_nms;
pub use objects::{find_objects, LshapeTies, ObjectCluster, ObjectParams};
