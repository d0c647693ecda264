//! The key of local products: SHA-256 of the scenario's canonical JSON without the sections
//! that only the cooperative stages and the outputs read, and the run's seed.

use sha2::{Digest, Sha256};

/// Top-level sections no local product depends on: the policy and its budget, the fusion and
/// pose settings (`[perception]`), the cooperative SLAM policy and back end (`[cslam]`), the
/// tracker (it reads the fused detections), the preset's name (its keys show in the sections),
/// the radio, the radio workloads, the attacks (falsified at encoding, after the local stages)
/// and the defences (the ego's cooperative stage), the outputs and the sweep.
pub const NON_LOCAL_SECTIONS: [&str; 10] = [
    "preset",
    "perception",
    "cslam",
    "tracking",
    "channel",
    "messages",
    "attacks",
    "defences",
    "output",
    "sweep",
];

/// Hex digits of a local key.
pub const LOCAL_KEY_HEX: usize = 16;

/// The local key of a loaded scenario (overrides applied, defaults filled in) at `seed`; `None`
/// when its resolved form does not read back (then the run shares nothing).
pub fn local_key_of(scn: &crate::scenario::Scenario, seed: u64) -> Option<String> {
    let text = crate::scenario::resolved_toml(scn);
    let table: toml::Table = toml::from_str(&text).ok()?;
    Some(local_key(&table, seed))
}

/// The local key of the scenario table `scenario` (overrides applied) at `seed`.
pub fn local_key(scenario: &toml::Table, seed: u64) -> String {
    let mut t = scenario.clone();
    for s in NON_LOCAL_SECTIONS {
        t.remove(s);
    }
    let text = serde_json::to_string(&t).unwrap_or_else(|_| format!("{t:?}"));
    let mut h = Sha256::new();
    h.update(b"slammot-local-v1");
    h.update(seed.to_le_bytes());
    h.update(text.as_bytes());
    h.finalize().iter().take(LOCAL_KEY_HEX / 2).map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(s: &str) -> toml::Table {
        toml::from_str(s).expect("toml")
    }

    #[test]
    fn policy_channel_attacks_and_defences_do_not_change_the_key_but_sensors_and_seed_do() {
        let a = table("[sensors.lidar]\nchannels = 64\n[perception]\npolicy = \"ce\"\n");
        let b = table("[sensors.lidar]\nchannels = 64\n[perception]\npolicy = \"full\"\n[channel]\nmodel = \"ideal\"\n[attacks.cav_e]\nkind = \"remove\"\n[defences]\nchecks = [\"time\"]\n");
        let c = table("[sensors.lidar]\nchannels = 32\n[perception]\npolicy = \"ce\"\n");
        assert_eq!(local_key(&a, 1), local_key(&b, 1));
        assert_ne!(local_key(&a, 1), local_key(&c, 1));
        assert_ne!(local_key(&a, 1), local_key(&a, 2));
        assert_eq!(local_key(&a, 1).len(), LOCAL_KEY_HEX);
    }
}
