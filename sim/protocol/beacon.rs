//! Beacon payload: a CAM-like status message (pose, velocity, size, pose uncertainty and a
//! short path history), about 300 bytes with the envelope.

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

fn f32_at(b: &[u8], at: usize) -> f32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[at..at + 4]);
    f32::from_le_bytes(a)
}

fn f64_at(b: &[u8], at: usize) -> f64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    f64::from_le_bytes(a)
}

impl Beacon {
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(BYTES);
        out.extend_from_slice(&self.pose.x_m.to_le_bytes());
        out.extend_from_slice(&self.pose.y_m.to_le_bytes());
        out.extend_from_slice(&(self.pose.yaw_rad as f32).to_le_bytes());
        for v in [self.speed_mps, self.yaw_rate_rps, self.accel_mps2, self.length_m, self.width_m] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for v in self.pose_cov {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for p in self.path_history {
            out.extend_from_slice(&p[0].to_le_bytes());
            out.extend_from_slice(&p[1].to_le_bytes());
        }
        out
    }

    /// Decodes a beacon payload; `None` when the length is wrong.
    pub fn decode(b: &[u8]) -> Option<Beacon> {
        if b.len() != BYTES {
            return None;
        }
        let mut pose_cov = [0f32; 6];
        for (i, c) in pose_cov.iter_mut().enumerate() {
            *c = f32_at(b, 40 + 4 * i);
        }
        let mut path_history = [[0f32; 2]; BEACON_PATH_POINTS];
        for (i, p) in path_history.iter_mut().enumerate() {
            *p = [f32_at(b, 64 + 8 * i), f32_at(b, 68 + 8 * i)];
        }
        Some(Beacon {
            pose: Pose2::new(f64_at(b, 0), f64_at(b, 8), f64::from(f32_at(b, 16))),
            speed_mps: f32_at(b, 20),
            yaw_rate_rps: f32_at(b, 24),
            accel_mps2: f32_at(b, 28),
            length_m: f32_at(b, 32),
            width_m: f32_at(b, 36),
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
