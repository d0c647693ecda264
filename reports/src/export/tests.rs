//! Round trips of every format, and malformed input. Text round trips hold to the written
//! precision: 1e-6 m for positions, 1e-9 for angles and g2o values.

use super::*;
use crate::metrics::tracking::TrackObject;
use crate::metrics::trajectory::StampedPose;
use slammot_algos::{LidarPoint, OrientedBox, PointCloud, Pose2, Se3};

fn ok<T>(r: Result<T, ExportError>) -> T {
    r.unwrap_or_else(|e| panic!("export error: {e}"))
}

#[test]
fn tum_round_trip_and_quaternion() {
    let poses = vec![
        StampedPose::new(0, Pose2::new(0.0, 0.0, 0.0)),
        StampedPose::new(1_234_567_891, Pose2::new(12.345678, -3.5, 2.5)),
        StampedPose::new(20_000_000_000, Pose2::new(-1.0, 4.0, -3.0)),
    ];
    let mut buf = Vec::new();
    ok(write_tum(&mut buf, &poses));
    let text = String::from_utf8_lossy(&buf).to_string();
    // yaw 2.5: qz = sin(1.25) = 0.948984619, qw = cos(1.25) = 0.315322362.
    assert!(text.lines().nth(1).is_some_and(|l| l
        == "1.234567891 12.345678 -3.500000 0.000000 0.000000000 0.000000000 0.948984619 0.315322362"));
    let back = ok(read_tum(text.as_bytes()));
    assert_eq!(back.len(), 3);
    for (a, b) in poses.iter().zip(&back) {
        assert_eq!(a.t_ns, b.t_ns);
        assert!((a.pose.x_m - b.pose.x_m).abs() < 1e-6 && (a.pose.y_m - b.pose.y_m).abs() < 1e-6);
        assert!(slammot_algos::geometry::wrap_angle(a.pose.yaw_rad - b.pose.yaw_rad).abs() < 1e-8);
    }
}

#[test]
fn tum_reader_skips_comments_and_rejects_bad_lines() {
    let text = "# timestamp tx ty tz qx qy qz qw\n\n0.5 1 2 0 0 0 0 1\n";
    let p = ok(read_tum(text.as_bytes()));
    assert_eq!((p.len(), p[0].t_ns), (1, 500_000_000));
    assert!(matches!(
        read_tum("0.5 1 2 0 0 0\n".as_bytes()),
        Err(ExportError::Parse { line: 1, .. })
    ));
    assert!(matches!(
        read_tum("x 1 2 0 0 0 0 1\n".as_bytes()),
        Err(ExportError::Parse { line: 1, .. })
    ));
    // A scaled yaw-only quaternion (x2) still reads as yaw pi/2.
    let q = ok(read_tum("1 0 0 0 0 0 1.414213562 1.414213562\n".as_bytes()));
    assert!((q[0].pose.yaw_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{:?}", q[0]);
    assert!(read_tum("1 0 0 0 0 0 0 0\n".as_bytes()).is_err());
    assert_eq!(parse_seconds("1.5e-3"), Some(1_500_000));
    assert_eq!(parse_seconds("-1.0"), None);
}

#[test]
fn mot_round_trip_is_one_based() {
    let rows = vec![
        TrackRow {
            frame: 0,
            object: TrackObject::new(0, 1.5, -2.25, 0.3, 8.0),
            length_m: 3.9,
            width_m: 1.6,
            score: 0.75,
        },
        TrackRow {
            frame: 9,
            object: TrackObject::new(41, -7.0, 3.0, -1.2, 0.0),
            length_m: 4.5,
            width_m: 1.8,
            score: 1.0,
        },
    ];
    let mut buf = Vec::new();
    ok(write_mot_tracks(&mut buf, &rows));
    let text = String::from_utf8_lossy(&buf).to_string();
    assert!(
        text.starts_with(
            "1,1,1.500000,-2.250000,3.900000,1.600000,0.750000,0.300000000,8.000000\n"
        ),
        "{text}"
    );
    let back = ok(read_mot_tracks(text.as_bytes()));
    assert_eq!(back.len(), 2);
    for (a, b) in rows.iter().zip(&back) {
        assert_eq!((a.frame, a.object.id), (b.frame, b.object.id));
        assert!(
            (a.object.x_m - b.object.x_m).abs() < 1e-6
                && (a.object.yaw_rad - b.object.yaw_rad).abs() < 1e-9
        );
        assert!((a.score - b.score).abs() < 1e-6 && (a.length_m - b.length_m).abs() < 1e-6);
    }
    assert!(read_mot_tracks("0,1,0,0,0,0,0,0,0\n".as_bytes()).is_err(), "frame 0 is not 1-based");
}

#[test]
fn mot_frames_groups_rows_by_frame() {
    let row = |frame: u32, id: u32| TrackRow {
        frame,
        object: TrackObject::new(id, id as f64, 0.0, 0.0, 0.0),
        length_m: 4.5,
        width_m: 1.8,
        score: 1.0,
    };
    // Frame 2 has hypotheses only, frame 5 ground truth only, frame 3 nothing (not produced).
    let gt = [row(5, 1), row(0, 1), row(0, 2)];
    let hyp = [row(2, 7), row(0, 9)];
    let frames = mot_frames(&gt, &hyp);
    let summary: Vec<(u32, Vec<u32>, Vec<u32>)> = frames
        .iter()
        .map(|f| {
            let ids = |v: &[TrackObject]| v.iter().map(|o| o.id).collect::<Vec<_>>();
            (f.frame, ids(&f.ground_truth), ids(&f.hypotheses))
        })
        .collect();
    assert_eq!(summary, vec![(0, vec![1, 2], vec![9]), (2, vec![], vec![7]), (5, vec![1], vec![])]);
    assert!(mot_frames(&[], &[]).is_empty());
}

#[test]
fn detection_and_ground_truth_csv_round_trip() {
    let b = OrientedBox::new(100.123456, -20.5, 1.25, 3.9, 1.6);
    let dets = vec![DetectionRow { frame: 3, ego: 1, t_ns: 300_000_000, bbox: b, score: 0.875 }];
    let gts = vec![GroundTruthRow { frame: 3, ego: 1, t_ns: 300_000_000, id: 17, bbox: b }];
    let (mut d, mut g) = (Vec::new(), Vec::new());
    ok(write_detection_csv(&mut d, &dets));
    ok(write_ground_truth_csv(&mut g, &gts));
    let dtext = String::from_utf8_lossy(&d).to_string();
    assert_eq!(dtext.lines().next(), Some(DETECTION_CSV_HEADER));
    assert_eq!(
        dtext.lines().nth(1),
        Some("3,1,0.300000000,100.123456,-20.500000,1.250000000,3.900000,1.600000,0.875000")
    );
    let dback = ok(read_detection_csv(d.as_slice()));
    let gback = ok(read_ground_truth_csv(g.as_slice()));
    assert_eq!((dback.len(), gback.len()), (1, 1));
    assert_eq!(
        (dback[0].frame, dback[0].ego, dback[0].t_ns, dback[0].score),
        (3, 1, 300_000_000, 0.875)
    );
    assert_eq!((gback[0].id, gback[0].t_ns), (17, 300_000_000));
    for back in [dback[0].bbox, gback[0].bbox] {
        assert!((back.x_m - b.x_m).abs() < 1e-6 && (back.yaw_rad - b.yaw_rad).abs() < 1e-9);
    }
    assert!(read_detection_csv(g.as_slice()).is_err(), "wrong header must be rejected");
}

#[test]
fn kitti_bin_round_trip_is_exact() {
    let cloud = PointCloud {
        stamp_ns: 0,
        points: vec![
            LidarPoint { x_m: 1.5, y_m: -2.25, z_m: 0.125, intensity: 0.5, time_offset_s: 0.0 },
            LidarPoint { x_m: -100.1, y_m: 3.3, z_m: -1.7, intensity: 1.0, time_offset_s: 0.0 },
        ],
    };
    let mut buf = Vec::new();
    ok(write_kitti_bin(&mut buf, &cloud));
    assert_eq!(buf.len(), 32);
    assert_eq!(&buf[0..4], &1.5f32.to_le_bytes());
    assert_eq!(ok(read_kitti_bin(buf.as_slice())), cloud);
    assert!(matches!(read_kitti_bin(&buf[..31]), Err(ExportError::BinLength { len: 31 })));
}

#[test]
fn g2o_round_trip_with_symmetric_information() {
    let info = [[100.0, 1.0, 0.5], [1.0, 200.0, 0.25], [0.5, 0.25, 1000.0]];
    let graph = G2oGraph {
        vertices: vec![
            G2oVertex { id: 0, pose: Pose2::IDENTITY },
            G2oVertex { id: 1, pose: Pose2::new(1.0, 0.5, 0.1) },
        ],
        edges: vec![G2oEdge {
            from: 0,
            to: 1,
            measurement: Pose2::new(1.0, 0.5, 0.1),
            information: info,
        }],
    };
    let mut buf = Vec::new();
    ok(write_g2o(&mut buf, &graph));
    let text = String::from_utf8_lossy(&buf).to_string() + "FIX 0\n# comment\n";
    assert!(text.contains("EDGE_SE2 0 1 1.000000000 0.500000000 0.100000000 100.000000000 1.000000000 0.500000000 200.000000000 0.250000000 1000.000000000"));
    let (back, skipped) = ok(read_g2o(text.as_bytes()));
    assert_eq!(skipped, 1);
    assert_eq!(back, graph);
    assert!(matches!(
        read_g2o("EDGE_SE2 0 1 1 2\n".as_bytes()),
        Err(ExportError::Parse { line: 1, .. })
    ));
}

#[test]
fn kitti_poses_round_trip_within_written_precision() {
    use nalgebra::{UnitQuaternion, Vector3};
    let poses = vec![
        Se3::IDENTITY,
        Se3::new(
            UnitQuaternion::from_euler_angles(0.01, -0.02, 1.2),
            Vector3::new(12.5, -3.25, 0.4),
        ),
    ];
    let mut buf = Vec::new();
    ok(write_kitti_poses(&mut buf, &poses));
    let text = String::from_utf8_lossy(&buf).to_string();
    assert_eq!(text.lines().count(), 2);
    assert!(text.starts_with("1.000000000 0.000000000 0.000000000 0.000000000 0.000000000"));
    let back = ok(read_kitti_poses(text.as_bytes()));
    assert_eq!(back.len(), 2);
    for (a, b) in poses.iter().zip(&back) {
        assert!((a.translation_m - b.translation_m).norm() < 1e-8);
        assert!(a.rotation.angle_to(&b.rotation) < 1e-8);
    }
    assert!(matches!(
        read_kitti_poses("1 2 3\n".as_bytes()),
        Err(ExportError::Parse { line: 1, .. })
    ));
}

#[test]
fn tum_se3_writes_translation_and_quaternion() {
    use nalgebra::{UnitQuaternion, Vector3};
    let q = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5);
    let pose = Se3::new(q, Vector3::new(1.0, 2.0, 1.9));
    let mut buf = Vec::new();
    ok(write_tum_se3(&mut buf, &[(1_500_000_000, pose)]));
    let text = String::from_utf8_lossy(&buf).to_string();
    let (qz, qw) = 0.25f64.sin_cos();
    assert_eq!(
        text.trim(),
        format!("1.500000000 1.000000 2.000000 1.900000 0.000000000 0.000000000 {qz:.9} {qw:.9}")
    );
    let back = ok(read_tum(text.as_bytes()));
    assert!((back[0].pose.yaw_rad - 0.5).abs() < 1e-8);
}
