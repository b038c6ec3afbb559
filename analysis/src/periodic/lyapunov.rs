//! The first Lyapunov coefficient of a Neimark-Sacker point of the stroboscopic map, whose sign
//! says whether the invariant torus born there is attracting (supercritical, `d < 0`) or not,
//! and whose zero along an NS curve is a Chenciner (generalized NS) point.
//!
//! At a fixed point `x` of `P` with `A = Phi = DP(x)`, `A q = e^(i theta) q`,
//! `A^T p = e^(-i theta) p`, `<p, q> = conj(p)^T q = 1`, `|q| = 1`, and the multilinear forms
//! `B = D^2 P(x)`, `C = D^3 P(x)`, the critical normal form coefficient is (Kuznetsov,
//! *Elements of Applied Bifurcation Theory*, the Neimark-Sacker bifurcation of maps)
//!
//! ```text
//!     c1 = 1/2 e^(-i theta) <p, C(q, q, conj q) + 2 B(q, (I - A)^-1 B(q, conj q))
//!                              + B(conj q, (e^(2 i theta) I - A)^-1 B(q, q))>,     d = Re c1.
//! ```
//!
//! `B` and `C` come from differences of the monodromy, which the variational equations give
//! exactly for the numerical map: with `q = a + i b`, four runs at `x +- h a`, `x +- h b` give
//! `B(a, v) = (Phi(x + h a) - Phi(x - h a)) v / 2h` and `C(a, a, v) = (Phi(x + h a) - 2 Phi(x) +
//! Phi(x - h a)) v / h^2` for every `v` (errors `O(h^2)`), and everything in the formula is
//! built from those by (bi)linearity:
//!
//! ```text
//!     C(q, q, conj q) = C(a, a, a) + C(b, b, a) + i (C(a, a, b) + C(b, b, b)),
//!     B(q, conj q) = B(a, a) + B(b, b),      B(q, q) = B(a, a) - B(b, b) + 2 i B(a, b).
//! ```
//!
//! `d` is invariant under changes of coordinates up to a positive factor (the
//! normalization of `q`), so its zeros are too: the tests put a Chenciner point of a normal
//! form through a nonlinear change of coordinates and find it where it was.

use super::bifurcation::cmul as mul;
use super::error::OrbitError;
use super::extended::{ShootingJacobian, eigenpair_nearest, monodromy, transpose};
use crate::linalg::Lu;

type Complex = (f64, f64);

fn conj(a: Complex) -> Complex {
    (a.0, -a.1)
}

/// `<p, v> = conj(p)^T v`.
fn inner(p: &[Complex], v: &[Complex]) -> Complex {
    p.iter().zip(v).fold((0.0, 0.0), |acc, (&pi, &vi)| {
        let t = mul(conj(pi), vi);
        (acc.0 + t.0, acc.1 + t.1)
    })
}

/// `m v` for a real row-major `n x n` matrix.
fn apply(m: &[f64], v: &[f64]) -> Vec<f64> {
    let n = v.len();
    (0..n).map(|i| (0..n).map(|j| m[i * n + j] * v[j]).sum()).collect()
}

/// `(m_plus - m_minus) v / 2h` and `(m_plus - 2 m0 + m_minus) v / h^2`.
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
fn solve_shifted(a: &[f64], n: usize, s: Complex, r: &[Complex]) -> Result<Vec<Complex>, OrbitError> {
    let m = 2 * n;
    let mut big = vec![0.0; m * m];
    for i in 0..n {
        for j in 0..n {
            let d = if i == j { 1.0 } else { 0.0 };
            let re = s.0 * d - a[i * n + j];
            let im = s.1 * d;
            big[i * m + j] = re;
            big[i * m + n + j] = -im;
            big[(n + i) * m + j] = im;
            big[(n + i) * m + n + j] = re;
        }
    }
    let lin = |error| OrbitError::Linalg {
        context: "the first Lyapunov coefficient of the Neimark-Sacker point".into(),
        error,
    };
    let lu = Lu::factor(&big, m).map_err(lin)?;
    let mut rhs: Vec<f64> = r.iter().map(|c| c.0).chain(r.iter().map(|c| c.1)).collect();
    lu.solve(&mut rhs).map_err(lin)?;
    Ok((0..n).map(|i| (rhs[i], rhs[n + i])).collect())
}

/// The unit eigenvector of `a` for the eigenvalue closest to `target`, as complex entries.
fn eigenvector(a: &[f64], n: usize, target: Complex) -> Result<(Complex, Vec<Complex>), OrbitError> {
    let distance = |v: Complex| Some((v.0 - target.0).hypot(v.1 - target.1));
    let (value, re, im) = eigenpair_nearest(a, n, "the Neimark-Sacker pair", distance)?
        .ok_or_else(|| OrbitError::invalid("no multipliers"))?;
    Ok((value, re.into_iter().zip(im).collect()))
}

/// `d`, the real part of the critical normal form coefficient, at the fixed point `y = (x,
/// params)` of `source` whose multipliers include the pair `e^(+-i theta)`, `cos theta =
/// kappa`.
pub fn ns_lyapunov_coefficient<S: ShootingJacobian + ?Sized>(
    source: &mut S,
    y: &[f64],
    kappa: f64,
) -> Result<f64, OrbitError> {
    let n = source.state_dim();
    let m1 = y.len();
    let phi = monodromy(&source.shooting(y, false)?.1, n, m1);
    let sin = (1.0 - kappa * kappa).max(0.0).sqrt();
    let (lambda, q) = eigenvector(&phi, n, (kappa, sin))?;
    let r = lambda.0.hypot(lambda.1);
    let e = (lambda.0 / r, (lambda.1 / r).abs());
    let (_, p0) = eigenvector(&transpose(&phi, n), n, conj(e))?;
    // q with a positive imaginary-part eigenvalue; <p, q> = 1.
    let q: Vec<Complex> = if lambda.1 >= 0.0 {
        q
    } else {
        q.into_iter().map(conj).collect()
    };
    let s = inner(&p0, &q);
    let inv_conj_s = {
        let cs = conj(s);
        let d = cs.0 * cs.0 + cs.1 * cs.1;
        (cs.0 / d, -cs.1 / d)
    };
    let p: Vec<Complex> = p0.iter().map(|&pi| mul(pi, inv_conj_s)).collect();
    let a: Vec<f64> = q.iter().map(|c| c.0).collect();
    let b: Vec<f64> = q.iter().map(|c| c.1).collect();
    let scale = 1.0 + y[..n].iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    let h = 1e-3 * scale;
    let mut shifted = |dir: &[f64], sign: f64| -> Result<Vec<f64>, OrbitError> {
        let mut yk = y.to_vec();
        for (yi, d) in yk.iter_mut().zip(dir) {
            *yi += sign * h * d;
        }
        Ok(monodromy(&source.shooting(&yk, false)?.1, n, m1))
    };
    let (pa, ma, pb, mb) = (
        shifted(&a, 1.0)?,
        shifted(&a, -1.0)?,
        shifted(&b, 1.0)?,
        shifted(&b, -1.0)?,
    );
    let da = Differences {
        plus: &pa,
        zero: &phi,
        minus: &ma,
        h,
    };
    let db = Differences {
        plus: &pb,
        zero: &phi,
        minus: &mb,
        h,
    };
    let add = |u: &[f64], v: &[f64], k: f64| -> Vec<f64> { u.iter().zip(v).map(|(x, z)| x + k * z).collect() };
    let (b_aa, b_bb, b_ab) = (da.first(&a), db.first(&b), da.first(&b));
    // C(q, q, conj q).
    let c_re = add(&da.second(&a), &db.second(&a), 1.0);
    let c_im = add(&da.second(&b), &db.second(&b), 1.0);
    // 2 B(q, (I - A)^-1 B(q, conj q)).
    let w: Vec<Complex> = solve_shifted(
        &phi,
        n,
        (1.0, 0.0),
        &add(&b_aa, &b_bb, 1.0).into_iter().map(|v| (v, 0.0)).collect::<Vec<_>>(),
    )?;
    let wr: Vec<f64> = w.iter().map(|c| c.0).collect();
    let (bqw_re, bqw_im) = (da.first(&wr), db.first(&wr));
    // B(conj q, (e^(2 i theta) I - A)^-1 B(q, q)).
    let bqq: Vec<Complex> = (0..n).map(|i| (b_aa[i] - b_bb[i], 2.0 * b_ab[i])).collect();
    let z = solve_shifted(&phi, n, mul(e, e), &bqq)?;
    let zr: Vec<f64> = z.iter().map(|c| c.0).collect();
    let zi: Vec<f64> = z.iter().map(|c| c.1).collect();
    let bz_re = add(&da.first(&zr), &db.first(&zi), 1.0);
    let bz_im = add(&da.first(&zi), &db.first(&zr), -1.0);
    let total: Vec<Complex> = (0..n)
        .map(|i| {
            (
                c_re[i] + 2.0 * bqw_re[i] + bz_re[i],
                c_im[i] + 2.0 * bqw_im[i] + bz_im[i],
            )
        })
        .collect();
    let pt = inner(&p, &total);
    let c1 = mul(conj(e), pt);
    Ok(0.5 * c1.0)
}
