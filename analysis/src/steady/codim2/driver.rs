//! The run of a curve of equilibria: the start (borders from the critical eigenvectors), the
//! continuation driver with both parameters bounded, and the curve read off its branch.

use super::borders::Borders;
use super::curve::{SteadyCurve, SteadyCurveOptions, SteadyCurvePoint, SteadyCurveSpecialPoint, SteadyCurveStart};
use super::kind::{SteadyCurveKind, SteadyCurveSpecialKind};
use super::problem::CurveProblem;
use super::spectral;
use crate::continuation::options::evaluation_window;
use crate::continuation::{Branch, SpecialKind, continue_branch};
use crate::parameter::parameter_index;
use crate::steady::autonomy::check_autonomous;
use crate::steady::{SteadyBranch, SteadyError, SteadySpecialPoint};
use sleigh_generated::Model;

fn invalid(message: impl Into<String>) -> SteadyError {
    SteadyError::InvalidInput {
        message: message.into(),
    }
}

/// Follow the fold or Hopf point `special` of the equilibrium branch `branch` as a curve in
/// (the branch's parameter, `param2`), from the model's current `param2`: the curve of
/// [`continue_steady_curve`] from [`SteadyCurveStart::at`].
///
/// `model` is left with its parameters as they were on entry.
pub fn continue_steady_curve_from<M: Model + ?Sized>(
    model: &mut M,
    branch: &SteadyBranch,
    special: &SteadySpecialPoint,
    param2: &str,
    options: &SteadyCurveOptions,
) -> Result<SteadyCurve, SteadyError> {
    let name = model
        .info()
        .parameter_names
        .get(branch.param)
        .cloned()
        .ok_or_else(|| invalid(format!("the branch's parameter index {} is out of range", branch.param)))?;
    continue_steady_curve(model, &SteadyCurveStart::at(&name, special)?, param2, options)
}

/// Follow the codimension-one point `start` as a curve in (`start.param`, `param2`), from the
/// model's current `param2`.
///
/// `model` is left with its parameters as they were on entry.
pub fn continue_steady_curve<M: Model + ?Sized>(
    model: &mut M,
    start: &SteadyCurveStart,
    param2: &str,
    options: &SteadyCurveOptions,
) -> Result<SteadyCurve, SteadyError> {
    let p = parameter_index(&*model, &start.param).map_err(|e| invalid(e.to_string()))?;
    let q = parameter_index(&*model, param2).map_err(|e| invalid(e.to_string()))?;
    if p == q {
        return Err(invalid("the two parameters of a curve must differ"));
    }
    let saved = model.params().to_vec();
    let result = run_curve(model, start, p, q, options);
    model.set_params(&saved);
    result.map(|mut c| {
        c.param_name = start.param.clone();
        c.param2_name = param2.into();
        c
    })
}

fn run_curve<M: Model + ?Sized>(
    model: &mut M,
    start: &SteadyCurveStart,
    p: usize,
    q: usize,
    options: &SteadyCurveOptions,
) -> Result<SteadyCurve, SteadyError> {
    let n = model.dim();
    if start.state.len() != n || !start.state.iter().all(|v| v.is_finite()) {
        return Err(invalid(format!("the start must be {n} finite numbers, one per state")));
    }
    let ((lo, hi), (lo2, hi2)) = (options.range, options.range2);
    if lo.is_nan() || hi.is_nan() || lo > hi || lo2.is_nan() || hi2.is_nan() || lo2 > hi2 {
        return Err(invalid("empty parameter range"));
    }
    let (p0, q0) = (start.value, model.params()[q]);
    if !(p0 >= lo && p0 <= hi && q0 >= lo2 && q0 <= hi2) {
        return Err(invalid(format!(
            "the start ({p0}, {q0}) lies outside the ranges [{lo}, {hi}] x [{lo2}, {hi2}]"
        )));
    }
    model.set_param(p, p0);
    check_autonomous(&*model, &start.state)?;
    let copts = &options.continuation;
    let mut problem = CurveProblem {
        model,
        kind: start.kind,
        p,
        q,
        n,
        borders: Borders::default(),
        window: [
            evaluation_window(options.range, copts.max_step),
            evaluation_window(options.range2, copts.max_step),
        ],
        stability_tol: options.stability_tol,
    };
    let mut y0 = start.state.clone();
    y0.extend([p0, q0]);
    problem
        .initial_borders(&y0)
        .map_err(|e| invalid(format!("the {} start: {e}", start.kind.label())))?;
    let copts = copts.for_curve(n, options.range, options.range2);
    let branch = continue_branch(&mut problem, &y0, &copts)?;
    Ok(curve_of(start.kind, start.kind.tests(), branch, n, n))
}

/// The curve of `kind` with the tests `tests` from the driver's branch, whose points have the
/// state in `y[..n]` and the two parameters at `y[params]`, `y[params + 1]`; zeros of a
/// pair-sum test that are neutral saddles left out.
pub(super) fn curve_of(
    kind: SteadyCurveKind,
    tests: &[SteadyCurveSpecialKind],
    branch: Branch,
    n: usize,
    params: usize,
) -> SteadyCurve {
    let eigenvalues =
        |s: &Option<crate::continuation::Stability>| s.as_ref().map(|s| s.eigenvalues.clone()).unwrap_or_default();
    let points = branch
        .points
        .iter()
        .map(|bp| SteadyCurvePoint {
            param: bp.y[params],
            param2: bp.y[params + 1],
            state: bp.y[..n].to_vec(),
            eigenvalues: eigenvalues(&bp.stability),
            arclength: bp.arclength,
            tests: bp.test_values.clone(),
        })
        .collect();
    let special_points = branch
        .special_points
        .into_iter()
        .filter_map(|sp| {
            let ev = eigenvalues(&sp.stability);
            let which = match &sp.kind {
                SpecialKind::EP => SteadyCurveSpecialKind::EP,
                SpecialKind::User(label) => *tests.iter().find(|k| k.label() == label)?,
                SpecialKind::LP | SpecialKind::BP => return None,
            };
            if !spectral::confirmed(kind, which, &ev) {
                return None;
            }
            let note = match (&sp.kind, sp.note) {
                (SpecialKind::User(_), None) => Some(format!(
                    "located on the arclength in {} re-corrected trials",
                    sp.evaluations
                )),
                (_, note) => note,
            };
            Some(SteadyCurveSpecialPoint {
                kind: which,
                param: sp.y[params],
                param2: sp.y[params + 1],
                state: sp.y[..n].to_vec(),
                eigenvalues: ev,
                arclength: sp.arclength,
                test_value: sp.test_value,
                located: sp.converged,
                note,
            })
        })
        .collect();
    SteadyCurve {
        kind,
        tests: tests.to_vec(),
        param_name: String::new(),
        param2_name: String::new(),
        points,
        special_points,
    }
}
