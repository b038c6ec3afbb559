//! The first Lyapunov coefficient of a Hopf point: whether the cycle born there is stable.
//!
//! At an equilibrium `x` with `J q = i omega q`, `J^T p = -i omega p`, `|q| = 1`, `<p, q> = 1`,
//! and `B = D^2 rhs(x)`, `C = D^3 rhs(x)` (Kuznetsov, *Elements of Applied Bifurcation Theory*,
//! 3rd ed., eq. (3.20) and sec. 8.7.2),
//!
//! ```text
//!     l1 = 1/(2 omega) Re[ <p, C(q, q, conj q)> - 2 <p, B(q, J^-1 B(q, conj q))>
//!                          + <p, B(conj q, (2 i omega I - J)^-1 B(q, q))> ],
//! ```
//!
//! the bracket of [`crate::normal_form`] with `s1 = 0`, `s2 = 2 i omega`; `B` and `C` are
//! differences of the analytic Jacobian at `x +- h Re q`, `x +- h Im q` (`h = 1e-4 (1 + |x|)`:
//! second differences, error `O(h^2)` from truncation and `O(eps / h^2) ~ 1e-8` relative from
//! rounding). `l1 < 0`: the Hopf bifurcation is supercritical (a stable cycle on the side where
//! the equilibrium is unstable); `l1 > 0`: subcritical.
//!
//! The value depends on the normalization of `q` (its sign does not): with `|q| = 1`, the normal
//! form `x' = mu x - y + s x r^2`, `y' = x + mu y + s y r^2` has `q = (1, -i)/sqrt 2`, the
//! complex coordinate `z = <p, (x, y)>` with `r^2 = 2 |z|^2`, so `z' = (mu + i) z + 2 s z |z|^2`
//! and `l1 = 2 s`.

use super::augmented::JacobianAt;
use super::problem::SteadyProblem;
use crate::linalg::c64;

/// Below this `|l1|` the sign is within the error of the differences: a degenerate Hopf point
/// (a generalized Hopf point, or a centre such as an undamped oscillator's) as far as the
/// computation can tell.
pub const DEGENERATE_L1: f64 = 1e-8;

/// `"supercritical"` (`l1 < 0`), `"subcritical"` (`l1 > 0`), or `"degenerate"` (see
/// [`DEGENERATE_L1`]).
pub fn criticality(l1: f64) -> &'static str {
    if l1.abs() <= DEGENERATE_L1 {
        "degenerate"
    } else if l1 < 0.0 {
        "supercritical"
    } else {
        "subcritical"
    }
}
use crate::normal_form::{Shifted, critical_pair, cubic_bracket};
use sleigh_generated::Model;

/// `l1` at the Hopf point `y = (x, p)` with frequency near `omega`. Fails (with a message) where
/// the formula breaks down: `J` singular (a Bogdanov-Takens point) or `2 i omega` an eigenvalue.
pub fn first_lyapunov_coefficient<M: Model + ?Sized>(
    problem: &mut SteadyProblem<M>,
    y: &[f64],
    omega: f64,
) -> Result<f64, String> {
    let (x, p) = y.split_at(y.len() - 1);
    let mut jacobian = |x: &[f64]| {
        let mut z = x.to_vec();
        z.extend_from_slice(p);
        problem.jacobian(&z).map_err(|e| e.to_string())
    };
    lyapunov_of(&mut jacobian, x, omega)
}

/// `l1` at the Hopf point `x` of the vector field whose Jacobian at a state is `jacobian(state)`
/// (its parameters fixed), as [`first_lyapunov_coefficient`].
pub fn lyapunov_of(jacobian: &mut JacobianAt, x: &[f64], omega: f64) -> Result<f64, String> {
    let n = x.len();
    let jac = jacobian(x)?;
    let pair = critical_pair(&jac, n, c64::new(0.0, omega)).map_err(|e| format!("critical eigenvectors: {e}"))?;
    let omega = pair.lambda.im;
    if omega.is_nan() || omega <= 0.0 {
        return Err("the critical pair is real (omega = 0): a Bogdanov-Takens point, l1 is undefined".into());
    }
    let scale = 1.0 + x.iter().fold(0.0, |a: f64, v| a.max(v.abs()));
    let h = 1e-4 * scale;
    let mut at = |part: fn(&c64) -> f64, sign: f64| -> Result<Vec<f64>, String> {
        let shifted: Vec<f64> = x.iter().zip(&pair.q).map(|(s, c)| s + sign * h * part(c)).collect();
        jacobian(&shifted)
    };
    let (plus_a, minus_a) = (at(|c| c.re, 1.0)?, at(|c| c.re, -1.0)?);
    let (plus_b, minus_b) = (at(|c| c.im, 1.0)?, at(|c| c.im, -1.0)?);
    let matrices = Shifted {
        zero: &jac,
        plus_a: &plus_a,
        minus_a: &minus_a,
        plus_b: &plus_b,
        minus_b: &minus_b,
        h,
    };
    let bracket = cubic_bracket(&matrices, &pair, c64::ZERO, c64::new(0.0, 2.0 * omega))
        .map_err(|e| format!("the normal form is degenerate here (J or 2 i omega I - J singular: {e})"))?;
    Ok(bracket.re / (2.0 * omega))
}
