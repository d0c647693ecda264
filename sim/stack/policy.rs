//! Builds the selection policy of `[perception]` with its budget knob.

use slammot_algos::perception::selection::*;

/// The policy named `name`, its budget set when given (otherwise the policy's default), and,
/// for `pr-selected`, the vehicles to ask.
pub fn build_policy(
    name: &str,
    budget: Option<f64>,
    pr_selected: Vec<AgentId>,
) -> Option<Box<dyn SelectionPolicy>> {
    macro_rules! with_budget {
        ($ty:ident, $params:ident) => {{
            let mut params = $params::default();
            if let Some(b) = budget {
                params.budget = b;
            }
            Box::new($ty { params }) as Box<dyn SelectionPolicy>
        }};
    }
    Some(match name {
        "none" => Box::new(NoCooperation),
        "early" => with_budget!(Early, EarlyParams),
        "late" => with_budget!(Late, LateParams),
        "full" => with_budget!(Full, FullParams),
        "when2com" => with_budget!(When2com, When2comParams),
        "who2com" => with_budget!(Who2com, Who2comParams),
        "where2comm" => with_budget!(Where2comm, Where2commParams),
        "ce" => with_budget!(Ce, CeParams),
        "pr-selected" => {
            let mut params =
                PrSelectedParams { selected: pr_selected, ..PrSelectedParams::default() };
            if let Some(b) = budget {
                params.budget = b;
            }
            Box::new(PrSelected { params })
        }
        _ => return None,
    })
}
