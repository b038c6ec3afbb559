//! The minimally augmented test of singularity shared by the fold and Hopf points of
//! equilibria, and by their curves in two parameters.
//!
//! A fold of equilibria is a point where `M = J` is singular, a Hopf point one where
//! `M = 2J (.) I` ([`super::bialternate`]) is. With borders `b`, `c` (approximate left and right
//! null vectors of `M`, `m x m`) the bordered system (Govaerts, *Numerical Methods for
//! Bifurcations of Dynamical Equilibria*, 2000, ch. 4; Kuznetsov, *Elements of Applied
//! Bifurcation Theory*, sec. 10.2)
//!
//! ```text
//!     [M b; c^T 0] [v; g] = [0; 1],      [M b; c^T 0]^T [w; g] = [0; 1]
//! ```
//!
//! gives `g = det M / det [M b; c^T 0]`, zero exactly where `M` is singular and regular where
//! its kernel is one dimensional, with `v`, `w` estimates of the right and left null vectors.
//! Both `M` are linear in `J`, so `dg/dy_k = -w^T M(dJ/dy_k) v`, with `dJ/dy_k` by central
//! differences of the analytic Jacobian (step `6e-6 (1 + |y|_inf)`, error `O(1e-11)`): this
//! only slows Newton slightly, the root being defined by `g` evaluated exactly.

use super::bialternate::bialternate;
use crate::linalg::Lu;

/// The model's `J` at a point (the point's layout is the caller's: a state, or a state with
/// parameters).
pub type JacobianAt<'a> = dyn FnMut(&[f64]) -> Result<Vec<f64>, String> + 'a;

/// Which matrix of the Jacobian `J` is singular at the points followed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Singular {
    /// `J` (folds).
    Fold,
    /// `2J (.) I` (Hopf points and neutral saddles).
    Hopf,
}

impl Singular {
    /// `M(J)` and its order.
    pub fn matrix(self, jac: &[f64], n: usize) -> (Vec<f64>, usize) {
        match self {
            Singular::Fold => (jac.to_vec(), n),
            Singular::Hopf => (bialternate(jac, n), n * n.saturating_sub(1) / 2),
        }
    }
}

/// `g`, `v`, `w` of the bordered system at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct Bordered {
    /// The test function: zero exactly where the matrix is singular.
    pub g: f64,
    /// The right kernel vector (approximate off the curve).
    pub v: Vec<f64>,
    /// The left kernel vector (approximate off the curve).
    pub w: Vec<f64>,
}

/// The bordered system of the module doc for the row-major `m x m` matrix `matrix`.
pub fn bordered_test(matrix: &[f64], m: usize, b: &[f64], c: &[f64]) -> Result<Bordered, String> {
    let m1 = m + 1;
    let mut big = vec![0.0; m1 * m1];
    for r in 0..m {
        big[r * m1..r * m1 + m].copy_from_slice(&matrix[r * m..(r + 1) * m]);
        big[r * m1 + m] = b[r];
    }
    big[m * m1..m * m1 + m].copy_from_slice(c);
    let lu = Lu::factor(&big, m1).map_err(|e| format!("bordered matrix: {e}"))?;
    let mut vg = vec![0.0; m1];
    vg[m] = 1.0;
    lu.solve(&mut vg).map_err(|e| format!("bordered matrix: {e}"))?;
    let mut wg = vec![0.0; m1];
    wg[m] = 1.0;
    lu.solve_transpose(&mut wg)
        .map_err(|e| format!("bordered matrix: {e}"))?;
    Ok(Bordered {
        g: vg[m],
        w: wg[..m].to_vec(),
        v: vg[..m].to_vec(),
    })
}

/// `dg/dy` at `y` (every component: states and parameters) for the test `test` there, with
/// `jacobian(y')` the model's `J` at `y'` (see the module doc).
pub fn gradient(
    kind: Singular,
    jacobian: &mut JacobianAt,
    y: &[f64],
    n: usize,
    test: &Bordered,
) -> Result<Vec<f64>, String> {
    let scale = 1.0 + y.iter().fold(0.0, |a: f64, t| a.max(t.abs()));
    gradient_with_steps(kind, jacobian, y, n, test, &vec![6e-6 * scale; y.len()])
}

/// [`gradient`] with the difference step of each component of `y` given: `steps[k] = 0` for
/// a component the matrix does not depend on (its derivative is 0, and `jacobian` is not
/// called for it). A problem whose unknowns have very different scales (a state of order 10,
/// a parameter of order 0.1, an energy of order 1e3) chooses each step on its own scale.
pub fn gradient_with_steps(
    kind: Singular,
    jacobian: &mut JacobianAt,
    y: &[f64],
    n: usize,
    test: &Bordered,
    steps: &[f64],
) -> Result<Vec<f64>, String> {
    let m = test.v.len();
    let mut out = Vec::with_capacity(y.len());
    for (k, &step) in steps.iter().enumerate().take(y.len()) {
        if step == 0.0 {
            out.push(0.0);
            continue;
        }
        let mut plus = y.to_vec();
        let mut minus = y.to_vec();
        plus[k] += step;
        minus[k] -= step;
        let (jp, jm) = (jacobian(&plus)?, jacobian(&minus)?);
        let djk: Vec<f64> = jp.iter().zip(&jm).map(|(p, m)| (p - m) / (2.0 * step)).collect();
        let (dm, _) = kind.matrix(&djk, n);
        let s: f64 = (0..m)
            .map(|r| test.w[r] * (0..m).map(|col| dm[r * m + col] * test.v[col]).sum::<f64>())
            .sum();
        out.push(-s);
    }
    Ok(out)
}
