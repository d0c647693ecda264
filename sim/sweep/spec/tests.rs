//! Unit tests of `[sweep]` parsing: seed forms, file order, flattening, exclusivity, limits.

use super::*;

fn parse(src: &str) -> Result<SweepSpec, String> {
    let doc: toml::Table = src.parse().map_err(|e| format!("test TOML: {e}"))?;
    let sweep = doc.get("sweep").and_then(|v| v.as_table()).cloned().unwrap_or_default();
    parse_sweep(&sweep, "s.toml", src).map_err(|e| e.to_string())
}

fn ok(src: &str) -> SweepSpec {
    parse(src).unwrap_or_else(|e| panic!("{e}\nsource:\n{src}"))
}

#[test]
fn seed_forms() {
    let s = ok("[sweep]\nseeds = [3, 1]\n");
    assert_eq!((s.seeds, s.seeds_given), (vec![3, 1], true));
    assert_eq!(ok("[sweep]\nseeds = { count = 3 }\n").seeds, [1, 2, 3]);
    assert_eq!(ok("[sweep]\nseeds = { first = 10, count = 2 }\n").seeds, [10, 11]);
    let s = ok("[sweep]\n");
    assert_eq!((s.seeds, s.seeds_given), (vec![DEFAULT_SEED], false));
    let e = parse("[sweep]\nseeds = { count = 0 }\n").err().unwrap_or_default();
    assert!(e.contains("s.toml:2:11: key 'sweep.seeds.count': `count` must be in 1..="), "{e}");
    let e = parse("[sweep]\nseeds = { last = 3 }\n").err().unwrap_or_default();
    assert!(e.contains("key 'sweep.seeds.last': unknown key"), "{e}");
    let e = parse("[sweep]\nseeds = [1, 1]\n").err().unwrap_or_default();
    assert!(e.contains("duplicate seed 1"), "{e}");
}

#[test]
fn grid_axes_keep_file_order_not_key_order() {
    let s = ok("[sweep.grid]\nzeta = [1]\n\"alpha.x\" = [2, 3]\nmid.y = [\"a\"]\n");
    let paths: Vec<&str> = s.grid.iter().map(|a| a.path.as_str()).collect();
    assert_eq!(paths, ["zeta", "alpha.x", "mid.y"]);
    assert_eq!(s.grid[1].values, [toml::Value::Integer(2), toml::Value::Integer(3)]);
}

#[test]
fn presets_flatten_to_dotted_overrides_in_file_order() {
    let src = "[sweep]\npreset = [\"b\", \"a\"]\n[sweep.presets.a]\nz = 1\n\
               [sweep.presets.b]\nchannel.phy.mcs = 2\n\"perception.policy\" = \"ce\"\n\
               fault = { loss = 0.1 }\n";
    let s = ok(src);
    assert_eq!(s.variant_kind, Some(VariantKind::Preset));
    let names: Vec<&str> = s.variants.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["b", "a"], "selection order, not definition order");
    let paths: Vec<&str> = s.variants[0].overrides.iter().map(|(p, _)| p.as_str()).collect();
    assert_eq!(paths, ["channel.phy.mcs", "perception.policy", "fault.loss"]);
}

#[test]
fn series_start_from_their_preset_then_own_overrides() {
    let src = "[sweep.presets.p]\nx = 1\ny = 2\n[[sweep.series]]\nname = \"s\"\npreset = \"p\"\n\
               overrides = { x = 5 }\naxes = { b = [1, 2] }\n";
    let s = ok(src);
    let v = &s.variants[0];
    assert_eq!(
        v.overrides,
        [("y".to_string(), toml::Value::Integer(2)), ("x".to_string(), toml::Value::Integer(5))]
    );
    assert_eq!(v.axes.len(), 1);
    assert_eq!(s.label_columns(), ["series", "b"]);
}

#[test]
fn variant_axis_errors() {
    let cases = [
        (
            "[sweep]\npreset = [\"p\"]\n[sweep.presets.p]\nx = 1\n[[sweep.series]]\nname = \"s\"\n",
            "key 'sweep.series': `preset` and `series` both define the variant axis",
        ),
        ("[sweep]\npreset = []\n", "s.toml:2:1: key 'sweep.preset': empty list"),
        (
            "[sweep]\npreset = [\"p\", \"p\"]\n[sweep.presets.p]\nx = 1\n",
            "s.toml:2:16: key 'sweep.preset[1]': preset 'p' selected twice",
        ),
        (
            "[[sweep.series]]\nname = \"s\"\n[[sweep.series]]\nname = \"s\"\n",
            "s.toml:4:1: key 'sweep.series[1].name': duplicate series name 's'",
        ),
        ("[[sweep.series]]\npreset = \"q\"\n", "key 'sweep.series[0]': a series needs `name"),
        (
            "[[sweep.series]]\nname = \"s\"\naxes = { a = [1] }\n[sweep.grid]\na = [2]\n",
            "key 'sweep.series[0].axes.a': 'a' is swept twice",
        ),
        ("[sweep.presets]\np = 3\n", "s.toml:2:1: key 'sweep.presets.p': a preset is a table"),
        (
            "[[sweep.series]]\nname = \"s\"\n[sweep.grid]\nseries = [1]\n",
            "s.toml:4:1: key 'sweep.grid.series': 'series' is the label column",
        ),
    ];
    for (src, want) in cases {
        let got = parse(src).map(|_| "valid".to_string()).unwrap_or_else(|e| e);
        assert!(got.contains(want), "source:\n{src}\nwant: {want}\ngot:  {got}");
    }
}

#[test]
fn too_many_runs_is_refused_before_expanding() {
    let values: Vec<String> = (0..1001).map(|i| i.to_string()).collect();
    let list = values.join(", ");
    let src = format!("[sweep.grid]\na = [{list}]\nb = [{list}]\n");
    let s = ok(&src);
    assert_eq!(s.run_count(), None);
    let e = s.plan("x", "h").map(|p| p.runs.len().to_string()).unwrap_or_else(|e| e.to_string());
    assert!(e.contains("more than 1000000 runs"), "{e}");
}
