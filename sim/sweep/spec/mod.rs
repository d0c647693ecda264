//! The sweep specification: what a scenario's `[sweep]` table asks to vary.
//!
//! ```text
//! [sweep] (toml::Table + source text) --parse_sweep--> SweepSpec --expand--> Vec<RunSpec>
//! ```
//!
//! A spec has up to four kinds of axes, expanded in this order (outermost first):
//! 1. the *variant* axis: either `preset = [...]` (named override sets from `[sweep.presets]`)
//!    or `[[sweep.series]]` (each series: a name, an optional preset, fixed overrides and its
//!    own axes, so that every policy sweeps its own budget knob);
//! 2. the variant's own axes (series `axes`), in file order;
//! 3. the `[sweep.grid]` axes, in file order (cartesian product);
//! 4. the `[[sweep.zip]]` groups, in file order (the lists of one group advance together);
//!
//! and the seeds innermost. The full schema is documented in `docs/sweep.md`.

mod axes;
mod locate;
mod parse;

pub use parse::parse_sweep;

/// Seed list used when the `[sweep]` table has no `seeds` key (see [`SweepSpec::seeds_given`]).
pub const DEFAULT_SEED: u64 = 1;

/// Upper bound on the number of runs one sweep may expand into.
pub const MAX_RUNS: usize = 1_000_000;

/// One swept scenario key and the values it takes, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted path of the scenario key, e.g. `channel.phy.mcs`.
    pub path: String,
    /// Values in file order (at least one, no two alike).
    pub values: Vec<toml::Value>,
}

/// What the variant axis is made of; also the name of its `results.csv` label column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VariantKind {
    /// `preset = ["a", "b"]`: label column `preset`.
    Preset,
    /// `[[sweep.series]]`: label column `series`.
    Series,
}

impl VariantKind {
    /// Label column of the variant axis.
    pub fn column(self) -> &'static str {
        match self {
            VariantKind::Preset => "preset",
            VariantKind::Series => "series",
        }
    }
}

/// One value of the variant axis: a named set of fixed overrides plus its own axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Preset or series name (the label value).
    pub name: String,
    /// Fixed overrides in application order (the preset's, then the series' own).
    pub overrides: Vec<(String, toml::Value)>,
    /// Axes swept only within this variant (series `axes`; empty for presets).
    pub axes: Vec<Axis>,
}

/// A validated `[sweep]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Seeds, innermost axis, in the given order.
    pub seeds: Vec<u64>,
    /// False when `seeds` was absent and `seeds == [DEFAULT_SEED]`; a caller may then replace
    /// `seeds` by the scenario's own seed before expanding.
    pub seeds_given: bool,
    /// Kind of the variant axis; `None` when there is none.
    pub variant_kind: Option<VariantKind>,
    /// Values of the variant axis (empty when `variant_kind` is `None`).
    pub variants: Vec<Variant>,
    /// `[sweep.grid]` axes in file order.
    pub grid: Vec<Axis>,
    /// `[[sweep.zip]]` groups in file order; the axes of one group have equal lengths.
    pub zips: Vec<Vec<Axis>>,
}

#[cfg(test)]
mod tests;
