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

use super::error::OrbitError;
use super::extended::{ShootingJacobian, monodromy};
use crate::linalg::c64;
use crate::normal_form::{Shifted, critical_pair, cubic_bracket};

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
    let lin = |error| OrbitError::Linalg {
        context: "the first Lyapunov coefficient of the Neimark-Sacker point".into(),
        error,
    };
    let pair = critical_pair(&phi, n, c64::new(kappa, sin)).map_err(lin)?;
    let e = pair.lambda / pair.lambda.norm();
    let a: Vec<f64> = pair.q.iter().map(|c| c.re).collect();
    let b: Vec<f64> = pair.q.iter().map(|c| c.im).collect();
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
    let matrices = Shifted {
        zero: &phi,
        plus_a: &pa,
        minus_a: &ma,
        plus_b: &pb,
        minus_b: &mb,
        h,
    };
    let bracket = cubic_bracket(&matrices, &pair, c64::ONE, e * e).map_err(lin)?;
    Ok(0.5 * (e.conj() * bracket).re)
}
