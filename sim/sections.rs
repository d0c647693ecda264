//! Validation of the scenario sections that belong to other modules (`[channel]`, and the
//! CAV names that `[perception]` refers to), so that `slammot validate` reports their
//! problems with file, line and key like every other key.

use crate::run::section::{from_section, SectionError};
use crate::scenario::Scenario;
use slammot_channel::ChannelConfig;

/// `[channel]` into the radio configuration.
pub fn channel(t: &toml::Table) -> Result<ChannelConfig, SectionError> {
    let c: ChannelConfig = from_section(t, "channel")?;
    c.validate().map_err(|e| SectionError::new(format!("channel.{}", e.key), e.message))?;
    Ok(c)
}

/// Problems of keys that name vehicles: every name must be a CAV of `[traffic]`.
pub fn cross_check(scn: &Scenario) -> Vec<(String, String)> {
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
    problems
}
