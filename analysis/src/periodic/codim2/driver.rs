//! The run of a bifurcation curve: the start (borders from the critical eigenvectors, the NS
//! system's defining pair and `kappa`), the continuation driver with both parameters bounded,
//! and the curve read off its branch.

use super::curve::{BifurcationCurve, CurveOptions, CurvePoint, CurveSpecialPoint, CurveStart};
use super::kind::{CurveKind, CurveSpecialKind};
use super::problem::CurveProblem;
use crate::continuation::options::evaluation_window;
use crate::continuation::{Branch, SpecialKind, Stability, continue_branch, continue_branch_parallel};
use crate::parameter::parameter_index;
use crate::periodic::branch::{OrbitBranch, OrbitSpecialPoint};
use crate::periodic::error::OrbitError;
use crate::periodic::extended::{Borders, ShootingJacobian, initial_borders, monodromy};
use crate::periodic::neimark_sacker::NsBorders;
use crate::periodic::stroboscopic::Stroboscopic;
use sleigh_generated::Model;

/// Follow the fold, flip or Neimark-Sacker point `special` of the orbit branch `branch` as a
/// curve in (the branch's parameter, `param2`), from the model's current `param2`: the curve
/// of [`continue_bifurcation`] from [`CurveStart::at`].
///
/// `model` is left with its parameters as they were on entry.
pub fn continue_bifurcation_from<M: Model + ?Sized>(
    model: &mut M,
    branch: &OrbitBranch,
    special: &OrbitSpecialPoint,
    param2: &str,
    options: &CurveOptions,
) -> Result<BifurcationCurve, OrbitError> {
    continue_bifurcation(model, &CurveStart::at(branch, special)?, param2, options)
}

/// [`continue_bifurcation_from`] with the two directions of the curve traced in parallel, the
/// second on `spare`, a copy of `model` with the same parameters (see
/// [`continue_bifurcation_with_spare`]).
pub fn continue_bifurcation_from_with_spare<M: Model + ?Sized>(
    model: &mut M,
    spare: &mut M,
    branch: &OrbitBranch,
    special: &OrbitSpecialPoint,
    param2: &str,
    options: &CurveOptions,
) -> Result<BifurcationCurve, OrbitError> {
    continue_bifurcation_with_spare(model, Some(spare), &CurveStart::at(branch, special)?, param2, options)
}

/// Follow the codimension-one point `start` as a curve in (`start.param`, `param2`), from the
/// model's current `param2`.
///
/// `model` is left with its parameters as they were on entry.
pub fn continue_bifurcation<M: Model + ?Sized>(
    model: &mut M,
    start: &CurveStart,
    param2: &str,
    options: &CurveOptions,
) -> Result<BifurcationCurve, OrbitError> {
    continue_bifurcation_with_spare(model, None, start, param2, options)
}

/// [`continue_bifurcation`], with the two directions of the curve traced at the same time
/// when `spare` is given: the second on `spare`, a copy of `model` with the same parameters,
/// in a second thread ([`continue_branch_parallel`]). The curve is the same bit for bit; only
/// the wall time differs. `spare` is left with its parameters as they were on entry.
pub fn continue_bifurcation_with_spare<M: Model + ?Sized>(
    model: &mut M,
    spare: Option<&mut M>,
    start: &CurveStart,
    param2: &str,
    options: &CurveOptions,
) -> Result<BifurcationCurve, OrbitError> {
    let p = parameter_index(&*model, &start.param)?;
    let q = parameter_index(&*model, param2)?;
    if p == q {
        return Err(OrbitError::invalid("the two parameters of a curve must differ"));
    }
    let saved = model.params().to_vec();
    let spare = spare.map(|s| {
        let saved = s.params().to_vec();
        (s, saved)
    });
    let result = match spare {
        Some((s, saved_spare)) => {
            let r = run_curve(
                model,
                Some(&mut *s),
                &start.state0,
                start.value,
                start.kind,
                p,
                q,
                options,
            );
            s.set_params(&saved_spare);
            r
        }
        None => run_curve(model, None, &start.state0, start.value, start.kind, p, q, options),
    };
    model.set_params(&saved);
    result.map(|mut c| {
        c.param_name = start.param.clone();
        c.param2_name = param2.into();
        c
    })
}

#[allow(clippy::too_many_arguments)]
fn run_curve<M: Model + ?Sized>(
    model: &mut M,
    spare: Option<&mut M>,
    state0: &[f64],
    p0: f64,
    kind: CurveKind,
    p: usize,
    q: usize,
    options: &CurveOptions,
) -> Result<BifurcationCurve, OrbitError> {
    let n = model.dim();
    if state0.len() != n {
        return Err(OrbitError::invalid(format!(
            "the start state has {} components, the model {n}",
            state0.len()
        )));
    }
    let (lo, hi) = options.range;
    let (lo2, hi2) = options.range2;
    if lo.is_nan() || hi.is_nan() || lo > hi || lo2.is_nan() || hi2.is_nan() || lo2 > hi2 {
        return Err(OrbitError::invalid("empty parameter range"));
    }
    let q0 = model.params()[q];
    if !(p0 >= lo && p0 <= hi && q0 >= lo2 && q0 <= hi2) {
        return Err(OrbitError::invalid(format!(
            "the start ({p0}, {q0}) lies outside the ranges [{lo}, {hi}] x [{lo2}, {hi2}]"
        )));
    }
    let copts = &options.continuation;
    model.set_param(p, p0);
    let strobe = Stroboscopic::new(&*model, &options.orbit)?;
    let mut y0 = state0.to_vec();
    y0.push(p0);
    y0.push(q0);
    let window = [
        evaluation_window(options.range, copts.max_step),
        evaluation_window(options.range2, copts.max_step),
    ];
    let problem_of = |model| CurveProblem {
        model,
        strobe: strobe.clone(),
        kind,
        p,
        q,
        n,
        borders: Borders {
            b: vec![0.0; n],
            c: vec![0.0; n],
        },
        ns: None,
        window,
        cache: Vec::new(),
        tests_at: None,
        spread_limit: options.orbit.spread_limit,
        liouville_limit: options.orbit.liouville_limit,
        defects: Vec::new(),
        evaluations: 0,
        start_borders: None,
    };
    let mut problem = problem_of(model);
    // Borders from the eigenvectors of the critical multiplier at the start.
    match kind.extended() {
        Some(extended) => {
            let (_, jac) = ShootingJacobian::shooting(&mut problem, &y0, false)?;
            problem.borders = initial_borders(&monodromy(&jac, n, n + 2), n, extended)?;
        }
        None => {
            // The defining pair is chosen for the system without the column of q, the
            // parameter the start is corrected at.
            let start = NsBorders::at(&mut problem, &y0, Some(n + 1))?;
            problem.ns = Some(start.borders);
            y0.push(start.kappa);
        }
    }
    let copts = copts.for_curve(n, options.range, options.range2);
    let branch = match spare {
        Some(spare) => {
            spare.set_param(p, p0);
            let mut second = problem_of(spare);
            let branch = continue_branch_parallel(&mut problem, &mut second, &y0, &copts)?;
            problem.defects.append(&mut second.defects);
            problem.evaluations += second.evaluations;
            branch
        }
        None => continue_branch(&mut problem, &y0, &copts)?,
    };
    Ok(curve_of(&mut problem, branch))
}

/// The curve from the driver's branch: the multipliers and defects the problem recorded, the
/// cusp test and the Lyapunov coefficient among the test values.
fn curve_of<M: Model + ?Sized>(problem: &mut CurveProblem<'_, M>, branch: Branch) -> BifurcationCurve {
    let (n, kind) = (problem.n, problem.kind);
    let defect = |y: &[f64]| {
        problem
            .defects
            .iter()
            .rev()
            .find(|(r, _)| r.as_slice() == y)
            .map_or(f64::NAN, |d| d.1)
    };
    // On a pitchfork curve the problem's eigenvalues are those of DG: the Floquet multipliers
    // are their squares (DP = DG^2 on a symmetric orbit).
    let square = kind.half_map();
    let multipliers = |s: &Option<Stability>| {
        s.as_ref()
            .map(|s| s.eigenvalues.iter().map(|&m| if square { m * m } else { m }).collect())
            .unwrap_or_default()
    };
    let points = branch
        .points
        .iter()
        .map(|bp| CurvePoint {
            param: bp.y[n],
            param2: bp.y[n + 1],
            state0: bp.y[..n].to_vec(),
            multipliers: multipliers(&bp.stability),
            liouville_defect: defect(&bp.y),
            arclength: bp.arclength,
            quadratic: kind
                .test_value(&bp.test_values, CurveSpecialKind::CP)
                .unwrap_or(f64::NAN),
            kappa: bp.y.get(n + 2).copied(),
            first_lyapunov: kind.test_value(&bp.test_values, CurveSpecialKind::CH),
        })
        .collect();
    let special_points = branch
        .special_points
        .into_iter()
        .filter_map(|sp| {
            let kind = match &sp.kind {
                SpecialKind::EP => CurveSpecialKind::EP,
                SpecialKind::User(label) => *kind.tests().iter().find(|k| k.label() == label)?,
                SpecialKind::LP | SpecialKind::BP => return None,
            };
            let note = match (&sp.kind, sp.note) {
                (SpecialKind::User(_), None) => Some(format!(
                    "located on the arclength in {} re-corrected trials",
                    sp.evaluations
                )),
                (_, note) => note,
            };
            Some(CurveSpecialPoint {
                kind,
                param: sp.y[n],
                param2: sp.y[n + 1],
                state0: sp.y[..n].to_vec(),
                multipliers: multipliers(&sp.stability),
                arclength: sp.arclength,
                located: sp.converged,
                note,
            })
        })
        .collect();
    BifurcationCurve {
        kind,
        param_name: String::new(),
        param2_name: String::new(),
        points,
        special_points,
        map_evaluations: problem.evaluations,
    }
}
