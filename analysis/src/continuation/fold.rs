//! Folds (limit points) of `H(x, p) = 0` by the minimally augmented system.
//!
//! Write `y = (x, p)` and `G_x = dH/dx` (the Jacobian without the parameter column, `m x m`).
//! A fold is a solution where `G_x` is singular. With bordering vectors `b, c` (approximate left
//! and right null vectors of `G_x`), the bordered matrix
//!
//! ```text
//! B = [ G_x  b ]        B [v; g] = [0; 1],     B^T [w; g] = [0; 1]
//!     [ c^T  0 ]
//! ```
//!
//! is regular near the fold, and the scalar `g(y)` vanishes exactly where `G_x` is singular
//! (`G_x v = -g b`, and Cramer: `g = det G_x / det B`). The fold is the regular root of the
//! square system `F(y) = [H(y); g(y)] = 0` (Govaerts, *Numerical Methods for Bifurcations of
//! Dynamical Equilibria*, 2000, ch. 4), solved by Newton. Differentiating `B [v; g] = e` gives
//! `dg/dy_k = -w^T (d G_x / d y_k) v`, and by symmetry of second derivatives
//! `(d G_x / d y_k) v = d/dv (dH/dy_k)`: the whole row `dg/dy = -w^T D_v(dH/dy)` needs only the
//! directional derivative of the Jacobian along `(v, 0)`, taken here by a central difference of
//! two Jacobian evaluations (step `h ~ eps^(1/3)` relative, error `O(h^2) ~ 1e-11`). That error
//! only slows Newton slightly; the root itself is defined by `H` and `g`, evaluated exactly, so
//! the fold is located to the accuracy of the residuals.
//!
//! The borders come from the located fold: `c` = the state part of the tangent (the right null
//! vector at a fold, where `t_p = 0`); `b` from `[dH/dy; t^T]^T z = e_p`, whose first `m`
//! components are a left null vector of `G_x` at the fold (the last one vanishes there).

use super::point::{PointState, evaluate_point};
use super::problem::{ContinuationProblem, ProblemError};
use super::tangent::bordered;
use crate::linalg::dense;
use crate::linalg::error::check_len;
use crate::linalg::{LinalgError, Lu};
use crate::newton::{NewtonOptions, NewtonSolution, solve};

/// The minimally augmented fold test at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct FoldTest {
    /// `g`: zero exactly at a fold.
    pub g: f64,
    /// Right null vector estimate of `G_x` (length `m`, the state components).
    pub v: Vec<f64>,
    /// Left null vector estimate of `G_x` (length `m`).
    pub w: Vec<f64>,
}

/// Bordering vectors for the fold test near a point with Jacobian `jac` and tangent `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct FoldBorders {
    /// The border column of `B`: approximately a left null vector of `G_x` (unit length `m`).
    pub b: Vec<f64>,
    /// The border row of `B`: approximately a right null vector of `G_x`, the state part of the
    /// tangent (unit length `m`).
    pub c: Vec<f64>,
}

/// The columns of `y` other than the parameter.
fn state_part(y: &[f64], param: usize) -> Vec<f64> {
    y.iter()
        .enumerate()
        .filter(|(i, _)| *i != param)
        .map(|(_, v)| *v)
        .collect()
}

fn unit(v: Vec<f64>) -> Option<Vec<f64>> {
    let n = dense::norm(&v);
    if n > 0.0 && n.is_finite() {
        Some(v.into_iter().map(|x| x / n).collect())
    } else {
        None
    }
}

/// Borders from the Jacobian and tangent at (or near) a fold, as the module doc says.
pub fn fold_borders(jac: &[f64], tangent: &[f64], param: usize) -> Result<FoldBorders, LinalgError> {
    let m1 = tangent.len();
    if param >= m1 {
        return Err(LinalgError::Dimension {
            what: "parameter index",
            expected: m1,
            found: param,
        });
    }
    let c = unit(state_part(tangent, param)).ok_or(LinalgError::ZeroVector {
        what: "tangent state part",
    })?;
    let lu = Lu::factor(&bordered(jac, tangent), m1)?;
    let mut z = vec![0.0; m1];
    z[param] = 1.0;
    let b = match lu.solve_transpose(&mut z) {
        Ok(()) => unit(z[..m1 - 1].to_vec()).unwrap_or_else(|| c.clone()),
        // Only an exactly singular bordered matrix (a branch point) gets here: fall back to the
        // symmetric choice, which is right whenever G_x is symmetric.
        Err(_) => c.clone(),
    };
    Ok(FoldBorders { b, c })
}

/// `g`, `v`, `w` of the bordered system for the Jacobian `jac` (`m x (m + 1)`).
pub fn fold_test(jac: &[f64], m1: usize, param: usize, borders: &FoldBorders) -> Result<FoldTest, LinalgError> {
    if m1 == 0 || param >= m1 {
        return Err(LinalgError::Dimension {
            what: "parameter index",
            expected: m1,
            found: param,
        });
    }
    let m = m1 - 1;
    check_len("Jacobian", jac, m * m1)?;
    check_len("border b", &borders.b, m)?;
    check_len("border c", &borders.c, m)?;
    // B = [G_x b; c^T 0], (m + 1) x (m + 1)
    let mut bm = vec![0.0; m1 * m1];
    for i in 0..m {
        let mut col = 0;
        for j in 0..m1 {
            if j == param {
                continue;
            }
            bm[i * m1 + col] = jac[i * m1 + j];
            col += 1;
        }
        bm[i * m1 + m] = borders.b[i];
    }
    bm[m * m1..m * m1 + m].copy_from_slice(&borders.c);
    let lu = Lu::factor(&bm, m1)?;
    let mut vg = vec![0.0; m1];
    vg[m] = 1.0;
    lu.solve(&mut vg)?;
    let mut wg = vec![0.0; m1];
    wg[m] = 1.0;
    lu.solve_transpose(&mut wg)?;
    Ok(FoldTest {
        g: vg[m],
        v: vg[..m].to_vec(),
        w: wg[..m].to_vec(),
    })
}

/// A fold polished by Newton on the minimally augmented system.
#[derive(Clone, Debug, PartialEq)]
pub struct FoldRefinement {
    /// The refined fold with its Jacobian, tangent and tests.
    pub point: PointState,
    /// `g` at the refined point.
    pub g: f64,
    /// Newton steps on `[H; g] = 0`.
    pub iterations: usize,
}

fn jacobian_at<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    y: &[f64],
    m: usize,
) -> Result<Vec<f64>, ProblemError> {
    let mut h = vec![0.0; m];
    let mut jac = vec![0.0; m * y.len()];
    problem.residual_and_jacobian(y, &mut h, &mut jac)?;
    Ok(jac)
}

/// Newton on `[H(y); g(y)] = 0` from a located fold `start` (see the module doc). Fails when
/// Newton fails or lands farther than `1e-4 (1 + |y|)` from `start` (another fold).
pub fn refine_fold<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    start: &PointState,
) -> Result<FoldRefinement, String> {
    let m1 = start.y.len();
    let m = m1 - 1;
    let param = problem.param_index();
    let borders = fold_borders(&start.jac, &start.tangent, param).map_err(|e| format!("fold borders: {e}"))?;
    let eval = |y: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), String> {
        let mut h = vec![0.0; m];
        let mut j0 = vec![0.0; m * m1];
        problem
            .residual_and_jacobian(y, &mut h, &mut j0)
            .map_err(|e| e.to_string())?;
        let test = fold_test(&j0, m1, param, &borders).map_err(|e| format!("fold test: {e}"))?;
        f[..m].copy_from_slice(&h);
        f[m] = test.g;
        if let Some(jac) = jac {
            jac[..m * m1].copy_from_slice(&j0);
            // (v, 0): the null direction in y
            let mut dir = vec![0.0; m1];
            let mut k = 0;
            for (i, d) in dir.iter_mut().enumerate() {
                if i != param {
                    *d = test.v[k];
                    k += 1;
                }
            }
            let vnorm = dense::norm(&dir);
            if !(vnorm > 0.0 && vnorm.is_finite()) {
                return Err("fold null vector vanished".into());
            }
            let scale = 1.0 + y.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
            let hstep = 6e-6 * scale;
            let plus: Vec<f64> = y.iter().zip(&dir).map(|(a, d)| a + hstep * d / vnorm).collect();
            let minus: Vec<f64> = y.iter().zip(&dir).map(|(a, d)| a - hstep * d / vnorm).collect();
            let jp = jacobian_at(problem, &plus, m).map_err(|e| e.to_string())?;
            let jm = jacobian_at(problem, &minus, m).map_err(|e| e.to_string())?;
            for col in 0..m1 {
                let mut s = 0.0;
                for i in 0..m {
                    s += test.w[i] * (jp[i * m1 + col] - jm[i * m1 + col]);
                }
                jac[m * m1 + col] = -s * vnorm / (2.0 * hstep);
            }
        }
        Ok(())
    };
    let sol = solve_extended(eval, &start.y, "fold")?;
    let g = sol.residual[m];
    let point = evaluate_point(problem, sol.x, &start.tangent, sol.iterations).map_err(|e| e.to_string())?;
    Ok(FoldRefinement {
        point,
        g,
        iterations: sol.iterations,
    })
}

/// Undamped Newton on an extended (minimally augmented) system from a located special point
/// `start`, to the step tolerance (the residual of `g` has no natural scale). Fails when Newton
/// fails or lands farther than `1e-4 (1 + |y|)` from `start`: on another special point.
pub(crate) fn solve_extended<F>(eval: F, start: &[f64], what: &str) -> Result<NewtonSolution, String>
where
    F: FnMut(&[f64], &mut [f64], Option<&mut [f64]>) -> Result<(), String>,
{
    let options = NewtonOptions {
        max_iterations: 25,
        residual_tol: 0.0,
        step_tol: 1e-13,
        damped: false,
        max_backtracks: 0,
    };
    let sol = solve(eval, start, &options).map_err(|e| e.to_string())?;
    let scale = 1.0 + start.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
    let moved = sol.x.iter().zip(start).fold(0.0, |a: f64, (x, y)| a.max((x - y).abs()));
    if moved > 1e-4 * scale {
        return Err(format!(
            "the extended system converged {moved:.2e} away from the located {what}"
        ));
    }
    Ok(sol)
}
