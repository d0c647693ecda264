//! Greedy rotated non-maximum suppression with the rotated BEV IoU of `geometry`.

use super::detection::Detection;
use crate::geometry::bev_iou;

/// Keeps detections in descending score (ties by input order), dropping every box whose IoU with
/// an already kept box exceeds `iou_threshold`.
pub fn rotated_nms(dets: &[Detection], iou_threshold: f64) -> Vec<Detection> {
    let mut order: Vec<usize> = (0..dets.len()).collect();
    order.sort_by(|&a, &b| dets[b].score.total_cmp(&dets[a].score).then(a.cmp(&b)));
    let mut kept: Vec<Detection> = Vec::new();
    for i in order {
        let d = dets[i];
        if kept.iter().all(|k| bev_iou(&k.bbox, &d.bbox) <= iou_threshold) {
            kept.push(d);
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::OrientedBox;

    #[test]
    fn removes_overlapping_duplicate_keeps_distinct() {
        let a = Detection { bbox: OrientedBox::new(0.0, 0.0, 0.0, 3.9, 1.6), score: 0.9 };
        let dup = Detection { bbox: OrientedBox::new(0.3, 0.1, 0.05, 3.9, 1.6), score: 0.6 };
        let far = Detection { bbox: OrientedBox::new(10.0, 0.0, 0.0, 3.9, 1.6), score: 0.5 };
        let out = rotated_nms(&[dup, far, a], 0.15);
        assert_eq!(out.len(), 2);
        assert_eq!(out[0], a);
        assert_eq!(out[1], far);
    }
}
