//! Zeros of the Hopf test: told apart (Hopf point or neutral saddle) and located by the
//! minimally augmented system.
//!
//! At a zero of `det(2J (.) I)` two eigenvalues sum to zero; the pair with the smallest
//! `|lambda_i + lambda_j|` is the one. A conjugate pair `+- i omega` is a Hopf point; anything
//! else (a real pair `+- a`, or `a + i b` with `-a - i b` in a larger spectrum) a neutral saddle,
//! where nothing bifurcates.
//!
//! The zero is polished by Newton on `[H(y); g(y)] = 0`, `n + 1` equations in `y = (x, p)`,
//! where `g` is the bordered test of singularity of `M = 2J (.) I` (as for folds in
//! [`fold`](crate::continuation::fold_test)): `[M b; c^T 0] [v; g] = [0; 1]`, `[M b; c^T 0]^T [w; g] =
//! [0; 1]`, so `g = det M / det [M b; c^T 0]`, regular where `M` has a one-dimensional kernel.
//! The borders are the kernel vectors at the located point: `c = u_1 ^ u_2` for a real basis
//! `u_1, u_2` of the critical invariant plane of `J` (`Re q`, `Im q` for a Hopf pair),
//! `b` the same for `J^T`. `M` is linear in `J`, so `dg/dy_k = -w^T (2 (dJ/dy_k) (.) I) v`, with
//! `dJ/dy_k` by central differences of the analytic Jacobian (step `6e-6 (1 + |y|)`, error
//! `O(1e-11)`: it slows Newton slightly and leaves the root, defined by `H` and `g` exactly,
//! where it is).

use super::bialternate::{bialternate, wedge};
use super::problem::SteadyProblem;
use crate::continuation::ContinuationProblem;
use crate::continuation::fold::solve_extended;
use crate::linalg::{Lu, eigen, eigenvalues};
use sleigh_generated::Model;

/// What a zero of the Hopf test is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PairKind {
    /// `+- i omega`, `omega > 0`.
    Hopf { omega: f64 },
    /// Two eigenvalues summing to zero that are not a conjugate pair.
    NeutralSaddle,
}

/// The indices of the two eigenvalues with the sum nearest zero, and what they are.
pub fn critical_pair_kind(eigenvalues: &[(f64, f64)]) -> Option<(usize, usize, PairKind)> {
    let mut best: Option<(usize, usize, f64)> = None;
    for i in 0..eigenvalues.len() {
        for j in i + 1..eigenvalues.len() {
            let (a, b) = (eigenvalues[i], eigenvalues[j]);
            let sum = (a.0 + b.0).hypot(a.1 + b.1);
            if best.is_none_or(|(_, _, s)| sum < s) {
                best = Some((i, j, sum));
            }
        }
    }
    let (i, j, _) = best?;
    let (a, b) = (eigenvalues[i], eigenvalues[j]);
    let scale = eigenvalues.iter().map(|(re, im)| re.hypot(*im)).fold(1e-300, f64::max);
    let conjugate = a.1 != 0.0 && (a.1 + b.1).abs() <= 1e-10 * scale && (a.0 - b.0).abs() <= 1e-10 * scale;
    let kind = if conjugate {
        PairKind::Hopf { omega: a.1.abs() }
    } else {
        PairKind::NeutralSaddle
    };
    Some((i, j, kind))
}

/// `u_1 ^ u_2`, unit, for the critical plane of `a`: the eigenvalues nearest `pair`.
fn plane_wedge(a: &[f64], n: usize, pair: [(f64, f64); 2], hopf: bool) -> Result<Vec<f64>, String> {
    let evd = eigen(a, n).map_err(|e| e.to_string())?;
    let nearest = |target: (f64, f64), skip: Option<usize>| -> usize {
        let d = |v: &(f64, f64)| (v.0 - target.0).hypot(v.1 - target.1);
        (0..evd.values.len())
            .filter(|k| Some(*k) != skip)
            .min_by(|&x, &y| d(&evd.values[x]).total_cmp(&d(&evd.values[y])))
            .unwrap_or(0)
    };
    let i = nearest(pair[0], None);
    let j = nearest(pair[1], Some(i));
    let real = |v: &[(f64, f64)]| -> Vec<f64> {
        let re: Vec<f64> = v.iter().map(|c| c.0).collect();
        let im: Vec<f64> = v.iter().map(|c| c.1).collect();
        let norm = |x: &[f64]| x.iter().map(|t| t * t).sum::<f64>();
        if norm(&re) >= norm(&im) { re } else { im }
    };
    let (u1, u2) = if hopf {
        let q = &evd.vectors[i];
        (q.iter().map(|c| c.0).collect(), q.iter().map(|c| c.1).collect())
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

/// `g`, `v`, `w` of the bordered system for `M = 2J (.) I`.
fn bordered(jac: &[f64], n: usize, b: &[f64], c: &[f64]) -> Result<(f64, Vec<f64>, Vec<f64>), String> {
    let m = n * (n - 1) / 2;
    let m1 = m + 1;
    let inner = bialternate(jac, n);
    let mut big = vec![0.0; m1 * m1];
    for r in 0..m {
        big[r * m1..r * m1 + m].copy_from_slice(&inner[r * m..(r + 1) * m]);
        big[r * m1 + m] = b[r];
    }
    big[m * m1..m * m1 + m].copy_from_slice(c);
    let lu = Lu::factor(&big, m1).map_err(|e| e.to_string())?;
    let mut vg = vec![0.0; m1];
    vg[m] = 1.0;
    lu.solve(&mut vg).map_err(|e| format!("bordered Hopf matrix: {e}"))?;
    let mut wg = vec![0.0; m1];
    wg[m] = 1.0;
    lu.solve_transpose(&mut wg)
        .map_err(|e| format!("bordered Hopf matrix: {e}"))?;
    Ok((vg[m], vg[..m].to_vec(), wg[..m].to_vec()))
}

/// A zero of the Hopf test polished by the minimally augmented system.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfRefinement {
    pub y: Vec<f64>,
    /// The critical pair at the refined point.
    pub kind: PairKind,
    /// `g` at the refined point.
    pub g: f64,
    pub iterations: usize,
}

/// Newton on `[H; g] = 0` from `start` (see the module doc), for the critical pair there, by
/// the engine's extended-system solve (which fails on landing far from `start`).
pub fn refine_hopf<M: Model + ?Sized>(problem: &mut SteadyProblem<M>, start: &[f64]) -> Result<HopfRefinement, String> {
    let n1 = start.len();
    let n = n1 - 1;
    let jac0 = problem.jacobian(start).map_err(|e| e.to_string())?;
    let values = eigenvalues(&jac0, n).map_err(|e| e.to_string())?;
    let (i, j, kind) = critical_pair_kind(&values).ok_or("fewer than two eigenvalues")?;
    let hopf = matches!(kind, PairKind::Hopf { .. });
    let (li, lj) = (values[i], values[j]);
    // For a Hopf pair the member with the positive imaginary part gives q.
    let pair_values = if li.1 >= lj.1 { [li, lj] } else { [lj, li] };
    let c = plane_wedge(&jac0, n, pair_values, hopf)?;
    let mut jt = vec![0.0; n * n];
    for r in 0..n {
        for s in 0..n {
            jt[s * n + r] = jac0[r * n + s];
        }
    }
    let b = plane_wedge(&jt, n, pair_values, hopf)?;
    let eval = |y: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), String> {
        let mut h = vec![0.0; n];
        let mut dh = vec![0.0; n * n1];
        problem
            .residual_and_jacobian(y, &mut h, &mut dh)
            .map_err(|e| e.to_string())?;
        let jx = problem.jacobian(y).map_err(|e| e.to_string())?;
        let (g, v, w) = bordered(&jx, n, &b, &c)?;
        f[..n].copy_from_slice(&h);
        f[n] = g;
        if let Some(jac) = jac {
            jac[..n * n1].copy_from_slice(&dh);
            let scale = 1.0 + y.iter().fold(0.0, |a: f64, t| a.max(t.abs()));
            let step = 6e-6 * scale;
            for k in 0..n1 {
                let mut plus = y.to_vec();
                let mut minus = y.to_vec();
                plus[k] += step;
                minus[k] -= step;
                let jp = problem.jacobian(&plus).map_err(|e| e.to_string())?;
                let jm = problem.jacobian(&minus).map_err(|e| e.to_string())?;
                let djk: Vec<f64> = jp.iter().zip(&jm).map(|(p, m)| (p - m) / (2.0 * step)).collect();
                let dm = bialternate(&djk, n);
                let m = w.len();
                let mut s = 0.0;
                for r in 0..m {
                    s += w[r] * (0..m).map(|col| dm[r * m + col] * v[col]).sum::<f64>();
                }
                jac[n * n1 + k] = -s;
            }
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
