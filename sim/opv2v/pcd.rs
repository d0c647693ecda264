//! PCD v0.7 files as OPV2V stores LiDAR sweeps: `FIELDS x y z intensity`, float32, one row.
//! The writer writes `DATA binary` (little-endian); the reader also reads `DATA ascii` and any
//! field order that has `x y z` (intensity 0 when absent).

/// Why a PCD file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct PcdError(pub String);

/// One point: x, y, z [m] and intensity, as stored.
pub type PcdPoint = [f32; 4];

/// The header and body of a binary PCD of `points`.
pub fn write_pcd(points: &[PcdPoint]) -> Vec<u8> {
    let n = points.len();
    let header = format!(
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n\
         SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH {n}\nHEIGHT 1\n\
         VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA binary\n"
    );
    let mut out = Vec::with_capacity(header.len() + 16 * n);
    out.extend_from_slice(header.as_bytes());
    for p in points {
        for v in p {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out
}

/// What the header says: the fields in row order, the point count, binary or ASCII data.
struct Layout {
    fields: Vec<String>,
    points: usize,
    binary: bool,
}

/// Reads a PCD written by [`write_pcd`] or an ASCII/binary PCD with float32 `x y z` fields.
pub fn read_pcd(bytes: &[u8]) -> Result<Vec<PcdPoint>, PcdError> {
    let (layout, body) = read_header(bytes)?;
    let col = |name: &str| layout.fields.iter().position(|f| f == name);
    let (Some(x), Some(y), Some(z)) = (col("x"), col("y"), col("z")) else {
        return Err(PcdError(format!("FIELDS {} lack x, y or z", layout.fields.join(" "))));
    };
    let idx = [Some(x), Some(y), Some(z), col("intensity")];
    let w = layout.fields.len();
    let pick = |row: &[f32]| idx.map(|i| i.map_or(0.0, |i| row[i]));
    if layout.binary {
        // Checked before anything is allocated: POINTS may claim more than the bytes hold.
        let need = layout.points.checked_mul(w * 4).filter(|n| *n <= body.len());
        if need.is_none() {
            return Err(PcdError(format!(
                "{} points of {w} fields need {} bytes of data, the file has {}",
                layout.points,
                (layout.points as u128) * (w as u128) * 4,
                body.len()
            )));
        }
        let row = |k: usize| -> Vec<f32> {
            let at = |j: usize| {
                let o = (k * w + j) * 4;
                f32::from_le_bytes([body[o], body[o + 1], body[o + 2], body[o + 3]])
            };
            (0..w).map(at).collect()
        };
        return Ok((0..layout.points).map(|k| pick(&row(k))).collect());
    }
    let text = std::str::from_utf8(body).map_err(|_| PcdError("ASCII data not UTF-8".into()))?;
    // At most one point per line of the data (POINTS alone does not size the allocation).
    let mut out = Vec::with_capacity(layout.points.min(text.lines().count()));
    for (k, line) in text.lines().filter(|l| !l.trim().is_empty()).enumerate() {
        let row: Result<Vec<f32>, _> = line.split_whitespace().map(str::parse::<f32>).collect();
        match row {
            Ok(r) if r.len() == w => out.push(pick(&r)),
            _ => return Err(PcdError(format!("data row {}: want {w} numbers: {line:?}", k + 1))),
        }
    }
    if out.len() != layout.points {
        return Err(PcdError(format!("POINTS {} but {} data rows", layout.points, out.len())));
    }
    Ok(out)
}

/// Parses the header lines up to `DATA`; returns the layout and the bytes after it.
fn read_header(bytes: &[u8]) -> Result<(Layout, &[u8]), PcdError> {
    let mut layout = Layout { fields: Vec::new(), points: 0, binary: false };
    let (mut sizes, mut types, mut counts) = (Vec::new(), Vec::new(), Vec::new());
    let mut at = 0;
    while at < bytes.len() {
        let end = bytes[at..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |e| at + e);
        let line = std::str::from_utf8(&bytes[at..end])
            .map_err(|_| PcdError("header not UTF-8".into()))?
            .trim();
        at = (end + 1).min(bytes.len());
        let mut words = line.split_whitespace();
        let (Some(key), rest) = (words.next(), words.map(str::to_string).collect::<Vec<_>>())
        else {
            continue;
        };
        match key {
            k if k.starts_with('#') => {}
            "FIELDS" => layout.fields = rest,
            "SIZE" => sizes = rest,
            "TYPE" => types = rest,
            "COUNT" => counts = rest,
            "POINTS" => {
                let v = rest.first().and_then(|v| v.parse().ok());
                layout.points = v.ok_or_else(|| PcdError(format!("bad POINTS line {line:?}")))?;
            }
            "DATA" => {
                layout.binary = match rest.first().map(String::as_str) {
                    Some("binary") => true,
                    Some("ascii") => false,
                    _ => return Err(PcdError(format!("unsupported {line:?} (binary or ascii)"))),
                };
                check_float32(&layout.fields, &sizes, &types, &counts)?;
                return Ok((layout, &bytes[at..]));
            }
            "VERSION" | "WIDTH" | "HEIGHT" | "VIEWPOINT" => {}
            other => return Err(PcdError(format!("unknown header line {other:?}"))),
        }
    }
    Err(PcdError("no DATA line".into()))
}

fn check_float32(
    fields: &[String],
    sizes: &[String],
    types: &[String],
    counts: &[String],
) -> Result<(), PcdError> {
    let n = fields.len();
    let all = |v: &[String], want: &str| v.len() == n && v.iter().all(|s| s == want);
    if n == 0 || !all(sizes, "4") || !all(types, "F") || !(counts.is_empty() || all(counts, "1")) {
        return Err(PcdError(format!(
            "want float32 fields of count 1 (SIZE 4, TYPE F), have FIELDS {fields:?} SIZE \
             {sizes:?} TYPE {types:?} COUNT {counts:?}"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_binary_pcd_reads_back_bit_for_bit() {
        let pts = vec![[1.5, -2.25, 0.125, 0.5], [-100.0, 3.0e-3, 7.0, 1.0], [0.0; 4]];
        let bytes = write_pcd(&pts);
        let text = String::from_utf8_lossy(&bytes[..bytes.len() - 48]).to_string();
        assert!(text.starts_with("# .PCD v0.7"), "{text}");
        assert!(text.contains("\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"));
        assert!(text.ends_with("POINTS 3\nDATA binary\n"), "{text}");
        assert_eq!(read_pcd(&bytes), Ok(pts));
    }

    #[test]
    fn an_ascii_pcd_with_other_fields_reads() {
        let f = "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n\
                 WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 0.5\n-1 -2 -3 0\n";
        assert_eq!(read_pcd(f.as_bytes()), Ok(vec![[1.0, 2.0, 3.0, 0.0], [-1.0, -2.0, -3.0, 0.0]]));
    }

    #[test]
    fn broken_files_are_refused_with_a_reason() {
        let mut short = write_pcd(&[[1.0; 4], [2.0; 4]]);
        short.truncate(short.len() - 1);
        let err = read_pcd(&short).unwrap_err().0;
        assert!(err.contains("need 32 bytes"), "{err}");
        let f64s = "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nPOINTS 0\nDATA binary\n";
        assert!(read_pcd(f64s.as_bytes()).unwrap_err().0.contains("float32"));
        assert!(read_pcd(b"VERSION 0.7\n").unwrap_err().0.contains("no DATA"));
        let huge = format!("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS {}\nDATA ", usize::MAX);
        for data in ["binary\n", "ascii\n1 2 3\n"] {
            let err = read_pcd(format!("{huge}{data}").as_bytes()).unwrap_err().0;
            assert!(err.contains("need") || err.contains("data rows"), "{data}: {err}");
        }
        let lzf = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 0\nDATA binary_compressed\n";
        assert!(read_pcd(lzf.as_bytes()).unwrap_err().0.contains("unsupported"));
    }
}
