//! The block-style YAML subset of OPV2V's annotation files, written by hand (small,
//! deterministic) and read back.
//!
//! Written: maps (keys in the given order), lists of scalars or maps, floats always with a
//! decimal point and fixed digits (OpenCOOD's loader resolves floats by a regex that needs
//! the point or an exponent), integers, plain strings. Read: the same subset, two-space
//! indentation, `#` comment lines, `{}` and `[]` for empty collections, and inline lists of
//! numbers (`[1.0, 2.0]`).

use std::fmt::Write as _;

/// A YAML node.
#[derive(Debug, Clone, PartialEq)]
pub enum Yaml {
    /// Written with 6 decimals.
    Float(f64),
    /// Written with the given number of decimals.
    Fixed(f64, usize),
    Int(i64),
    Str(String),
    List(Vec<Yaml>),
    Map(Vec<(String, Yaml)>),
}

/// Why a YAML text could not be read (`line` counts from 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct YamlError {
    pub line: usize,
    pub message: String,
}

/// Digits after the point of every float written (micrometres, microdegrees).
const FLOAT_DIGITS: usize = 6;

impl Yaml {
    /// A list of floats.
    pub fn floats(v: &[f64]) -> Yaml {
        Yaml::List(v.iter().map(|&x| Yaml::Float(x)).collect())
    }

    /// The value under `key` of a map.
    pub fn get(&self, key: &str) -> Option<&Yaml> {
        match self {
            Yaml::Map(m) => m.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }

    /// A number as f64 (an integer too).
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Yaml::Float(x) | Yaml::Fixed(x, _) => Some(x),
            Yaml::Int(i) => Some(i as f64),
            _ => None,
        }
    }

    /// A list of `N` numbers.
    pub fn as_floats<const N: usize>(&self) -> Option<[f64; N]> {
        let Yaml::List(v) = self else { return None };
        let nums: Option<Vec<f64>> = v.iter().map(Yaml::as_f64).collect();
        nums?.try_into().ok()
    }

    /// The document as text (ends with a newline).
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        match self {
            Yaml::Map(m) if !m.is_empty() => write_map(&mut out, m, 0),
            Yaml::List(l) if !l.is_empty() => write_list(&mut out, l, 0),
            other => out.push_str(&format!("{}\n", scalar(other))),
        }
        out
    }
}

fn scalar(v: &Yaml) -> String {
    match v {
        Yaml::Float(x) => {
            let x = if *x == 0.0 { 0.0 } else { *x };
            format!("{x:.FLOAT_DIGITS$}")
        }
        Yaml::Fixed(x, digits) => {
            let x = if *x == 0.0 { 0.0 } else { *x };
            format!("{x:.digits$}")
        }
        Yaml::Int(i) => i.to_string(),
        Yaml::Str(s) => s.clone(),
        Yaml::List(_) => "[]".into(),
        Yaml::Map(_) => "{}".into(),
    }
}

fn write_map(out: &mut String, m: &[(String, Yaml)], indent: usize) {
    for (k, v) in m {
        let pad = " ".repeat(indent);
        match v {
            Yaml::Map(sub) if !sub.is_empty() => {
                let _ = writeln!(out, "{pad}{k}:");
                write_map(out, sub, indent + 2);
            }
            // A list under a key starts at the key's own indentation (PyYAML's layout).
            Yaml::List(l) if !l.is_empty() => {
                let _ = writeln!(out, "{pad}{k}:");
                write_list(out, l, indent);
            }
            _ => {
                let _ = writeln!(out, "{pad}{k}: {}", scalar(v));
            }
        }
    }
}

fn write_list(out: &mut String, l: &[Yaml], indent: usize) {
    let pad = " ".repeat(indent);
    // Lists hold scalars only in the files written here (a collection inside one is
    // written as empty).
    for v in l {
        let _ = writeln!(out, "{pad}- {}", scalar(v));
    }
}

/// Reads a document of the subset.
pub fn parse(text: &str) -> Result<Yaml, YamlError> {
    let lines: Vec<(usize, usize, &str)> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|(i, l)| (i + 1, l.len() - l.trim_start().len(), l.trim()))
        .collect();
    let Some(&(_, indent, _)) = lines.first() else { return Ok(Yaml::Map(Vec::new())) };
    let mut at = 0;
    let doc = parse_block(&lines, &mut at, indent)?;
    match lines.get(at) {
        Some(&(line, _, l)) => Err(YamlError { line, message: format!("unexpected {l:?}") }),
        None => Ok(doc),
    }
}

type Line<'a> = (usize, usize, &'a str);

fn parse_block(lines: &[Line<'_>], at: &mut usize, indent: usize) -> Result<Yaml, YamlError> {
    let is_list = lines[*at].2.starts_with("- ") || lines[*at].2 == "-";
    if is_list {
        let mut items = Vec::new();
        // A list under a key may share the key's indentation: it ends at the first line
        // that is not an item.
        while let Some(&(line, _, l)) = lines.get(*at).filter(|x| x.1 == indent) {
            let Some(item) = l.strip_prefix('-') else { break };
            if !(item.is_empty() || item.starts_with(' ')) {
                return Err(YamlError { line, message: format!("want a list item: {l:?}") });
            }
            *at += 1;
            items.push(parse_scalar(item.trim()));
        }
        return Ok(Yaml::List(items));
    }
    let mut map = Vec::new();
    while let Some(&(line, ind, l)) = lines.get(*at) {
        if ind < indent || (ind == indent && l.starts_with('-')) {
            break;
        }
        if ind > indent {
            return Err(YamlError { line, message: format!("unexpected indentation: {l:?}") });
        }
        let Some((key, rest)) = l.split_once(':') else {
            return Err(YamlError { line, message: format!("want `key: value`: {l:?}") });
        };
        *at += 1;
        let (key, rest) = (key.trim().to_string(), rest.trim());
        if map.iter().any(|(k, _)| *k == key) {
            return Err(YamlError { line, message: format!("key {key:?} twice") });
        }
        let value = if !rest.is_empty() {
            parse_scalar(rest)
        } else {
            match lines.get(*at) {
                Some(&(_, i, l)) if i > indent || (i == indent && l.starts_with('-')) => {
                    parse_block(lines, at, i)?
                }
                _ => return Err(YamlError { line, message: format!("key {key:?} has no value") }),
            }
        };
        map.push((key, value));
    }
    Ok(Yaml::Map(map))
}

fn parse_scalar(s: &str) -> Yaml {
    match s {
        "{}" => return Yaml::Map(Vec::new()),
        "[]" => return Yaml::List(Vec::new()),
        _ => {}
    }
    if let Some(inner) = s.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
        return Yaml::List(inner.split(',').map(|x| parse_scalar(x.trim())).collect());
    }
    if let Ok(i) = s.parse::<i64>() {
        return Yaml::Int(i);
    }
    if let Ok(x) = s.parse::<f64>() {
        return Yaml::Float(x);
    }
    Yaml::Str(s.trim_matches(|c| c == '\'' || c == '"').to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Yaml {
        Yaml::Map(vec![
            ("ego_speed".into(), Yaml::Float(-0.0)),
            ("lidar_pose".into(), Yaml::floats(&[1.0, -2.5, 1e-7])),
            ("name".into(), Yaml::Str("cav_w".into())),
            (
                "vehicles".into(),
                Yaml::Map(vec![(
                    "12".into(),
                    Yaml::Map(vec![
                        ("angle".into(), Yaml::floats(&[0.0, -90.0, 0.0])),
                        ("speed".into(), Yaml::Float(36.0)),
                    ]),
                )]),
            ),
            ("empty".into(), Yaml::Map(Vec::new())),
            ("count".into(), Yaml::Int(3)),
        ])
    }

    #[test]
    fn the_layout_is_pyyamls_block_style() {
        let text = sample().to_text();
        let want = "ego_speed: 0.000000\nlidar_pose:\n- 1.000000\n- -2.500000\n- 0.000000\n\
                    name: cav_w\nvehicles:\n  12:\n    angle:\n    - 0.000000\n    - -90.000000\n\
                    \x20   - 0.000000\n    speed: 36.000000\nempty: {}\ncount: 3\n";
        assert_eq!(text, want);
    }

    #[test]
    fn written_text_reads_back() {
        let back = parse(&sample().to_text()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back.get("name"), Some(&Yaml::Str("cav_w".into())));
        assert_eq!(back.get("lidar_pose").and_then(Yaml::as_floats::<3>), Some([1.0, -2.5, 0.0]));
        let v = back.get("vehicles").and_then(|v| v.get("12")).and_then(|v| v.get("speed"));
        assert_eq!(v.and_then(Yaml::as_f64), Some(36.0));
        assert_eq!(back.get("empty"), Some(&Yaml::Map(Vec::new())));
        assert_eq!(back.get("count"), Some(&Yaml::Int(3)));
    }

    #[test]
    fn opv2v_style_text_with_comments_and_inline_lists_reads() {
        let t = "# header\nlidar_pose: [1.0, 2, -3.5]\nvehicles:\n  7:\n    extent:\n      - 2.4\n";
        let y = parse(t).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(y.get("lidar_pose").and_then(Yaml::as_floats::<3>), Some([1.0, 2.0, -3.5]));
        let e = y.get("vehicles").and_then(|v| v.get("7")).and_then(|v| v.get("extent"));
        assert_eq!(e.and_then(Yaml::as_floats::<1>), Some([2.4]));
    }

    #[test]
    fn broken_text_names_the_line() {
        let e = parse("a: 1\nb\n").unwrap_err();
        assert_eq!(e.line, 2, "{e}");
        assert_eq!(parse("a: 1\na: 2\n").unwrap_err().line, 2);
        assert_eq!(parse("a:\nb: 1\n").unwrap_err().line, 1);
    }
}
