//! The cubic coefficient of the normal form at a critical complex pair, shared by the Hopf
//! points of equilibria ([`crate::steady::lyapunov`]) and the Neimark-Sacker points of the
//! stroboscopic map ([`lyapunov`](crate::periodic::ns_lyapunov_coefficient)).
//!
//! At a point `x` with linearization `A` (the Jacobian of a flow, or the monodromy of a map),
//! `A q = lambda q` for the critical eigenvalue `lambda` (taken with positive imaginary part),
//! `A^T p = conj(lambda) p`, `|q| = 1`, `<p, q> = conj(p)^T q = 1`, and with the multilinear
//! forms `B = D^2 F(x)`, `C = D^3 F(x)` of the vector field or map, both normal-form formulas of
//! Kuznetsov (*Elements of Applied Bifurcation Theory*, the Hopf bifurcation of flows and the
//! Neimark-Sacker bifurcation of maps in `n` dimensions) are built from one bracket
//!
//! ```text
//!     <p, C(q, q, conj q) + 2 B(q, (s1 I - A)^-1 B(q, conj q)) + B(conj q, (s2 I - A)^-1 B(q, q))>
//! ```
//!
//! with `s1 = 0`, `s2 = 2 i omega` for a flow and `s1 = 1`, `s2 = lambda^2` for a map.
//!
//! `B` and `C` come from differences of the linearization itself (the Jacobian is analytic, the
//! monodromy exact for the numerical map): with `q = a + i b` and the matrices `A(x +- h a)`,
//! `A(x +- h b)`, `B(a, v) = (A(x + h a) - A(x - h a)) v / 2h` and `C(a, a, v) = (A(x + h a) -
//! 2 A(x) + A(x - h a)) v / h^2` for every `v` (errors `O(h^2)`), and everything in the bracket
//! follows by (bi)linearity and symmetry:
//!
//! ```text
//!     C(q, q, conj q) = C(a, a, a) + C(b, b, a) + i (C(a, a, b) + C(b, b, b)),
//!     B(q, conj q) = B(a, a) + B(b, b),      B(q, q) = B(a, a) - B(b, b) + 2 i B(a, b).
//! ```

use crate::linalg::dense;
use crate::linalg::{LinalgError, Lu, c64, eigen};

/// `<p, v> = conj(p)^T v`.
fn inner(p: &[c64], v: &[c64]) -> c64 {
    p.iter().zip(v).fold(c64::ZERO, |acc, (pi, vi)| acc + pi.conj() * vi)
}

/// `m v` for a real row-major `n x n` matrix.
fn apply(m: &[f64], v: &[f64]) -> Vec<f64> {
    let n = v.len();
    (0..n).map(|i| (0..n).map(|j| m[i * n + j] * v[j]).sum()).collect()
}

/// The critical eigenvectors: `A q = lambda q` (`Im lambda >= 0`, `|q| = 1`) and
/// `A^T p = conj(lambda) p` with `<p, q> = 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalPair {
    /// The critical eigenvalue of `A`, with `Im lambda >= 0`.
    pub lambda: c64,
    /// The right eigenvector, `A q = lambda q`, of unit 2-norm.
    pub q: Vec<c64>,
    /// The left eigenvector, `A^T p = conj(lambda) p`, normalised by `<p, q> = conj(p)^T q = 1`.
    pub p: Vec<c64>,
}

/// The eigenvector of `a` for the eigenvalue nearest `target`, and its eigenvalue.
fn nearest(a: &[f64], n: usize, target: c64) -> Result<(c64, Vec<c64>), LinalgError> {
    let evd = eigen(a, n)?;
    let distance = |v: &c64| (v - target).norm();
    let k = (0..evd.values.len())
        .min_by(|&i, &j| distance(&evd.values[i]).total_cmp(&distance(&evd.values[j])))
        .ok_or(LinalgError::ZeroVector { what: "eigenvalues" })?;
    Ok((evd.values[k], evd.vectors[k].clone()))
}

/// The critical pair of the real `n x n` matrix `a` nearest the eigenvalue `target`.
pub fn critical_pair(a: &[f64], n: usize, target: c64) -> Result<CriticalPair, LinalgError> {
    let (lambda, q) = nearest(a, n, c64::new(target.re, target.im.abs()))?;
    let (lambda, q) = if lambda.im >= 0.0 {
        (lambda, q)
    } else {
        (lambda.conj(), q.iter().map(c64::conj).collect())
    };
    let (_, p0) = nearest(&dense::transpose(a, n), n, lambda.conj())?;
    let cs = inner(&p0, &q).conj();
    let d = cs.norm_sqr();
    if !(d > 0.0 && d.is_finite()) {
        return Err(LinalgError::ZeroVector {
            what: "the product of the left and right critical eigenvectors",
        });
    }
    let inv_conj_s = cs.inv();
    let p = p0.iter().map(|pi| pi * inv_conj_s).collect();
    Ok(CriticalPair { lambda, q, p })
}

/// The linearization at `x` and at `x +- h a`, `x +- h b` for `q = a + i b` (see the module doc).
pub struct Shifted<'a> {
    /// `A(x)`, row-major `n x n`.
    pub zero: &'a [f64],
    /// `A(x + h a)`, `a = Re q`.
    pub plus_a: &'a [f64],
    /// `A(x - h a)`.
    pub minus_a: &'a [f64],
    /// `A(x + h b)`, `b = Im q`.
    pub plus_b: &'a [f64],
    /// `A(x - h b)`.
    pub minus_b: &'a [f64],
    /// The difference step `h` along `a` and `b`, in the units of `x`.
    pub h: f64,
}

/// `(plus - minus) v / 2h` and `(plus - 2 zero + minus) v / h^2` along one direction.
struct Differences<'a> {
    plus: &'a [f64],
    zero: &'a [f64],
    minus: &'a [f64],
    h: f64,
}

impl Differences<'_> {
    fn first(&self, v: &[f64]) -> Vec<f64> {
        let (p, m) = (apply(self.plus, v), apply(self.minus, v));
        p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * self.h)).collect()
    }

    fn second(&self, v: &[f64]) -> Vec<f64> {
        let (p, z, m) = (apply(self.plus, v), apply(self.zero, v), apply(self.minus, v));
        (0..v.len())
            .map(|i| (p[i] - 2.0 * z[i] + m[i]) / (self.h * self.h))
            .collect()
    }
}

/// Solve `(s I - A) z = r` for complex `s`, `r` (`A` real `n x n`), as the real `2n` system.
fn solve_shifted(a: &[f64], n: usize, s: c64, r: &[c64]) -> Result<Vec<c64>, LinalgError> {
    let m = 2 * n;
    let mut big = vec![0.0; m * m];
    for i in 0..n {
        for j in 0..n {
            let d = if i == j { 1.0 } else { 0.0 };
            let re = s.re * d - a[i * n + j];
            let im = s.im * d;
            big[i * m + j] = re;
            big[i * m + n + j] = -im;
            big[(n + i) * m + j] = im;
            big[(n + i) * m + n + j] = re;
        }
    }
    let lu = Lu::factor(&big, m)?;
    let mut rhs: Vec<f64> = r.iter().map(|c| c.re).chain(r.iter().map(|c| c.im)).collect();
    lu.solve(&mut rhs)?;
    Ok((0..n).map(|i| c64::new(rhs[i], rhs[n + i])).collect())
}

/// The bracket of the module doc for the critical pair `pair` of `shifted.zero`, with the shifts
/// `s1` and `s2`.
pub fn cubic_bracket(shifted: &Shifted, pair: &CriticalPair, s1: c64, s2: c64) -> Result<c64, LinalgError> {
    let n = pair.q.len();
    let a: Vec<f64> = pair.q.iter().map(|c| c.re).collect();
    let b: Vec<f64> = pair.q.iter().map(|c| c.im).collect();
    let da = Differences {
        plus: shifted.plus_a,
        zero: shifted.zero,
        minus: shifted.minus_a,
        h: shifted.h,
    };
    let db = Differences {
        plus: shifted.plus_b,
        zero: shifted.zero,
        minus: shifted.minus_b,
        h: shifted.h,
    };
    let add = |u: &[f64], v: &[f64], k: f64| -> Vec<f64> { u.iter().zip(v).map(|(x, z)| x + k * z).collect() };
    let (b_aa, b_bb, b_ab) = (da.first(&a), db.first(&b), da.first(&b));
    // C(q, q, conj q).
    let c_re = add(&da.second(&a), &db.second(&a), 1.0);
    let c_im = add(&da.second(&b), &db.second(&b), 1.0);
    // 2 B(q, (s1 I - A)^-1 B(q, conj q)): B(q, conj q) is real, and so is w for real s1.
    let w = solve_shifted(
        shifted.zero,
        n,
        s1,
        &add(&b_aa, &b_bb, 1.0).into_iter().map(c64::from).collect::<Vec<_>>(),
    )?;
    let wr: Vec<f64> = w.iter().map(|c| c.re).collect();
    let (bqw_re, bqw_im) = (da.first(&wr), db.first(&wr));
    // B(conj q, (s2 I - A)^-1 B(q, q)).
    let bqq: Vec<c64> = (0..n).map(|i| c64::new(b_aa[i] - b_bb[i], 2.0 * b_ab[i])).collect();
    let z = solve_shifted(shifted.zero, n, s2, &bqq)?;
    let zr: Vec<f64> = z.iter().map(|c| c.re).collect();
    let zi: Vec<f64> = z.iter().map(|c| c.im).collect();
    let bz_re = add(&da.first(&zr), &db.first(&zi), 1.0);
    let bz_im = add(&da.first(&zi), &db.first(&zr), -1.0);
    let total: Vec<c64> = (0..n)
        .map(|i| {
            c64::new(
                c_re[i] + 2.0 * bqw_re[i] + bz_re[i],
                c_im[i] + 2.0 * bqw_im[i] + bz_im[i],
            )
        })
        .collect();
    Ok(inner(&pair.p, &total))
}
