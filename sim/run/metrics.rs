//! The metrics of one run: an ordered map of name to value, written at fixed precision.

use std::collections::BTreeMap;

/// Named results of a run, in name order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Metrics(pub BTreeMap<String, f64>);

impl Metrics {
    pub fn set(&mut self, name: impl Into<String>, v: f64) {
        self.0.insert(name.into(), v);
    }

    pub fn get(&self, name: &str) -> Option<f64> {
        self.0.get(name).copied()
    }

    /// `name,value` lines at 6 decimals.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("metric,value\n");
        for (k, v) in &self.0 {
            s.push_str(&format!("{k},{}\n", fmt_fixed(*v)));
        }
        s
    }
}

/// Fixed precision so last-bit float noise does not churn outputs; NaN is written as `nan`.
pub fn fmt_fixed(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else {
        let s = format!("{v:.6}");
        if s == "-0.000000" {
            "0.000000".to_string()
        } else {
            s
        }
    }
}
