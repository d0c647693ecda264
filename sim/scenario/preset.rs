//! The scenario side of `preset = "..."`: the file's section tables with the preset's keys
//! written in (see [`crate::config::preset`]); a conflict or an unknown name is a problem at its
//! own key.

use super::problems::Checks;
use super::raw::RawScenario;
use crate::config::preset::{self, Preset};

/// The preset the file names (if it names a known one) and the raw scenario with its keys.
pub fn apply(c: &mut Checks, r: &RawScenario) -> (Option<Preset>, RawScenario) {
    let Some(name) = &r.preset else { return (None, r.clone()) };
    let Some(p) = Preset::from_name(name) else {
        c.fail("preset", preset::unknown(name));
        return (None, r.clone());
    };
    let mut out = r.clone();
    let sections = [
        ("perception", &mut out.perception),
        ("slam", &mut out.slam),
        ("cslam", &mut out.cslam),
        ("tracking", &mut out.tracking),
    ];
    for (name, table) in sections {
        for conflict in preset::apply(p, name, table) {
            c.fail(conflict.key, conflict.message);
        }
    }
    (Some(p), out)
}
