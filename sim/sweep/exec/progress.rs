//! Progress bar of a sweep on stderr (runs done / to do, with ETA).
//!
//! The bar reads the wall clock for its ETA; it only draws, nothing it measures reaches a result.
//! It is hidden when disabled or when stderr is not a terminal (logs, CI, Slurm).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

const TEMPLATE: &str = "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, ETA {eta} {msg}";

/// A bar over `todo` runs; `skipped` finished runs are named in its message.
pub(crate) fn bar(todo: usize, skipped: usize, enabled: bool) -> ProgressBar {
    if !enabled || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(todo as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(TEMPLATE) {
        pb.set_style(style);
    }
    pb.set_message(message(skipped, 0));
    pb
}

/// The bar's message: skipped and failed counts.
pub(crate) fn message(skipped: usize, failed: usize) -> String {
    match (skipped, failed) {
        (0, 0) => String::new(),
        (s, 0) => format!("({s} already done)"),
        (0, f) => format!("({f} failed)"),
        (s, f) => format!("({s} already done, {f} failed)"),
    }
}
