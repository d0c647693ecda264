//! How well predicted probabilities match observed frequencies: the reliability table (ten
//! equal-width bins of the predicted probability), the expected calibration error, the mean log
//! loss and the Brier score.

/// One bin of the reliability table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReliabilityBin {
    /// Predicted probabilities in `[lo, hi)` (the last bin includes 1).
    pub lo: f64,
    pub hi: f64,
    pub count: usize,
    pub mean_predicted: f64,
    /// Fraction of the bin's samples that are positive.
    pub observed: f64,
}

/// Calibration of a set of (predicted probability, label) pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    pub bins: Vec<ReliabilityBin>,
    /// Sum over bins of |observed - mean predicted| weighted by the bin's share of samples.
    pub expected_calibration_error: f64,
    pub log_loss: f64,
    pub brier: f64,
    pub samples: usize,
    pub positives: usize,
}

/// Bins of the reliability table.
pub const RELIABILITY_BINS: usize = 10;

/// The calibration of `pairs` (probability, positive).
pub fn calibration(pairs: &[(f64, bool)]) -> Calibration {
    let mut sums = [(0usize, 0.0f64, 0usize); RELIABILITY_BINS];
    let (mut log_loss, mut brier) = (0.0, 0.0);
    for &(p, y) in pairs {
        let b = ((p * RELIABILITY_BINS as f64) as usize).min(RELIABILITY_BINS - 1);
        sums[b].0 += 1;
        sums[b].1 += p;
        sums[b].2 += usize::from(y);
        let t = f64::from(u8::from(y));
        let q = p.clamp(1e-12, 1.0 - 1e-12);
        log_loss -= t * q.ln() + (1.0 - t) * (1.0 - q).ln();
        brier += (p - t).powi(2);
    }
    let n = pairs.len().max(1) as f64;
    let bins: Vec<ReliabilityBin> = sums
        .iter()
        .enumerate()
        .map(|(b, &(count, sum_p, pos))| {
            let c = count.max(1) as f64;
            ReliabilityBin {
                lo: b as f64 / RELIABILITY_BINS as f64,
                hi: (b + 1) as f64 / RELIABILITY_BINS as f64,
                count,
                mean_predicted: sum_p / c,
                observed: pos as f64 / c,
            }
        })
        .collect();
    let ece = bins.iter().map(|b| b.count as f64 / n * (b.observed - b.mean_predicted).abs()).sum();
    Calibration {
        bins,
        expected_calibration_error: ece,
        log_loss: log_loss / n,
        brier: brier / n,
        samples: pairs.len(),
        positives: pairs.iter().filter(|p| p.1).count(),
    }
}

impl Calibration {
    /// The reliability table as Markdown.
    pub fn markdown(&self) -> String {
        let mut s = String::from(
            "| predicted | clusters | mean predicted | observed |\n|---|---|---|---|\n",
        );
        for b in self.bins.iter().filter(|b| b.count > 0) {
            s += &format!(
                "| {:.1}-{:.1} | {} | {:.3} | {:.3} |\n",
                b.lo, b.hi, b.count, b.mean_predicted, b.observed
            );
        }
        s += &format!(
            "\n{} clusters, {} positive; ECE {:.4}, log loss {:.4}, Brier {:.4}\n",
            self.samples,
            self.positives,
            self.expected_calibration_error,
            self.log_loss,
            self.brier
        );
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_calibrated_predictor_has_small_error_and_a_constant_one_does_not() {
        // In bin k, predicted 0.1k + 0.05 and exactly that fraction positive (of 20).
        let mut good = Vec::new();
        for k in 0..10 {
            let p = 0.1 * k as f64 + 0.05;
            for i in 0..20 {
                good.push((p, (i as f64) < (p * 20.0).round()));
            }
        }
        let c = calibration(&good);
        assert!(c.expected_calibration_error < 0.03, "{}", c.expected_calibration_error);
        let bad: Vec<(f64, bool)> = good.iter().map(|&(_, y)| (0.95, y)).collect();
        let b = calibration(&bad);
        assert!(b.expected_calibration_error > 0.4, "{}", b.expected_calibration_error);
        assert_eq!(c.samples, 200);
        assert_eq!(c.bins.iter().map(|b| b.count).sum::<usize>(), 200);
    }
}
