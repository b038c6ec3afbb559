//! The Newton iteration with optional backtracking.

use super::error::{NewtonError, NewtonFailure};
use super::options::NewtonOptions;
use super::solution::NewtonSolution;
use crate::linalg::Lu;
use std::fmt::Display;

/// Sufficient-decrease constant of the backtracking (Armijo) test.
const ARMIJO: f64 = 1e-4;

/// Below `lambda = 2^-60` a damped step no longer changes `x` in floating point.
const MAX_BACKTRACKS: usize = 60;

fn max_norm(v: &[f64]) -> f64 {
    // NaN-propagating: a NaN entry makes the norm NaN, which every test below rejects.
    v.iter().fold(0.0, |m: f64, x| {
        if x.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(x.abs())
        }
    })
}

/// Solve `F(x) = 0` for `F: R^n -> R^n` by Newton's method from `x0`.
///
/// `eval(x, f, jac)` must fill `f` with `F(x)` and, when `jac` is `Some`, the row-major `n x n`
/// Jacobian `dF/dx`; it returns `Err` when `F` cannot be evaluated at `x` (the message is kept).
/// Trial points of the line search are evaluated without the Jacobian.
///
/// Never panics, and takes at most `max_iterations` steps of at most 60 halvings each: every
/// failure (evaluation error, non-finite values, singular Jacobian, no decrease, iteration
/// limit) is a [`NewtonError`] carrying the last iterate and the history.
pub fn solve<F, E>(mut eval: F, x0: &[f64], options: &NewtonOptions) -> Result<NewtonSolution, NewtonError>
where
    F: FnMut(&[f64], &mut [f64], Option<&mut [f64]>) -> Result<(), E>,
    E: Display,
{
    let n = x0.len();
    let fail = |failure, x: &[f64], history: &[f64], iterations| NewtonError {
        failure,
        x: x.to_vec(),
        history: history.to_vec(),
        iterations,
    };
    if n == 0 {
        return Err(fail(
            NewtonFailure::InvalidInput {
                message: "no unknowns".into(),
            },
            x0,
            &[],
            0,
        ));
    }
    if !x0.iter().all(|v| v.is_finite()) {
        return Err(fail(
            NewtonFailure::InvalidInput {
                message: "initial guess is not finite".into(),
            },
            x0,
            &[],
            0,
        ));
    }
    let mut x = x0.to_vec();
    let mut f = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    let mut trial = vec![0.0; n];
    let mut f_trial = vec![0.0; n];
    let mut history = Vec::new();
    let mut step_norms = Vec::new();
    let mut damping = Vec::new();
    let mut rcond = 1.0;

    if let Err(e) = eval(&x, &mut f, Some(&mut jac)) {
        return Err(fail(
            NewtonFailure::Evaluation {
                iteration: 0,
                message: e.to_string(),
            },
            &x,
            &history,
            0,
        ));
    }
    let mut f_norm = max_norm(&f);
    if !f_norm.is_finite() {
        return Err(fail(
            NewtonFailure::NonFinite {
                iteration: 0,
                what: "residual",
            },
            &x,
            &history,
            0,
        ));
    }
    history.push(f_norm);
    let mut have_jacobian = true;
    let mut iterations = 0;

    loop {
        if f_norm <= options.residual_tol {
            break;
        }
        if iterations >= options.max_iterations {
            let failure = NewtonFailure::MaxIterations {
                iterations,
                residual_norm: f_norm,
            };
            return Err(fail(failure, &x, &history, iterations));
        }
        let k = iterations + 1;
        if !have_jacobian && let Err(e) = eval(&x, &mut f, Some(&mut jac)) {
            let failure = NewtonFailure::Evaluation {
                iteration: k,
                message: e.to_string(),
            };
            return Err(fail(failure, &x, &history, iterations));
        }
        // Factor fails only on sizes or non-finite entries; the sizes are right here.
        let factored = if jac.iter().all(|v| v.is_finite()) {
            Lu::factor(&jac, n).ok()
        } else {
            None
        };
        let Some(lu) = factored else {
            return Err(fail(
                NewtonFailure::NonFinite {
                    iteration: k,
                    what: "Jacobian",
                },
                &x,
                &history,
                iterations,
            ));
        };
        rcond = lu.rcond();
        let mut dx: Vec<f64> = f.iter().map(|v| -v).collect();
        if lu.solve(&mut dx).is_err() {
            let failure = NewtonFailure::SingularJacobian { iteration: k, rcond };
            return Err(fail(failure, &x, &history, iterations));
        }
        let dx_norm = max_norm(&dx);
        let mut lambda = 1.0;
        let mut backtracks = 0;
        let accepted_norm = loop {
            for i in 0..n {
                trial[i] = x[i] + lambda * dx[i];
            }
            let ok = eval(&trial, &mut f_trial, None);
            let t_norm = if ok.is_ok() { max_norm(&f_trial) } else { f64::NAN };
            let decreased = t_norm.is_finite() && t_norm <= (1.0 - ARMIJO * lambda) * f_norm;
            if t_norm.is_finite() && (!options.damped || decreased) {
                break t_norm;
            }
            if options.damped && backtracks < options.max_backtracks.min(MAX_BACKTRACKS) {
                lambda *= 0.5;
                backtracks += 1;
                continue;
            }
            let failure = match ok {
                Err(e) => NewtonFailure::Evaluation {
                    iteration: k,
                    message: e.to_string(),
                },
                Ok(()) if !t_norm.is_finite() => NewtonFailure::NonFinite {
                    iteration: k,
                    what: "residual",
                },
                Ok(()) => NewtonFailure::NoDecrease {
                    iteration: k,
                    residual_norm: f_norm,
                },
            };
            return Err(fail(failure, &x, &history, iterations));
        };
        std::mem::swap(&mut x, &mut trial);
        std::mem::swap(&mut f, &mut f_trial);
        f_norm = accepted_norm;
        history.push(f_norm);
        step_norms.push(dx_norm);
        damping.push(lambda);
        iterations = k;
        have_jacobian = false;
        if lambda == 1.0 && dx_norm <= options.step_tol * (1.0 + max_norm(&x)) {
            break;
        }
    }
    Ok(NewtonSolution {
        x,
        residual: f,
        residual_norm: f_norm,
        history,
        step_norms,
        damping,
        iterations,
        rcond,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rosen(x: &[f64], f: &mut [f64], j: Option<&mut [f64]>) -> Result<(), String> {
        // F = (10 (x1 - x0^2), 1 - x0): root (1, 1).
        f[0] = 10.0 * (x[1] - x[0] * x[0]);
        f[1] = 1.0 - x[0];
        if let Some(j) = j {
            j.copy_from_slice(&[-20.0 * x[0], 10.0, -1.0, 0.0]);
        }
        Ok(())
    }

    #[test]
    fn converges_quadratically() {
        let s = solve(rosen, &[-1.2, 1.0], &NewtonOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        assert!((s.x[0] - 1.0).abs() < 1e-14 && (s.x[1] - 1.0).abs() < 1e-14);
        assert_eq!(s.history.len(), s.iterations + 1);
    }

    #[test]
    fn singular_and_no_root() {
        // F = x^2 + 1 has no real root; at x = 0 the Jacobian vanishes.
        let f = |x: &[f64], f: &mut [f64], j: Option<&mut [f64]>| -> Result<(), String> {
            f[0] = x[0] * x[0] + 1.0;
            if let Some(j) = j {
                j[0] = 2.0 * x[0];
            }
            Ok(())
        };
        let e = solve(f, &[0.0], &NewtonOptions::default()).err();
        assert!(matches!(
            e.map(|e| e.failure),
            Some(NewtonFailure::SingularJacobian { iteration: 1, .. })
        ));
        let e = solve(f, &[0.5], &NewtonOptions::default()).err();
        assert!(e.is_some_and(|e| !e.to_string().is_empty()));
    }
}
