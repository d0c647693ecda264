//! Reading an OPV2V-format scene folder (an export of this simulator or an OPV2V scene) into
//! typed frames: the seam an import starts from. Clouds are read when asked for.
//!
//! ```text
//!  DIR/<id>/%06d.yaml --yaml.rs, frame.rs--> RecordedFrame (poses, vehicles, sweep start)
//!  DIR/<id>/%06d.pcd  --pcd.rs, y mirrored back--> PointCloud (right-handed LiDAR frame)
//!  DIR/cav_names.yaml --> CAV names (else `cav_<id>`); DIR/export.yaml --> frame period
//! ```

use super::frame::FrameYaml;
use super::pcd::read_pcd;
use super::yaml::{parse, Yaml};
use slammot_algos::{LidarPoint, PointCloud};
use std::path::{Path, PathBuf};

/// OPV2V's LiDAR period [s] (10 Hz), used when the scene does not state its own.
pub const OPV2V_FRAME_PERIOD_S: f64 = 0.1;

/// Why a scene folder cannot be read; names the file or folder.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct SceneError {
    pub path: PathBuf,
    pub message: String,
}

fn err(path: &Path, message: impl Into<String>) -> SceneError {
    SceneError { path: path.to_path_buf(), message: message.into() }
}

/// One frame of one CAV.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedFrame {
    /// The frame number (the file stem).
    pub frame: u64,
    /// The sweep start [s]: `sweep_start_s` when the file has it, else `frame` periods.
    pub start_s: f64,
    pub annotation: FrameYaml,
    pub pcd: PathBuf,
}

/// One CAV folder.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedCav {
    /// The folder name (OPV2V's vehicle id).
    pub id: u32,
    pub name: String,
    /// By frame number.
    pub frames: Vec<RecordedFrame>,
}

/// A scene folder: its CAVs by id and the LiDAR period.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedScene {
    pub dir: PathBuf,
    pub frame_period_s: f64,
    pub cavs: Vec<RecordedCav>,
}

/// Reads the folder layout and every annotation (not the clouds).
pub fn load_scene(dir: &Path) -> Result<RecordedScene, SceneError> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| err(dir, format!("not a readable folder ({e})")))?;
    let mut ids = Vec::new();
    for e in entries {
        let path = e.map_err(|e| err(dir, e.to_string()))?.path();
        let Some(name) = path.file_name().filter(|_| path.is_dir()) else { continue };
        let name = name.to_string_lossy();
        match name.parse::<i64>() {
            Ok(id) if (0..=u32::MAX as i64).contains(&id) => ids.push(id as u32),
            Ok(_) => return Err(err(&path, "a roadside unit (negative id): not supported")),
            Err(_) => return Err(err(&path, "not a CAV folder (OPV2V names them by number)")),
        }
    }
    ids.sort_unstable();
    if ids.is_empty() {
        return Err(err(dir, "no CAV folders (numeric names, as OPV2V lays out a scene)"));
    }
    let frame_period_s = frame_period(dir)?;
    let names = cav_names(dir)?;
    let cavs = ids
        .into_iter()
        .map(|id| {
            let name = names.iter().find(|(i, _)| *i == id).map(|(_, n)| n.clone());
            let folder = dir.join(id.to_string());
            let frames = load_frames(&folder, frame_period_s)?;
            Ok(RecordedCav { id, name: name.unwrap_or_else(|| format!("cav_{id}")), frames })
        })
        .collect::<Result<Vec<_>, SceneError>>()?;
    Ok(RecordedScene { dir: dir.to_path_buf(), frame_period_s, cavs })
}

fn read_yaml(path: &Path) -> Result<Yaml, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| err(path, e.to_string()))?;
    parse(&text).map_err(|e| err(path, e.to_string()))
}

/// `export.yaml`'s `frame_period_s`, or OPV2V's 0.1 s without the file.
fn frame_period(dir: &Path) -> Result<f64, SceneError> {
    let path = dir.join("export.yaml");
    if !path.exists() {
        return Ok(OPV2V_FRAME_PERIOD_S);
    }
    match read_yaml(&path)?.get("frame_period_s").and_then(Yaml::as_f64) {
        Some(t) if t > 0.0 && t.is_finite() => Ok(t),
        _ => Err(err(&path, "`frame_period_s`: want a period > 0 [s]")),
    }
}

/// `cav_names.yaml` (`<id>: <name>`), empty without the file.
fn cav_names(dir: &Path) -> Result<Vec<(u32, String)>, SceneError> {
    let path = dir.join("cav_names.yaml");
    if !path.exists() {
        return Ok(Vec::new());
    }
    let Yaml::Map(m) = read_yaml(&path)? else {
        return Err(err(&path, "want a map of CAV folder id to name"));
    };
    m.into_iter()
        .map(|(k, v)| match (k.parse::<u32>(), v) {
            (Ok(id), Yaml::Str(name)) => Ok((id, name)),
            (Ok(id), other) => Err(err(&path, format!("{id}: want a name, have {other:?}"))),
            _ => Err(err(&path, format!("{k:?}: not a CAV folder id"))),
        })
        .collect()
}

/// Every `%06d.yaml` of a CAV folder (OpenCOOD's rule: `.yaml` files without `additional`),
/// each with its `.pcd`, by frame number.
fn load_frames(folder: &Path, period_s: f64) -> Result<Vec<RecordedFrame>, SceneError> {
    let entries = std::fs::read_dir(folder).map_err(|e| err(folder, e.to_string()))?;
    let mut frames = Vec::new();
    for e in entries {
        let path = e.map_err(|e| err(folder, e.to_string()))?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let Some(stem) = name.strip_suffix(".yaml").filter(|_| !name.contains("additional")) else {
            continue;
        };
        let frame = stem.parse::<u64>().map_err(|_| err(&path, "not a frame number"))?;
        let pcd = folder.join(format!("{stem}.pcd"));
        if !pcd.is_file() {
            return Err(err(&pcd, "missing (every frame's .yaml needs its .pcd)"));
        }
        let annotation = FrameYaml::from_yaml(&read_yaml(&path)?).map_err(|m| err(&path, m))?;
        let start_s = annotation.sweep_start_s.unwrap_or(frame as f64 * period_s);
        frames.push(RecordedFrame { frame, start_s, annotation, pcd });
    }
    if frames.is_empty() {
        return Err(err(folder, "no frames (%06d.yaml with %06d.pcd)"));
    }
    frames.sort_by_key(|f| f.frame);
    Ok(frames)
}

impl RecordedFrame {
    /// The frame's cloud in this simulator's right-handed LiDAR frame; every point's time
    /// offset is 0 (the PCD has none).
    pub fn cloud(&self) -> Result<PointCloud, SceneError> {
        let bytes = std::fs::read(&self.pcd).map_err(|e| err(&self.pcd, e.to_string()))?;
        let points = read_pcd(&bytes).map_err(|e| err(&self.pcd, e.0))?;
        let points = points
            .iter()
            .map(|p| LidarPoint {
                x_m: p[0],
                y_m: -p[1],
                z_m: p[2],
                intensity: p[3],
                time_offset_s: 0.0,
            })
            .collect();
        Ok(PointCloud { stamp_ns: (self.start_s * 1e9).round() as u64, points })
    }
}
