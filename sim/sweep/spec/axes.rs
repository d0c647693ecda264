//! Parsing helpers shared by the `[sweep]` keys: the error context, file-order iteration,
//! flattening of nested tables into dotted paths, and axis (value list) validation.

use super::locate::{display_path, Locator, Seg};
use super::Axis;
use crate::sweep::error::SweepError;
use crate::sweep::overrides::value_repr;

/// File name and locator, to build located errors.
pub(crate) struct Ctx<'a> {
    pub file: &'a str,
    pub loc: Locator,
}

/// A leaf of a flattened table: dotted path, where it was written, and its value.
pub(crate) struct Leaf<'t> {
    pub path: String,
    pub segs: Vec<Seg>,
    pub value: &'t toml::Value,
}

/// An axis with the key path it was written at.
pub(crate) type Located = (Axis, Vec<Seg>);

/// `segs` extended by one key.
pub(crate) fn child(segs: &[Seg], key: &str) -> Vec<Seg> {
    let mut out = segs.to_vec();
    out.push(Seg::Key(key.to_string()));
    out
}

/// `segs` extended by one index.
pub(crate) fn elem(segs: &[Seg], i: usize) -> Vec<Seg> {
    let mut out = segs.to_vec();
    out.push(Seg::Index(i));
    out
}

impl Ctx<'_> {
    /// A located spec error for the key path `segs`.
    pub fn err(&self, segs: &[Seg], msg: impl Into<String>) -> SweepError {
        let (line, col) = self.loc.line_col(segs);
        SweepError::Spec {
            file: self.file.to_string(),
            line,
            col,
            key: display_path(segs),
            msg: msg.into(),
        }
    }

    /// Entries of `table` (found at `segs`) in file order; keys not in the source come last.
    pub fn ordered<'t>(
        &self,
        table: &'t toml::Table,
        segs: &[Seg],
    ) -> Vec<(&'t String, &'t toml::Value)> {
        let mut entries: Vec<_> = table
            .iter()
            .map(|(k, v)| {
                let pos = self.loc.position(&child(segs, k)).unwrap_or(usize::MAX);
                (pos, k, v)
            })
            .collect();
        // Stable sort: ties (unknown positions) keep the table's own order.
        entries.sort_by_key(|(pos, _, _)| *pos);
        entries.into_iter().map(|(_, k, v)| (k, v)).collect()
    }

    /// Flattens nested tables into dotted-path leaves, in file order.
    pub fn flatten<'t>(
        &self,
        table: &'t toml::Table,
        segs: &[Seg],
        prefix: &str,
        out: &mut Vec<Leaf<'t>>,
    ) -> Result<(), SweepError> {
        for (key, value) in self.ordered(table, segs) {
            let here = child(segs, key);
            if key.split('.').any(str::is_empty) {
                return Err(self.err(&here, "empty segment in dotted path"));
            }
            let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
            match value {
                toml::Value::Table(sub) => self.flatten(sub, &here, &path, out)?,
                _ => out.push(Leaf { path, segs: here, value }),
            }
        }
        Ok(())
    }

    /// A table of dotted paths to value lists (`[sweep.grid]`, series `axes`).
    pub fn axes(
        &self,
        value: Option<&toml::Value>,
        segs: &[Seg],
    ) -> Result<Vec<Located>, SweepError> {
        let Some(value) = value else {
            return Ok(Vec::new());
        };
        let toml::Value::Table(table) = value else {
            return Err(self.err(
                segs,
                "expected a table of dotted scenario paths to value lists, \
                 e.g. \"channel.phy.mcs\" = [0, 2, 4]",
            ));
        };
        let mut leaves = Vec::new();
        self.flatten(table, segs, "", &mut leaves)?;
        leaves.into_iter().map(|leaf| Ok((self.value_list(&leaf, true)?, leaf.segs))).collect()
    }

    /// Checks that a leaf is a non-empty list (with distinct values when `distinct`).
    pub fn value_list(&self, leaf: &Leaf<'_>, distinct: bool) -> Result<Axis, SweepError> {
        let toml::Value::Array(values) = leaf.value else {
            return Err(self.err(
                &leaf.segs,
                format!(
                    "expected a list of values, e.g. [{}], found a {}",
                    value_repr(leaf.value),
                    leaf.value.type_str()
                ),
            ));
        };
        if values.is_empty() {
            return Err(self.err(&leaf.segs, "empty list: an axis needs at least one value"));
        }
        if distinct {
            for (i, v) in values.iter().enumerate() {
                if values[..i].contains(v) {
                    let msg = format!(
                        "duplicate value {}: the values of an axis must differ",
                        value_repr(v)
                    );
                    return Err(self.err(&elem(&leaf.segs, i), msg));
                }
            }
        }
        Ok(Axis { path: leaf.path.clone(), values: values.clone() })
    }

    /// `[[sweep.zip]]`: groups of equal-length lists that advance together.
    pub fn zips(
        &self,
        value: Option<&toml::Value>,
        segs: &[Seg],
    ) -> Result<Vec<Vec<Located>>, SweepError> {
        let Some(value) = value else {
            return Ok(Vec::new());
        };
        let hint = "expected an array of tables, each written [[sweep.zip]] with dotted paths \
                    to lists of equal length";
        let toml::Value::Array(groups) = value else {
            return Err(self.err(segs, hint));
        };
        let mut out = Vec::new();
        for (i, group) in groups.iter().enumerate() {
            let here = elem(segs, i);
            let toml::Value::Table(table) = group else {
                return Err(self.err(&here, hint));
            };
            out.push(self.zip_group(table, &here)?);
        }
        Ok(out)
    }

    fn zip_group(&self, table: &toml::Table, segs: &[Seg]) -> Result<Vec<Located>, SweepError> {
        let mut leaves = Vec::new();
        self.flatten(table, segs, "", &mut leaves)?;
        if leaves.is_empty() {
            return Err(self.err(segs, "empty zip group: give at least one path = [values]"));
        }
        let mut axes: Vec<Located> = Vec::new();
        for leaf in &leaves {
            let axis = self.value_list(leaf, false)?;
            if let Some((first, _)) = axes.first() {
                if first.values.len() != axis.values.len() {
                    let msg = format!(
                        "list has {} values but '{}' has {}: the lists of a zip group must \
                         have the same length",
                        axis.values.len(),
                        first.path,
                        first.values.len()
                    );
                    return Err(self.err(&leaf.segs, msg));
                }
            }
            axes.push((axis, leaf.segs.clone()));
        }
        let n = axes[0].0.values.len();
        for i in 0..n {
            for j in 0..i {
                if axes.iter().all(|(a, _)| a.values[i] == a.values[j]) {
                    let msg = format!("entries {j} and {i} of this zip group are identical");
                    return Err(self.err(&axes[0].1, msg));
                }
            }
        }
        Ok(axes)
    }
}
