//! Minimally augmented systems for folds (LP) and flips (PD) of forced periodic orbits.
//!
//! With `y = (x, p[, q])`, `H(y) = P(x; p, q) - x` and `Phi = dP/dx`, a fold is where
//! `G = Phi - I` is singular and a flip where `G = Phi + I` is. With bordering vectors
//! `b, c` (approximate left and right null vectors of `G`) the bordered matrix
//!
//! ```text
//!     B = [ G    b ]        B [v; g] = [0; 1],        B^T [w; g] = [0; 1]
//!         [ c^T  0 ]
//! ```
//!
//! is regular near the bifurcation and the scalar `g(y)` vanishes exactly where `G` is
//! singular (Cramer: `g = det G / det B`); `v` and `w` are then the right and left null vectors.
//! The bifurcation is the regular root of `F(y) = [H(y); g(y)] = 0` (Govaerts 2000, ch. 4;
//! Kuznetsov, *Elements of Applied Bifurcation Theory*, 10.3): `n + 1` equations, square in
//! `(x, p)` (a codimension-one point, solved by Newton to polish a located point) and one
//! unknown short in `(x, p, q)` (a curve in the two-parameter plane, followed by
//! [`super::codim2`]).
//!
//! Differentiating `B [v; g] = e` gives `dg/dy_k = -w^T (dG/dy_k) v`, and by the symmetry of
//! second derivatives `(dPhi/dy_k) v = D_v (dP/dy_k)`: the whole row is
//! `dg/dy = -w^T D_(v,0) [Phi - I | dP/dp | dP/dq]`, the derivative of the shooting Jacobian in
//! the single direction `(v, 0)`. It is taken by a forward difference of two Jacobians (the one
//! at `x`, already computed for the rows of `H`, and one more variational run at `x + h v/|v|`,
//! `h = 1e-5 (1 + |x|)`, truncation error `O(h)`, about `1e-5` relative; a central difference
//! would cost a second run per Newton iteration and only change the rate). Where a
//! run with every parameter sensitivity costs one integration per parameter (two parameters),
//! the parameter entries are instead forward differences of `g` itself (one run without
//! sensitivities each, step `1e-6 (1 + |p|)`, error about `1e-5` relative). These errors only
//! slow Newton slightly (linear convergence with a tiny rate); the root is defined by `H` and
//! `g`, which are evaluated without any difference quotient, and the rows of `H` use the exact
//! sensitivities.
//!
//! The same directional derivative gives the quadratic coefficient of the fold's normal form
//! `z -> z + beta + a z^2`: `a = w^T D^2 P[v, v] / (2 w^T v)`, with `D^2 P[v, v] = (D_v Phi) v`.
//! Its numerator `w^T (D_v Phi) v` (unit `v`, `w`, continuously oriented) changes sign at a cusp,
//! the test function of [`super::codim2`].
//!
//! Borders are taken from the eigenvectors of `Phi` and `Phi^T` for the real multiplier closest
//! to `+1` (fold) or `-1` (flip) at the start, and, along a curve, from the previous point's
//! `v` and `w` (normalized), which also keeps their orientation continuous.

use super::error::OrbitError;
use super::problem::OrbitProblem;
use crate::continuation::ContinuationProblem;
use crate::linalg::c64;
use crate::linalg::dense;
use crate::linalg::{Lu, eigen};
use sleigh_generated::Model;

/// Which multiplier the extended system puts on the unit circle, by the AUTO label of the
/// special point it locates (as [`OrbitSpecialKind`](super::OrbitSpecialKind)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ExtendedKind {
    /// Fold: a multiplier +1, `G = Phi - I`.
    LP,
    /// Flip (period doubling): a multiplier -1, `G = Phi + I`.
    PD,
}

impl ExtendedKind {
    /// The critical multiplier.
    pub fn multiplier(self) -> f64 {
        match self {
            ExtendedKind::LP => 1.0,
            ExtendedKind::PD => -1.0,
        }
    }
}

/// Bordering vectors (unit).
#[derive(Clone, Debug, PartialEq)]
pub struct Borders {
    /// The border column of `B`: approximately a left null vector of `G`.
    pub b: Vec<f64>,
    /// The border row of `B`: approximately a right null vector of `G`.
    pub c: Vec<f64>,
}

/// The bordered test at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct BorderedTest {
    /// `g`: zero exactly where `G` is singular (`g = det G / det B`).
    pub g: f64,
    /// Right null vector estimate (`c . v = 1`).
    pub v: Vec<f64>,
    /// Left null vector estimate (`b . w = 1`).
    pub w: Vec<f64>,
}

fn unit(v: &[f64]) -> Option<Vec<f64>> {
    let norm = dense::norm(v);
    (norm > 0.0 && norm.is_finite()).then(|| v.iter().map(|x| x / norm).collect())
}

/// `Phi` from a shooting Jacobian `[Phi - I | dP/dparams]` (`n x m1`, row-major).
pub(crate) fn monodromy(jac: &[f64], n: usize, m1: usize) -> Vec<f64> {
    let mut phi = vec![0.0; n * n];
    for i in 0..n {
        phi[i * n..(i + 1) * n].copy_from_slice(&jac[i * m1..i * m1 + n]);
        phi[i * n + i] += 1.0;
    }
    phi
}

/// An eigenvalue `(re, im)` with the real and imaginary parts of its eigenvector.
pub(crate) type Eigenpair = (c64, Vec<f64>, Vec<f64>);

/// The eigenvalue of `a` with the smallest `distance` (eigenvalues where it is `None` are
/// passed over) and the real and imaginary parts of its eigenvector; `None` when no eigenvalue
/// qualifies. `what` names the purpose in an error.
pub(crate) fn eigenpair_nearest(
    a: &[f64],
    n: usize,
    what: &str,
    distance: impl Fn(c64) -> Option<f64>,
) -> Result<Option<Eigenpair>, OrbitError> {
    let evd = eigen(a, n).map_err(|error| OrbitError::Linalg {
        context: format!("eigenvectors for {what}"),
        error,
    })?;
    let best = evd
        .values
        .iter()
        .enumerate()
        .filter_map(|(k, &v)| distance(v).map(|d| (k, d)))
        .min_by(|x, y| x.1.total_cmp(&y.1));
    Ok(best.map(|(k, _)| {
        let (re, im) = evd.vectors[k].iter().map(|c| (c.re, c.im)).unzip();
        (evd.values[k], re, im)
    }))
}

/// The real eigenvector of `a` for the eigenvalue closest to the real `target` (for a real
/// eigenvalue the solver's vector is real up to a complex phase: the larger of its real and
/// imaginary parts is taken).
fn real_eigenvector(a: &[f64], n: usize, target: f64) -> Result<Vec<f64>, OrbitError> {
    let (_, re, im) = eigenpair_nearest(a, n, "the bordering vectors", |v| Some((v - target).norm()))?
        .ok_or_else(|| OrbitError::invalid("no eigenvalues"))?;
    let nr: f64 = re.iter().map(|x| x * x).sum();
    let ni: f64 = im.iter().map(|x| x * x).sum();
    unit(if nr >= ni { &re } else { &im }).ok_or_else(|| OrbitError::invalid("zero eigenvector"))
}

/// Borders for `kind` at a point with monodromy `phi`: the right and left eigenvectors of the
/// multiplier closest to `+-1`.
pub fn initial_borders(phi: &[f64], n: usize, kind: ExtendedKind) -> Result<Borders, OrbitError> {
    let target = kind.multiplier();
    let c = real_eigenvector(phi, n, target)?;
    let b = real_eigenvector(&dense::transpose(phi, n), n, target)?;
    Ok(Borders { b, c })
}

/// `G = Phi -+ I` from the shooting Jacobian `jac` (`n x m1`, its first `n` columns `Phi - I`).
fn critical_matrix(jac: &[f64], n: usize, m1: usize, kind: ExtendedKind) -> Vec<f64> {
    let mut g = vec![0.0; n * n];
    for i in 0..n {
        g[i * n..(i + 1) * n].copy_from_slice(&jac[i * m1..i * m1 + n]);
        if kind == ExtendedKind::PD {
            // (Phi - I) + 2 I = Phi + I
            g[i * n + i] += 2.0;
        }
    }
    g
}

/// The bordered test of `G` (row-major `n x n`).
pub fn bordered_test(gm: &[f64], n: usize, borders: &Borders) -> Result<BorderedTest, OrbitError> {
    let n1 = n + 1;
    let mut bm = vec![0.0; n1 * n1];
    for i in 0..n {
        bm[i * n1..i * n1 + n].copy_from_slice(&gm[i * n..(i + 1) * n]);
        bm[i * n1 + n] = borders.b[i];
        bm[n * n1 + i] = borders.c[i];
    }
    let lin = |error| OrbitError::Linalg {
        context: "the bordered matrix of the minimally augmented system".into(),
        error,
    };
    let lu = Lu::factor(&bm, n1).map_err(lin)?;
    let mut rv = vec![0.0; n1];
    rv[n] = 1.0;
    let mut rw = rv.clone();
    lu.solve(&mut rv).map_err(lin)?;
    lu.solve_transpose(&mut rw).map_err(lin)?;
    Ok(BorderedTest {
        g: rv[n],
        v: rv[..n].to_vec(),
        w: rw[..n].to_vec(),
    })
}

/// The extended system at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtendedEval {
    /// `H(y)`.
    pub h: Vec<f64>,
    /// `g` and the right null vector estimate `v` at the point.
    pub test: BorderedTest,
    /// `[dH/dy; dg/dy]`, `(n + 1) x m1`, when asked for.
    pub jac: Option<Vec<f64>>,
    /// `w^T (D_v Phi) v` for unit `v`, `w` (the cusp test numerator), with the Jacobian.
    pub quadratic: Option<f64>,
    /// `w^T v` for unit `v`, `w` (vanishes where the critical multiplier is not simple).
    pub wv: f64,
}

/// `H` and the shooting Jacobian `[Phi - I | dP/dparams]` (`n x m1`) at a point.
pub trait ShootingJacobian {
    /// The state dimension `n` (the unknowns `y` have `n` states and then the parameters).
    fn state_dim(&self) -> usize;
    /// `(H(y), [Phi - I | dP/dparams])`; without `with_params` the parameter columns may be
    /// left zero (only `Phi` is needed), which saves the sensitivity integrations.
    fn shooting(&mut self, y: &[f64], with_params: bool) -> Result<(Vec<f64>, Vec<f64>), OrbitError>;
    /// How the parameter entries of `dg/dy` are obtained: `true`, from the same directional
    /// difference as the state entries (the shifted runs then need the sensitivities, which
    /// is free when every run has them anyway); `false`, by a forward difference of `g` in
    /// each parameter (one run without sensitivities per parameter, cheaper when a run with
    /// all sensitivities costs one integration per parameter).
    fn directional_params(&self) -> bool {
        true
    }
}

/// Evaluate `[H; g]` and, with `jacobian`, its Jacobian by the directional difference of the
/// module doc.
pub fn extended_eval<S: ShootingJacobian + ?Sized>(
    source: &mut S,
    y: &[f64],
    kind: ExtendedKind,
    borders: &Borders,
    jacobian: bool,
) -> Result<ExtendedEval, OrbitError> {
    let n = source.state_dim();
    let m1 = y.len();
    let (h, jac) = source.shooting(y, jacobian)?;
    let test = bordered_test(&critical_matrix(&jac, n, m1, kind), n, borders)?;
    let (vu, wu) = match (unit(&test.v), unit(&test.w)) {
        (Some(v), Some(w)) => (v, w),
        _ => return Err(OrbitError::invalid("the null vectors of the extended system vanished")),
    };
    let wv: f64 = dense::dot(&vu, &wu);
    if !jacobian {
        return Ok(ExtendedEval {
            h,
            test,
            jac: None,
            quadratic: None,
            wv,
        });
    }
    let vnorm = dense::norm(&test.v);
    let scale = 1.0 + y[..n].iter().fold(0.0, |a: f64, b| a.max(b.abs()));
    let step = 1e-5 * scale;
    let shifted = |sign: f64| -> Vec<f64> {
        let mut z = y.to_vec();
        for i in 0..n {
            z[i] += sign * step * vu[i];
        }
        z
    };
    let directional = source.directional_params();
    let (_, jp) = source.shooting(&shifted(1.0), directional)?;
    // D_v J (n x m1) for the unit direction by a forward difference from the Jacobian at `y`
    // (one run; a central difference would cost two for an accuracy Newton does not need),
    // then the row -w^T D_v J scaled back to v.
    let dj: Vec<f64> = jp.iter().zip(&jac).map(|(a, b)| (a - b) / step).collect();
    let mut full = Vec::with_capacity((n + 1) * m1);
    full.extend_from_slice(&jac);
    for col in 0..m1 {
        if col >= n && !directional {
            // Forward difference of g in this parameter, same borders.
            let hk = 1e-6 * (1.0 + y[col].abs());
            let mut z = y.to_vec();
            z[col] += hk;
            let (_, jz) = source.shooting(&z, false)?;
            let gz = bordered_test(&critical_matrix(&jz, n, m1, kind), n, borders)?.g;
            full.push((gz - test.g) / hk);
            continue;
        }
        let s: f64 = (0..n).map(|i| test.w[i] * dj[i * m1 + col]).sum();
        full.push(-s * vnorm);
    }
    // w^T (D_v Phi) v with unit vectors: the Phi block of D_v J is its first n columns.
    let quadratic: f64 = (0..n)
        .map(|i| wu[i] * (0..n).map(|j| dj[i * m1 + j] * vu[j]).sum::<f64>())
        .sum();
    Ok(ExtendedEval {
        h,
        test,
        jac: Some(full),
        quadratic: Some(quadratic),
        wv,
    })
}

impl<M: Model + ?Sized> ShootingJacobian for OrbitProblem<'_, M> {
    fn state_dim(&self) -> usize {
        self.model().dim()
    }

    fn shooting(&mut self, y: &[f64], _with_params: bool) -> Result<(Vec<f64>, Vec<f64>), OrbitError> {
        // One cached run gives both (the sensitivity costs little next to a re-run).
        let n = self.model().dim();
        let mut h = vec![0.0; n];
        let mut jac = vec![0.0; n * (n + 1)];
        self.residual_and_jacobian(y, &mut h, &mut jac)
            .map_err(|e| OrbitError::invalid(e.message))?;
        Ok((h, jac))
    }
}

/// A point polished by Newton on the square extended system.
#[derive(Clone, Debug, PartialEq)]
pub struct Refined {
    /// The polished point `(x, p)`.
    pub y: Vec<f64>,
    /// Newton steps taken.
    pub iterations: usize,
    /// `|dp|` of the last Newton step.
    pub last_param_step: f64,
    /// `g` at the polished point (zero up to the tolerance).
    pub g: f64,
}

/// Newton on `[H; g] = 0` in `y = (x, p)` (square) from a point near the bifurcation. Stops
/// when a step is below `1e-12 (1 + |y|)` or, once below `1e-9 (1 + |y|)`, stops shrinking (the
/// noise floor of the map); fails when it lands farther than `max_move (1 + |y|)` (max norm)
/// from the start (another point).
pub fn refine_special<S: ShootingJacobian + ?Sized>(
    source: &mut S,
    y0: &[f64],
    kind: ExtendedKind,
    max_move: f64,
) -> Result<Refined, OrbitError> {
    let n = source.state_dim();
    let m1 = y0.len();
    if m1 != n + 1 {
        return Err(OrbitError::invalid("refinement needs y = (x, p)"));
    }
    let (_, jac0) = source.shooting(y0, false)?;
    let borders = initial_borders(&monodromy(&jac0, n, m1), n, kind)?;
    let scale = 1.0 + y0.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
    let lin = |error| OrbitError::Linalg {
        context: "Newton on the minimally augmented system".into(),
        error,
    };
    let mut y = y0.to_vec();
    let mut last_step = f64::INFINITY;
    let mut last_param_step = f64::NAN;
    let mut g = f64::NAN;
    // Newton while the steps are large; once a step is below 1e-6 (relative) the Jacobian is
    // kept (chord iterations, one map evaluation each instead of three): the error then
    // contracts by a factor of the order of that step per iteration.
    let mut lu: Option<Lu> = None;
    let mut force_full = false;
    for it in 1..=MAX_REFINE_ITERATIONS {
        let chord = lu.is_some() && !force_full && last_step <= 1e-6 * scale;
        let e = extended_eval(source, &y, kind, &borders, !chord)?;
        g = e.test.g;
        if !chord {
            let jac = e
                .jac
                .ok_or_else(|| OrbitError::invalid("internal: extended Jacobian missing"))?;
            lu = Some(Lu::factor(&jac, m1).map_err(lin)?);
            force_full = false;
        }
        let mut rhs: Vec<f64> = e.h.iter().map(|v| -v).chain(std::iter::once(-e.test.g)).collect();
        lu.as_ref()
            .ok_or_else(|| OrbitError::invalid("internal: no factorization"))?
            .solve(&mut rhs)
            .map_err(lin)?;
        let step = rhs.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
        if !(step.is_finite() && step <= last_step.max(1e-9 * scale)) {
            if step <= 1e-9 * scale {
                // At the noise floor of the map: the previous iterate is as good as it gets.
                return finish(y0, y, it - 1, last_param_step, g, max_move * scale);
            }
            if chord {
                // The kept Jacobian is too stale: refresh it.
                force_full = true;
                continue;
            }
            // Not contracting: the start was too far or the system is degenerate.
            return Err(OrbitError::invalid(format!(
                "Newton on the extended system does not contract (step {step:.2e} after {last_step:.2e})"
            )));
        }
        for (yi, d) in y.iter_mut().zip(&rhs) {
            *yi += d;
        }
        last_param_step = rhs[n].abs();
        if step <= 1e-12 * scale || (step <= 1e-9 * scale && step > 0.5 * last_step) {
            return finish(y0, y, it, last_param_step, g, max_move * scale);
        }
        last_step = step;
    }
    if last_step <= 1e-8 * scale {
        return finish(y0, y, MAX_REFINE_ITERATIONS, last_param_step, g, max_move * scale);
    }
    Err(OrbitError::invalid(format!(
        "Newton on the extended system did not converge in {MAX_REFINE_ITERATIONS} iterations"
    )))
}

/// Iteration limit of [`refine_special`] (Newton and chord steps together).
const MAX_REFINE_ITERATIONS: usize = 20;

fn finish(
    y0: &[f64],
    y: Vec<f64>,
    iterations: usize,
    last_param_step: f64,
    g: f64,
    limit: f64,
) -> Result<Refined, OrbitError> {
    let moved = y.iter().zip(y0).fold(0.0, |a: f64, (p, q)| a.max((p - q).abs()));
    if moved.is_nan() || moved > limit {
        return Err(OrbitError::invalid(format!(
            "the extended system converged {moved:.2e} away from the located point"
        )));
    }
    Ok(Refined {
        y,
        iterations,
        last_param_step,
        g,
    })
}
