//! Keys that name vehicles: every name must be a CAV of `[traffic]`.

use super::types::Scenario;

/// Problems of keys that name vehicles: every name must be a CAV of `[traffic]`.
pub fn check_vehicle_names(scn: &Scenario) -> Vec<(String, String)> {
    let cavs: Vec<&str> =
        scn.traffic.vehicles.iter().filter(|v| v.is_cav).map(|v| v.name.as_str()).collect();
    let mut problems = Vec::new();
    let p = &scn.perception;
    let lists =
        [("perception.egos", &p.egos, true), ("perception.pr_selected", &p.pr_selected, false)];
    for (key, names, all_ok) in lists {
        for (i, n) in names.iter().enumerate() {
            if (all_ok && n == "all") || cavs.contains(&n.as_str()) {
                continue;
            }
            let valid =
                if all_ok { format!("\"all\", {}", cavs.join(", ")) } else { cavs.join(", ") };
            problems.push((format!("{key}[{i}]"), format!("'{n}' is not a CAV; valid: {valid}")));
        }
    }
    for name in scn.attacks.by_cav.keys() {
        if !cavs.contains(&name.as_str()) {
            problems.push((
                format!("attacks.{name}"),
                format!("'{name}' is not a CAV; valid: {}", cavs.join(", ")),
            ));
        }
    }
    problems
}
