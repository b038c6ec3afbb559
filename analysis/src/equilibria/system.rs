//! The regular unfolded system of an equilibrium on the energy level `E = E0`, at fixed
//! parameters: unknowns `z = (xi, mu)`,
//!
//! ```text
//! F(xi, mu) = [ rhs(xi) + mu grad E(xi) ]      dF = [ J + mu Hess E   grad E ]
//!             [ E(xi) - E0              ]           [ grad E^T        0      ]
//! ```

use crate::linalg::dense::Work;
use sleigh_generated::Model;

/// Evaluate `F` (length `n + 1`) and, when asked, `dF` (row-major `(n + 1) x (n + 1)`).
/// The model must be in its conservative parts (autonomous: evaluated at `t = 0`).
pub fn level_system<M: Model + ?Sized>(
    model: &M,
    energy: f64,
    z: &[f64],
    f: &mut [f64],
    jac: Option<&mut [f64]>,
) -> Result<(), String> {
    let n = model.dim();
    if z.len() != n + 1 || f.len() != n + 1 || jac.as_ref().is_some_and(|j| j.len() != (n + 1) * (n + 1)) {
        return Err(format!("the level system has {} unknowns", n + 1));
    }
    let xi = &z[..n];
    let mu = z[n];
    // On the stack up to 8 x 8: this runs in every Newton step of thousands of starts.
    let mut grad = Work::<8>::filled(n, 0.0);
    model.energy_gradient(xi, &mut grad);
    let e = model.energy(xi);
    match jac {
        None => model.rhs(0.0, xi, &mut f[..n]),
        Some(jac) => {
            let mut j = Work::<64>::filled(n * n, 0.0);
            model.rhs_and_jacobian(0.0, xi, &mut f[..n], &mut j);
            let mut hess = Work::<64>::filled(n * n, 0.0);
            if mu != 0.0 {
                model.energy_hessian(xi, &mut hess);
            }
            let n1 = n + 1;
            for r in 0..n {
                for c in 0..n {
                    jac[r * n1 + c] = j[r * n + c] + mu * hess[r * n + c];
                }
                jac[r * n1 + n] = grad[r];
                jac[n * n1 + r] = grad[r];
            }
            jac[n * n1 + n] = 0.0;
        }
    }
    for r in 0..n {
        f[r] += mu * grad[r];
    }
    f[n] = e - energy;
    if f.iter().all(|v| v.is_finite()) && e.is_finite() {
        Ok(())
    } else {
        Err("the model is not finite here (singular mass matrix?)".into())
    }
}
