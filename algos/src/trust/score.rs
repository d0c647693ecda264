//! The trust score of one neighbour: an exponential average of its checks' outcomes.

/// Trust in one neighbour, in [0, 1], starting at 1: each judged frame moves it towards 1
/// (consistent, by `gain`) or 0 (inconsistent, by `drop`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrustScore {
    pub trust: f64,
    /// Weight of a consistent frame (0 < gain <= 1).
    pub gain: f64,
    /// Weight of an inconsistent frame (0 < drop <= 1).
    pub drop: f64,
    /// Below this, the neighbour is left out.
    pub threshold: f64,
}

impl TrustScore {
    pub fn new(gain: f64, drop: f64, threshold: f64) -> Self {
        Self { trust: 1.0, gain, drop, threshold }
    }

    /// One frame's outcome: `Some(true)` consistent, `Some(false)` inconsistent, `None` no
    /// evidence (the trust stays).
    pub fn update(&mut self, consistent: Option<bool>) {
        match consistent {
            Some(true) => self.trust += self.gain * (1.0 - self.trust),
            Some(false) => self.trust -= self.drop * self.trust,
            None => {}
        }
    }

    pub fn excluded(&self) -> bool {
        self.trust < self.threshold
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeated_lies_exclude_and_trust_comes_back_slowly() {
        let mut t = TrustScore::new(0.1, 0.3, 0.6);
        assert!(!t.excluded());
        t.update(None);
        assert_eq!(t.trust, 1.0, "no evidence leaves the trust");
        t.update(Some(false));
        assert!(!t.excluded(), "one false alarm does not exclude: {}", t.trust);
        t.update(Some(false));
        assert!(t.excluded(), "two lies do: {}", t.trust);
        let mut frames = 0;
        while t.excluded() {
            t.update(Some(true));
            frames += 1;
        }
        assert_eq!(frames, 3, "trust {}", t.trust);
        // A neighbour lying in every other frame stays out.
        for k in 0..20 {
            t.update(Some(k % 2 == 1));
        }
        assert!(t.excluded(), "trust {}", t.trust);
    }
}
