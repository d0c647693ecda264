//! `parse_sweep`: raw `[sweep]` table -> validated [`SweepSpec`], with located errors.

use std::collections::BTreeMap;

use super::axes::{child, elem, Ctx, Leaf, Located};
use super::locate::{Locator, Seg};
use super::{SweepSpec, Variant, VariantKind, DEFAULT_SEED, MAX_RUNS};
use crate::sweep::error::SweepError;

type Overrides = Vec<(String, toml::Value)>;

const KEYS: &str = "seeds, grid, presets, preset, series, zip";
const SERIES_KEYS: &str = "name, preset, overrides, axes";

/// Parses and validates the `[sweep]` table of a scenario.
///
/// `table` is the content of `[sweep]`; `file` names the scenario in errors; `source` is the
/// scenario text, used only to locate keys (`file:line:col`) and to keep file order.
pub fn parse_sweep(table: &toml::Table, file: &str, source: &str) -> Result<SweepSpec, SweepError> {
    let ctx = Ctx { file, loc: Locator::new(source) };
    let root = vec![Seg::Key("sweep".to_string())];
    for (key, _) in ctx.ordered(table, &root) {
        if !KEYS.split(", ").any(|k| k == key) {
            let msg = format!("unknown key; the keys of [sweep] are {KEYS}");
            return Err(ctx.err(&child(&root, key), msg));
        }
    }
    if table.contains_key("preset") && table.contains_key("series") {
        let msg = "`preset` and `series` both define the variant axis; use only `series` \
                   (a series with `preset = NAME` and no axes sweeps that preset)";
        return Err(ctx.err(&child(&root, "series"), msg));
    }
    let presets = parse_presets(&ctx, table.get("presets"), &child(&root, "presets"))?;
    let (seeds, seeds_given) = match table.get("seeds") {
        Some(v) => (parse_seeds(&ctx, v, &child(&root, "seeds"))?, true),
        None => (vec![DEFAULT_SEED], false),
    };
    let (variant_kind, variants, variant_axes) = if let Some(v) = table.get("preset") {
        let list = parse_selection(&ctx, v, &child(&root, "preset"), &presets)?;
        (Some(VariantKind::Preset), list, Vec::new())
    } else if let Some(v) = table.get("series") {
        let (list, axes) = parse_series(&ctx, v, &child(&root, "series"), &presets)?;
        (Some(VariantKind::Series), list, axes)
    } else {
        (None, Vec::new(), Vec::new())
    };
    let grid = ctx.axes(table.get("grid"), &child(&root, "grid"))?;
    let zips = ctx.zips(table.get("zip"), &child(&root, "zip"))?;
    check_swept_once(&ctx, &variant_axes, &grid, &zips)?;
    if let Some(kind) = variant_kind {
        let all = variant_axes.iter().flatten().chain(&grid).chain(zips.iter().flatten());
        if let Some((_, segs)) = all.into_iter().find(|(a, _)| a.path == kind.column()) {
            let msg = format!(
                "'{}' is the label column of the variant axis and cannot also be a swept path",
                kind.column()
            );
            return Err(ctx.err(segs, msg));
        }
    }
    Ok(SweepSpec {
        seeds,
        seeds_given,
        variant_kind,
        variants,
        grid: grid.into_iter().map(|(a, _)| a).collect(),
        zips: zips.into_iter().map(|g| g.into_iter().map(|(a, _)| a).collect()).collect(),
    })
}

fn seed_of(ctx: &Ctx<'_>, v: &toml::Value, segs: &[Seg], what: &str) -> Result<u64, SweepError> {
    match v {
        toml::Value::Integer(i) if *i >= 0 => Ok(*i as u64),
        _ => Err(ctx.err(segs, format!("{what} must be an integer >= 0, found {v}"))),
    }
}

fn parse_seeds(ctx: &Ctx<'_>, v: &toml::Value, segs: &[Seg]) -> Result<Vec<u64>, SweepError> {
    match v {
        toml::Value::Array(list) => {
            if list.is_empty() {
                return Err(ctx.err(segs, "empty list: give at least one seed"));
            }
            let mut seeds = Vec::with_capacity(list.len());
            for (i, s) in list.iter().enumerate() {
                let seed = seed_of(ctx, s, &elem(segs, i), "a seed")?;
                if seeds.contains(&seed) {
                    return Err(ctx.err(&elem(segs, i), format!("duplicate seed {seed}")));
                }
                seeds.push(seed);
            }
            Ok(seeds)
        }
        toml::Value::Table(t) => seed_range(ctx, t, segs),
        _ => Err(ctx.err(
            segs,
            "expected a list of seeds like [1, 2, 3] or a range { first = 1, count = 3 }",
        )),
    }
}

fn seed_range(ctx: &Ctx<'_>, t: &toml::Table, segs: &[Seg]) -> Result<Vec<u64>, SweepError> {
    for (key, _) in ctx.ordered(t, segs) {
        if key != "first" && key != "count" {
            let msg = "unknown key; a seed range has `first` (default 1) and `count`";
            return Err(ctx.err(&child(segs, key), msg));
        }
    }
    let first = match t.get("first") {
        Some(v) => seed_of(ctx, v, &child(segs, "first"), "`first`")?,
        None => DEFAULT_SEED,
    };
    let count_segs = child(segs, "count");
    let Some(count_v) = t.get("count") else {
        return Err(ctx.err(segs, "a seed range needs `count`, e.g. { first = 1, count = 3 }"));
    };
    let count = seed_of(ctx, count_v, &count_segs, "`count`")?;
    if count == 0 || count > MAX_RUNS as u64 {
        return Err(ctx.err(&count_segs, format!("`count` must be in 1..={MAX_RUNS}")));
    }
    if first.checked_add(count - 1).is_none() {
        return Err(ctx.err(&count_segs, "the seed range overflows u64"));
    }
    Ok((first..first + count).collect())
}

fn parse_presets(
    ctx: &Ctx<'_>,
    v: Option<&toml::Value>,
    segs: &[Seg],
) -> Result<BTreeMap<String, Overrides>, SweepError> {
    let mut out = BTreeMap::new();
    let Some(v) = v else {
        return Ok(out);
    };
    let toml::Value::Table(t) = v else {
        let msg = "`presets` holds the preset tables, [sweep.presets.NAME]; select the presets \
                   to sweep with `preset = [\"NAME\", ...]`";
        return Err(ctx.err(segs, msg));
    };
    for (name, body) in ctx.ordered(t, segs) {
        let here = child(segs, name);
        let toml::Value::Table(body) = body else {
            let msg = "a preset is a table of dotted-path overrides, e.g. \
                       [sweep.presets.NAME] \"perception.policy\" = \"ce\"";
            return Err(ctx.err(&here, msg));
        };
        out.insert(name.clone(), flat_overrides(ctx, body, &here)?);
    }
    Ok(out)
}

fn flat_overrides(ctx: &Ctx<'_>, t: &toml::Table, segs: &[Seg]) -> Result<Overrides, SweepError> {
    let mut leaves: Vec<Leaf<'_>> = Vec::new();
    ctx.flatten(t, segs, "", &mut leaves)?;
    Ok(leaves.into_iter().map(|l| (l.path, l.value.clone())).collect())
}

/// The overrides of the preset `v` names: a `[sweep.presets.NAME]` table, or else one of the
/// paper's systems (`crate::config::Preset`), which sets the scenario's own `preset` key.
fn preset_ref(
    ctx: &Ctx<'_>,
    v: &toml::Value,
    segs: &[Seg],
    presets: &BTreeMap<String, Overrides>,
) -> Result<(String, Overrides), SweepError> {
    let known = || {
        let mut names: Vec<String> = presets.keys().cloned().collect();
        names.extend(crate::config::Preset::ALL.iter().map(|p| p.name().to_string()));
        names.join(", ")
    };
    let toml::Value::String(name) = v else {
        return Err(ctx.err(segs, format!("expected a preset name; defined: {}", known())));
    };
    if let Some(ov) = presets.get(name) {
        return Ok((name.clone(), ov.clone()));
    }
    match crate::config::Preset::from_name(name) {
        Some(p) => Ok((name.clone(), vec![("preset".into(), p.name().into())])),
        None => Err(ctx.err(
            segs,
            format!(
                "no preset '{name}' in [sweep.presets] nor among the paper's systems; defined: {}",
                known()
            ),
        )),
    }
}

fn parse_selection(
    ctx: &Ctx<'_>,
    v: &toml::Value,
    segs: &[Seg],
    presets: &BTreeMap<String, Overrides>,
) -> Result<Vec<Variant>, SweepError> {
    let toml::Value::Array(list) = v else {
        return Err(ctx.err(segs, "expected a list of preset names, e.g. [\"a\", \"b\"]"));
    };
    if list.is_empty() {
        return Err(ctx.err(segs, "empty list: select at least one preset"));
    }
    let mut out: Vec<Variant> = Vec::new();
    for (i, item) in list.iter().enumerate() {
        let (name, ov) = preset_ref(ctx, item, &elem(segs, i), presets)?;
        if out.iter().any(|p| p.name == name) {
            return Err(ctx.err(&elem(segs, i), format!("preset '{name}' selected twice")));
        }
        out.push(Variant { name, overrides: ov, axes: Vec::new() });
    }
    Ok(out)
}

type SeriesAxes = Vec<Located>;

fn parse_series(
    ctx: &Ctx<'_>,
    v: &toml::Value,
    segs: &[Seg],
    presets: &BTreeMap<String, Overrides>,
) -> Result<(Vec<Variant>, Vec<SeriesAxes>), SweepError> {
    let hint = "expected an array of tables, each written [[sweep.series]] with `name`";
    let toml::Value::Array(list) = v else {
        return Err(ctx.err(segs, hint));
    };
    if list.is_empty() {
        return Err(ctx.err(segs, "empty list: give at least one [[sweep.series]]"));
    }
    let (mut variants, mut all_axes) = (Vec::new(), Vec::new());
    for (i, item) in list.iter().enumerate() {
        let here = elem(segs, i);
        let toml::Value::Table(t) = item else {
            return Err(ctx.err(&here, hint));
        };
        let (variant, axes) = parse_one_series(ctx, t, &here, presets)?;
        if variants.iter().any(|s: &Variant| s.name == variant.name) {
            let msg = format!("duplicate series name '{}'", variant.name);
            return Err(ctx.err(&child(&here, "name"), msg));
        }
        variants.push(variant);
        all_axes.push(axes);
    }
    Ok((variants, all_axes))
}

fn parse_one_series(
    ctx: &Ctx<'_>,
    t: &toml::Table,
    segs: &[Seg],
    presets: &BTreeMap<String, Overrides>,
) -> Result<(Variant, SeriesAxes), SweepError> {
    for (key, _) in ctx.ordered(t, segs) {
        if !SERIES_KEYS.split(", ").any(|k| k == key) {
            let msg = format!("unknown key; the keys of a series are {SERIES_KEYS}");
            return Err(ctx.err(&child(segs, key), msg));
        }
    }
    let name = match t.get("name") {
        Some(toml::Value::String(s)) if !s.is_empty() => s.clone(),
        Some(_) => return Err(ctx.err(&child(segs, "name"), "expected a non-empty string")),
        None => return Err(ctx.err(segs, "a series needs `name = \"...\"`")),
    };
    let mut overrides = match t.get("preset") {
        Some(v) => preset_ref(ctx, v, &child(segs, "preset"), presets)?.1,
        None => Vec::new(),
    };
    match t.get("overrides") {
        Some(toml::Value::Table(ov)) => {
            for (path, value) in flat_overrides(ctx, ov, &child(segs, "overrides"))? {
                crate::sweep::overrides::set_override(&mut overrides, &path, value);
            }
        }
        Some(_) => {
            let msg = "expected a table of dotted-path overrides, e.g. { \"a.b\" = 1 }";
            return Err(ctx.err(&child(segs, "overrides"), msg));
        }
        None => {}
    }
    let axes = ctx.axes(t.get("axes"), &child(segs, "axes"))?;
    let variant = Variant { name, overrides, axes: axes.iter().map(|(a, _)| a.clone()).collect() };
    Ok((variant, axes))
}

/// A scenario path may be swept by one axis only (per series for series axes).
fn check_swept_once(
    ctx: &Ctx<'_>,
    series_axes: &[SeriesAxes],
    grid: &[Located],
    zips: &[Vec<Located>],
) -> Result<(), SweepError> {
    let mut shared: Vec<&Located> = grid.iter().collect();
    shared.extend(zips.iter().flatten());
    for (i, (axis, segs)) in shared.iter().enumerate() {
        if shared[..i].iter().any(|(a, _)| a.path == axis.path) {
            let msg = format!("'{}' is swept twice (grid and zip axes)", axis.path);
            return Err(ctx.err(segs, msg));
        }
    }
    for axes in series_axes {
        for (i, (axis, segs)) in axes.iter().enumerate() {
            let twice = axes[..i].iter().any(|(a, _)| a.path == axis.path)
                || shared.iter().any(|(a, _)| a.path == axis.path);
            if twice {
                let msg = format!(
                    "'{}' is swept twice (series axes and grid/zip); sweep it in one place",
                    axis.path
                );
                return Err(ctx.err(segs, msg));
            }
        }
    }
    Ok(())
}
