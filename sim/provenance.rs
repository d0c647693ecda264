//! The resolved configuration of a run, with its hash and the git revision of the code.

use crate::scenario::{resolved_toml, Scenario};
use sha2::{Digest, Sha256};

/// Git revision the binary was built from (`unknown` outside a git checkout).
pub const GIT_REV: &str = env!("SLAMMOT_GIT_REV");

/// Hex SHA-256 of the resolved scenario (all defaults filled in).
pub fn scenario_hash(scn: &Scenario) -> String {
    let d = Sha256::digest(resolved_toml(scn).as_bytes());
    d.iter().take(8).map(|b| format!("{b:02x}")).collect()
}

/// `config.toml` of a run: a provenance table, then the resolved scenario.
pub fn resolved_config(scn: &Scenario, seed: u64) -> String {
    format!(
        "# Resolved configuration of a slammot run: every default filled in.\n\
         # Rerun with: slammot run <this file> --seed {seed}\n\
         [provenance]\nscenario_sha256_16 = \"{}\"\ngit_rev = \"{GIT_REV}\"\nrun_seed = {seed}\n\n{}",
        scenario_hash(scn),
        resolved_toml(scn)
    )
}
