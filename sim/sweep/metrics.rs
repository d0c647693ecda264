//! Metrics of one run and their fixed-precision text form.
//!
//! Floats are written with [`FLOAT_SIGNIFICANT_DIGITS`] significant digits, so last-bit noise
//! (0.30000000000000004 vs 0.3) does not change `results.csv`; integers are exact.

use serde::{Deserialize, Serialize};

/// Significant digits of a float metric in `results.csv`.
pub const FLOAT_SIGNIFICANT_DIGITS: usize = 6;

/// The value of one metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MetricValue {
    /// A measured quantity, written at fixed precision. Stored in `result.json` as a JSON number,
    /// or as the string `"NaN"`, `"inf"` or `"-inf"`.
    Float(#[serde(with = "json_f64")] f64),
    /// A count (bytes, frames, events), written exactly.
    Int(i64),
    /// A text value (a name, a reason).
    Text(String),
}

impl MetricValue {
    /// The `results.csv` cell of this value.
    pub fn to_cell(&self) -> String {
        match self {
            MetricValue::Float(x) => format_float(*x),
            MetricValue::Int(i) => i.to_string(),
            MetricValue::Text(s) => s.clone(),
        }
    }
}

impl From<f64> for MetricValue {
    fn from(x: f64) -> Self {
        MetricValue::Float(x)
    }
}

impl From<i64> for MetricValue {
    fn from(i: i64) -> Self {
        MetricValue::Int(i)
    }
}

impl From<&str> for MetricValue {
    fn from(s: &str) -> Self {
        MetricValue::Text(s.to_string())
    }
}

impl From<String> for MetricValue {
    fn from(s: String) -> Self {
        MetricValue::Text(s)
    }
}

/// Metrics of one run: name -> value, in insertion order (the column order they first
/// contribute to `results.csv`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Metrics {
    entries: Vec<(String, MetricValue)>,
}

impl Metrics {
    /// No metrics.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets a metric; a name set again keeps its first position and takes the new value.
    pub fn insert(&mut self, name: impl Into<String>, value: impl Into<MetricValue>) {
        let name = name.into();
        let value = value.into();
        match self.entries.iter_mut().find(|(n, _)| *n == name) {
            Some(entry) => entry.1 = value,
            None => self.entries.push((name, value)),
        }
    }

    /// The value of a metric.
    pub fn get(&self, name: &str) -> Option<&MetricValue> {
        self.entries.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    /// Metrics in insertion order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &MetricValue)> {
        self.entries.iter().map(|(n, v)| (n.as_str(), v))
    }

    /// Number of metrics.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// A float rounded to [`FLOAT_SIGNIFICANT_DIGITS`] significant digits, in the shortest text that
/// reads back as the rounded value: plain decimals for exponents in -5..15 (`0.000123457`,
/// `8650750`), scientific otherwise (`1.23457e20`); `0`, `NaN`, `inf`, `-inf` as such.
pub fn format_float(x: f64) -> String {
    if x.is_nan() {
        return "NaN".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let sci = format!("{:.*e}", FLOAT_SIGNIFICANT_DIGITS - 1, x);
    let exponent: i32 = sci.rsplit('e').next().and_then(|e| e.parse().ok()).unwrap_or(0);
    let rounded: f64 = sci.parse().unwrap_or(x);
    if (-5..15).contains(&exponent) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

/// JSON has no NaN or infinity: store those as strings.
mod json_f64 {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    #[serde(untagged)]
    enum Repr {
        Num(f64),
        Text(String),
    }

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        if x.is_finite() {
            Repr::Num(*x).serialize(s)
        } else {
            Repr::Text(super::format_float(*x)).serialize(s)
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match Repr::deserialize(d)? {
            Repr::Num(x) => Ok(x),
            Repr::Text(t) => match t.as_str() {
                "NaN" => Ok(f64::NAN),
                "inf" => Ok(f64::INFINITY),
                "-inf" => Ok(f64::NEG_INFINITY),
                other => Err(serde::de::Error::custom(format!("not a float: '{other}'"))),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_have_six_significant_digits() {
        let cases = [
            (0.1 + 0.2, "0.3"),
            (0.30000000000000004, "0.3"),
            (2.0 / 3.0, "0.666667"),
            (8650752.0, "8650750"),
            (-1234.5678, "-1234.57"),
            (0.000123456789, "0.000123457"),
            (1.0e-7, "1e-7"),
            (1.2345678e20, "1.23457e20"),
            (-0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, want) in cases {
            assert_eq!(format_float(x), want, "format_float({x:e})");
        }
    }

    #[test]
    fn insert_keeps_first_position() {
        let mut m = Metrics::new();
        m.insert("ap", 0.5);
        m.insert("bytes", 10_i64);
        m.insert("ap", 0.7);
        let names: Vec<&str> = m.iter().map(|(n, _)| n).collect();
        assert_eq!(names, ["ap", "bytes"]);
        assert_eq!(m.get("ap"), Some(&MetricValue::Float(0.7)));
    }

    #[test]
    fn json_round_trip_keeps_non_finite_floats() {
        let mut m = Metrics::new();
        m.insert("a", f64::INFINITY);
        m.insert("b", 0.1);
        m.insert("c", "text");
        m.insert("d", -3_i64);
        let text = serde_json::to_string(&m).unwrap_or_default();
        let back: Result<Metrics, _> = serde_json::from_str(&text);
        assert_eq!(back.ok(), Some(m), "{text}");
    }
}
