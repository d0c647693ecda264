//! `--shard K/N`: which runs of a plan one process executes.
//!
//! Shard `K/N` (1-based `K`) owns the runs with `index % N == K - 1`. The split depends only on
//! the run index, so it is deterministic, and consecutive runs (the seeds of one configuration)
//! land on different shards, which balances work when configurations differ in cost.

use std::fmt;
use std::str::FromStr;

use super::error::SweepError;

/// One shard of a sweep: the `k`-th (1-based) of `n`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number, in `1..=n`.
    pub k: usize,
    /// Number of shards, at least 1.
    pub n: usize,
}

impl Shard {
    /// A shard, checking `1 <= k <= n`.
    pub fn new(k: usize, n: usize) -> Result<Shard, SweepError> {
        let given = format!("{k}/{n}");
        if n == 0 {
            return Err(shard_err(&given, "N must be at least 1"));
        }
        if k == 0 || k > n {
            return Err(shard_err(&given, &format!("K must be in 1..={n} (K is 1-based)")));
        }
        Ok(Shard { k, n })
    }

    /// Whether this shard owns the run with this index.
    pub fn owns(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
}

fn shard_err(given: &str, msg: &str) -> SweepError {
    SweepError::Shard { given: given.to_string(), msg: msg.to_string() }
}

/// Parses `"K/N"`, e.g. `"3/8"` (surrounding spaces allowed).
pub fn parse_shard(text: &str) -> Result<Shard, SweepError> {
    let expected = "expected K/N with whole numbers 1 <= K <= N, e.g. 3/8";
    let (k, n) = text.trim().split_once('/').ok_or_else(|| shard_err(text, expected))?;
    let num = |s: &str| s.trim().parse::<usize>().map_err(|_| shard_err(text, expected));
    Shard::new(num(k)?, num(n)?).map_err(|e| match e {
        SweepError::Shard { msg, .. } => shard_err(text, &msg),
        other => other,
    })
}

impl FromStr for Shard {
    type Err = SweepError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_shard(s)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_valid_shards() {
        assert_eq!(parse_shard("3/8").ok(), Some(Shard { k: 3, n: 8 }));
        assert_eq!(parse_shard(" 1 / 1 ").ok(), Some(Shard { k: 1, n: 1 }));
        assert_eq!(parse_shard("8/8").map(|s| s.to_string()).ok().as_deref(), Some("8/8"));
    }

    #[test]
    fn rejects_bad_shards_with_reason() {
        for (text, reason) in [
            ("0/4", "1-based"),
            ("5/4", "1..=4"),
            ("1/0", "at least 1"),
            ("3", "expected K/N"),
            ("a/4", "expected K/N"),
            ("-1/4", "expected K/N"),
            ("1/2/3", "expected K/N"),
        ] {
            let msg = parse_shard(text).map(|s| s.to_string()).unwrap_or_else(|e| e.to_string());
            assert!(msg.contains(reason) && msg.contains(text.trim()), "{text}: {msg}");
        }
    }

    #[test]
    fn shards_partition_the_indices() {
        let n = 5;
        for index in 0..100 {
            let owners = (1..=n).filter(|&k| Shard { k, n }.owns(index)).count();
            assert_eq!(owners, 1, "index {index}");
        }
    }
}
