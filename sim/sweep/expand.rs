//! Expansion of a [`SweepSpec`] into the ordered list of runs.
//!
//! Order (outermost first): variant (preset or series) -> the variant's own axes -> grid axes
//! in file order -> zip groups in file order -> seeds. Within each level the first axis varies
//! slowest ("odometer" order). Overrides of a run: the variant's fixed overrides (preset first,
//! then the series' own), then one value per axis in the order above; a later value for the
//! same path replaces the earlier one.

use std::collections::BTreeMap;

use super::error::SweepError;
use super::overrides::{set_override, value_label};
use super::run::{run_id, RunSpec, SweepPlan};
use super::spec::{Axis, SweepSpec, Variant, MAX_RUNS};

/// One choice of an axis: the `(path, value)` assignments it makes (one for a grid axis, one
/// per list for a zip group).
type Choice = Vec<(String, toml::Value)>;

fn axis_choices(axis: &Axis) -> Vec<Choice> {
    axis.values.iter().map(|v| vec![(axis.path.clone(), v.clone())]).collect()
}

fn zip_choices(group: &[Axis]) -> Vec<Choice> {
    let n = group.first().map_or(0, |a| a.values.len());
    (0..n)
        .map(|i| {
            group
                .iter()
                .filter_map(|a| a.values.get(i).map(|v| (a.path.clone(), v.clone())))
                .collect()
        })
        .collect()
}

impl SweepSpec {
    /// Label columns of `results.csv` in order: the variant column (`preset` or `series`), then
    /// every series axis path (first seen over series in order), grid paths, zip paths.
    pub fn label_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> =
            self.variant_kind.map(|k| k.column().to_string()).into_iter().collect();
        let paths = self
            .variants
            .iter()
            .flat_map(|v| v.axes.iter())
            .chain(self.grid.iter())
            .chain(self.zips.iter().flatten());
        for axis in paths {
            if !cols.contains(&axis.path) {
                cols.push(axis.path.clone());
            }
        }
        cols
    }

    /// Number of runs the spec expands into (`None` when above [`MAX_RUNS`]).
    pub fn run_count(&self) -> Option<usize> {
        let shared = self
            .grid
            .iter()
            .map(|a| a.values.len())
            .chain(self.zips.iter().map(|g| g.first().map_or(1, |a| a.values.len())))
            .try_fold(self.seeds.len(), usize::checked_mul)?;
        let per_variant =
            |v: &Variant| v.axes.iter().try_fold(shared, |acc, a| acc.checked_mul(a.values.len()));
        let total = if self.variants.is_empty() {
            Some(shared)
        } else {
            self.variants.iter().try_fold(0usize, |acc, v| acc.checked_add(per_variant(v)?))
        }?;
        (total <= MAX_RUNS).then_some(total)
    }

    /// Expands the spec into a validated plan (see the module docs for the order).
    pub fn plan(&self, scenario: &str, scenario_hash: &str) -> Result<SweepPlan, SweepError> {
        if self.run_count().is_none() {
            return Err(SweepError::Plan(format!(
                "the sweep expands into more than {MAX_RUNS} runs"
            )));
        }
        let label_columns = self.label_columns();
        let implicit = [Variant { name: String::new(), overrides: Vec::new(), axes: Vec::new() }];
        let variants: &[Variant] =
            if self.variants.is_empty() { &implicit } else { &self.variants };
        let mut runs = Vec::new();
        for variant in variants {
            let mut levels: Vec<Vec<Choice>> = variant.axes.iter().map(axis_choices).collect();
            levels.extend(self.grid.iter().map(axis_choices));
            levels.extend(self.zips.iter().map(|g| zip_choices(g)));
            for combo in odometer(&levels) {
                self.push_runs(variant, &combo, &label_columns, &mut runs);
            }
        }
        let plan = SweepPlan {
            scenario: scenario.to_string(),
            scenario_hash: scenario_hash.to_string(),
            label_columns,
            runs,
        };
        plan.validate()?;
        Ok(plan)
    }

    fn push_runs(
        &self,
        variant: &Variant,
        combo: &[&Choice],
        cols: &[String],
        out: &mut Vec<RunSpec>,
    ) {
        let mut overrides = variant.overrides.clone();
        let mut labels = BTreeMap::new();
        if let Some(kind) = self.variant_kind {
            labels.insert(kind.column().to_string(), variant.name.clone());
        }
        for (path, value) in combo.iter().flat_map(|c| c.iter()) {
            labels.insert(path.clone(), value_label(value));
            set_override(&mut overrides, path, value.clone());
        }
        for &seed in &self.seeds {
            out.push(RunSpec {
                index: out.len(),
                run_id: run_id(cols, &labels, seed, &overrides),
                seed,
                overrides: overrides.clone(),
                labels: labels.clone(),
            });
        }
    }
}

/// Cartesian product of the levels, the last level varying fastest. No levels: one empty combo.
fn odometer(levels: &[Vec<Choice>]) -> Vec<Vec<&Choice>> {
    let mut combos: Vec<Vec<&Choice>> = vec![Vec::new()];
    for level in levels {
        combos = combos
            .into_iter()
            .flat_map(|prefix| {
                level.iter().map(move |choice| {
                    let mut c = prefix.clone();
                    c.push(choice);
                    c
                })
            })
            .collect();
    }
    combos
}
