//! Dotted-path overrides (`traffic.vehicles[2].desired_speed_mps = 8.0`) applied to the file's
//! table before deserialising, and wording of serde errors.

use super::raw::RawScenario;

/// One step of a dotted path.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

fn parse_path(path: &str) -> Result<Vec<Step>, String> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() {
            return Err(format!("malformed override path '{path}'"));
        }
        steps.push(Step::Key(name.to_string()));
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']').ok_or_else(|| format!("malformed override path '{path}'"))?;
            let i = r[..end].parse().map_err(|_| format!("bad index in override path '{path}'"))?;
            steps.push(Step::Index(i));
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            return Err(format!("malformed override path '{path}'"));
        }
    }
    Ok(steps)
}

fn set(table: &mut toml::Table, steps: &[Step], value: toml::Value) -> Result<(), String> {
    let mut cur: &mut toml::Value = match steps.first() {
        Some(Step::Key(k)) => {
            if steps.len() == 1 {
                table.insert(k.clone(), value);
                return Ok(());
            }
            table.entry(k.clone()).or_insert_with(|| toml::Value::Table(toml::Table::new()))
        }
        _ => return Err("override path must start with a key".into()),
    };
    for (n, step) in steps.iter().enumerate().skip(1) {
        let last = n + 1 == steps.len();
        cur = match (step, cur) {
            (Step::Key(k), toml::Value::Table(t)) => {
                if last {
                    t.insert(k.clone(), value);
                    return Ok(());
                }
                t.entry(k.clone()).or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            (Step::Index(i), toml::Value::Array(a)) => {
                let len = a.len();
                let slot = a.get_mut(*i).ok_or_else(|| {
                    format!("index {i} out of range: the array has {len} elements")
                })?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            (Step::Key(k), _) => return Err(format!("cannot set '{k}': parent is not a table")),
            (Step::Index(i), _) => return Err(format!("cannot index [{i}]: not an array")),
        };
    }
    Ok(())
}

fn to_raw(table: toml::Table) -> Result<RawScenario, String> {
    toml::Value::Table(table).try_into().map_err(|e: toml::de::Error| explain_serde(e.message()))
}

/// Applies the overrides in order, checking the scenario after each (so that an error names the
/// first override that breaks it). A later override sees the earlier ones: an axis may index
/// into an array that a series' fixed override set (`blackouts_s = [[0.0, 1.0]]`, then
/// `blackouts_s[0][1]`).
pub fn apply_all(
    src: &str,
    overrides: &[(String, toml::Value)],
) -> Result<RawScenario, (String, String)> {
    let mut all: toml::Table = toml::from_str(src).map_err(|e| (String::new(), e.to_string()))?;
    for (path, value) in overrides {
        let steps = parse_path(path).map_err(|m| (path.clone(), m))?;
        set(&mut all, &steps, value.clone()).map_err(|m| (path.clone(), m))?;
        to_raw(all.clone()).map_err(|m| (path.clone(), m))?;
    }
    to_raw(all).map_err(|m| {
        let joined: Vec<&str> = overrides.iter().map(|(p, _)| p.as_str()).collect();
        (joined.join(", "), m)
    })
}

/// Rewords a serde message: unknown keys list the valid ones, wrong types say what is expected.
pub fn explain_serde(msg: &str) -> String {
    let msg = msg.trim();
    if let Some(rest) = msg.strip_prefix("unknown field ") {
        let (name, valid) = rest.split_once(", expected").unwrap_or((rest, ""));
        let valid = valid.trim().trim_start_matches("one of").trim().replace('`', "");
        return format!("unknown key {}; valid keys: {valid}", name.replace('`', "'"));
    }
    if let Some(rest) = msg.strip_prefix("invalid type: ") {
        if let Some((got, want)) = rest.split_once(", expected ") {
            return format!("wrong type: expected {want}, got {got}");
        }
    }
    if let Some(rest) = msg.strip_prefix("unknown variant ") {
        return format!("unknown value {}", rest.replace('`', "'"));
    }
    msg.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_and_set() {
        let steps = parse_path("a.b[1].c").expect("valid path");
        assert_eq!(steps.len(), 4);
        let mut t: toml::Table = toml::from_str("[a]\nb = [{c = 1}, {c = 2}]").expect("toml");
        set(&mut t, &steps, toml::Value::Integer(5)).expect("set");
        assert_eq!(t["a"]["b"][1]["c"].as_integer(), Some(5));
        assert!(set(&mut t, &parse_path("a.b[7].c").expect("path"), 1.into()).is_err());
        assert!(parse_path("a..b").is_err());
        assert!(parse_path("a[x]").is_err());
    }

    fn golden() -> String {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden_sweep.toml");
        std::fs::read_to_string(path).expect("golden scenario")
    }

    /// An override may index into an array that an earlier override set.
    #[test]
    fn later_overrides_see_earlier_ones() {
        let arr = |v: Vec<toml::Value>| toml::Value::Array(v);
        let window = arr(vec![arr(vec![0.0.into(), 1.0.into()])]);
        let ov = vec![
            ("channel.faults.blackouts_s".to_string(), window),
            ("channel.faults.blackouts_s[0][1]".to_string(), 4.5.into()),
        ];
        let raw = apply_all(&golden(), &ov).unwrap_or_else(|(k, m)| panic!("{k}: {m}"));
        let end = raw.channel["faults"]["blackouts_s"][0][1].as_float();
        assert_eq!(end, Some(4.5), "{:?}", raw.channel);
        // Alone, the indexed override has nothing to index: its own path is named.
        let (key, msg) = apply_all(&golden(), &ov[1..]).expect_err("no array to index");
        assert_eq!(key, "channel.faults.blackouts_s[0][1]");
        assert!(msg.contains("cannot index [0]"), "{msg}");
    }

    /// The error names the first override that breaks the scenario.
    #[test]
    fn the_first_breaking_override_is_named() {
        let ov = vec![
            ("sensors.lidar.range_m".to_string(), 80.0.into()),
            ("sensors.lidar.bogus_key".to_string(), 1.into()),
            ("channel.model".to_string(), "ideal".into()),
        ];
        let (key, msg) = apply_all(&golden(), &ov).expect_err("unknown key");
        assert_eq!(key, "sensors.lidar.bogus_key");
        assert!(msg.contains("unknown key 'bogus_key'"), "{msg}");
    }
}
