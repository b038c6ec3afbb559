//! Single shooting: Newton's method on `P(x) - x = 0`.
//!
//! With `P` the stroboscopic map over `K` forcing periods ([`super::stroboscopic`]), the
//! residual is `R(x) = P(x) - x` and its Jacobian `Phi(x) - I`, with `Phi` from the variational
//! equations on the steps of the state: the exact derivative of the numerical map for those
//! steps, so the iteration converges quadratically (`|R_(k+1)| ~ C |R_k|^2`) until the residual
//! reaches the integration noise. The iteration is Newton's with backtracking on `|R|_inf`
//! ([`crate::newton::solve()`]); the residual history is kept.
//!
//! `Phi - I` is singular exactly when a multiplier is 1 (a fold of the orbit family): there
//! Newton reports a singular Jacobian, and the orbit is found by continuation instead. The
//! residual where Newton stalls at a residual below `residual_tol max(1, |x|_inf)` (the noise floor of
//! the map) is accepted, so a fold state given as the guess (the end of a branch) is accepted
//! as it is.
//!
//! Each Newton evaluation integrates the variational equations once: a trial point of the line
//! search is integrated with them, and when it is accepted its monodromy is reused for the next
//! step (rather than integrating again), so a step costs one variational run.

use super::error::OrbitError;
use super::floquet::{Floquet, floquet};
use super::options::OrbitOptions;
use super::stroboscopic::{MapEval, Stroboscopic};
use crate::newton::{NewtonError, NewtonFailure, NewtonOptions, NewtonSolution, solve};
use sleigh_generated::Model;

/// A converged periodic orbit.
#[derive(Clone, Debug, PartialEq)]
pub struct Orbit {
    /// `xi(t0)` on the orbit.
    pub state0: Vec<f64>,
    /// Section time.
    pub t0: f64,
    /// The return time `K T = 2 pi K / Omega`.
    pub period: f64,
    /// `K`.
    pub periods: usize,
    /// The model's parameters when the orbit was computed.
    pub params: Vec<f64>,
    /// `dP/dx` at `state0`, row-major.
    pub monodromy: Vec<f64>,
    /// The Floquet multipliers of the monodromy, the stability verdict and the accuracy checks.
    pub floquet: Floquet,
    /// Newton iterations of the shooting.
    pub newton_iterations: usize,
    /// `|P(state0) - state0|_inf`.
    pub residual: f64,
    /// `|P(x_k) - x_k|_inf` at every Newton iterate, the guess first.
    pub residual_history: Vec<f64>,
    /// Shooting segments (1 for single shooting).
    pub segments: usize,
}

impl Orbit {
    /// Every Floquet multiplier strictly inside the unit circle.
    pub fn stable(&self) -> bool {
        self.floquet.stable
    }
}

/// Whether a failed Newton iteration stopped at an iterate that is already a root to the
/// accuracy of the map: singular, or with no step decreasing `|F|`, at a residual below
/// `residual_tol max(1, |x|_inf)`. `P(x) - x` is the difference of two numbers of the size of
/// `x`, each integrated to a relative tolerance, so its noise floor grows with `|x|_inf`; at a
/// fold `Phi - I` is singular and no step can go below it (an exact fold state of a fast gait,
/// `|x| ~ 130`, has `|P(x) - x| ~ 1e-10`). Away from folds the iteration goes on to the absolute
/// tolerance as before.
pub(crate) fn at_noise_floor(error: &NewtonError, newton: &NewtonOptions) -> bool {
    let scale = error.x.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    matches!(
        error.failure,
        NewtonFailure::SingularJacobian { .. } | NewtonFailure::NoDecrease { .. }
    ) && error.last_residual().is_some_and(|r| r <= newton.residual_tol * scale)
}

/// `Phi - I` into `out`.
pub(crate) fn minus_identity(phi: &[f64], n: usize, out: &mut [f64]) {
    out[..n * n].copy_from_slice(&phi[..n * n]);
    for i in 0..n {
        out[i * n + i] -= 1.0;
    }
}

/// The last variational evaluation, reused when Newton asks for the Jacobian at the point
/// whose residual it just accepted.
pub(crate) struct MapCache {
    pub eval: Option<MapEval>,
}

impl MapCache {
    pub fn new() -> Self {
        MapCache { eval: None }
    }

    /// The evaluation at `x` (bit-identical), from the cache or a new run.
    pub fn get<M: Model + ?Sized>(
        &mut self,
        strobe: &mut Stroboscopic,
        model: &M,
        x: &[f64],
        param: Option<usize>,
    ) -> Result<&MapEval, OrbitError> {
        let hit = self
            .eval
            .as_ref()
            .is_some_and(|e| e.x0 == x && (param.is_none() || e.dp.is_some()));
        if !hit {
            self.eval = None;
            self.eval = Some(strobe.map_with_variations(model, x, param)?);
        }
        // Filled just above when it was not already there.
        self.eval
            .as_ref()
            .ok_or_else(|| OrbitError::invalid("internal: map cache empty after evaluation"))
    }
}

/// The `K T`-periodic orbit of `model` near `guess`, by single shooting.
pub fn find_orbit<M: Model + ?Sized>(model: &M, guess: &[f64], options: &OrbitOptions) -> Result<Orbit, OrbitError> {
    let mut strobe = Stroboscopic::new(model, options)?;
    find_orbit_with(&mut strobe, model, guess, options)
}

/// [`find_orbit`] with a given map (and its integrator workspace).
pub fn find_orbit_with<M: Model + ?Sized>(
    strobe: &mut Stroboscopic,
    model: &M,
    guess: &[f64],
    options: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    let n = model.dim();
    if guess.len() != n {
        return Err(OrbitError::invalid(format!(
            "the guess has {} components, the model's state {n} ({})",
            guess.len(),
            model.info().state_names.join(", ")
        )));
    }
    let period = strobe.return_time(model)?;
    let mut cache = MapCache::new();
    let mut last_error: Option<OrbitError> = None;
    let result = solve(
        |x: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), String> {
            let e = match cache.get(strobe, model, x, None) {
                Ok(e) => e,
                Err(err) => {
                    let msg = err.to_string();
                    last_error = Some(err);
                    return Err(msg);
                }
            };
            for i in 0..n {
                f[i] = e.x1[i] - x[i];
            }
            if let Some(j) = jac {
                minus_identity(&e.monodromy, n, j);
            }
            Ok(())
        },
        guess,
        &options.newton,
    );
    let sol = match result {
        Ok(sol) => sol,
        Err(error) if at_noise_floor(&error, &options.newton) => NewtonSolution::accepted(error),
        Err(error) => {
            // An escape at the guess itself is clearer as such than as a Newton failure.
            if error.iterations == 0
                && let Some(e @ OrbitError::Escaped { .. }) = last_error
            {
                return Err(e);
            }
            return Err(OrbitError::Newton {
                context: format!(
                    "single shooting over {} forcing period(s) from {guess:?}",
                    strobe.periods()
                ),
                error,
            });
        }
    };
    let eval = cache.get(strobe, model, &sol.x, None)?;
    let fl = floquet(
        &eval.monodromy,
        n,
        eval.liouville_defect,
        eval.trace_integral,
        options.spread_limit,
        options.liouville_limit,
    )?;
    Ok(Orbit {
        state0: sol.x.clone(),
        t0: strobe.t0(),
        period,
        periods: strobe.periods(),
        params: model.params().to_vec(),
        monodromy: eval.monodromy.clone(),
        floquet: fl,
        newton_iterations: sol.iterations,
        residual: sol.residual_norm,
        residual_history: sol.history,
        segments: 1,
    })
}
