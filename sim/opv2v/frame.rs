//! One OPV2V annotation file (`%06d.yaml`): the CAV's poses and speed and the vehicles around
//! it, in OPV2V's frame and units, to and from [`Yaml`].

use super::convert::OpvPose;
use super::yaml::Yaml;

/// km/h per m/s.
pub const KMH_PER_MPS: f64 = 3.6;

/// A vehicle of `vehicles`: CARLA frame, metres, degrees, km/h.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleYaml {
    /// The bottom centre of the box.
    pub location_m: [f64; 3],
    /// Roll, yaw, pitch [deg].
    pub angle_deg: [f64; 3],
    /// From `location` to the box centre, in world axes [m].
    pub center_m: [f64; 3],
    /// Half length, half width, half height [m].
    pub extent_m: [f64; 3],
    pub speed_kmh: f64,
}

/// The annotation of one CAV at one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameYaml {
    /// Ego speed [km/h].
    pub ego_speed_kmh: f64,
    /// The LiDAR's true pose at the sweep start.
    pub lidar_pose: OpvPose,
    /// The vehicle's true pose (box centre at ground height) at the sweep start.
    pub true_ego_pos: OpvPose,
    /// The simulated time of the sweep start [s] (not an OPV2V key; absent in OPV2V's files).
    pub sweep_start_s: Option<f64>,
    /// Every other vehicle with a LiDAR return in its box, by vehicle id.
    pub vehicles: Vec<(u32, VehicleYaml)>,
}

impl VehicleYaml {
    fn to_yaml(self) -> Yaml {
        Yaml::Map(vec![
            ("angle".into(), Yaml::floats(&self.angle_deg)),
            ("center".into(), Yaml::floats(&self.center_m)),
            ("extent".into(), Yaml::floats(&self.extent_m)),
            ("location".into(), Yaml::floats(&self.location_m)),
            ("speed".into(), Yaml::Float(self.speed_kmh)),
        ])
    }

    fn from_yaml(y: &Yaml) -> Result<Self, String> {
        Ok(Self {
            location_m: floats(y, "location")?,
            angle_deg: floats(y, "angle")?,
            center_m: floats(y, "center")?,
            extent_m: floats(y, "extent")?,
            speed_kmh: number(y, "speed")?,
        })
    }
}

impl FrameYaml {
    /// The document, keys in sorted order as PyYAML writes them.
    pub fn to_yaml(&self) -> Yaml {
        let vehicles = self.vehicles.iter().map(|(id, v)| (id.to_string(), v.to_yaml())).collect();
        let mut keys = vec![
            ("ego_speed".into(), Yaml::Float(self.ego_speed_kmh)),
            ("lidar_pose".into(), Yaml::floats(&self.lidar_pose)),
            ("true_ego_pos".into(), Yaml::floats(&self.true_ego_pos)),
            ("vehicles".into(), Yaml::Map(vehicles)),
        ];
        if let Some(t) = self.sweep_start_s {
            keys.insert(2, ("sweep_start_s".into(), Yaml::Fixed(t, 9)));
        }
        Yaml::Map(keys)
    }

    /// Reads a document; `sweep_start_s` is optional (absent in OPV2V's own files).
    pub fn from_yaml(y: &Yaml) -> Result<Self, String> {
        let mut vehicles = Vec::new();
        match y.get("vehicles") {
            Some(Yaml::Map(m)) => {
                for (k, v) in m {
                    let id = k.parse::<u32>().map_err(|_| format!("vehicle id {k:?}"))?;
                    let v = VehicleYaml::from_yaml(v).map_err(|e| format!("vehicles.{k}: {e}"))?;
                    vehicles.push((id, v));
                }
            }
            _ => return Err("no `vehicles` map".into()),
        }
        Ok(Self {
            ego_speed_kmh: number(y, "ego_speed")?,
            lidar_pose: floats(y, "lidar_pose")?,
            true_ego_pos: floats(y, "true_ego_pos")?,
            sweep_start_s: y.get("sweep_start_s").and_then(Yaml::as_f64),
            vehicles,
        })
    }
}

fn floats<const N: usize>(y: &Yaml, key: &str) -> Result<[f64; N], String> {
    y.get(key).and_then(Yaml::as_floats::<N>).ok_or_else(|| format!("`{key}`: want {N} numbers"))
}

fn number(y: &Yaml, key: &str) -> Result<f64, String> {
    y.get(key).and_then(Yaml::as_f64).ok_or_else(|| format!("`{key}`: want a number"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_reads_back_with_every_key() {
        let v = VehicleYaml {
            location_m: [1.0, -2.0, 0.0],
            angle_deg: [0.0, -45.0, 0.0],
            center_m: [0.0, 0.0, 0.75],
            extent_m: [2.25, 0.9, 0.75],
            speed_kmh: 30.5,
        };
        let f = FrameYaml {
            ego_speed_kmh: 12.0,
            lidar_pose: [1.0, 2.0, 1.9, 0.1, -170.0, 0.2],
            true_ego_pos: [1.0, 2.0, 0.0, 0.0, -170.0, 0.0],
            sweep_start_s: Some(0.0125),
            vehicles: vec![(3, v), (11, v)],
        };
        let text = f.to_yaml().to_text();
        for key in ["ego_speed:", "lidar_pose:", "true_ego_pos:", "vehicles:", "  3:", "  11:"] {
            assert!(text.contains(key), "{key} missing in\n{text}");
        }
        let back = super::super::yaml::parse(&text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(FrameYaml::from_yaml(&back), Ok(f));
    }
}
