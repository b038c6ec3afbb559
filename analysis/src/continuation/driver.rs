//! The continuation driver: start, step control, range limits, events, both directions; the
//! one stepping loop of the crate (equilibria, orbits and bifurcation curves are problems it
//! runs, with the hooks of [`super::hooks`]).
//!
//! The arclength of a step is `t . (y_next - y)` along the tangent `t` of the earlier point:
//! the parametrization in which [`super::locate`] searches the step (it differs from the
//! requested `ds` by the predictor's curvature term, and at a landing on a bound).

use super::branch::{Branch, BranchEnd, BranchPoint, EndReason, SpecialKind, SpecialPoint};
use super::corrector::correct;
use super::error::ContinuationError;
use super::events::{TestKind, crossings};
use super::fold::refine_fold;
use super::hooks::ProblemLocation;
use super::locate::locate;
use super::options::{Bound, ContinuationOptions, Direction, RunEvent};
use super::point::{PointState, evaluate_point};
use super::predictor::curvature;
use super::problem::ContinuationProblem;
use super::step::step;
use super::tangent::initial_tangent;
use crate::linalg::dense;
use crate::newton::{NewtonError, NewtonOptions, NewtonSolution};

/// Follow the branch of `H(y) = 0` through (a point near) `y0`.
///
/// The start is first corrected at fixed parameter (damped Newton; if that fails, e.g. at a
/// fold, along the kernel direction of the Jacobian). Errors are returned only when the run
/// cannot start; afterwards every failure ends the side it happened on, with the points and
/// special points found so far and an [`EndReason`].
pub fn continue_branch<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    y0: &[f64],
    options: &ContinuationOptions,
) -> Result<Branch, ContinuationError> {
    trace(problem, y0, options, sides_in_turn)
}

/// [`continue_branch`] with the two sides traced at the same time, the backward one on
/// `spare` (the same problem on its own copy of the model) in a second thread; `spare` first
/// takes over the start's state ([`ContinuationProblem::adopt`]). Each side is a function of
/// the start alone, so the branch is the one [`continue_branch`] gives, bit for bit; what the
/// backward side recorded in its problem (stability records, evaluation counts) stays in
/// `spare`. A one-sided run does not use `spare`.
pub fn continue_branch_parallel<P: ContinuationProblem + Send>(
    problem: &mut P,
    spare: &mut P,
    y0: &[f64],
    options: &ContinuationOptions,
) -> Result<Branch, ContinuationError> {
    trace(problem, y0, options, |problem, start, sides, options, bounds, p| {
        if sides.len() < 2 {
            return sides_in_turn(problem, start, sides, options, bounds, p);
        }
        spare.adopt(problem);
        let (forward, backward) = std::thread::scope(|scope| {
            let backward = scope.spawn(|| run_side(spare, start.reversed(), options, bounds, p));
            let forward = run_side(problem, start.clone(), options, bounds, p);
            (
                forward,
                backward.join().unwrap_or_else(|e| std::panic::resume_unwind(e)),
            )
        });
        // As in turn: a closed loop makes the backward side redundant.
        let closed = forward.reason == EndReason::ClosedLoop;
        (Some(forward), (!closed).then_some(backward))
    })
}

/// The forward and the backward side of a run (`None`: not run).
type Sides = (Option<SideResult>, Option<SideResult>);

/// The sides of `sides` one after the other on `problem` (a closed loop ends the run).
fn sides_in_turn<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    start: &PointState,
    sides: &[Direction],
    options: &ContinuationOptions,
    bounds: &[Bound],
    p: usize,
) -> Sides {
    let mut forward = None;
    let mut backward = None;
    for &side in sides {
        let init = if side == Direction::Forward {
            start.clone()
        } else {
            start.reversed()
        };
        let result = run_side(problem, init, options, bounds, p);
        let closed = result.reason == EndReason::ClosedLoop;
        if side == Direction::Forward {
            forward = Some(result);
        } else {
            backward = Some(result);
        }
        if closed {
            break;
        }
    }
    (forward, backward)
}

/// The run of [`continue_branch`] with its sides traced by `run_sides`.
fn trace<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    y0: &[f64],
    options: &ContinuationOptions,
    run_sides: impl FnOnce(&mut P, &PointState, &[Direction], &ContinuationOptions, &[Bound], usize) -> Sides,
) -> Result<Branch, ContinuationError> {
    let invalid = |message: String| ContinuationError::InvalidInput { message };
    options.validate().map_err(invalid)?;
    let m1 = problem.dim();
    let p = problem.param_index();
    if m1 == 0 {
        return Err(invalid("the problem has no unknowns".into()));
    }
    if y0.len() != m1 {
        return Err(invalid(format!(
            "start point has {} components, the problem {m1}",
            y0.len()
        )));
    }
    if p >= m1 {
        return Err(invalid(format!("parameter index {p} out of range for {m1} unknowns")));
    }
    if !y0.iter().all(|v| v.is_finite()) {
        return Err(invalid("start point is not finite".into()));
    }
    let bounds = bounds(options, p);
    if let Some(b) = bounds.iter().find(|b| b.index >= m1) {
        return Err(invalid(format!(
            "the bound of {} is on component {}, the problem has {m1}",
            b.name, b.index
        )));
    }
    if let Some(b) = bounds.iter().find(|b| y0[b.index] < b.min || y0[b.index] > b.max) {
        let what = if b.index == p { "parameter" } else { b.name.as_str() };
        return Err(invalid(format!(
            "start {what} {} outside the range [{}, {}]",
            y0[b.index], b.min, b.max
        )));
    }
    let m = m1 - 1;
    let start = start_point(problem, y0, p, m, options)?;
    let start_stability = problem.stability(&start.y).ok().flatten();
    let sides: &[Direction] = match options.direction {
        Direction::Forward => &[Direction::Forward],
        Direction::Backward => &[Direction::Backward],
        Direction::Both => &[Direction::Forward, Direction::Backward],
    };
    let (forward, backward) = run_sides(problem, &start, sides, options, &bounds, p);

    let mut points = Vec::new();
    let mut special_points = Vec::new();
    let mut ends = Vec::new();
    let flip = |v: &[f64]| v.iter().map(|x| -x).collect::<Vec<f64>>();
    if let Some(side) = backward {
        for bp in side.points.iter().rev() {
            let mut bp = bp.clone();
            bp.tangent = flip(&bp.tangent);
            bp.arclength = -bp.arclength;
            points.push(bp);
        }
        for mut sp in side.specials {
            sp.tangent = flip(&sp.tangent);
            sp.arclength = -sp.arclength;
            special_points.push(sp);
        }
        special_points.push(end_point(
            points.first(),
            &start,
            start_stability.clone(),
            &side.reason,
            p,
        ));
        ends.push(BranchEnd {
            direction: Direction::Backward,
            reason: side.reason,
            points: side.points.len(),
        });
    }
    let start_index = points.len();
    points.push(BranchPoint {
        y: start.y.clone(),
        tangent: start.tangent.clone(),
        param: start.y[p],
        arclength: 0.0,
        residual: start.residual,
        stability: start_stability.clone(),
        iterations: start.iterations,
        test_values: start.tests.user.clone(),
    });
    if let Some(side) = forward {
        points.extend(side.points.iter().cloned());
        special_points.extend(side.specials);
        special_points.push(end_point(
            points.last().filter(|_| !side.points.is_empty()),
            &start,
            start_stability.clone(),
            &side.reason,
            p,
        ));
        ends.push(BranchEnd {
            direction: Direction::Forward,
            reason: side.reason,
            points: side.points.len(),
        });
    }
    // A one-sided run also ends at its start.
    if sides.len() == 1 {
        let mut ep = end_point(
            None,
            &start,
            start_stability,
            &EndReason::RangeEnd {
                bound: start.y[p],
                name: PARAMETER.into(),
            },
            p,
        );
        ep.note = Some("start of a one-sided run".into());
        special_points.push(ep);
    }
    special_points.sort_by(|a, b| a.arclength.total_cmp(&b.arclength));
    Ok(Branch {
        points,
        special_points,
        ends,
        param_index: p,
        start_index,
    })
}

/// How a range end of the continuation parameter names it.
const PARAMETER: &str = "parameter";

/// The parameter's range and the further bounds of `options`.
fn bounds(options: &ContinuationOptions, p: usize) -> Vec<Bound> {
    let parameter = Bound {
        index: p,
        min: options.param_min,
        max: options.param_max,
        name: PARAMETER.into(),
    };
    std::iter::once(parameter)
        .chain(options.bounds.iter().cloned())
        .collect()
}

/// The end point (EP) record of a side: its last point, or the start if it has none.
fn end_point(
    last: Option<&BranchPoint>,
    start: &PointState,
    start_stability: Option<super::problem::Stability>,
    reason: &EndReason,
    p: usize,
) -> SpecialPoint {
    let (y, tangent, arclength, residual, stability) = match last {
        Some(bp) => (
            bp.y.clone(),
            bp.tangent.clone(),
            bp.arclength,
            bp.residual,
            bp.stability.clone(),
        ),
        None => (
            start.y.clone(),
            start.tangent.clone(),
            0.0,
            start.residual,
            start_stability,
        ),
    };
    SpecialPoint {
        kind: SpecialKind::EP,
        param: y[p],
        y,
        tangent,
        arclength,
        residual,
        test_value: 0.0,
        stability,
        converged: true,
        evaluations: 0,
        note: Some(reason.to_string()),
    }
}

/// Correct `y0` onto the branch and evaluate its tangent and tests.
fn start_point<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    y0: &[f64],
    p: usize,
    m: usize,
    options: &ContinuationOptions,
) -> Result<PointState, ContinuationError> {
    let m1 = m + 1;
    let start_options = NewtonOptions {
        damped: true,
        max_iterations: 50,
        max_backtracks: 30,
        ..options.corrector.clone()
    };
    let mut e_p = vec![0.0; m1];
    e_p[p] = 1.0;
    let sol = match correct(problem, y0, &e_p, y0[p], &start_options) {
        Ok(sol) => sol,
        Err(first) => {
            // At a fold the fixed-parameter system is singular: correct across the kernel.
            let mut h = vec![0.0; m];
            let mut jac = vec![0.0; m * m1];
            problem
                .residual_and_jacobian(y0, &mut h, &mut jac)
                .map_err(|e| ContinuationError::StartPoint { message: e.to_string() })?;
            let (t, _) =
                initial_tangent(&jac, m1, p).map_err(|e| ContinuationError::StartPoint { message: e.to_string() })?;
            let level: f64 = dense::dot(&t, y0);
            correct(problem, y0, &t, level, &start_options).map_err(|_| ContinuationError::Start { error: first })?
        }
    };
    problem
        .accept(&sol.x)
        .map_err(|e| ContinuationError::StartPoint { message: e.to_string() })?;
    let mut h = vec![0.0; m];
    let mut jac = vec![0.0; m * m1];
    problem
        .residual_and_jacobian(&sol.x, &mut h, &mut jac)
        .map_err(|e| ContinuationError::StartPoint { message: e.to_string() })?;
    let (t0, _) = initial_tangent(&jac, m1, p).map_err(|e| ContinuationError::StartPoint { message: e.to_string() })?;
    evaluate_point(problem, sol.x, &t0, sol.iterations)
        .map_err(|e| ContinuationError::StartPoint { message: e.to_string() })
}

struct SideResult {
    points: Vec<BranchPoint>,
    specials: Vec<SpecialPoint>,
    reason: EndReason,
}

fn to_branch_point<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    s: &PointState,
    arclength: f64,
    p: usize,
) -> BranchPoint {
    BranchPoint {
        y: s.y.clone(),
        tangent: s.tangent.clone(),
        param: s.y[p],
        arclength,
        residual: s.residual,
        stability: problem.stability(&s.y).ok().flatten(),
        iterations: s.iterations,
        test_values: s.tests.user.clone(),
    }
}

/// Follow one side from `init` (oriented along its tangent) until an end reason.
fn run_side<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    init: PointState,
    options: &ContinuationOptions,
    bounds: &[Bound],
    p: usize,
) -> SideResult {
    let start_y = init.y.clone();
    let start_t = init.tangent.clone();
    let mut points = Vec::new();
    let mut specials = Vec::new();
    if let Err(e) = problem.accept(&init.y) {
        return SideResult {
            points,
            specials,
            reason: EndReason::ProblemEnd { message: e.to_string() },
        };
    }
    let mut cur = init;
    let mut ds = options.initial_step;
    let mut arclength = 0.0;
    let reason = loop {
        if points.len() >= options.max_points {
            break EndReason::MaxPoints { points: points.len() };
        }
        let next = match step(problem, &cur, ds, options) {
            Ok(next) => next,
            Err(why) => {
                ds *= 0.5;
                if ds < options.min_step {
                    break EndReason::StepUnderflow {
                        step: ds,
                        last_failure: why,
                    };
                }
                continue;
            }
        };
        let mut end = None;
        let next = match first_crossing(bounds, &cur.y, &next.y) {
            Some((theta, bound, level)) => {
                if (cur.y[bound.index] - level).abs() <= 1e-14 * (1.0 + level.abs()) {
                    break EndReason::RangeEnd {
                        bound: level,
                        name: bound.name.clone(),
                    };
                }
                match land(problem, &cur, &next.y, theta, bound.index, level, &options.corrector) {
                    Ok(landed) => {
                        end = Some(EndReason::RangeEnd {
                            bound: level,
                            name: bound.name.clone(),
                        });
                        landed
                    }
                    Err(why) => {
                        // Landing on the bound failed from this far: approach it with shorter steps.
                        ds *= 0.5;
                        if ds < options.min_step {
                            break EndReason::StepUnderflow {
                                step: ds,
                                last_failure: format!("landing on the range bound: {why}"),
                            };
                        }
                        continue;
                    }
                }
            }
            None => next,
        };
        // The arclength of the step in the parametrization of `locate` (the predictor's
        // curvature term and a landing make it differ from `ds`).
        let s_next = along(&cur, &next.y);
        for kind in crossings(
            &cur.tests,
            &next.tests,
            options.detect_folds,
            options.detect_branch_points,
        ) {
            specials.push(special_point(problem, &cur, &next, s_next, kind, arclength, options, p));
            options.observer.tell(RunEvent::Special);
        }
        if let Some(message) = problem.ends_before(&next.y) {
            break EndReason::ProblemEnd { message };
        }
        arclength += s_next;
        points.push(to_branch_point(problem, &next, arclength, p));
        options.observer.tell(RunEvent::Point);
        let closed =
            end.is_none() && options.detect_loops && points.len() >= 3 && passes(&cur.y, &next.y, &start_y) && {
                let c: f64 = dense::dot(&next.tangent, &start_t);
                c > 0.0
            };
        if let Err(e) = problem.accept(&next.y) {
            break EndReason::ProblemEnd { message: e.to_string() };
        }
        let fast = next.iterations <= options.fast_iterations;
        let mut next = next;
        next.curvature = curvature(&cur.tangent, &next.tangent, s_next);
        cur = next;
        if closed {
            break EndReason::ClosedLoop;
        }
        if let Some(reason) = end {
            break reason;
        }
        if fast {
            ds = (ds * options.step_growth).min(options.max_step);
        }
    };
    SideResult {
        points,
        specials,
        reason,
    }
}

/// `t . (y - y_cur)`: how far along the tangent of `cur` the point `y` lies.
fn along(cur: &PointState, y: &[f64]) -> f64 {
    y.iter()
        .zip(&cur.y)
        .zip(&cur.tangent)
        .map(|((a, b), t)| (a - b) * t)
        .sum()
}

/// The first bound the step from `a` to `b` crosses: the fraction of the step where it does,
/// the bound, and the bound's value crossed.
fn first_crossing<'a>(bounds: &'a [Bound], a: &[f64], b: &[f64]) -> Option<(f64, &'a Bound, f64)> {
    let mut first: Option<(f64, &Bound, f64)> = None;
    for bound in bounds {
        let (u, v) = (a[bound.index], b[bound.index]);
        let level = if v > bound.max {
            bound.max
        } else if v < bound.min {
            bound.min
        } else {
            continue;
        };
        let theta = if v != u {
            ((level - u) / (v - u)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        if first.is_none_or(|f| theta < f.0) {
            first = Some((theta, bound, level));
        }
    }
    first
}

/// The solution with `y[index] = level` corrected from the fraction `theta` of the step from
/// `cur` to `next`, evaluated (Newton leaves `y[index]` within rounding of the level; it is
/// set to the level itself, so that tables of several runs join exactly at a range end).
fn land<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    cur: &PointState,
    next: &[f64],
    theta: f64,
    index: usize,
    level: f64,
    corrector: &NewtonOptions,
) -> Result<PointState, String> {
    let sol = correct_on_level(problem, &cur.y, next, theta, index, level, corrector).map_err(|e| e.to_string())?;
    let mut y = sol.x;
    y[index] = level;
    evaluate_point(problem, y, &cur.tangent, sol.iterations).map_err(|e| e.to_string())
}

/// `[H(y); y[index] - level] = 0` solved from the fraction `theta` of the segment from `a` to `b`.
fn correct_on_level<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    a: &[f64],
    b: &[f64],
    theta: f64,
    index: usize,
    level: f64,
    corrector: &NewtonOptions,
) -> Result<NewtonSolution, NewtonError> {
    let guess: Vec<f64> = a.iter().zip(b).map(|(u, v)| u + theta * (v - u)).collect();
    let mut e = vec![0.0; guess.len()];
    e[index] = 1.0;
    correct(problem, &guess, &e, level, corrector)
}

/// Does the segment from `a` to `b` pass within a tenth of its length of `target`?
fn passes(a: &[f64], b: &[f64], target: &[f64]) -> bool {
    let d: Vec<f64> = b.iter().zip(a).map(|(x, y)| x - y).collect();
    let dd: f64 = d.iter().map(|x| x * x).sum();
    if dd <= 0.0 || !dd.is_finite() {
        return false;
    }
    let tau: f64 = target
        .iter()
        .zip(a)
        .zip(&d)
        .map(|((t, x), di)| (t - x) * di)
        .sum::<f64>()
        / dd;
    if !(0.0..=1.0).contains(&tau) {
        return false;
    }
    let dist2: f64 = target
        .iter()
        .zip(a)
        .zip(&d)
        .map(|((t, x), di)| (t - x - tau * di).powi(2))
        .sum();
    dist2 <= 0.01 * dd
}

/// Locate a crossing and build its special point (refining folds; test functions by the
/// problem's hooks first, see [`super::hooks`]).
#[allow(clippy::too_many_arguments)]
fn special_point<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    cur: &PointState,
    next: &PointState,
    s_next: f64,
    kind: TestKind,
    arclength: f64,
    options: &ContinuationOptions,
    p: usize,
) -> SpecialPoint {
    let label = match kind {
        TestKind::Fold => SpecialKind::LP,
        TestKind::BranchPoint => SpecialKind::BP,
        TestKind::User(i) => SpecialKind::User(
            problem
                .test_function_names()
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("user{i}")),
        ),
    };
    if let TestKind::User(i) = kind
        && let Some(found) =
            on_level(problem, cur, next, i, options).or_else(|| problem.locate_test(cur, next, s_next, i, options))
    {
        let stability = problem.stability(&found.y).ok().flatten();
        return SpecialPoint {
            kind: label,
            param: found.y[p],
            tangent: interpolated_tangent(cur, next, found.s / s_next),
            y: found.y,
            arclength: arclength + found.s,
            residual: found.residual,
            test_value: f64::NAN,
            stability,
            converged: found.converged,
            evaluations: found.evaluations,
            note: Some(found.note),
        };
    }
    let located = locate(problem, cur, next, s_next, kind, options);
    let (point, value, converged, evaluations, note) = if kind == TestKind::Fold && options.refine_folds {
        match refine_fold(problem, &located.point) {
            Ok(r) => (
                r.point,
                r.g,
                true,
                located.evaluations + r.iterations,
                Some(format!(
                    "refined by the minimally augmented system in {} Newton iterations",
                    r.iterations
                )),
            ),
            Err(e) => (
                located.point,
                located.value,
                located.converged,
                located.evaluations,
                Some(format!("located on the arclength only (extended system: {e})")),
            ),
        }
    } else {
        (
            located.point,
            located.value,
            located.converged,
            located.evaluations,
            located.note,
        )
    };
    let stability = problem.stability(&point.y).ok().flatten();
    SpecialPoint {
        kind: label,
        param: point.y[p],
        arclength: arclength + located.s,
        residual: point.residual,
        test_value: value,
        stability,
        converged,
        evaluations,
        note,
        tangent: point.tangent,
        y: point.y,
    }
}

/// The zero of test `i` on its level (see [`ContinuationProblem::test_level`]), corrected from
/// the point of the step where the test interpolates linearly to zero; `None` where there is
/// no level or the corrector fails.
fn on_level<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    cur: &PointState,
    next: &PointState,
    i: usize,
    options: &ContinuationOptions,
) -> Option<ProblemLocation> {
    let level = problem.test_level(i)?;
    let (a, b) = (cur.tests.user.get(i)?, next.tests.user.get(i)?);
    let theta = a / (a - b);
    let sol = correct_on_level(
        problem,
        &cur.y,
        &next.y,
        theta,
        level.index,
        level.level,
        &options.corrector,
    )
    .ok()?;
    Some(ProblemLocation {
        s: along(cur, &sol.x),
        y: sol.x,
        converged: true,
        residual: sol.residual_norm,
        evaluations: sol.iterations,
        note: format!(
            "landed on {} = {} in {} Newton iterations",
            level.name, level.level, sol.iterations
        ),
    })
}

/// The unit tangent interpolated linearly at the fraction `theta` of the step from `cur` to
/// `next` (for points located without an evaluation of their own).
fn interpolated_tangent(cur: &PointState, next: &PointState, theta: f64) -> Vec<f64> {
    let t: Vec<f64> = cur
        .tangent
        .iter()
        .zip(&next.tangent)
        .map(|(a, b)| a + theta * (b - a))
        .collect();
    let norm = dense::norm(&t);
    if norm > 0.0 && norm.is_finite() {
        t.iter().map(|x| x / norm).collect()
    } else {
        cur.tangent.clone()
    }
}
