//! The paper's published numbers (`scenarios/paper/published/*.csv`, transcribed from its
//! Tables 1-7: AP and MOTA as fractions, CommVol as log2 bytes, errors in m, rad and m/s), read
//! as tidy rows so each table can print them beside ours, labelled as the paper's.

use std::collections::BTreeMap;

/// One published value: its scene (`OPV2V curved_road`, `test_scene_1`, ...), method, the other
/// key columns of its table (`pose`, `commvol_log2`, ...), metric and value.
#[derive(Debug, Clone, PartialEq)]
pub struct PublishedRow {
    pub scene: String,
    pub method: String,
    pub keys: BTreeMap<String, String>,
    pub metric: String,
    pub value: f64,
}

/// The published file of each table, by number (1-7).
pub fn source(table: u8) -> Option<&'static str> {
    Some(match table {
        1 => include_str!("../../scenarios/paper/published/table1_place_recognition.csv"),
        2 => include_str!("../../scenarios/paper/published/table2_local_features.csv"),
        3 => include_str!("../../scenarios/paper/published/table3_ego_pose.csv"),
        4 => include_str!("../../scenarios/paper/published/table4_ap_vs_commvol.csv"),
        5 => include_str!("../../scenarios/paper/published/table5_pose_noise.csv"),
        6 => include_str!("../../scenarios/paper/published/table6_ap_mota_vs_commvol.csv"),
        7 => include_str!("../../scenarios/paper/published/table7_per_object_rmse.csv"),
        _ => return None,
    })
}

/// Parses a published file. The scene is the `scene` (or `dataset`) column; the method the
/// `method` column, or `extraction + matching` (Table 2); rows that do not parse are skipped
/// (the files are the project's own).
pub fn parse(text: &str) -> Vec<PublishedRow> {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let Ok(header) = r.headers().cloned() else { return Vec::new() };
    let names: Vec<String> = header.iter().map(str::to_string).collect();
    r.records()
        .filter_map(Result::ok)
        .filter_map(|rec| {
            let mut cols: BTreeMap<String, String> =
                names.iter().cloned().zip(rec.iter().map(str::to_string)).collect();
            let value = cols.remove("value")?.parse().ok()?;
            let metric = cols.remove("metric")?;
            let scene = cols.remove("scene").or_else(|| cols.remove("dataset"))?;
            let method = match cols.remove("method") {
                Some(m) => m,
                None => {
                    let e = cols.remove("extraction")?;
                    let m = cols.remove("matching")?;
                    format!("{e} + {m}")
                }
            };
            Some(PublishedRow { scene, method, keys: cols, metric, value })
        })
        .collect()
}

/// The paper's name of a bundled scene in Tables 3 and 5-7 (the same scene kinds: OPV2V's
/// t_junction, curved_road and intersection, V2V4Real's turning_junction); `None` for a scene
/// the paper has no counterpart of.
pub fn paper_scene(scene: &str) -> Option<String> {
    match scene {
        "t_junction" | "curved_road" | "intersection" => Some(format!("OPV2V {scene}")),
        "turning_junction" => Some(format!("V2V4Real {scene}")),
        _ => None,
    }
}

/// The value of `metric` for `method` in `scene`, among rows whose other keys include `keys`.
pub fn lookup(
    rows: &[PublishedRow],
    scene: &str,
    method: &str,
    keys: &[(&str, &str)],
    metric: &str,
) -> Option<f64> {
    rows.iter()
        .find(|r| {
            r.scene == scene
                && r.method == method
                && r.metric == metric
                && keys.iter().all(|(k, v)| r.keys.get(*k).map(String::as_str) == Some(*v))
        })
        .map(|r| r.value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_parses_with_its_scenes_methods_and_keys() {
        for t in 1..=7 {
            let rows = parse(source(t).expect("bundled"));
            assert!(rows.len() >= 18, "table {t}: {} rows", rows.len());
        }
        let t2 = parse(source(2).expect("t2"));
        assert!(t2.iter().any(|r| r.method == "ORB + brute_force"));
        let t5 = parse(source(5).expect("t5"));
        let v = lookup(&t5, "OPV2V curved_road", "When2com", &[("pose", "perfect")], "ap_50");
        assert!(v.is_some_and(|v| (v - 0.806).abs() < 1e-9), "{v:?}");
        assert_eq!(source(8), None);
    }

    #[test]
    fn bundled_scenes_map_to_the_papers() {
        assert_eq!(paper_scene("intersection").as_deref(), Some("OPV2V intersection"));
        assert_eq!(paper_scene("turning_junction").as_deref(), Some("V2V4Real turning_junction"));
        assert_eq!(paper_scene("elsewhere"), None);
    }
}
