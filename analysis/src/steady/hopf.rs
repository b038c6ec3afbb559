//! Zeros of the Hopf test: told apart (Hopf point or neutral saddle) and located by the
//! minimally augmented system.
//!
//! At a zero of `det(2J (.) I)` two eigenvalues sum to zero; the pair with the smallest
//! `|lambda_i + lambda_j|` is the one. A conjugate pair `+- i omega` is a Hopf point; anything
//! else (a real pair `+- a`, or `a + i b` with `-a - i b` in a larger spectrum) a neutral saddle,
//! where nothing bifurcates.
//!
//! The zero is polished by Newton on `[H(y); g(y)] = 0`, `n + 1` equations in `y = (x, p)`,
//! where `g` is the bordered test of singularity of `M = 2J (.) I` of [`super::augmented`]
//! (`g = det M / det [M b; c^T 0]`, regular where `M` has a one-dimensional kernel). The borders
//! are the kernel vectors at the located point: `c = u_1 ^ u_2` for a real basis `u_1, u_2` of
//! the critical invariant plane of `J` (`Re q`, `Im q` for a Hopf pair), `b` the same for
//! `J^T`.

use super::augmented::{Singular, bordered_test, gradient};
use super::bialternate::wedge;
use super::problem::SteadyProblem;
use crate::continuation::ContinuationProblem;
use crate::continuation::fold::solve_extended;
use crate::linalg::c64;
use crate::linalg::{eigen, eigenvalues};
use sleigh_generated::Model;

/// What a zero of the Hopf test is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PairKind {
    /// `+- i omega`, `omega > 0`.
    Hopf {
        /// The angular frequency of the pair (radians per unit time).
        omega: f64,
    },
    /// Two eigenvalues summing to zero that are not a conjugate pair.
    NeutralSaddle,
}

/// The indices of the two eigenvalues with the sum nearest zero, and what they are.
pub fn critical_pair_kind(eigenvalues: &[c64]) -> Option<(usize, usize, PairKind)> {
    let mut best: Option<(usize, usize, f64)> = None;
    for i in 0..eigenvalues.len() {
        for j in i + 1..eigenvalues.len() {
            let (a, b) = (eigenvalues[i], eigenvalues[j]);
            let sum = (a.re + b.re).hypot(a.im + b.im);
            if best.is_none_or(|(_, _, s)| sum < s) {
                best = Some((i, j, sum));
            }
        }
    }
    let (i, j, _) = best?;
    let (a, b) = (eigenvalues[i], eigenvalues[j]);
    let scale = eigenvalues.iter().map(|l| l.norm()).fold(1e-300, f64::max);
    let conjugate = a.im != 0.0 && (a.im + b.im).abs() <= 1e-10 * scale && (a.re - b.re).abs() <= 1e-10 * scale;
    let kind = if conjugate {
        PairKind::Hopf { omega: a.im.abs() }
    } else {
        PairKind::NeutralSaddle
    };
    Some((i, j, kind))
}

/// `u_1 ^ u_2`, unit, for the critical plane of `a`: the eigenvalues nearest `pair`.
fn plane_wedge(a: &[f64], n: usize, pair: [c64; 2], hopf: bool) -> Result<Vec<f64>, String> {
    let evd = eigen(a, n).map_err(|e| e.to_string())?;
    let nearest = |target: c64, skip: Option<usize>| -> usize {
        let d = |v: &c64| (v - target).norm();
        (0..evd.values.len())
            .filter(|k| Some(*k) != skip)
            .min_by(|&x, &y| d(&evd.values[x]).total_cmp(&d(&evd.values[y])))
            .unwrap_or(0)
    };
    let i = nearest(pair[0], None);
    let j = nearest(pair[1], Some(i));
    let real = |v: &[c64]| -> Vec<f64> {
        let re: Vec<f64> = v.iter().map(|c| c.re).collect();
        let im: Vec<f64> = v.iter().map(|c| c.im).collect();
        let norm = |x: &[f64]| x.iter().map(|t| t * t).sum::<f64>();
        if norm(&re) >= norm(&im) { re } else { im }
    };
    let (u1, u2) = if hopf {
        let q = &evd.vectors[i];
        (q.iter().map(|c| c.re).collect(), q.iter().map(|c| c.im).collect())
    } else {
        (real(&evd.vectors[i]), real(&evd.vectors[j]))
    };
    let w = wedge(&u1, &u2);
    let norm = w.iter().map(|t| t * t).sum::<f64>().sqrt();
    if norm > 0.0 && norm.is_finite() {
        Ok(w.into_iter().map(|t| t / norm).collect())
    } else {
        Err("the critical eigenvectors are parallel (a degenerate pair)".into())
    }
}

/// The borders of the bordered `2J (.) I` at (or near) a zero of the Hopf test, `b` for `J^T`
/// and `c` for `J` (see the module doc), and what the critical pair is.
pub fn hopf_borders(jac: &[f64], n: usize) -> Result<(Vec<f64>, Vec<f64>, PairKind), String> {
    let values = eigenvalues(jac, n).map_err(|e| e.to_string())?;
    let (i, j, kind) = critical_pair_kind(&values).ok_or("fewer than two eigenvalues")?;
    let hopf = matches!(kind, PairKind::Hopf { .. });
    let (li, lj) = (values[i], values[j]);
    // For a Hopf pair the member with the positive imaginary part gives q.
    let pair_values = if li.im >= lj.im { [li, lj] } else { [lj, li] };
    let c = plane_wedge(jac, n, pair_values, hopf)?;
    let mut jt = vec![0.0; n * n];
    for r in 0..n {
        for s in 0..n {
            jt[s * n + r] = jac[r * n + s];
        }
    }
    let b = plane_wedge(&jt, n, pair_values, hopf)?;
    Ok((b, c, kind))
}

/// A zero of the Hopf test polished by the minimally augmented system.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfRefinement {
    /// The refined point: the state followed by the parameter.
    pub y: Vec<f64>,
    /// The critical pair at the refined point.
    pub kind: PairKind,
    /// `g` at the refined point.
    pub g: f64,
    /// Newton steps on the minimally augmented system.
    pub iterations: usize,
}

/// Newton on `[H; g] = 0` from `start` (see the module doc), for the critical pair there, by
/// the engine's extended-system solve (which fails on landing far from `start`).
pub fn refine_hopf<M: Model + ?Sized>(problem: &mut SteadyProblem<M>, start: &[f64]) -> Result<HopfRefinement, String> {
    let n1 = start.len();
    let n = n1 - 1;
    let jac0 = problem.jacobian(start).map_err(|e| e.to_string())?;
    let (b, c, _) = hopf_borders(&jac0, n)?;
    let eval = |y: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), String> {
        let mut h = vec![0.0; n];
        let mut dh = vec![0.0; n * n1];
        problem
            .residual_and_jacobian(y, &mut h, &mut dh)
            .map_err(|e| e.to_string())?;
        let jx = problem.jacobian(y).map_err(|e| e.to_string())?;
        let (matrix, m) = Singular::Hopf.matrix(&jx, n);
        let test = bordered_test(&matrix, m, &b, &c)?;
        f[..n].copy_from_slice(&h);
        f[n] = test.g;
        if let Some(jac) = jac {
            jac[..n * n1].copy_from_slice(&dh);
            let mut jacobian = |y: &[f64]| problem.jacobian(y).map_err(|e| e.to_string());
            let row = gradient(Singular::Hopf, &mut jacobian, y, n, &test)?;
            jac[n * n1..].copy_from_slice(&row);
        }
        Ok(())
    };
    let sol = solve_extended(eval, start, "zero of the Hopf test")?;
    let values = eigenvalues(&problem.jacobian(&sol.x).map_err(|e| e.to_string())?, n).map_err(|e| e.to_string())?;
    let (_, _, kind) = critical_pair_kind(&values).ok_or("fewer than two eigenvalues")?;
    Ok(HopfRefinement {
        kind,
        g: sol.residual[n],
        y: sol.x,
        iterations: sol.iterations,
    })
}
