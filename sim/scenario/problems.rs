//! Small helpers that record validation problems as (dotted key, message) pairs.

/// Largest plausible map coordinate [m] (100 km from the origin).
pub const MAX_COORD_M: f64 = 100_000.0;

/// Collected problems of one file, located later.
#[derive(Debug, Default)]
pub struct Checks {
    pub problems: Vec<(String, String)>,
}

fn fmt_num(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.1}")
    } else if v.abs() >= 1e15 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl Checks {
    pub fn fail(&mut self, key: impl Into<String>, msg: impl Into<String>) {
        self.problems.push((key.into(), msg.into()));
    }

    fn finite(&mut self, key: &str, v: f64) -> bool {
        if !v.is_finite() {
            self.fail(key, format!("must be a finite number, got {v}"));
        }
        v.is_finite()
    }

    /// `v > 0`.
    pub fn positive(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v <= 0.0 {
            self.fail(key, format!("must be > 0, got {}", fmt_num(v)));
        }
    }

    /// `v >= 0`.
    pub fn non_negative(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v < 0.0 {
            self.fail(key, format!("must be >= 0, got {}", fmt_num(v)));
        }
    }

    /// `lo <= v <= hi`.
    pub fn closed(&mut self, key: &str, v: f64, lo: f64, hi: f64) {
        if self.finite(key, v) && !(lo..=hi).contains(&v) {
            self.fail(key, format!("must be in [{lo}, {hi}], got {}", fmt_num(v)));
        }
    }

    /// `lo <= v < hi`.
    pub fn half_open(&mut self, key: &str, v: f64, lo: f64, hi: f64) {
        if self.finite(key, v) && !(lo..hi).contains(&v) {
            self.fail(key, format!("must be in [{lo}, {hi}), got {}", fmt_num(v)));
        }
    }

    /// Upper end of a plausible range whose lower end is checked elsewhere (`positive`,
    /// `non_negative`): a finite `v > hi` fails with the whole range stated,
    /// "must be within 0..=70 m/s, got 1e300".
    pub fn at_most(&mut self, key: &str, v: f64, lo: f64, hi: f64, unit: &str) {
        if v.is_finite() && v > hi {
            let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
            self.fail(key, format!("must be within {lo}..={hi}{unit}, got {}", fmt_num(v)));
        }
    }

    /// `lo <= v <= hi` for a physical quantity: "must be within lo..=hi unit, got v".
    pub fn within(&mut self, key: &str, v: f64, lo: f64, hi: f64, unit: &str) {
        if self.finite(key, v) && v < lo {
            let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
            self.fail(key, format!("must be within {lo}..={hi}{unit}, got {}", fmt_num(v)));
        } else {
            self.at_most(key, v, lo, hi, unit);
        }
    }

    /// Reflectivity in [0, 1].
    pub fn unit(&mut self, key: &str, v: f64) {
        self.closed(key, v, 0.0, 1.0);
    }

    /// A point given as a list of numbers: must be exactly `[x, y]`, finite.
    pub fn xy(&mut self, key: &str, p: &[f64]) -> [f64; 2] {
        if p.len() != 2 {
            self.fail(key, format!("must be a point [x, y] of 2 numbers, got {} numbers", p.len()));
            return [0.0, 0.0];
        }
        self.point(key, [p[0], p[1]]);
        if p.iter().any(|v| v.is_finite() && v.abs() > MAX_COORD_M) {
            self.fail(
                key,
                format!(
                    "coordinates must be within -{MAX_COORD_M}..={MAX_COORD_M} m, got [{}, {}]",
                    fmt_num(p[0]),
                    fmt_num(p[1])
                ),
            );
        }
        [p[0], p[1]]
    }

    /// Both coordinates finite.
    pub fn point(&mut self, key: &str, p: [f64; 2]) {
        if !(p[0].is_finite() && p[1].is_finite()) {
            self.fail(key, format!("must be finite coordinates [x, y], got {p:?}"));
        }
    }
}
