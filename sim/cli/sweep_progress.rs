//! Progress bar of a sweep on stderr (runs done / to do, with ETA), fed by the sweep engine's
//! progress callback.
//!
//! The bar reads the wall clock for its ETA; it only draws, nothing it measures reaches a result.
//! It is hidden when disabled or when stderr is not a terminal (logs, CI, Slurm).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

const TEMPLATE: &str = "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, ETA {eta} {msg}";

/// A bar over `todo` runs; `skipped` finished runs are named in its message.
fn bar(todo: usize, skipped: usize, enabled: bool) -> ProgressBar {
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
fn message(skipped: usize, failed: usize) -> String {
    match (skipped, failed) {
        (0, 0) => String::new(),
        (s, 0) => format!("({s} already done)"),
        (0, f) => format!("({f} failed)"),
        (s, f) => format!("({s} already done, {f} failed)"),
    }
}

/// The engine's progress callback drawing this bar (hidden when `enabled` is false or stderr is
/// not a terminal).
pub fn callback(enabled: bool) -> Option<slammot::sweep::SweepProgressFn> {
    if !enabled {
        return None;
    }
    let pb = std::sync::Mutex::new(None::<ProgressBar>);
    Some(std::sync::Arc::new(move |p: slammot::sweep::SweepProgress| {
        let mut pb = pb.lock().unwrap_or_else(|e| e.into_inner());
        let b = pb.get_or_insert_with(|| bar(p.todo, p.skipped, true));
        b.set_position(p.done as u64);
        b.set_message(message(p.skipped, p.failed));
        if p.done >= p.todo {
            b.finish_and_clear();
        }
    }))
}
