//! The registry of selection policies: one serde enum, the names a scenario uses, and `build()`.
//!
//! ```text
//!  [perception] policy = "ce", budget = 0.3  --serde-->  PolicyKind::Ce  --build(0.3, ..)-->  Box<dyn SelectionPolicy>
//! ```
//! Adding a policy is one variant here and its arm in [`PolicyKind::build`] and
//! [`PolicyKind::default_budget`]; nothing else lists policy names.

use super::*;
use serde::{Deserialize, Serialize};

/// Every selection policy of the perception side (DESIGN.md, Policies).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum PolicyKind {
    /// Every CAV detects alone.
    #[default]
    None,
    Early,
    Late,
    Full,
    When2com,
    Who2com,
    Where2comm,
    Ce,
    PrSelected,
}

impl PolicyKind {
    pub const ALL: [PolicyKind; 9] = [
        PolicyKind::None,
        PolicyKind::Early,
        PolicyKind::Late,
        PolicyKind::Full,
        PolicyKind::When2com,
        PolicyKind::Who2com,
        PolicyKind::Where2comm,
        PolicyKind::Ce,
        PolicyKind::PrSelected,
    ];

    /// The name a scenario uses (`"pr-selected"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            PolicyKind::None => "none",
            PolicyKind::Early => "early",
            PolicyKind::Late => "late",
            PolicyKind::Full => "full",
            PolicyKind::When2com => "when2com",
            PolicyKind::Who2com => "who2com",
            PolicyKind::Where2comm => "where2comm",
            PolicyKind::Ce => "ce",
            PolicyKind::PrSelected => "pr-selected",
        }
    }

    /// The policy's default budget knob; `None` for `none`, which has no knob.
    pub fn default_budget(self) -> Option<f64> {
        Some(match self {
            PolicyKind::None => return None,
            PolicyKind::Early => EarlyParams::default().budget,
            PolicyKind::Late => LateParams::default().budget,
            PolicyKind::Full => FullParams::default().budget,
            PolicyKind::When2com => When2comParams::default().budget,
            PolicyKind::Who2com => Who2comParams::default().budget,
            PolicyKind::Where2comm => Where2commParams::default().budget,
            PolicyKind::Ce => CeParams::default().budget,
            PolicyKind::PrSelected => PrSelectedParams::default().budget,
        })
    }

    /// The policy with `budget` (its default when `None`) and, for `pr-selected`, the vehicles
    /// to ask.
    pub fn build(self, budget: Option<f64>, pr_selected: Vec<AgentId>) -> Box<dyn SelectionPolicy> {
        macro_rules! with_budget {
            ($ty:ident, $params:ident) => {{
                let mut params = $params::default();
                if let Some(b) = budget {
                    params.budget = b;
                }
                Box::new($ty { params })
            }};
        }
        match self {
            PolicyKind::None => Box::new(NoCooperation),
            PolicyKind::Early => with_budget!(Early, EarlyParams),
            PolicyKind::Late => with_budget!(Late, LateParams),
            PolicyKind::Full => with_budget!(Full, FullParams),
            PolicyKind::When2com => with_budget!(When2com, When2comParams),
            PolicyKind::Who2com => with_budget!(Who2com, Who2comParams),
            PolicyKind::Where2comm => with_budget!(Where2comm, Where2commParams),
            PolicyKind::Ce => with_budget!(Ce, CeParams),
            PolicyKind::PrSelected => {
                let mut params =
                    PrSelectedParams { selected: pr_selected, ..PrSelectedParams::default() };
                if let Some(b) = budget {
                    params.budget = b;
                }
                Box::new(PrSelected { params })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::value::{Error, StrDeserializer};

    fn parse(name: &str) -> Result<PolicyKind, Error> {
        PolicyKind::deserialize(StrDeserializer::<Error>::new(name))
    }

    #[test]
    fn names_round_trip_through_serde_and_build_names_the_policy() {
        for k in PolicyKind::ALL {
            assert_eq!(parse(k.name()).ok(), Some(k));
            assert_eq!(k.build(None, Vec::new()).name(), k.name());
        }
    }

    #[test]
    fn unknown_name_is_refused_with_the_valid_names() {
        let text = parse("bogus").map(|k| k.name()).unwrap_err().to_string();
        assert!(text.contains("where2comm") && text.contains("pr-selected"), "{text}");
    }
}
