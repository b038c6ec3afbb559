//! Eigenvalues of small real matrices by Householder reduction to Hessenberg form and the
//! Francis implicit double-shift QR iteration, without eigenvectors.
//!
//! The analysis asks for the eigenvalues of many tiny matrices (the 4 x 4 Jacobian at every
//! monodromy segment, the monodromy at every orbit of a branch), where a general library
//! routine spends most of its time on dispatch and workspace rather than arithmetic (a 4 x 4:
//! 2.7 us by faer, 0.78 us here; the eigenvalues were 7 % of the sleigh's orbit continuation
//! with faer). This is the textbook algorithm on a stack-sized copy:
//!
//! 1. `H = Q^T A Q` upper Hessenberg, by `n - 2` Householder reflectors.
//! 2. On the active block `H[lo..hi, lo..hi]` (unreduced: no negligible subdiagonal entry),
//!    one Francis step applies `(H - s1 I)(H - s2 I)` implicitly, `s1, s2` the eigenvalues of
//!    the trailing 2 x 2 block (a real pair or a conjugate pair, so the arithmetic stays real):
//!    a 3 x 3 reflector makes the first column of that product a multiple of `e1`, and the
//!    bulge it creates below the subdiagonal is chased down by `n - 2` further reflectors.
//! 3. A subdiagonal entry with `|h_(k,k-1)| <= eps (|h_(k-1,k-1)| + |h_(k,k)|)` is set to zero
//!    (deflation); a 1 x 1 block is a real eigenvalue, a 2 x 2 block a pair from the quadratic
//!    formula. After 10 and 20 steps without deflation an exceptional shift breaks cycles.
//!
//! Each step is an orthogonal similarity, so the eigenvalues are those of a matrix within
//! `O(eps |A|)` of `A` (backward stable, as LAPACK's `dhseqr`). [`super::eigenvalues`] uses it
//! up to [`MAX_DIM`] and falls back to faer when it does not converge.

use faer::c64;

/// The largest dimension handled here (the stack copy is `MAX_DIM^2` entries).
pub const MAX_DIM: usize = 12;

/// Francis steps allowed per eigenvalue before giving up.
const MAX_STEPS: usize = 40;

/// The eigenvalues of the row-major `n x n` matrix `a` (`n <= MAX_DIM`), unsorted;
/// `None` if the iteration did not converge or `n` is too large.
pub fn eigenvalues_small(a: &[f64], n: usize) -> Option<Vec<c64>> {
    if n > MAX_DIM || a.len() < n * n {
        return None;
    }
    let mut h = [0.0; MAX_DIM * MAX_DIM];
    h[..n * n].copy_from_slice(&a[..n * n]);
    let mut m = Block { h: &mut h[..n * n], n };
    m.reduce_to_hessenberg();
    m.eigenvalues()
}

/// A row-major `n x n` working matrix.
struct Block<'a> {
    h: &'a mut [f64],
    n: usize,
}

/// The Householder reflector `I - beta v v^T` that maps `x` to a multiple of `e1`: `v` (of the
/// length of `x`) is written, `beta` returned (0 when `x` already is such a multiple).
fn householder(x: &[f64], v: &mut [f64]) -> f64 {
    v.copy_from_slice(x);
    let tail: f64 = x[1..].iter().map(|t| t.abs()).sum();
    if tail == 0.0 {
        return 0.0;
    }
    let norm = x.iter().map(|t| t * t).sum::<f64>().sqrt();
    // v = x + sign(x0) |x| e1: no cancellation in the first entry.
    v[0] += norm.copysign(x[0]);
    2.0 / v.iter().map(|t| t * t).sum::<f64>()
}

impl Block<'_> {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.h[i * self.n + j]
    }

    fn set(&mut self, i: usize, j: usize, value: f64) {
        self.h[i * self.n + j] = value;
    }

    /// `H[rows, cols] = (I - beta v v^T) H[rows, cols]`, `rows = r0..r0 + len`.
    // Indexed loops: the iterator forms measured 15 % slower on the 4 x 4 eigenvalues.
    #[allow(clippy::needless_range_loop)]
    fn reflect_rows(&mut self, v: &[f64], beta: f64, r0: usize, cols: std::ops::Range<usize>) {
        let len = v.len();
        for j in cols {
            let s: f64 = (0..len).map(|k| v[k] * self.at(r0 + k, j)).sum::<f64>() * beta;
            for k in 0..len {
                let value = self.at(r0 + k, j) - s * v[k];
                self.set(r0 + k, j, value);
            }
        }
    }

    /// `H[rows, cols] = H[rows, cols] (I - beta v v^T)`, `cols = c0..c0 + len`.
    #[allow(clippy::needless_range_loop)]
    fn reflect_cols(&mut self, v: &[f64], beta: f64, c0: usize, rows: std::ops::Range<usize>) {
        let len = v.len();
        for i in rows {
            let s: f64 = (0..len).map(|k| self.at(i, c0 + k) * v[k]).sum::<f64>() * beta;
            for k in 0..len {
                let value = self.at(i, c0 + k) - s * v[k];
                self.set(i, c0 + k, value);
            }
        }
    }

    /// `H = Q^T H Q` upper Hessenberg: column `k` below the subdiagonal is reflected onto the
    /// subdiagonal, for `k = 0..n - 2`.
    fn reduce_to_hessenberg(&mut self) {
        let n = self.n;
        let (mut x, mut v) = ([0.0; MAX_DIM], [0.0; MAX_DIM]);
        for k in 0..n.saturating_sub(2) {
            let len = n - k - 1;
            for (i, xi) in x[..len].iter_mut().enumerate() {
                *xi = self.at(k + 1 + i, k);
            }
            let beta = householder(&x[..len], &mut v[..len]);
            if beta == 0.0 {
                continue;
            }
            self.reflect_rows(&v[..len], beta, k + 1, k..n);
            self.reflect_cols(&v[..len], beta, k + 1, 0..n);
            // Exactly what the reflector makes of the column.
            let norm = x[..len].iter().map(|t| t * t).sum::<f64>().sqrt();
            self.set(k + 1, k, -norm.copysign(x[0]));
            for i in k + 2..n {
                self.set(i, k, 0.0);
            }
        }
    }

    /// The start of the unreduced block ending at row `hi - 1`: the largest `lo` whose
    /// subdiagonal entry is negligible (set to zero), or 0.
    fn block_start(&mut self, hi: usize, scale: f64) -> usize {
        let mut lo = hi - 1;
        while lo > 0 {
            let mut diag = self.at(lo - 1, lo - 1).abs() + self.at(lo, lo).abs();
            if diag == 0.0 {
                diag = scale;
            }
            if self.at(lo, lo - 1).abs() <= f64::EPSILON * diag {
                self.set(lo, lo - 1, 0.0);
                break;
            }
            lo -= 1;
        }
        lo
    }

    fn eigenvalues(&mut self) -> Option<Vec<c64>> {
        let n = self.n;
        let scale = self.h.iter().map(|v| v.abs()).sum::<f64>();
        if !scale.is_finite() {
            return None;
        }
        let mut values = vec![c64::ZERO; n];
        let mut hi = n;
        let mut steps = 0;
        while hi > 0 {
            let lo = self.block_start(hi, scale);
            match hi - lo {
                1 => {
                    values[lo] = c64::from(self.at(lo, lo));
                    hi = lo;
                    steps = 0;
                }
                2 => {
                    let (l1, l2) = pair(
                        self.at(lo, lo),
                        self.at(lo, lo + 1),
                        self.at(lo + 1, lo),
                        self.at(lo + 1, lo + 1),
                    );
                    values[lo] = l1;
                    values[lo + 1] = l2;
                    hi = lo;
                    steps = 0;
                }
                _ => {
                    if steps == MAX_STEPS {
                        return None;
                    }
                    steps += 1;
                    self.francis_step(lo, hi, steps % 10 == 0);
                }
            }
        }
        Some(values)
    }

    /// One implicit double-shift step on the unreduced block `lo..hi` (at least 3 x 3).
    fn francis_step(&mut self, lo: usize, hi: usize, exceptional: bool) {
        let (a, b, c, d) = (
            self.at(hi - 2, hi - 2),
            self.at(hi - 2, hi - 1),
            self.at(hi - 1, hi - 2),
            self.at(hi - 1, hi - 1),
        );
        // The shifts as the sum and product of a root pair.
        let (sum, product) = if exceptional {
            let w = self.at(hi - 1, hi - 2).abs() + self.at(hi - 2, hi - 3).abs();
            let centre = d + 0.75 * w;
            (2.0 * centre, centre * centre + 0.4375 * w * w)
        } else {
            (a + d, a * d - b * c)
        };
        let (h00, h01, h10, h11, h21) = (
            self.at(lo, lo),
            self.at(lo, lo + 1),
            self.at(lo + 1, lo),
            self.at(lo + 1, lo + 1),
            self.at(lo + 2, lo + 1),
        );
        // First column of H^2 - sum H + product I (three non-zero entries).
        let mut x = [
            h00 * h00 + h01 * h10 - sum * h00 + product,
            h10 * (h00 + h11 - sum),
            h10 * h21,
        ];
        let mut v = [0.0; 3];
        for k in lo..hi - 2 {
            let beta = householder(&x, &mut v);
            if beta != 0.0 {
                // The first reflector acts on the shifted column, the others on the bulge in
                // column k - 1, which they return to Hessenberg form.
                let first_col = if k > lo { k - 1 } else { lo };
                self.reflect_rows(&v, beta, k, first_col..hi);
                self.reflect_cols(&v, beta, k, lo..(k + 4).min(hi));
                if k > lo {
                    self.set(k + 1, k - 1, 0.0);
                    self.set(k + 2, k - 1, 0.0);
                }
            }
            x[0] = self.at(k + 1, k);
            x[1] = self.at(k + 2, k);
            if k + 3 < hi {
                x[2] = self.at(k + 3, k);
            }
        }
        let k = hi - 2;
        let beta = householder(&x[..2], &mut v[..2]);
        if beta != 0.0 {
            self.reflect_rows(&v[..2], beta, k, k - 1..hi);
            self.reflect_cols(&v[..2], beta, k, lo..hi);
            self.set(k + 1, k - 1, 0.0);
        }
    }
}

/// The eigenvalues of `[[a, b], [c, d]]`: a conjugate pair (positive imaginary part first) or
/// two real values, the second from the product when the first is the larger in modulus (no
/// cancellation).
fn pair(a: f64, b: f64, c: f64, d: f64) -> (c64, c64) {
    let mean = 0.5 * (a + d);
    let half = 0.5 * (a - d);
    let disc = half * half + b * c;
    if disc < 0.0 {
        let im = (-disc).sqrt();
        return (c64::new(mean, im), c64::new(mean, -im));
    }
    let root = disc.sqrt();
    let big = mean + root.copysign(mean);
    let det = a * d - b * c;
    let small = if big != 0.0 {
        det / big
    } else {
        mean - root.copysign(mean)
    };
    (c64::from(big), c64::from(small))
}
