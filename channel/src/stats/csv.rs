//! CSV writers of [`super::ChannelStats`] with fixed precision (latencies in ms, 3 decimals).

use super::{ChannelStats, Counters};
use crate::types::DropReason;
use std::io::{self, Write};

const REASONS: [DropReason; 10] = [
    DropReason::OutOfRange,
    DropReason::Per,
    DropReason::Collision,
    DropReason::HalfDuplex,
    DropReason::Deadline,
    DropReason::Budget,
    DropReason::BurstLoss,
    DropReason::Blackout,
    DropReason::NodeDown,
    DropReason::RetryLimit,
];

fn header(first: &str) -> String {
    let mut h = format!(
        "{first},bytes_offered,bytes_delivered,messages_offered,messages_delivered,\
         frames_sent,frames_delivered,latency_p50_ms,latency_p95_ms,latency_p99_ms"
    );
    for r in REASONS {
        h.push_str(&format!(",drops_{}", r.name()));
    }
    h
}

fn opt_ms(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.3}")).unwrap_or_default()
}

fn row(c: &Counters) -> String {
    let mut s = format!(
        "{},{},{},{},{},{},{},{},{}",
        c.bytes_offered,
        c.bytes_delivered,
        c.messages_offered,
        c.messages_delivered,
        c.frames_sent,
        c.frames_delivered,
        opt_ms(c.latency_percentile_ms(0.50)),
        opt_ms(c.latency_percentile_ms(0.95)),
        opt_ms(c.latency_percentile_ms(0.99)),
    );
    for r in REASONS {
        s.push_str(&format!(",{}", c.drops_of(r)));
    }
    s
}

/// One row per directed link: `src,receiver,...`.
pub fn write_links_csv(stats: &ChannelStats, w: &mut dyn Write) -> io::Result<()> {
    writeln!(w, "{}", header("src,receiver"))?;
    for ((src, rx), c) in stats.links() {
        writeln!(w, "{src},{rx},{}", row(c))?;
    }
    Ok(())
}

/// One `overall` row, then one row per tag (`tag=<n>`), then busy ratios.
pub fn write_overall_csv(stats: &ChannelStats, w: &mut dyn Write) -> io::Result<()> {
    writeln!(w, "{},air_busy_ratio,corrupted_frames,corrupted_messages", header("scope"))?;
    let tail = format!(
        "{:.6},{},{}",
        stats.air_busy_ratio(),
        stats.corrupted_frames,
        stats.corrupted_messages
    );
    writeln!(w, "overall,{},{tail}", row(&stats.overall))?;
    for (tag, c) in &stats.tags {
        writeln!(w, "tag={tag},{},,,", row(c))?;
    }
    Ok(())
}
