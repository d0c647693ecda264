//! Checks of the [`LosDecision`] contract (trait and module docs of
//! [`crate::propagation::los`]): deterministic for the same inputs and stream; a valid memory
//! (the previous one kept, or a fresh decision at the current distance); a building on the line
//! gives NLOS. Geometry-based decisions follow the obstruction query and draw nothing;
//! probability-based ones draw LOS with their probability, else NLOSv, and keep a draw while the
//! distance moved less than the redraw distance. Each panics with the label and what failed.

use crate::propagation::{LinkState, LosDecision, LosMemory};
use crate::types::Obstruction;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seeds of the deterministic checks.
const SEEDS: std::ops::Range<u64> = 0..8;

/// Obstructions of the checks: free line, a car, a truck, a building.
pub const OBSTRUCTIONS: [Obstruction; 4] = [
    Obstruction::Los,
    Obstruction::NlosVehicle { blocker_height_m: 1.6 },
    Obstruction::NlosVehicle { blocker_height_m: 3.0 },
    Obstruction::NlosBuilding,
];

/// 2D distances [m] of the checks, 0 to 10 km, both sides of the highway formula's 475 m knee.
pub const DISTANCES_M: [f64; 10] = [0.0, 0.5, 10.0, 55.0, 100.0, 300.0, 475.0, 476.0, 1500.0, 1e4];

/// Previous memories of the checks: none, and each state drawn at 0, 100 and 1000 m.
fn previous_memories() -> Vec<Option<LosMemory>> {
    let states = [LinkState::Los, LinkState::NlosV { blocker_height_m: 1.6 }, LinkState::Nlos];
    let mut out = vec![None];
    for state in states {
        for drawn_at_distance_m in [0.0, 100.0, 1000.0] {
            out.push(Some(LosMemory { state, drawn_at_distance_m }));
        }
    }
    out
}

/// Every (obstruction, distance, previous) case of the checks.
fn cases() -> Vec<(Obstruction, f64, Option<LosMemory>)> {
    let mut out = Vec::new();
    for obs in OBSTRUCTIONS {
        for d in DISTANCES_M {
            for p in previous_memories() {
                out.push((obs, d, p));
            }
        }
    }
    out
}

/// The same inputs and the same stream give the same memory and consume the stream alike.
pub fn is_deterministic(label: &str, los: &dyn LosDecision) {
    for seed in SEEDS {
        for (obs, d, p) in cases() {
            let mut a = ChaCha8Rng::seed_from_u64(seed);
            let mut b = ChaCha8Rng::seed_from_u64(seed);
            let ma = los.decide(obs, d, p.as_ref(), &mut a);
            let mb = los.decide(obs, d, p.as_ref(), &mut b);
            assert_eq!(ma, mb, "{label}: seed {seed}, {obs:?} at {d} m after {p:?}");
            assert_eq!(
                a.gen::<u64>(),
                b.gen::<u64>(),
                "{label}: seed {seed}, {obs:?} at {d} m after {p:?}: streams diverged"
            );
        }
    }
}

/// A valid memory: either the previous one unchanged, or a fresh decision drawn at the current
/// distance; an NLOSv blocker of finite positive height.
pub fn returns_a_valid_memory(label: &str, los: &dyn LosDecision) {
    for seed in SEEDS {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for (obs, d, p) in cases() {
            let m = los.decide(obs, d, p.as_ref(), &mut rng);
            let kept = p.as_ref() == Some(&m);
            assert!(
                kept || m.drawn_at_distance_m == d,
                "{label}: seed {seed}, {obs:?} at {d} m after {p:?}: {m:?} is neither the \
                 previous memory nor drawn at {d} m"
            );
            if let LinkState::NlosV { blocker_height_m } = m.state {
                assert!(
                    blocker_height_m.is_finite() && blocker_height_m > 0.0,
                    "{label}: seed {seed}, {obs:?} at {d} m: blocker height {blocker_height_m}"
                );
            }
        }
    }
}

/// A building on the line gives NLOS, whatever was decided before (both LOS modes: "buildings
/// from the query still give NLOS").
pub fn buildings_give_nlos(label: &str, los: &dyn LosDecision) {
    for seed in SEEDS {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for d in DISTANCES_M {
            for p in previous_memories() {
                let m = los.decide(Obstruction::NlosBuilding, d, p.as_ref(), &mut rng);
                assert_eq!(m.state, LinkState::Nlos, "{label}: seed {seed}, {d} m after {p:?}");
            }
        }
    }
}

/// Geometry-based: the state is the obstruction query as is (LOS with no obstruction, NLOSv
/// with the blocker's height, NLOS for a building), drawn at the current distance, whatever was
/// decided before, and nothing is drawn from the stream.
pub fn follows_the_obstruction(label: &str, los: &dyn LosDecision) {
    for seed in SEEDS {
        for (obs, d, p) in cases() {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let m = los.decide(obs, d, p.as_ref(), &mut rng);
            let want = match obs {
                Obstruction::Los => LinkState::Los,
                Obstruction::NlosVehicle { blocker_height_m } => {
                    LinkState::NlosV { blocker_height_m }
                }
                Obstruction::NlosBuilding => LinkState::Nlos,
            };
            assert_eq!(
                m,
                LosMemory { state: want, drawn_at_distance_m: d },
                "{label}: seed {seed}, {obs:?} at {d} m after {p:?}"
            );
            let mut fresh = ChaCha8Rng::seed_from_u64(seed);
            assert_eq!(rng.gen::<u64>(), fresh.gen::<u64>(), "{label}: drew from the stream");
        }
    }
}

/// Links per distance and obstruction of [`los_fraction_matches`].
pub const LOS_FRACTION_LINKS: u64 = 4000;
/// Bound on `|LOS fraction - probability|` of [`los_fraction_matches`]: 5 standard deviations
/// of a fraction of [`LOS_FRACTION_LINKS`] draws (at most `5 * 0.5 / sqrt(4000)` = 0.040).
pub const LOS_FRACTION_TOLERANCE: f64 = 0.04;

/// Probability-based: a new link without a building (free line or vehicle) is LOS with
/// `probability(d2d)` and NLOSv otherwise (never NLOS). One link per seed
/// `0..LOS_FRACTION_LINKS` at each distance: the LOS fraction lies within
/// [`LOS_FRACTION_TOLERANCE`] of the probability, and is exactly 0 or 1 where it is.
pub fn los_fraction_matches(label: &str, los: &dyn LosDecision, probability: &dyn Fn(f64) -> f64) {
    for obs in [OBSTRUCTIONS[0], OBSTRUCTIONS[1], OBSTRUCTIONS[2]] {
        for d in DISTANCES_M {
            let mut n_los = 0u64;
            for seed in 0..LOS_FRACTION_LINKS {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let m = los.decide(obs, d, None, &mut rng);
                match m.state {
                    LinkState::Los => n_los += 1,
                    LinkState::NlosV { .. } => {}
                    LinkState::Nlos => panic!("{label}: seed {seed}, {obs:?} at {d} m: NLOS"),
                }
            }
            let frac = n_los as f64 / LOS_FRACTION_LINKS as f64;
            let p = probability(d);
            let exact_ok = (p != 0.0 || n_los == 0) && (p != 1.0 || n_los == LOS_FRACTION_LINKS);
            assert!(
                (frac - p).abs() <= LOS_FRACTION_TOLERANCE && exact_ok,
                "{label}: {obs:?} at {d} m: LOS fraction {frac} vs probability {p} \
                 (seeds 0..{LOS_FRACTION_LINKS})"
            );
        }
    }
}

/// Probability-based: a drawn state (LOS or NLOSv) is kept, unchanged, while the 2D distance
/// moved less than `redraw_distance_m` from where it was drawn, and redrawn at the current
/// distance once it moved that much; an NLOS state (a building) is not kept once the building
/// is gone.
pub fn kept_within_redraw_distance(label: &str, los: &dyn LosDecision, redraw_distance_m: f64) {
    let r = redraw_distance_m;
    let states = [LinkState::Los, LinkState::NlosV { blocker_height_m: 1.6 }, LinkState::Nlos];
    for seed in SEEDS {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for obs in [OBSTRUCTIONS[0], OBSTRUCTIONS[1], OBSTRUCTIONS[2]] {
            for state in states {
                for d0 in [0.0, 100.0, 1000.0] {
                    let p = LosMemory { state, drawn_at_distance_m: d0 };
                    for d in [d0, d0 + 0.5 * r, d0 + 0.999 * r, d0 + r, d0 + 2.0 * r] {
                        let m = los.decide(obs, d, Some(&p), &mut rng);
                        let keep = state != LinkState::Nlos && (d - d0).abs() < r;
                        if keep {
                            assert_eq!(m, p, "{label}: seed {seed}, {obs:?}: redrawn at {d} m");
                        } else {
                            assert_eq!(
                                m.drawn_at_distance_m, d,
                                "{label}: seed {seed}, {obs:?}: {p:?} kept at {d} m"
                            );
                        }
                    }
                }
            }
        }
    }
}
