//! The single-vehicle front end as one pluggable stage: sweep in, F / C / D / N / boxes out.

use super::confidence::{confidence_map, dynamic_mask, request_map, ConfidenceParams};
use super::decoder::{decode_boxes, DecoderParams, Detection};
use super::encoder::{encode_pillars, PillarParams};
use super::grid::{BinaryMask, FeatureMap};
use crate::geometry::PointCloud;
use serde::{Deserialize, Serialize};

/// Everything the front end makes of one sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontEnd {
    pub features: FeatureMap,
    pub confidence: Vec<f32>,
    pub dynamic: BinaryMask,
    pub request: Vec<f32>,
    pub detections: Vec<Detection>,
}

/// One pluggable BEV detector.
pub trait BevDetector: Send + Sync {
    fn name(&self) -> &'static str;
    /// Encode the sweep and derive C, D, N and the single-vehicle boxes.
    fn front_end(&self, cloud: &PointCloud) -> FrontEnd;
    /// Decode boxes from a (possibly fused) feature map.
    fn decode(&self, features: &FeatureMap) -> Vec<Detection>;
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DetectorParams {
    pub pillars: PillarParams,
    pub confidence: ConfidenceParams,
    pub decoder: DecoderParams,
}

/// Hand-crafted pillar features plus cluster-and-fit boxes: the classical stand-in for
/// PointPillars.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClassicalBevDetector {
    pub params: DetectorParams,
}

impl BevDetector for ClassicalBevDetector {
    fn name(&self) -> &'static str {
        "classical-pillars"
    }

    fn front_end(&self, cloud: &PointCloud) -> FrontEnd {
        let p = &self.params;
        let features = encode_pillars(cloud, &p.pillars);
        let confidence = confidence_map(&features, &p.confidence);
        let dynamic = dynamic_mask(&features, &confidence, &p.confidence);
        let request = request_map(&confidence);
        let detections = decode_boxes(&features, &p.decoder);
        FrontEnd { features, confidence, dynamic, request, detections }
    }

    fn decode(&self, features: &FeatureMap) -> Vec<Detection> {
        decode_boxes(features, &self.params.decoder)
    }
}
