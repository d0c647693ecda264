//! The conformance checks are not vacuous: each rejects a stage that breaks the property it
//! checks (a broken stage per check, built from a correct one).

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use slammot_channel::config::Scenario;
use slammot_channel::conformance::{error_model, faults, los, pathloss, range};
use slammot_channel::faults::{FrameFault, FrameView};
use slammot_channel::phy::{ErrorModel, Mcs, NistErrorModel};
use slammot_channel::propagation::los::los_probability;
use slammot_channel::propagation::{
    GeometryLos, LinkState, LosDecision, LosMemory, PathLossModel, ProbabilityLos, RangeGate,
    Tr37885PathLoss,
};
use slammot_channel::{DropReason, Obstruction};
use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU64, Ordering};

type Verdict = Result<(), DropReason>;

/// `check` panics (the broken stage is caught).
fn rejects(what: &str, check: impl FnOnce()) {
    assert!(catch_unwind(AssertUnwindSafe(check)).is_err(), "{what}: not caught");
}

/// A range gate from a function of the distance.
struct Gate<F>(F);
impl<F: Fn(f64) -> Verdict> RangeGate for Gate<F> {
    fn check(&self, d: f64) -> Verdict {
        (self.0)(d)
    }
}

#[test]
fn range_checks_reject_broken_gates() {
    let out = Err(DropReason::OutOfRange);
    let inclusive = Gate(|d| if d >= 70.0 { out } else { Ok(()) });
    rejects("drops at the range", || range::in_range_up_to_the_range("t", &inclusive, 70.0));
    let band = Gate(|d| if d > 70.0 && d < 1e3 { out } else { Ok(()) });
    rejects("in range again", || range::monotone_in_distance("t", &band, 70.0));
    rejects("passes beyond", || range::out_of_range_beyond_the_range("t", &band, 70.0));
    let per = Gate(|d| if d > 70.0 { Err(DropReason::Per) } else { Ok(()) });
    rejects("wrong reason", || range::out_of_range_beyond_the_range("t", &per, 70.0));
    let calls = Cell::new(0u32);
    let flaky = Gate(|d| {
        calls.set(calls.get() + 1);
        if d > 70.0 || calls.get() == 2000 {
            out
        } else {
            Ok(())
        }
    });
    rejects("state", || range::is_deterministic("t", &flaky, 70.0));
}

/// A LOS decision from a function of the inputs.
struct Los(fn(Obstruction, f64, Option<&LosMemory>, &mut ChaCha8Rng) -> LosMemory);
impl LosDecision for Los {
    fn decide(
        &self,
        o: Obstruction,
        d: f64,
        p: Option<&LosMemory>,
        r: &mut ChaCha8Rng,
    ) -> LosMemory {
        (self.0)(o, d, p, r)
    }
}

static LOS_CALLS: AtomicU64 = AtomicU64::new(0);

#[test]
fn los_checks_reject_broken_decisions() {
    let urban = |d| los_probability(Scenario::Urban, d);
    let always_los = Los(|_, d, _, _| LosMemory { state: LinkState::Los, drawn_at_distance_m: d });
    rejects("ignores buildings", || los::buildings_give_nlos("t", &always_los));
    let drawing = Los(|o, d, p, r| {
        r.gen::<u8>();
        GeometryLos.decide(o, d, p, r)
    });
    rejects("geometry that draws", || los::follows_the_obstruction("t", &drawing));
    let stale = Los(|o, d, p, r| {
        let mut m = ProbabilityLos::default().decide(o, d, p, r);
        m.drawn_at_distance_m += 0.5;
        m
    });
    rejects("stale distance", || los::returns_a_valid_memory("t", &stale));
    let biased = Los(|o, d, p, r| {
        let mut m = ProbabilityLos::default().decide(o, d, p, r);
        if d == 100.0 && r.gen::<f64>() < 0.2 {
            m.state = LinkState::Los;
        }
        m
    });
    rejects("biased", || los::los_fraction_matches("t", &biased, &urban));
    let geometry = GeometryLos;
    rejects("geometry as probability", || los::los_fraction_matches("t", &geometry, &urban));
    rejects("never kept", || los::kept_within_redraw_distance("t", &geometry, 10.0));
    let probability = ProbabilityLos::default();
    rejects("probability as geometry", || los::follows_the_obstruction("t", &probability));
    let counting = Los(|o, d, p, r| {
        let mut m = GeometryLos.decide(o, d, p, r);
        if LOS_CALLS.fetch_add(1, Ordering::Relaxed).is_multiple_of(3) {
            m.state = LinkState::Nlos;
        }
        m
    });
    rejects("hidden state", || los::is_deterministic("t", &counting));
}

/// A path-loss model from a function of the state and distance.
struct Loss<F>(F);
impl<F: Fn(LinkState, f64) -> f64> PathLossModel for Loss<F> {
    fn path_loss_db(&self, s: LinkState, d: f64) -> f64 {
        (self.0)(s, d)
    }
}

#[test]
fn path_loss_checks_reject_broken_models() {
    let tr = |s, d| Tr37885PathLoss::default().path_loss_db(s, d);
    let dip = Loss(|s, d| if d > 300.0 && d < 301.0 { tr(s, d) - 1.0 } else { tr(s, d) });
    rejects("dip", || pathloss::non_decreasing_in_distance("t", &dip));
    let blocked = Loss(|s, d| tr(s, d) + if s == LinkState::Los { 0.0 } else { 3.0 });
    rejects("blockage in the median", || pathloss::nlosv_median_is_los("t", &blocked));
    let unclamped = Loss(|_, d: f64| 38.77 + 16.7 * d.log10());
    rejects("unclamped", || pathloss::finite_at_every_distance("t", &unclamped));
    let swapped =
        Loss(|s, d| tr(if s == LinkState::Nlos { LinkState::Los } else { LinkState::Nlos }, d));
    rejects("NLOS below LOS", || pathloss::nlos_not_below_los("t", &swapped));
}

/// An error model from a function of the inputs.
struct Per<F>(F);
impl<F: Fn(&Mcs, f64, u32) -> f64> ErrorModel for Per<F> {
    fn frame_error_probability(&self, m: &Mcs, s: f64, b: u32) -> f64 {
        (self.0)(m, s, b)
    }
}

#[test]
fn error_model_checks_reject_broken_models() {
    let nist = |m: &Mcs, s, b| NistErrorModel.frame_error_probability(m, s, b);
    let nan = Per(|m: &Mcs, s: f64, b| if s.is_nan() { s } else { nist(m, s, b) });
    rejects("NaN", || error_model::probability_in_unit_interval("t", &nan));
    let reversed = Per(|m: &Mcs, s, b: u32| nist(m, s, 2404 - b.min(2404)));
    rejects("shorter is worse", || error_model::non_decreasing_in_length("t", &reversed));
    let bump = Per(|m: &Mcs, s, b| {
        let p = nist(m, s, b);
        if (30.0..30.1).contains(&s) {
            (p + 1e-15).min(1.0)
        } else {
            p
        }
    });
    rejects("bump", || error_model::non_increasing_in_sinr("t", &bump));
    let floor = Per(|m: &Mcs, s, b| nist(m, s, b).max(1e-5));
    rejects("error floor", || error_model::limits_far_from_sensitivity("t", &floor));
}

/// A fault stage from a function of a counter and the frame.
struct Fault<F>(u64, F);
impl<F: Fn(u64, &FrameView) -> Verdict> FrameFault for Fault<F> {
    fn apply(&mut self, f: &FrameView, _rng: &mut ChaCha8Rng) -> Verdict {
        self.0 += 1;
        (self.1)(self.0, f)
    }
}

fn boxed(f: fn(u64, &FrameView) -> Verdict) -> Box<dyn FrameFault> {
    Box::new(Fault(0, f))
}

static SHARED: AtomicU64 = AtomicU64::new(0);

#[test]
fn fault_checks_reject_broken_stages() {
    let every_7th =
        || boxed(|k, _| if k.is_multiple_of(7) { Err(DropReason::BurstLoss) } else { Ok(()) });
    rejects("loses at rate 0", || faults::inert_passes_every_frame("t", &every_7th));
    rejects("wrong rate", || faults::loss_rate_matches("t", &every_7th, 0.2, 0.01));
    let per = || boxed(|k, _| if k.is_multiple_of(7) { Err(DropReason::Per) } else { Ok(()) });
    rejects("wrong reason", || faults::drops_carry_the_reason("t", &per, DropReason::BurstLoss));
    let shared = || {
        boxed(|_, _| {
            let k = SHARED.fetch_add(1, Ordering::Relaxed);
            if k % 7 == 3 {
                Err(DropReason::BurstLoss)
            } else {
                Ok(())
            }
        })
    };
    rejects("shared state", || faults::is_deterministic("t", &shared));
    let index = || {
        boxed(|_, f| {
            let per_node = [Ok(()); 4];
            per_node[f.receiver as usize]
        })
    };
    rejects("unknown node", || faults::degenerate_frames_do_not_panic("t", &index));
}
