//! Judging the defences: every judgement of an ego is labelled with the truth the run knows
//! (whether the neighbour was attacking at the frame's time, from `[attacks]`), counted, and
//! written to `trust.csv`.
//!
//! An attacked frame is an (ego frame, attacking neighbour) pair the ego judged while the
//! attack was on; it is detected when the neighbour's trust is below the threshold after the
//! frame. A clean frame is the same for an honest neighbour (or an attacker outside its active
//! interval); flagging it is a false alarm.

use super::driver::Sim;
use crate::sweep::Metrics;
use crate::vehicle::Judgement;
use slammot_algos::trust::{CheckKind, Verdict};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// One judgement, labelled.
#[derive(Debug, Clone)]
pub struct TrustRow {
    pub stamp_ns: u64,
    pub ego: u32,
    pub judgement: Judgement,
    /// The attack the neighbour was running at the frame (`None`: honest then).
    pub attack: Option<&'static str>,
}

/// Every judgement of the run.
#[derive(Debug, Clone, Default)]
pub struct TrustLog {
    pub rows: Vec<TrustRow>,
}

/// Counts of the judgements of one label.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct Counts {
    frames: usize,
    flagged: usize,
}

impl Sim<'_> {
    /// Labels and keeps the judgements of ego `cav`'s frame `stamp_ns`.
    pub(super) fn record_judgements(&mut self, cav: usize, stamp_ns: u64, js: Vec<Judgement>) {
        let t_s = stamp_ns as f64 * 1e-9;
        for j in js {
            let name = self.cavs.get(j.sender as usize).map(|c| c.name.as_str());
            let attack = name
                .and_then(|n| self.scn.attacks.by_cav.get(n))
                .filter(|a| a.active_at(t_s))
                .map(|a| a.kind.name());
            self.trust_log.rows.push(TrustRow { stamp_ns, ego: cav as u32, judgement: j, attack });
        }
    }

    /// `trust_*` metrics: attacked and clean frames, how many were flagged, per check the
    /// inconsistent verdicts. Present only with `[defences]`.
    pub(super) fn trust_metrics(&self, m: &mut Metrics) {
        if !self.scn.defences.is_on() {
            return;
        }
        let (mut attacked, mut clean) = (Counts::default(), Counts::default());
        let mut by_check: BTreeMap<CheckKind, (usize, usize)> = BTreeMap::new();
        for r in &self.trust_log.rows {
            let c = if r.attack.is_some() { &mut attacked } else { &mut clean };
            c.frames += 1;
            c.flagged += usize::from(r.judgement.below_threshold);
            for (k, v) in &r.judgement.verdicts {
                let e = by_check.entry(*k).or_default();
                if r.attack.is_some() {
                    e.0 += usize::from(v.is_inconsistent());
                } else {
                    e.1 += usize::from(v.is_inconsistent());
                }
            }
        }
        let ratio =
            |c: Counts| if c.frames > 0 { c.flagged as f64 / c.frames as f64 } else { f64::NAN };
        m.insert("trust_attacked_frames", attacked.frames as i64);
        m.insert("trust_attacked_flagged", attacked.flagged as i64);
        m.insert("trust_detection_rate", ratio(attacked));
        m.insert("trust_clean_frames", clean.frames as i64);
        m.insert("trust_clean_flagged", clean.flagged as i64);
        m.insert("trust_false_alarm_rate", ratio(clean));
        let excluded = self.trust_log.rows.iter().filter(|r| r.judgement.excluded).count();
        m.insert("trust_excluded", excluded as i64);
        for (k, (a, c)) in by_check {
            let name = k.name().replace('-', "_");
            m.insert(format!("trust_{name}_inconsistent_attacked"), a as i64);
            m.insert(format!("trust_{name}_inconsistent_clean"), c as i64);
        }
    }

    /// `trust.csv`: one row per judgement, `None` without `[defences]`.
    pub(super) fn trust_csv(&self) -> Option<String> {
        if !self.scn.defences.is_on() {
            return None;
        }
        let mut s = String::from(
            "t_s,ego,neighbour,attack,check,verdict,value,trust,flagged,excluded,had_data\n",
        );
        for r in &self.trust_log.rows {
            let j = &r.judgement;
            let name = |i: u32| self.cavs.get(i as usize).map_or("?", |c| c.name.as_str());
            for (k, v) in &j.verdicts {
                let (verdict, value) = match v {
                    Verdict::Consistent { value } => ("consistent", format!("{value:.6}")),
                    Verdict::Inconsistent { value } => ("inconsistent", format!("{value:.6}")),
                    Verdict::Unknown => ("unknown", String::new()),
                };
                let _ = writeln!(
                    s,
                    "{:.6},{},{},{},{},{verdict},{value},{:.6},{},{},{}",
                    r.stamp_ns as f64 * 1e-9,
                    name(r.ego),
                    name(j.sender),
                    r.attack.unwrap_or("none"),
                    k.name(),
                    j.trust,
                    u8::from(j.below_threshold),
                    u8::from(j.excluded),
                    u8::from(j.had_data),
                );
            }
        }
        Some(s)
    }
}
