//! Configuration parsing and validation: errors name the key.

use slammot_channel::config::{ErrorModelKind, LosMode, ModelKind, Scenario};
use slammot_channel::{ChannelConfig, Medium};

fn parse(text: &str) -> Result<ChannelConfig, String> {
    toml::from_str::<ChannelConfig>(text).map_err(|e| e.to_string())
}

fn key_of(text: &str) -> String {
    match parse(text) {
        Ok(c) => match c.validate() {
            Err(e) => e.key,
            Ok(()) => panic!("config should be invalid: {text}"),
        },
        Err(e) => panic!("config should parse: {e}"),
    }
}

#[test]
fn empty_table_gives_defaults() {
    let Ok(c) = parse("") else { panic!("empty config must parse") };
    assert_eq!(c, ChannelConfig::default());
    assert!(c.validate().is_ok());
    assert_eq!(c.model, ModelKind::Ieee80211p);
    assert_eq!(c.phy.mcs, 2);
    assert_eq!(c.mac.max_payload_bytes, 1398);
}

#[test]
fn full_table_parses() {
    let text = r#"
model = "80211p"
range_m = 120.0
hard_range_gate = false
[propagation]
scenario = "highway"
carrier_ghz = 5.9
shadowing = false
los_mode = "probability"
[antennas]
tx_power_dbm = 20.0
[phy]
mcs = 3
error_model = "threshold"
[mac]
carrier_sense_dbm = -65.0
[budget]
rate_bytes_per_s = 1e6
burst_bytes = 2e5
deadline_ms = 100.0
[faults]
blackouts_s = [[1.0, 2.0]]
corruption_probability = 0.001
node_dropouts = [{ node = 3, start_s = 5.0, end_s = 6.0 }]
[faults.burst_loss]
p_good_to_bad = 0.02
[ideal]
latency_ms = 1.0
"#;
    let c = match parse(text) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    assert!(c.validate().is_ok());
    assert_eq!(c.propagation.scenario, Scenario::Highway);
    assert_eq!(c.propagation.los_mode, LosMode::Probability);
    assert_eq!(c.phy.error_model, ErrorModelKind::Threshold);
    assert_eq!(c.faults.burst_loss.map(|b| b.p_bad_to_good), Some(0.1));
}

#[test]
fn bad_values_name_their_key() {
    assert_eq!(key_of("[budget]\nrate_bytes_per_s = -5.0"), "budget.rate_bytes_per_s");
    assert_eq!(key_of("[faults.burst_loss]\nloss_in_bad = 1.5"), "faults.burst_loss.loss_in_bad");
    assert_eq!(key_of("[phy]\nmcs = 9"), "phy.mcs");
    assert_eq!(key_of("range_m = 0.0"), "range_m");
    assert_eq!(key_of("[faults]\ncorruption_probability = 2.0"), "faults.corruption_probability");
    assert_eq!(key_of("[faults]\nblackouts_s = [[3.0, 1.0]]"), "faults.blackouts_s[0]");
    assert_eq!(key_of("[mac]\nmax_payload_bytes = 5000"), "mac.max_payload_bytes");
    assert_eq!(key_of("[antennas]\nbandwidth_mhz = -10.0"), "antennas.bandwidth_mhz");
    let msg = match parse("[budget]\nrate_bytes_per_s = -5.0").map(|c| c.validate()) {
        Ok(Err(e)) => e.to_string(),
        other => panic!("expected an error, got {other:?}"),
    };
    assert!(msg.contains("must be > 0") && msg.contains("-5"), "message: {msg}");
}

#[test]
fn unknown_names_and_keys_are_rejected_with_the_key() {
    let e = parse("model = \"lte\"").err().unwrap_or_default();
    assert!(e.contains("model") && e.contains("80211p") && e.contains("lte"), "{e}");
    let e = parse("[propagation]\nscenario = \"rural\"").err().unwrap_or_default();
    assert!(e.contains("propagation.scenario") && e.contains("urban"), "{e}");
    let e = parse("[phy]\nmsc = 2").err().unwrap_or_default();
    assert!(e.contains("msc"), "{e}");
}

#[test]
fn medium_new_validates() {
    let mut c = ChannelConfig::default();
    c.faults.corruption_probability = -0.1;
    match Medium::new(&c, 3, [0; 32]) {
        Err(e) => assert_eq!(e.key, "faults.corruption_probability"),
        Ok(_) => panic!("invalid config accepted"),
    }
}

/// The resolved configuration serializes and reads back to the same value.
#[test]
fn config_round_trips_through_toml() {
    let mut c = ChannelConfig { model: ModelKind::Ideal, ..ChannelConfig::default() };
    c.propagation.los_mode = LosMode::Probability;
    c.budget.deadline_ms = Some(100.0);
    c.faults.blackouts_s = vec![[1.0, 2.0]];
    let text = match toml::to_string(&c) {
        Ok(t) => t,
        Err(e) => panic!("serialize: {e}"),
    };
    assert!(text.contains("model = \"ideal\""), "{text}");
    assert_eq!(parse(&text), Ok(c), "{text}");
}
