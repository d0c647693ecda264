//! A radix-2 complex FFT, in place, 2D over a square power-of-two grid (for the log-Gabor
//! filter bank of `bvft`).

use std::f64::consts::PI;

/// A complex number `(re, im)`.
pub(crate) type Complex = (f64, f64);

/// `exp(-2 pi i k / n)` for `k < n / 2`.
fn twiddles(n: usize) -> Vec<Complex> {
    (0..n / 2).map(|k| (-2.0 * PI * k as f64 / n as f64).sin_cos()).map(|(s, c)| (c, s)).collect()
}

/// In-place FFT of a power-of-two length with the twiddle table of that length; `inverse`
/// divides by the length.
fn fft_with(buf: &mut [Complex], table: &[Complex], inverse: bool) {
    let n = buf.len();
    if n < 2 {
        return;
    }
    let bits = n.trailing_zeros();
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if j > i {
            buf.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let stride = n / len;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (wr, w) = table[k * stride];
                let wi = if inverse { -w } else { w };
                let (ar, ai) = buf[start + k];
                let (br, bi) = buf[start + k + len / 2];
                let (tr, ti) = (br * wr - bi * wi, br * wi + bi * wr);
                buf[start + k] = (ar + tr, ai + ti);
                buf[start + k + len / 2] = (ar - tr, ai - ti);
            }
        }
        len <<= 1;
    }
    if inverse {
        for v in buf.iter_mut() {
            *v = (v.0 / n as f64, v.1 / n as f64);
        }
    }
}

/// In-place 2D FFT of an `n x n` row-major grid (`n` a power of two).
pub(crate) fn fft2(grid: &mut [Complex], n: usize, inverse: bool) {
    let table = twiddles(n);
    for row in grid.chunks_mut(n) {
        fft_with(row, &table, inverse);
    }
    let mut col = vec![(0.0, 0.0); n];
    for c in 0..n {
        for r in 0..n {
            col[r] = grid[r * n + c];
        }
        fft_with(&mut col, &table, inverse);
        for r in 0..n {
            grid[r * n + c] = col[r];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_undoes_forward_and_a_delta_is_flat() {
        let mut g: Vec<Complex> = vec![(0.0, 0.0); 64];
        g[0] = (1.0, 0.0);
        fft2(&mut g, 8, false);
        assert!(g.iter().all(|v| (v.0 - 1.0).abs() < 1e-12 && v.1.abs() < 1e-12));
        let orig: Vec<Complex> = (0..64).map(|i| ((i as f64).sin(), 0.5 * i as f64)).collect();
        let mut h = orig.clone();
        fft2(&mut h, 8, false);
        fft2(&mut h, 8, true);
        for (a, b) in h.iter().zip(&orig) {
            assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
        }
    }
}
