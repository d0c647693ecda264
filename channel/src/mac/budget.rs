//! Per-vehicle byte budget: a token bucket that polices messages at `send` (a message larger
//! than the tokens available is dropped with reason `budget`, it is not delayed).

/// Parameters of [`TokenBucket`].
#[derive(Debug, Clone, PartialEq)]
pub struct TokenBucketParams {
    /// Refill rate [bytes/s].
    pub rate_bytes_per_s: f64,
    /// Depth [bytes]; the bucket starts full.
    pub burst_bytes: f64,
}

impl Default for TokenBucketParams {
    fn default() -> Self {
        Self { rate_bytes_per_s: 1e6, burst_bytes: 1e6 }
    }
}

/// A token bucket in bytes.
#[derive(Debug, Clone)]
pub struct TokenBucket {
    params: TokenBucketParams,
    tokens: f64,
    last_ns: u64,
}

impl TokenBucket {
    /// A full bucket at time 0.
    pub fn new(params: TokenBucketParams) -> Self {
        let tokens = params.burst_bytes;
        Self { params, tokens, last_ns: 0 }
    }

    /// Takes `bytes` tokens at `now_ns` if available.
    pub fn try_consume(&mut self, now_ns: u64, bytes: usize) -> bool {
        let dt_s = now_ns.saturating_sub(self.last_ns) as f64 * 1e-9;
        self.last_ns = self.last_ns.max(now_ns);
        self.tokens =
            (self.tokens + dt_s * self.params.rate_bytes_per_s).min(self.params.burst_bytes);
        if self.tokens >= bytes as f64 {
            self.tokens -= bytes as f64;
            true
        } else {
            false
        }
    }
}
