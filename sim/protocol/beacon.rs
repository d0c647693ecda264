//! Beacon payload: a CAM-like status message (pose, velocity, size, pose uncertainty and a
//! short path history), about 300 bytes with the envelope.

use slammot_algos::codec::{Reader, Writer};
use slammot_algos::Pose2;

/// Number of past positions carried in the path history.
pub const BEACON_PATH_POINTS: usize = 26;

/// What a CAV says about itself every beacon period.
#[derive(Debug, Clone, PartialEq)]
pub struct Beacon {
    pub pose: Pose2,
    pub speed_mps: f32,
    pub yaw_rate_rps: f32,
    pub accel_mps2: f32,
    pub length_m: f32,
    pub width_m: f32,
    /// Upper triangle of the pose covariance (xx, xy, xyaw, yy, yyaw, yawyaw).
    pub pose_cov: [f32; 6],
    /// Past positions relative to the current one [m], newest first; zero-padded.
    pub path_history: [[f32; 2]; BEACON_PATH_POINTS],
}

const BYTES: usize = 8 + 8 + 4 + 5 * 4 + 6 * 4 + BEACON_PATH_POINTS * 8;

impl Beacon {
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer { buf: Vec::with_capacity(BYTES) };
        w.f64(self.pose.x_m);
        w.f64(self.pose.y_m);
        w.f32(self.pose.yaw_rad as f32);
        for v in [self.speed_mps, self.yaw_rate_rps, self.accel_mps2, self.length_m, self.width_m] {
            w.f32(v);
        }
        for v in self.pose_cov {
            w.f32(v);
        }
        for p in self.path_history {
            w.f32(p[0]);
            w.f32(p[1]);
        }
        w.buf
    }

    /// Decodes a beacon payload; `None` when the length is wrong or a value is not finite.
    pub fn decode(b: &[u8]) -> Option<Beacon> {
        let mut r = Reader::new(b);
        let (x_m, y_m, yaw) = (r.f64().ok()?, r.f64().ok()?, r.f32().ok()?);
        let mut scalars = [0f32; 5];
        for v in scalars.iter_mut() {
            *v = r.f32().ok()?;
        }
        let mut pose_cov = [0f32; 6];
        for c in pose_cov.iter_mut() {
            *c = r.f32().ok()?;
        }
        let mut path_history = [[0f32; 2]; BEACON_PATH_POINTS];
        for p in path_history.iter_mut() {
            *p = [r.f32().ok()?, r.f32().ok()?];
        }
        r.finish().ok()?;
        let [speed_mps, yaw_rate_rps, accel_mps2, length_m, width_m] = scalars;
        Some(Beacon {
            pose: Pose2::new(x_m, y_m, f64::from(yaw)),
            speed_mps,
            yaw_rate_rps,
            accel_mps2,
            length_m,
            width_m,
            pose_cov,
            path_history,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{encode, MessageKind};

    #[test]
    fn beacon_round_trip_and_about_300_bytes() {
        let b = Beacon {
            pose: Pose2::new(10.5, -3.25, 0.5),
            speed_mps: 8.0,
            yaw_rate_rps: 0.1,
            accel_mps2: -0.5,
            length_m: 4.5,
            width_m: 1.8,
            pose_cov: [0.1, 0.0, 0.0, 0.1, 0.0, 0.01],
            path_history: [[1.0, 2.0]; BEACON_PATH_POINTS],
        };
        let payload = b.encode();
        let back = Beacon::decode(&payload).unwrap();
        assert_eq!(back.pose.x_m, 10.5);
        assert_eq!(back.path_history, b.path_history);
        let msg = encode(MessageKind::Beacon, 0, 0, 0, &payload);
        assert!((280..=320).contains(&msg.len()), "beacon message is {} bytes", msg.len());
        assert!(Beacon::decode(&payload[1..]).is_none());
    }
}
