//! Early fusion (merging raw point clouds) and late fusion (merging box lists).

use crate::geometry::{LidarPoint, PointCloud, Pose2};
use crate::perception::decoder::{postprocess, DecoderParams, Detection};

/// Early fusion: the points of every neighbour moved into the ego sensor frame and appended to
/// the ego's. `others` holds (cloud, sender_in_ego, sender sensor height [m]); the heights keep
/// z relative to each sensor consistent (z_ego = z_n + h_n - h_e). Time offsets are kept.
pub fn merge_clouds(
    ego: &PointCloud,
    ego_height_m: f64,
    others: &[(&PointCloud, Pose2, f64)],
) -> PointCloud {
    let mut out = ego.clone();
    for (cloud, pose, h) in others {
        let dz = (h - ego_height_m) as f32;
        out.points.extend(cloud.points.iter().map(|p| {
            let q = pose.transform_point([f64::from(p.x_m), f64::from(p.y_m)]);
            LidarPoint { x_m: q[0] as f32, y_m: q[1] as f32, z_m: p.z_m + dz, ..*p }
        }));
    }
    out
}

/// Late fusion: neighbour boxes moved into the ego frame, pooled with the ego's, then the
/// decoder's post-processing (pre-filter, rotated NMS, cap).
pub fn fuse_boxes(
    ego: &[Detection],
    others: &[(&[Detection], Pose2)],
    params: &DecoderParams,
) -> Vec<Detection> {
    let mut all = ego.to_vec();
    for (dets, pose) in others {
        all.extend(
            dets.iter().map(|d| Detection { bbox: d.bbox.transformed(pose), score: d.score }),
        );
    }
    postprocess(all, params)
}
