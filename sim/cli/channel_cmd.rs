//! `slammot channel`: the link budget of the configured radio.

use super::args::ChannelArgs;
use super::CliError;
use slammot::scenario::load_scenario;
use slammot_channel::{link_budget, ChannelConfig};

pub fn run(a: ChannelArgs) -> Result<(), CliError> {
    let cfg: ChannelConfig = match &a.scenario {
        Some(p) => {
            let scn = load_scenario(p).map_err(|e| CliError::input(e.to_string()))?;
            scn.channel
        }
        None => ChannelConfig::default(),
    };
    if let Some(d) = a.distances.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
        return Err(CliError::input(format!("--distances: every distance must be > 0 m, got {d}")));
    }
    let rows = link_budget(&cfg, &a.distances);
    let text = match a.format.as_str() {
        "table" => slammot_channel::format_link_budget_table(&rows),
        "csv" => slammot_channel::format_link_budget_csv(&rows),
        other => {
            return Err(CliError::input(format!("--format: '{other}' is not one of table, csv")))
        }
    };
    print!("{text}");
    Ok(())
}
