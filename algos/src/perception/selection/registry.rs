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

/// Knobs beside the budget, for the policies that have them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PolicyOptions {
    /// `ce`: f1's budget, the most neighbours selected (`None`: no limit).
    pub max_neighbours: Option<usize>,
    /// `where2comm`, `ce`, `pr-selected`: f2 grows its cells to whole objects.
    pub whole_objects: bool,
}

impl Default for PolicyOptions {
    fn default() -> Self {
        Self { max_neighbours: None, whole_objects: true }
    }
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

    /// The policy's default budget knob; `None` for `none` and `full`, which have no knob (a
    /// broadcast `full` sends every map; see [`FullParams`]).
    pub fn default_budget(self) -> Option<f64> {
        Some(match self {
            PolicyKind::None | PolicyKind::Full => return None,
            PolicyKind::Early => EarlyParams::default().budget,
            PolicyKind::Late => LateParams::default().budget,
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
        self.build_with(budget, pr_selected, PolicyOptions::default())
    }

    /// As [`Self::build`], with the knobs of [`PolicyOptions`] (ignored by the policies that do
    /// not have them; the scenario check refuses those).
    pub fn build_with(
        self,
        budget: Option<f64>,
        pr_selected: Vec<AgentId>,
        options: PolicyOptions,
    ) -> Box<dyn SelectionPolicy> {
        let PolicyOptions { max_neighbours, whole_objects } = options;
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
            PolicyKind::Where2comm => {
                let mut params = Where2commParams { whole_objects, ..Default::default() };
                params.budget = budget.unwrap_or(params.budget);
                Box::new(Where2comm { params })
            }
            PolicyKind::Ce => {
                let mut params = CeParams { whole_objects, ..Default::default() };
                params.budget = budget.unwrap_or(params.budget);
                params.max_neighbours = max_neighbours.unwrap_or(params.max_neighbours);
                Box::new(Ce { params })
            }
            PolicyKind::PrSelected => {
                let mut params = PrSelectedParams {
                    selected: pr_selected,
                    whole_objects,
                    ..PrSelectedParams::default()
                };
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
