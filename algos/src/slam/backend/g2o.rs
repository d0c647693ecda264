//! The pose graph in the g2o text format (the lines `slammot_reports::export::g2o` writes, and
//! that `gtsam.readG2o` and g2o read):
//!
//! ```text
//!  VERTEX_SE2 id x y theta                                   one per pose, id = key
//!  VERTEX_SE2 a 0 0 0                                        the anchor (only with unary
//!                                                              factors), a = number of poses
//!  EDGE_SE2 i j dx dy dtheta I11 I12 I13 I22 I23 I33         BetweenFactor i -> j
//!  EDGE_SE2 a k x y theta I11 ...                            a unary factor on pose k
//!  FIX a                                                     last: gtsam.readG2o (4.3) reads
//!                                                              no edge after a line it does
//!                                                              not know
//! ```
//!
//! g2o has no unary SE(2) edge that `gtsam.readG2o` reads, so every unary factor (prior or
//! inter-vehicle) is an edge from an anchor vertex at the identity, marked `FIX` (g2o keeps it
//! fixed; `scripts/gtsam_crosscheck.py` turns its edges back into priors). At the identity,
//! `Log(Z^-1 (A^-1 X)) = Log(Z^-1 X)`: the edge is the unary factor exactly. What g2o cannot
//! carry: the factor kinds (the reader makes every anchor edge a [`PriorFactor`]) and the robust
//! kernels (the reader sets none). Numbers are written in Rust's shortest round-trip form, so
//! reading a written graph gives it back bit for bit (up to those two losses).

use super::factor::{BetweenFactor, Factor, Information, PriorFactor};
use super::graph::PoseGraph;
use super::BackendError;
use crate::geometry::Pose2;
use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use thiserror::Error;

/// Why a g2o file could not be read.
#[derive(Debug, Error)]
pub enum G2oError {
    #[error("io: {0}")]
    Io(#[from] std::io::Error),
    #[error("line {line}: {message}")]
    Parse { line: usize, message: String },
    #[error("line {line}: {source}")]
    Factor { line: usize, source: BackendError },
}

/// A graph read from g2o, with the g2o id of each key (ids in ascending order; the anchor left
/// out).
#[derive(Debug, Clone, PartialEq)]
pub struct G2oRead {
    pub graph: PoseGraph,
    pub ids: Vec<u32>,
}

const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// `VERTEX_SE2 id x y theta`, numbers in Rust's shortest round-trip form.
pub(crate) fn vertex_line(id: usize, p: &Pose2) -> String {
    format!("VERTEX_SE2 {id} {} {} {}", p.x_m, p.y_m, p.yaw_rad)
}

/// `EDGE_SE2 from to dx dy dtheta` and the upper triangle of `info` row by row, numbers in
/// Rust's shortest round-trip form.
pub(crate) fn edge_line(from: usize, to: usize, z: &Pose2, info: &Information) -> String {
    let upper: Vec<String> = UPPER.iter().map(|&(r, c)| format!("{}", info[(r, c)])).collect();
    format!("EDGE_SE2 {from} {to} {} {} {} {}", z.x_m, z.y_m, z.yaw_rad, upper.join(" "))
}

/// Writes the poses (ids = keys), the anchor when there are unary factors, the factors in their
/// order, then the `FIX` line of the anchor.
pub fn write_g2o<W: Write>(mut w: W, graph: &PoseGraph) -> std::io::Result<()> {
    for (k, p) in graph.poses().iter().enumerate() {
        writeln!(w, "{}", vertex_line(k, p))?;
    }
    let anchor = graph.len();
    let has_unary = graph.factors().iter().any(|f| f.keys().1.is_none());
    if has_unary {
        writeln!(w, "{}", vertex_line(anchor, &Pose2::IDENTITY))?;
    }
    for f in graph.factors() {
        let line = match f {
            Factor::Between(b) => {
                edge_line(b.from as usize, b.to as usize, &b.measured, &b.information)
            }
            Factor::Prior(p) => edge_line(anchor, p.key as usize, &p.prior, &p.information),
            Factor::InterVehicle(v) => {
                edge_line(anchor, v.key as usize, &v.indirect, &v.information)
            }
        };
        writeln!(w, "{line}")?;
    }
    if has_unary {
        writeln!(w, "FIX {anchor}")?;
    }
    Ok(())
}

fn parse<T: std::str::FromStr>(field: &str, line: usize) -> Result<T, G2oError> {
    field
        .parse()
        .map_err(|_| G2oError::Parse { line, message: format!("'{field}' is not a number") })
}

/// Reads `VERTEX_SE2`, `EDGE_SE2` and `FIX` lines; skips blank lines, `#` comments and other
/// tags. Vertices get keys in ascending id order; edges from a fixed vertex become priors (a
/// fixed vertex that is not at the identity is refused).
pub fn read_g2o<R: BufRead>(r: R) -> Result<G2oRead, G2oError> {
    let mut vertices = BTreeMap::new();
    let mut edges = Vec::new();
    let mut fixed = Vec::new();
    for (i, line) in r.lines().enumerate() {
        let (line, n) = (line?, i + 1);
        let f: Vec<&str> = line.split_whitespace().collect();
        let need = |k: usize| match f.len() == k {
            true => Ok(()),
            false => Err(G2oError::Parse {
                line: n,
                message: format!("{} needs {k} fields, got {}", f[0], f.len()),
            }),
        };
        match f.first().copied() {
            Some("VERTEX_SE2") => {
                need(5)?;
                let id: u32 = parse(f[1], n)?;
                let pose = Pose2::new(parse(f[2], n)?, parse(f[3], n)?, parse(f[4], n)?);
                if vertices.insert(id, pose).is_some() {
                    return Err(G2oError::Parse { line: n, message: format!("vertex {id} twice") });
                }
            }
            Some("FIX") => fixed
                .extend(f[1..].iter().map(|s| parse::<u32>(s, n)).collect::<Result<Vec<_>, _>>()?),
            Some("EDGE_SE2") => {
                need(12)?;
                let mut info = Information::zeros();
                for (k, &(r, c)) in UPPER.iter().enumerate() {
                    info[(r, c)] = parse(f[6 + k], n)?;
                    info[(c, r)] = info[(r, c)];
                }
                let z = Pose2::new(parse(f[3], n)?, parse(f[4], n)?, parse(f[5], n)?);
                edges.push((n, parse::<u32>(f[1], n)?, parse::<u32>(f[2], n)?, z, info));
            }
            _ => {}
        }
    }
    for id in &fixed {
        if vertices.get(id).is_some_and(|p| *p != Pose2::IDENTITY) {
            let message = format!("fixed vertex {id} is not at the identity");
            return Err(G2oError::Parse { line: 0, message });
        }
    }
    let (mut graph, mut key_of, mut ids) = (PoseGraph::new(), BTreeMap::new(), Vec::new());
    for (&id, &pose) in vertices.iter().filter(|(id, _)| !fixed.contains(id)) {
        key_of.insert(id, graph.add_variable(pose));
        ids.push(id);
    }
    for (n, from, to, z, info) in edges {
        let key = |id: u32| {
            key_of.get(&id).copied().ok_or_else(|| G2oError::Parse {
                line: n,
                message: format!("edge to unknown vertex {id}"),
            })
        };
        let factor: Factor = if fixed.contains(&from) {
            PriorFactor::new(key(to)?, z, info).into()
        } else {
            BetweenFactor::new(key(from)?, key(to)?, z, info).into()
        };
        graph.add_factor(factor).map_err(|source| G2oError::Factor { line: n, source })?;
    }
    Ok(G2oRead { graph, ids })
}
