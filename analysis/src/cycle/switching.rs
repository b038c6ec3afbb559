//! Branch switching at a period doubling (PD) of a cycle onto the cycles of twice the period.
//!
//! At a PD point `(x*, T*, p*)` a non-trivial multiplier is `-1`, with eigenvector `v`. Over
//! twice the period the point is a pitchfork: the cycle traversed twice solves the doubled
//! shooting equations too, and the new branch leaves it along `v`,
//! `x = x* + eps v + O(eps^2)`, `T = 2 T* + O(eps^2)`, `p = p* + O(eps^2)` (Kuznetsov, sec. 10.3).
//! It is reached as the forced flip is ([`switch_at_flip`](crate::periodic::switch_at_flip)): Newton on the doubled
//! shooting equations of [`super::problem`] (single shooting over `2 T`, the phase condition
//! through `x* + eps v`) bordered by `v . (x - x*) = eps`, in `(x, T, p)`, from
//! `(x* + eps v, 2 T*, p*)`. The result is accepted when it is not the primary cycle, i.e. when
//! the flow over half its period does not bring it back (`|phi_(T/2)(x) - x| > 1e3` Newton's
//! tolerance); otherwise `eps` is tried on the other side and then larger (by 4, up to three
//! times).

use super::branch::{CycleBranch, CycleContinuationOptions, CycleSpecialPoint, continue_cycle};
use super::options::CycleOptions;
use super::problem::CycleProblem;
use super::shooting::{Cycle, find_cycle};
use crate::continuation::corrector::correct;
use crate::periodic::bifurcation::closest_multiplier;
use crate::periodic::switching::flip_vector;
use crate::periodic::{OrbitError, OrbitSpecialKind, Stroboscopic};
use sleigh_generated::Model;

/// The cycle of twice the period born at the PD point `pd` of a branch in the parameter at
/// index `param`, from the displacement `epsilon` along the flip eigenvector. The model's
/// parameters are left as they were on entry.
pub fn switch_at_period_doubling<M: Model + ?Sized>(
    model: &mut M,
    pd: &CycleSpecialPoint,
    param: usize,
    options: &CycleOptions,
    epsilon: f64,
) -> Result<Cycle, OrbitError> {
    if pd.kind != OrbitSpecialKind::PD {
        return Err(OrbitError::invalid(format!(
            "a {} point is not a period doubling",
            pd.kind
        )));
    }
    if !(epsilon.is_finite() && epsilon > 0.0) || param >= model.params().len() {
        return Err(OrbitError::invalid(
            "the switching displacement must be positive and the parameter index in range",
        ));
    }
    let saved = model.params().to_vec();
    let result = switch(model, pd, param, options, epsilon);
    model.set_params(&saved);
    result
}

fn switch<M: Model + ?Sized>(
    model: &mut M,
    pd: &CycleSpecialPoint,
    param: usize,
    options: &CycleOptions,
    epsilon: f64,
) -> Result<Cycle, OrbitError> {
    let n = model.dim();
    let (x0, period, p0) = (&pd.point.state0, pd.point.period, pd.point.param);
    model.set_param(param, p0);
    let mut map = Stroboscopic::autonomous(&*model, &options.orbit, period)?;
    let eval = map.map_with_variations(&*model, x0, None)?;
    let near = closest_multiplier(&pd.point.multipliers, -1.0).map_or(f64::INFINITY, |m| m.1);
    if near > 1e-3 {
        return Err(OrbitError::Switching {
            message: format!("no multiplier near -1 at the PD point (closest at distance {near:.2e})"),
        });
    }
    let v = flip_vector(&eval.monodromy, n)?;
    let single = CycleOptions {
        segments: 1,
        ..options.clone()
    };
    let tol = options.orbit.newton.residual_tol.max(1e-12);
    let mut eps = epsilon;
    let mut last_failure = String::new();
    for _ in 0..4 {
        for sign in [1.0, -1.0] {
            let e = sign * eps;
            let x: Vec<f64> = x0.iter().zip(&v).map(|(a, b)| a + e * b).collect();
            let mut y = x.clone();
            y.extend([2.0 * period, p0]);
            let mut c = v.clone();
            c.extend([0.0, 0.0]);
            let level: f64 = x0.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>() + e;
            let attempt = {
                let mut problem = CycleProblem::new(&mut *model, param, &y[..n + 1], &single)?;
                correct(&mut problem, &y, &c, level, &options.orbit.newton)
            };
            let sol = match attempt {
                Ok(sol) => sol,
                Err(err) => {
                    last_failure = format!("eps = {e:e}: {err}");
                    continue;
                }
            };
            model.set_param(param, sol.x[n + 1]);
            map.set_span(sol.x[n] / 2.0)?;
            let half = map.map(&*model, &sol.x[..n])?;
            let distance = half
                .iter()
                .zip(&sol.x[..n])
                .fold(0.0, |a: f64, (p, q)| a.max((p - q).abs()));
            if distance > 1e3 * tol {
                // Converged already; this gives it its multipliers and diagnostics.
                return find_cycle(&*model, &sol.x[..n], Some(sol.x[n]), &single);
            }
            last_failure = format!("eps = {e:e} fell back onto the primary cycle");
        }
        eps *= 4.0;
    }
    Err(OrbitError::Switching {
        message: format!("no period-doubled cycle found near the PD point ({last_failure})"),
    })
}

/// Switch at the PD point `pd` and continue the doubled branch in the same parameter.
pub fn continue_period_doubled_cycle<M: Model + ?Sized>(
    model: &mut M,
    pd: &CycleSpecialPoint,
    param: usize,
    options: &CycleContinuationOptions,
    epsilon: f64,
) -> Result<(Cycle, CycleBranch), OrbitError> {
    let start = switch_at_period_doubling(model, pd, param, &options.cycle, epsilon)?;
    let single = CycleContinuationOptions {
        cycle: CycleOptions {
            segments: 1,
            ..options.cycle.clone()
        },
        ..options.clone()
    };
    let branch = continue_cycle(model, &start, param, &single)?;
    Ok((start, branch))
}
