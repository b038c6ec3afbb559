//! Location of a special point between two consecutive orbits of a branch.
//!
//! Given corrected points `y_a`, `y_b` (with unit tangent `t_a` at `y_a`) between which a test
//! function `psi` of [`super::bifurcation`] changes sign:
//!
//! - LP and PD: an estimate on the cubic Hermite interpolant of the step (through `y_a`, `y_b`
//!   with the unit tangents `t_a`, `t_b` scaled by the chord `L = |y_b - y_a|`), at a fold where
//!   its parameter component turns (a root of the quadratic `dp/dsigma`), at a flip at the
//!   secant zero `theta = e_a / (e_a - e_b)` of `psi_PD`, starts Newton on the square minimally
//!   augmented system `[H; g] = 0` in `(x, p)` ([`super::extended`]). The chord's midpoint is
//!   off the branch by `O(L^2)` curvature, the Hermite point by `O(L^4)`: on a long step over a
//!   fold (the continuation takes steps of 2 in arclength on the sleigh) only the latter is
//!   close enough for Newton, and close enough that correcting it onto the branch first (as
//!   the system solves `H = 0` anyway) saves nothing. Newton converges quadratically to the
//!   bifurcation (to the accuracy of the map itself, about `1e-12` in the parameter here). The
//!   result must lie near the segment `[y_a, y_b]` (projection fraction in `[-0.5, 1.5]`,
//!   distance below `|y_b - y_a|`), otherwise it belongs to another point and the arclength
//!   method below is used instead.
//! - NS: the Hermite point at the secant zero of `psi_NS` starts Newton on the extended system
//!   of [`super::neimark_sacker`] in `(x, p, cos theta)`.
//! - BP, and the fallback: the root of `psi(s)` on the pseudo-arclength
//!   `t_a . (y - y_a) = s` by the Illinois method ([`crate::newton::illinois`]), each trial
//!   point corrected onto the branch (a genuine orbit, whatever the tolerance) from the linear
//!   interpolation of the two already corrected points that bracket it (closer than the
//!   tangent predictor, so each trial costs one or two Newton iterations), to `tol` in `s`;
//!   since `|dp/ds| <= 1`, the parameter is located at least as well.

use super::bifurcation::test_values;
use super::error::OrbitError;
use super::extended::{ExtendedKind, refine_special};
use super::neimark_sacker::refine_neimark_sacker;
use super::problem::OrbitProblem;
use crate::continuation::corrector::correct;
use crate::newton::{NewtonOptions, illinois};
use sleigh_generated::Model;

/// A located special point.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// The located point `(x, p)` on the branch.
    pub y: Vec<f64>,
    /// Position along the segment: `(y - y_a) . (y_b - y_a) / |y_b - y_a|^2`.
    pub fraction: f64,
    /// The test function (or `g` of the extended system) at the point.
    pub test_value: f64,
    /// The location met its tolerance.
    pub converged: bool,
    /// Map evaluations (variational runs) spent.
    pub evaluations: usize,
    /// For the extended system: `|dp|` of its last Newton step.
    pub last_param_step: Option<f64>,
    /// How it was located, or why the location is less accurate than asked.
    pub note: String,
}

fn fraction(y: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    let d: Vec<f64> = b.iter().zip(a).map(|(p, q)| p - q).collect();
    let dd: f64 = d.iter().map(|v| v * v).sum();
    if dd.is_nan() || dd <= 0.0 {
        return (0.0, 0.0);
    }
    let theta: f64 = y.iter().zip(a).zip(&d).map(|((p, q), di)| (p - q) * di).sum::<f64>() / dd;
    let dist2: f64 = y
        .iter()
        .zip(a)
        .zip(&d)
        .map(|((p, q), di)| (p - q - theta * di).powi(2))
        .sum();
    (theta, (dist2 / dd).sqrt())
}

/// The cubic Hermite interpolant of a step from `a` (unit tangent `t_a`) to `b` (`t_b`), with
/// the tangents scaled by the chord length, at `sigma` in `[0, 1]`.
pub(crate) fn hermite(a: &[f64], t_a: &[f64], b: &[f64], t_b: &[f64], sigma: f64) -> Vec<f64> {
    let chord = a.iter().zip(b).map(|(p, q)| (q - p) * (q - p)).sum::<f64>().sqrt();
    let (s2, s3) = (sigma * sigma, sigma * sigma * sigma);
    let (h00, h10, h01, h11) = (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + sigma,
        3.0 * s2 - 2.0 * s3,
        s3 - s2,
    );
    (0..a.len())
        .map(|i| h00 * a[i] + h10 * chord * t_a[i] + h01 * b[i] + h11 * chord * t_b[i])
        .collect()
}

/// Where the component `p` of the Hermite interpolant turns (`dp/dsigma = 0`) in `[0, 1]`: the
/// root of a quadratic; the secant zero of the tangent components if it has none there.
fn hermite_turn(a: &[f64], t_a: &[f64], b: &[f64], t_b: &[f64], p: usize) -> f64 {
    let chord = a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum::<f64>().sqrt();
    let (ta, tb, dp) = (chord * t_a[p], chord * t_b[p], a[p] - b[p]);
    // dp/dsigma = q2 sigma^2 + q1 sigma + q0.
    let (q2, q1, q0) = (6.0 * dp + 3.0 * (ta + tb), -6.0 * dp - 4.0 * ta - 2.0 * tb, ta);
    let secant = secant_zero(ta, tb);
    let disc = q1 * q1 - 4.0 * q2 * q0;
    if q2.abs() <= 1e-14 * (q1.abs() + q0.abs()) || disc < 0.0 {
        return if q1 != 0.0 && (0.0..=1.0).contains(&(-q0 / q1)) {
            -q0 / q1
        } else {
            secant
        };
    }
    // The root nearer the secant estimate, computed without cancellation.
    let w = -0.5 * (q1 + q1.signum() * disc.sqrt());
    [w / q2, if w != 0.0 { q0 / w } else { f64::NAN }]
        .into_iter()
        .filter(|r| (0.0..=1.0).contains(r))
        .min_by(|x, y| (x - secant).abs().total_cmp(&(y - secant).abs()))
        .unwrap_or(secant)
}

/// Where the component `p` of the Hermite interpolant takes the value `level`, given that it
/// lies between `a[p]` and `b[p]`: bisection on the cubic (no evaluations of the problem).
pub(crate) fn hermite_level(a: &[f64], t_a: &[f64], b: &[f64], t_b: &[f64], p: usize, level: f64) -> f64 {
    let value = |sigma: f64| hermite(a, t_a, b, t_b, sigma)[p] - level;
    let (mut lo, mut hi) = (0.0, 1.0);
    let below = value(lo) < 0.0;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (value(mid) < 0.0) == below {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Where the secant through `(0, psi_a)` and `(1, psi_b)` vanishes, in `[0, 1]`.
fn secant_zero(psi_a: f64, psi_b: f64) -> f64 {
    if psi_a != psi_b {
        (psi_a / (psi_a - psi_b)).clamp(0.0, 1.0)
    } else {
        0.5
    }
}

/// LP or PD between `a` (tangent `t_a`) and `b` (tangent `t_b`) by the extended system from
/// the estimate of the module doc (`psi_a`, `psi_b`: `psi_PD` at the ends, for a flip).
#[allow(clippy::too_many_arguments)]
pub fn locate_extended<M: Model + ?Sized>(
    problem: &mut OrbitProblem<'_, M>,
    a: &[f64],
    t_a: &[f64],
    b: &[f64],
    t_b: &[f64],
    psi_a: f64,
    psi_b: f64,
    kind: ExtendedKind,
) -> Result<Located, OrbitError> {
    let theta = match kind {
        ExtendedKind::LP => hermite_turn(a, t_a, b, t_b, a.len() - 1),
        ExtendedKind::PD => secant_zero(psi_a, psi_b),
    };
    let before = problem.evaluations;
    let start = hermite(a, t_a, b, t_b, theta);
    let refined = refine_special(problem, &start, kind, f64::INFINITY)?;
    let frac = within_step(&refined.y, a, b)?;
    Ok(Located {
        fraction: frac,
        test_value: refined.g,
        converged: true,
        evaluations: problem.evaluations - before,
        last_param_step: Some(refined.last_param_step),
        note: format!(
            "minimally augmented system from the Hermite estimate: {} Newton iterations, last parameter step {:.1e}",
            refined.iterations, refined.last_param_step
        ),
        y: refined.y,
    })
}

/// An NS point between `a` (tangent `t_a`) and `b` (tangent `t_b`), where `psi_NS` goes from
/// `psi_a` to `psi_b`, by the extended system of [`neimark_sacker`](crate::periodic::refine_neimark_sacker) from the Hermite
/// point at the secant zero of the test.
#[allow(clippy::too_many_arguments)]
pub fn locate_neimark_sacker<M: Model + ?Sized>(
    problem: &mut OrbitProblem<'_, M>,
    a: &[f64],
    t_a: &[f64],
    b: &[f64],
    t_b: &[f64],
    psi_a: f64,
    psi_b: f64,
) -> Result<Located, OrbitError> {
    let theta = secant_zero(psi_a, psi_b);
    let before = problem.evaluations;
    let start = hermite(a, t_a, b, t_b, theta);
    let ns = refine_neimark_sacker(problem, &start, f64::INFINITY)?;
    let frac = within_step(&ns.y, a, b)?;
    Ok(Located {
        fraction: frac,
        test_value: 0.0,
        converged: true,
        evaluations: problem.evaluations - before,
        last_param_step: Some(ns.last_param_step),
        note: format!(
            "Neimark-Sacker system from the Hermite estimate: {} Newton iterations, last parameter step {:.1e}; \
             critical pair exp(+-i theta), theta = {:.10} rad",
            ns.iterations,
            ns.last_param_step,
            ns.kappa.acos()
        ),
        y: ns.y,
    })
}

/// The position of `y` along the step from `a` to `b`, or an error when an extended system
/// converged to a point that belongs to another step.
pub(super) fn within_step(y: &[f64], a: &[f64], b: &[f64]) -> Result<f64, OrbitError> {
    let (frac, dist) = fraction(y, a, b);
    if !(-0.5..=1.5).contains(&frac) || dist > 1.0 {
        return Err(OrbitError::invalid(format!(
            "the extended system converged outside the step (fraction {frac:.2}, distance {dist:.2} step lengths)"
        )));
    }
    Ok(frac)
}

/// The zero of test function `which` (0 LP, 1 PD, 2 NS) between `a` (tangent `t_a`) and `b`
/// on the pseudo-arclength, by the Illinois method with re-correction.
#[allow(clippy::too_many_arguments)]
pub fn locate_on_arclength<M: Model + ?Sized>(
    problem: &mut OrbitProblem<'_, M>,
    a: &[f64],
    t_a: &[f64],
    b: &[f64],
    psi_a: f64,
    psi_b: f64,
    which: usize,
    tol: f64,
    max_evaluations: usize,
    corrector: &NewtonOptions,
) -> Located {
    let multiplier_test = |problem: &mut OrbitProblem<'_, M>, y: &[f64]| -> Result<f64, String> {
        let fl = problem.floquet_at(y).map_err(|e| e.to_string())?;
        Ok(test_values(&fl.multipliers)[which])
    };
    locate_zero_on_arclength(
        problem,
        a,
        t_a,
        b,
        (psi_a, psi_b),
        multiplier_test,
        tol,
        max_evaluations,
        corrector,
    )
}

/// The zero of any continuous function `test` of the orbit `y = (x, p)` (the multiplier tests,
/// a user's observable minus a value) between `a` and `b`, which it takes the values `psi` at,
/// on the pseudo-arclength `t_a . (y - a) = s` (`t_a` a unit vector along the branch at `a`: its
/// tangent, or the chord to `b`), by the Illinois method, every trial corrected onto the
/// branch before `test` sees it.
#[allow(clippy::too_many_arguments)]
pub fn locate_zero_on_arclength<M: Model + ?Sized>(
    problem: &mut OrbitProblem<'_, M>,
    a: &[f64],
    t_a: &[f64],
    b: &[f64],
    (psi_a, psi_b): (f64, f64),
    mut test: impl FnMut(&mut OrbitProblem<'_, M>, &[f64]) -> Result<f64, String>,
    tol: f64,
    max_evaluations: usize,
    corrector: &NewtonOptions,
) -> Located {
    let before = problem.evaluations;
    let level_a: f64 = t_a.iter().zip(a).map(|(t, y)| t * y).sum();
    let s_b: f64 = t_a.iter().zip(b).map(|(t, y)| t * y).sum::<f64>() - level_a;
    // Corrected points (s, y), kept sorted by s, for warm starts.
    let mut known: Vec<(f64, Vec<f64>)> = vec![(0.0, a.to_vec()), (s_b, b.to_vec())];
    let root = illinois(
        |s: f64| -> Result<(f64, Vec<f64>), String> {
            let lower = known.iter().filter(|k| k.0 <= s).max_by(|x, y| x.0.total_cmp(&y.0));
            let upper = known.iter().filter(|k| k.0 >= s).min_by(|x, y| x.0.total_cmp(&y.0));
            let start: Vec<f64> = match (lower, upper) {
                (Some(l), Some(u)) if u.0 > l.0 => {
                    let w = (s - l.0) / (u.0 - l.0);
                    l.1.iter().zip(&u.1).map(|(p, q)| p + w * (q - p)).collect()
                }
                (Some(l), _) => l.1.clone(),
                (_, Some(u)) => u.1.clone(),
                _ => a.to_vec(),
            };
            let sol = correct(&mut *problem, &start, t_a, level_a + s, corrector).map_err(|e| e.to_string())?;
            let psi = test(&mut *problem, &sol.x)?;
            known.push((s, sol.x.clone()));
            Ok((psi, sol.x))
        },
        0.0,
        psi_a,
        s_b,
        psi_b,
        tol,
        max_evaluations,
    );
    let y = root
        .payload
        .unwrap_or_else(|| if root.s <= 0.5 * s_b { a.to_vec() } else { b.to_vec() });
    let (frac, _) = fraction(&y, a, b);
    let note = match (&root.failure, root.converged) {
        (Some(f), _) => format!("arclength location stopped: {f}"),
        (None, false) => format!(
            "arclength location did not meet the tolerance in {} trials",
            root.evaluations
        ),
        (None, true) => format!(
            "located on the arclength by the Illinois method in {} re-corrected trials (bracket {:.1e})",
            root.evaluations,
            (root.bracket.1 - root.bracket.0).abs()
        ),
    };
    Located {
        y,
        fraction: frac,
        test_value: root.value,
        converged: root.converged && root.failure.is_none(),
        evaluations: problem.evaluations - before,
        last_param_step: None,
        note,
    }
}
