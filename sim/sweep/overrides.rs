//! Dotted-path overrides: their text forms and how they are applied to a scenario table.
//!
//! An override is `(path, value)` with `path` a dotted key path into the scenario
//! (`channel.phy.mcs`); a segment that is a decimal number indexes an array
//! (`vehicles.0.speed_mps`). Path segments therefore cannot contain dots themselves.

use super::error::SweepError;

/// TOML text of a value, as written in a scenario (`2`, `"ce"`, `0.5`, `[1, 2]`). Used in run
/// hashes and in `result.json`, so it must stay stable across versions of the engine.
pub fn value_repr(value: &toml::Value) -> String {
    value.to_string()
}

/// Short text of a swept value for labels and `results.csv` cells: strings without quotes,
/// everything else as its TOML text.
pub fn value_label(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => s.clone(),
        other => value_repr(other),
    }
}

/// Sets `path = value` in an override list: a previous entry for the same path is removed and
/// the new one appended, so the list holds each path once, in the order it was last set.
pub fn set_override(list: &mut Vec<(String, toml::Value)>, path: &str, value: toml::Value) {
    list.retain(|(p, _)| p != path);
    list.push((path.to_string(), value));
}

/// Applies overrides in order to a scenario table (the base scenario of a run).
///
/// Missing intermediate tables are created; an existing value is replaced whole (a table value
/// replaces the whole table). Errors when a path walks through a value that is neither a table
/// nor (for a numeric segment) an array, or indexes past the end of an array.
pub fn apply_overrides(
    base: &mut toml::Table,
    overrides: &[(String, toml::Value)],
) -> Result<(), SweepError> {
    for (path, value) in overrides {
        apply_one(base, path, value.clone())?;
    }
    Ok(())
}

fn apply_one(base: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), SweepError> {
    let segs: Vec<&str> = path.split('.').collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(override_err(path, "empty segment in dotted path"));
    }
    let (last, parents) = segs.split_last().ok_or_else(|| override_err(path, "empty path"))?;
    let mut node = TableOrArray::Table(base);
    for (depth, seg) in parents.iter().enumerate() {
        node = node.child(seg).map_err(|m| override_err(path, &at(&segs, depth, &m)))?;
    }
    node.set(last, value).map_err(|m| override_err(path, &at(&segs, parents.len(), &m)))
}

fn at(segs: &[&str], depth: usize, msg: &str) -> String {
    format!("at '{}': {msg}", segs[..=depth].join("."))
}

fn override_err(path: &str, msg: &str) -> SweepError {
    SweepError::Override { path: path.to_string(), msg: msg.to_string() }
}

enum TableOrArray<'a> {
    Table(&'a mut toml::Table),
    Array(&'a mut Vec<toml::Value>),
}

fn index_of(seg: &str, len: usize) -> Result<usize, String> {
    let i: usize = seg.parse().map_err(|_| format!("'{seg}' is not an index of an array"))?;
    if i >= len {
        return Err(format!("index {i} is past the end of an array of {len}"));
    }
    Ok(i)
}

fn descend(value: &mut toml::Value) -> Result<TableOrArray<'_>, String> {
    match value {
        toml::Value::Table(t) => Ok(TableOrArray::Table(t)),
        toml::Value::Array(a) => Ok(TableOrArray::Array(a)),
        other => Err(format!("holds a value of type {}, not a table or array", other.type_str())),
    }
}

impl<'a> TableOrArray<'a> {
    fn child(self, seg: &str) -> Result<TableOrArray<'a>, String> {
        match self {
            TableOrArray::Table(t) => {
                let entry = t
                    .entry(seg.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                descend(entry)
            }
            TableOrArray::Array(a) => {
                let i = index_of(seg, a.len())?;
                descend(&mut a[i])
            }
        }
    }

    fn set(self, seg: &str, value: toml::Value) -> Result<(), String> {
        match self {
            TableOrArray::Table(t) => {
                t.insert(seg.to_string(), value);
            }
            TableOrArray::Array(a) => {
                let i = index_of(seg, a.len())?;
                a[i] = value;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(src: &str) -> toml::Table {
        match src.parse::<toml::Table>() {
            Ok(t) => t,
            Err(e) => panic!("test TOML does not parse: {e}"),
        }
    }

    #[test]
    fn sets_nested_creates_tables_and_indexes_arrays() {
        let mut base = table("[channel.phy]\nmcs = 1\n[[vehicles]]\nspeed_mps = 1.0\n");
        let ov = vec![
            ("channel.phy.mcs".to_string(), toml::Value::Integer(4)),
            ("perception.policy".to_string(), toml::Value::String("ce".into())),
            ("vehicles.0.speed_mps".to_string(), toml::Value::Float(7.5)),
        ];
        assert!(apply_overrides(&mut base, &ov).is_ok());
        let want = table(
            "[channel.phy]\nmcs = 4\n[perception]\npolicy = \"ce\"\n[[vehicles]]\nspeed_mps = 7.5\n",
        );
        assert_eq!(base, want);
    }

    #[test]
    fn walking_through_a_number_is_an_error() {
        let mut base = table("a = 1\nv = [1]\n");
        let err = apply_one(&mut base, "a.b", toml::Value::Integer(2));
        let msg = err.map_err(|e| e.to_string()).err().unwrap_or_default();
        assert!(msg.contains("at 'a': holds a value of type integer"), "{msg}");
        let err = apply_one(&mut base, "v.3", toml::Value::Integer(2));
        let msg = err.map_err(|e| e.to_string()).err().unwrap_or_default();
        assert!(msg.contains("past the end"), "{msg}");
    }

    #[test]
    fn set_override_keeps_each_path_once_last_wins() {
        let mut list = Vec::new();
        set_override(&mut list, "a", toml::Value::Integer(1));
        set_override(&mut list, "b", toml::Value::Integer(2));
        set_override(&mut list, "a", toml::Value::Integer(3));
        assert_eq!(
            list,
            vec![
                ("b".to_string(), toml::Value::Integer(2)),
                ("a".to_string(), toml::Value::Integer(3))
            ]
        );
    }

    #[test]
    fn labels_drop_string_quotes_repr_keeps_them() {
        let s = toml::Value::String("ce".into());
        assert_eq!(value_label(&s), "ce");
        assert_eq!(value_repr(&s), "\"ce\"");
        assert_eq!(value_label(&toml::Value::Float(0.5)), "0.5");
        assert_eq!(value_label(&toml::Value::Integer(-2)), "-2");
    }
}
