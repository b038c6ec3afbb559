//! Branch switching at a flip (PD) onto the branch of period-doubled orbits.
//!
//! At a flip of the `K T` map `P` at `(x*, p*)`, `Phi` has the eigenvalue `-1` with eigenvector
//! `v`. For the doubled map `P^2` (over `2 K T`) the point is a pitchfork: `P^2(x) - x` has the
//! two-dimensional null space spanned by the primary branch's tangent and `(v, 0)`, and the
//! new branch leaves along `(v, 0)`: `x = x* + eps v + O(eps^2)`, `p = p* + O(eps^2)`. It is
//! reached by Newton on the square system
//!
//! ```text
//!     P^2(x; p) - x = 0,        v . (x - x*) = eps,
//! ```
//!
//! in `(x, p)`, started at `(x* + eps v, p*)` (the pseudo-arclength corrector along the new
//! branch's direction, regular for small `eps != 0`). The result is accepted when it is not a
//! fixed point of `P` itself (`|P(x) - x| > 1e3 x` Newton's tolerance), i.e. when it is a
//! genuine `2 K T` orbit; otherwise `eps` is tried larger (up to three times, by 4 each).

use super::bifurcation::{OrbitSpecialKind, closest_multiplier};
use super::branch::{OrbitBranch, OrbitContinuationOptions, OrbitSpecialPoint, continue_orbit_from};
use super::error::OrbitError;
use super::floquet::squares;
use super::options::OrbitOptions;
use super::problem::OrbitProblem;
use super::stroboscopic::Stroboscopic;
use crate::continuation::corrector::correct;
use crate::linalg::dense;
use crate::linalg::eigen;
use crate::newton::NewtonOptions;
use crate::parameter::parameter_index;
use sleigh_generated::Model;

/// A start on the period-doubled branch.
#[derive(Clone, Debug, PartialEq)]
pub struct DoubledStart {
    /// The orbit's state at the section time.
    pub state0: Vec<f64>,
    /// The parameter value there.
    pub param: f64,
    /// `2 K`.
    pub periods: usize,
    /// The displacement `eps` along the flip eigenvector that was used.
    pub epsilon: f64,
    /// `|P(x) - x|_inf` over the original `K` periods (large: not a primary orbit).
    pub distance_from_primary: f64,
    /// Newton iterations of the shooting on the doubled map.
    pub newton_iterations: usize,
}

/// The real eigenvector of the multiplier closest to `-1`.
pub(crate) fn flip_vector(phi: &[f64], n: usize) -> Result<Vec<f64>, OrbitError> {
    let evd = eigen(phi, n).map_err(|error| OrbitError::Linalg {
        context: "the flip eigenvector".into(),
        error,
    })?;
    let (k, _) = evd
        .values
        .iter()
        .enumerate()
        .map(|(k, m)| (k, (m + 1.0).norm()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or_else(|| OrbitError::invalid("no multipliers"))?;
    let v = &evd.vectors[k];
    let re: Vec<f64> = v.iter().map(|c| c.re).collect();
    let im: Vec<f64> = v.iter().map(|c| c.im).collect();
    let pick = if re.iter().map(|x| x * x).sum::<f64>() >= im.iter().map(|x| x * x).sum::<f64>() {
        re
    } else {
        im
    };
    let norm = dense::norm(&pick);
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(OrbitError::invalid("the flip eigenvector vanished"));
    }
    Ok(pick.into_iter().map(|x| x / norm).collect())
}

/// Switch from the flip `(state0, param_value)` of the `K T` branch in `param` (with the orbit
/// settings `options`, `K = options.periods`) to the `2 K T` branch. `epsilon` is the initial
/// displacement along the flip eigenvector (e.g. `1e-3 (1 + |x|)`).
pub fn switch_at_flip<M: Model + ?Sized>(
    model: &mut M,
    state0: &[f64],
    param_value: f64,
    param: &str,
    options: &OrbitOptions,
    epsilon: f64,
) -> Result<DoubledStart, OrbitError> {
    let k = parameter_index(&*model, param)?;
    let saved = model.params().to_vec();
    let result = switch(model, state0, param_value, k, options, epsilon);
    model.set_params(&saved);
    result
}

fn switch<M: Model + ?Sized>(
    model: &mut M,
    state0: &[f64],
    p0: f64,
    k: usize,
    options: &OrbitOptions,
    epsilon: f64,
) -> Result<DoubledStart, OrbitError> {
    let n = model.dim();
    if state0.len() != n || !state0.iter().all(|v| v.is_finite()) || !p0.is_finite() {
        return Err(OrbitError::invalid(
            "the flip point must be a finite state of the model's size",
        ));
    }
    if !(epsilon.is_finite() && epsilon > 0.0) {
        return Err(OrbitError::invalid("the switching displacement must be positive"));
    }
    model.set_param(k, p0);
    let mut single = Stroboscopic::new(&*model, options)?;
    let eval = single.map_with_variations(&*model, state0, None)?;
    let fl = super::floquet::floquet(
        &eval.monodromy,
        n,
        eval.liouville_defect,
        eval.trace_integral,
        f64::INFINITY,
        f64::INFINITY,
    )?;
    let near = closest_multiplier(&fl.multipliers, -1.0).map_or(f64::INFINITY, |m| m.1);
    if near > 1e-3 {
        return Err(OrbitError::Switching {
            message: format!("no multiplier near -1 at the given point (closest at distance {near:.2e}): not a flip"),
        });
    }
    let v = flip_vector(&eval.monodromy, n)?;
    let doubled = options.clone().with_periods(2 * options.periods);
    let newton = NewtonOptions {
        max_iterations: 30,
        residual_tol: options.newton.residual_tol,
        step_tol: options.newton.step_tol,
        damped: true,
        max_backtracks: 20,
    };
    let tol = options.newton.residual_tol.max(1e-12);
    let mut eps = epsilon;
    let mut last_failure = String::new();
    for _ in 0..4 {
        for sign in [1.0, -1.0] {
            let e = sign * eps;
            let mut y: Vec<f64> = state0.iter().zip(&v).map(|(x, vi)| x + e * vi).collect();
            y.push(p0);
            let mut c = v.clone();
            c.push(0.0);
            let level: f64 = state0.iter().zip(&v).map(|(x, vi)| x * vi).sum::<f64>() + e;
            let attempt = {
                let mut problem = OrbitProblem::new(&mut *model, k, &doubled)?.with_engine_tests(false);
                correct(&mut problem, &y, &c, level, &newton)
            };
            match attempt {
                Ok(sol) => {
                    model.set_param(k, sol.x[n]);
                    let image = single.map(&*model, &sol.x[..n])?;
                    let distance = image
                        .iter()
                        .zip(&sol.x[..n])
                        .fold(0.0, |a: f64, (p, q)| a.max((p - q).abs()));
                    if distance > 1e3 * tol {
                        return Ok(DoubledStart {
                            state0: sol.x[..n].to_vec(),
                            param: sol.x[n],
                            periods: doubled.periods,
                            epsilon: e,
                            distance_from_primary: distance,
                            newton_iterations: sol.iterations,
                        });
                    }
                    last_failure = format!("eps = {e:e} fell back onto the primary orbit");
                }
                Err(err) => last_failure = format!("eps = {e:e}: {err}"),
            }
        }
        eps *= 4.0;
    }
    Err(OrbitError::Switching {
        message: format!("no period-doubled orbit found near the flip ({last_failure})"),
    })
}

/// Switch at the PD point `pd` of `branch` and continue the period-doubled branch in the same
/// parameter (with `options`, whose `orbit.periods` is doubled).
pub fn continue_period_doubled<M: Model + ?Sized>(
    model: &mut M,
    branch: &OrbitBranch,
    pd: &OrbitSpecialPoint,
    options: &OrbitContinuationOptions,
    epsilon: f64,
) -> Result<(DoubledStart, OrbitBranch), OrbitError> {
    let start = switch_at_flip(model, &pd.state0, pd.param, &branch.param_name, &options.orbit, epsilon)?;
    let mut doubled = options.clone();
    doubled.orbit = options.orbit.clone().with_periods(start.periods);
    let saved = model.params().to_vec();
    model.set_param(branch.param_index, start.param);
    let result = continue_orbit_from(model, &start.state0, &branch.param_name, &doubled);
    model.set_params(&saved);
    let mut result = result?;
    for s in result.special_points.iter_mut() {
        if s.kind == OrbitSpecialKind::BP && is_the_flip(s, pd) {
            *s = birth_point(s, pd);
        }
    }
    Ok((start, result))
}

/// Whether a branch point of the doubled branch is the flip it was born at: the doubled branch
/// passes through it (a pitchfork of `P^2`, singular, where the arclength location stalls
/// within about 1e-6 of it on the sleigh).
fn is_the_flip(bp: &OrbitSpecialPoint, pd: &OrbitSpecialPoint) -> bool {
    let near = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * (1.0 + b.abs());
    near(bp.param, pd.param, 1e-5) && bp.state0.iter().zip(&pd.state0).all(|(a, b)| near(*a, *b, 1e-4))
}

/// The branch point at the flip, as the flip located on the primary branch: its state and
/// parameter, and the multipliers of `P^2` there (the squares of those of `P`).
fn birth_point(bp: &OrbitSpecialPoint, pd: &OrbitSpecialPoint) -> OrbitSpecialPoint {
    let multipliers = squares(&pd.multipliers);
    OrbitSpecialPoint {
        kind: OrbitSpecialKind::BP,
        param: pd.param,
        state0: pd.state0.clone(),
        stable: multipliers.iter().all(|m| m.norm() < 1.0),
        multipliers,
        located: pd.located,
        polish_shift: None,
        note: Some(format!(
            "the flip of the primary branch where this branch is born (a pitchfork of the doubled map, singular \
             there): the PD point as located on the primary branch (the search on this branch stopped {:.1e} away)",
            (bp.param - pd.param).abs()
        )),
        ..bp.clone()
    }
}
