//! Dense output: DOP853's continuous extension of order 7 on an accepted step.
//!
//! Three extra stages (13, 14, 15 of [`super::tableau`], at `t + h/10`, `t + h/5`, `t + 7h/9`)
//! complete the data; the interpolant on the step `[t, t + h]` is, with `s = (tau - t) / h`,
//!
//! ```text
//!     y(t + s h) = r0 + s (r1 + s1 (r2 + s (r3 + s1 (r4 + s (r5 + s1 (r6 + s r7)))))),   s1 = 1 - s,
//! ```
//!
//! with `r0 = x`, `r1 = x_new - x`, `r2 = h k_0 - r1`, `r3 = r1 - h k_12 - r2` (so that the
//! interpolant matches the values and slopes at both ends) and `r_{4+q} = h sum_j d_qj k_j`.
//! Its local error is `O(h^8)`, one order below the step itself; it is continuous across steps.

use super::dop853::combine;
use super::error::NonFiniteQuantity;
use super::options::Stats;
use super::tableau::{A, C, D, FSAL, STAGES_DENSE};
use sleigh_generated::Model;

/// The interpolation coefficients `r0 .. r7` of one step (`r[q * n + i]`) and a scratch state.
#[derive(Clone, Debug)]
pub(crate) struct Dense {
    n: usize,
    r: Vec<f64>,
    y: Vec<f64>,
}

impl Dense {
    pub fn new(n: usize) -> Self {
        Dense {
            n,
            r: vec![0.0; 8 * n],
            y: vec![0.0; n],
        }
    }

    /// Evaluates the three extra stages into `k[13..16]` (the 12 stages and the FSAL stage must
    /// be present) and computes the interpolation coefficients of the step `[t, t + h]`.
    #[allow(clippy::too_many_arguments)]
    pub fn prepare<M: Model + ?Sized>(
        &mut self,
        m: &M,
        t: f64,
        h: f64,
        x: &[f64],
        x_new: &[f64],
        k: &mut [f64],
        stats: &mut Stats,
    ) -> Result<(), NonFiniteQuantity> {
        let n = self.n;
        for i in (FSAL + 1)..STAGES_DENSE {
            combine(&mut self.y, x, h, &A[i][..i], k, n);
            let ki = &mut k[i * n..(i + 1) * n];
            m.rhs(t + C[i] * h, &self.y, ki);
            stats.rhs_evals += 1;
            if !ki.iter().all(|v| v.is_finite()) {
                return Err(NonFiniteQuantity::Rhs);
            }
        }
        coefficients(n, h, x, x_new, k, &mut self.r);
        Ok(())
    }

    /// The interpolant at `s = (tau - t) / h` into `out`.
    pub fn eval(&self, s: f64, out: &mut [f64]) {
        let n = self.n;
        let r = |q: usize, i: usize| self.r[q * n + i];
        let s1 = 1.0 - s;
        for (i, o) in out.iter_mut().enumerate().take(n) {
            let p = r(4, i) + s * (r(5, i) + s1 * (r(6, i) + s * r(7, i)));
            *o = r(0, i) + s * (r(1, i) + s1 * (r(2, i) + s * (r(3, i) + s1 * p)));
        }
    }
}

/// The coefficients `r0 .. r7` from the step's data (all 16 stages in `k`).
fn coefficients(n: usize, h: f64, x: &[f64], x_new: &[f64], k: &[f64], r: &mut [f64]) {
    for i in 0..n {
        let diff = x_new[i] - x[i];
        let bspl = h * k[i] - diff;
        r[i] = x[i];
        r[n + i] = diff;
        r[2 * n + i] = bspl;
        r[3 * n + i] = diff - h * k[FSAL * n + i] - bspl;
        for (q, dq) in D.iter().enumerate() {
            let mut s = 0.0;
            for (j, &d) in dq.iter().enumerate() {
                if d != 0.0 {
                    s += d * k[j * n + i];
                }
            }
            r[(4 + q) * n + i] = h * s;
        }
    }
}

/// The weights `w_j(s)` with `y(t + s h) = x + h sum_j w_j(s) k_j`, for the order conditions of
/// the continuous extension (see the tableau tests): the interpolant applied to unit stages.
#[cfg(test)]
pub(crate) fn weights(s: f64) -> [f64; STAGES_DENSE] {
    use super::tableau::B;
    let n = STAGES_DENSE;
    let mut k = vec![0.0; n * n];
    for j in 0..n {
        k[j * n + j] = 1.0;
    }
    let x = vec![0.0; n];
    let mut x_new = vec![0.0; n];
    x_new[..B.len()].copy_from_slice(&B);
    let mut dense = Dense::new(n);
    coefficients(n, 1.0, &x, &x_new, &k, &mut dense.r);
    let mut w = [0.0; STAGES_DENSE];
    dense.eval(s, &mut w);
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolant_matches_the_step_ends() {
        let w0 = weights(0.0);
        assert!(w0.iter().all(|&w| w == 0.0));
        let w1 = weights(1.0);
        for (j, w) in w1.iter().enumerate() {
            let b = super::super::tableau::B.get(j).copied().unwrap_or(0.0);
            assert!((w - b).abs() < 1e-15, "stage {j}: {w} vs {b}");
        }
    }
}
