//! g2o pose graphs in SE(2):
//!
//! ```text
//!  VERTEX_SE2 id x y theta
//!  EDGE_SE2 i j dx dy dtheta I11 I12 I13 I22 I23 I33
//! ```
//!
//! The measurement `(dx, dy, dtheta)` is the pose of `j` in the frame of `i`; `I..` is the
//! upper triangle of the 3 x 3 information matrix in (x, y, theta) order. The reader skips
//! blank lines, `#` comments and other tags (e.g. `FIX`), and returns how many tag lines it
//! skipped; it fills the lower triangle symmetrically.

use super::{parse_field, ExportError};
use slammot_algos::Pose2;
use std::io::{BufRead, Write};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct G2oVertex {
    pub id: u32,
    pub pose: Pose2,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct G2oEdge {
    pub from: u32,
    pub to: u32,
    pub measurement: Pose2,
    /// Symmetric information matrix, (x, y, theta) order.
    pub information: [[f64; 3]; 3],
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct G2oGraph {
    pub vertices: Vec<G2oVertex>,
    pub edges: Vec<G2oEdge>,
}

const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// Writes all vertices, then all edges, in the order given.
pub fn write_g2o<W: Write>(mut w: W, graph: &G2oGraph) -> Result<(), ExportError> {
    for v in &graph.vertices {
        writeln!(
            w,
            "VERTEX_SE2 {} {:.9} {:.9} {:.9}",
            v.id, v.pose.x_m, v.pose.y_m, v.pose.yaw_rad
        )?;
    }
    for e in &graph.edges {
        let m = &e.measurement;
        let info: Vec<String> =
            UPPER.iter().map(|&(r, c)| format!("{:.9}", e.information[r][c])).collect();
        writeln!(
            w,
            "EDGE_SE2 {} {} {:.9} {:.9} {:.9} {}",
            e.from,
            e.to,
            m.x_m,
            m.y_m,
            m.yaw_rad,
            info.join(" ")
        )?;
    }
    Ok(())
}

/// Reads a graph; returns it with the number of skipped tag lines.
pub fn read_g2o<R: BufRead>(r: R) -> Result<(G2oGraph, usize), ExportError> {
    let (mut graph, mut skipped) = (G2oGraph::default(), 0);
    for (i, line) in r.lines().enumerate() {
        let line = line?;
        let n = i as u64 + 1;
        let f: Vec<&str> = line.split_whitespace().collect();
        let need_fields = |k: usize| {
            if f.len() == k {
                Ok(())
            } else {
                Err(ExportError::Parse {
                    line: n,
                    message: format!("{} needs {k} fields, got {}", f[0], f.len()),
                })
            }
        };
        let num = |k: usize| parse_field::<f64>(f[k], "value", n);
        match f.first().copied() {
            None => {}
            Some(tag) if tag.starts_with('#') => {}
            Some("VERTEX_SE2") => {
                need_fields(5)?;
                graph.vertices.push(G2oVertex {
                    id: parse_field(f[1], "id", n)?,
                    pose: Pose2::new(num(2)?, num(3)?, num(4)?),
                });
            }
            Some("EDGE_SE2") => {
                need_fields(12)?;
                let mut information = [[0.0; 3]; 3];
                for (k, &(r, c)) in UPPER.iter().enumerate() {
                    information[r][c] = num(6 + k)?;
                    information[c][r] = information[r][c];
                }
                graph.edges.push(G2oEdge {
                    from: parse_field(f[1], "from", n)?,
                    to: parse_field(f[2], "to", n)?,
                    measurement: Pose2::new(num(3)?, num(4)?, num(5)?),
                    information,
                });
            }
            Some(_) => skipped += 1,
        }
    }
    Ok((graph, skipped))
}
