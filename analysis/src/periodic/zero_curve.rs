//! A user zero continued in two parameters: the curve in `(p, q)` along which an observable of
//! the orbit keeps its value, e.g. the slip boundary `friction_utilisation = 1` of a gait.
//!
//! # The curve
//!
//! In `Y = (x, p, q)` the system
//!
//! ```text
//!     H(Y) = P(x; p, q) - x = 0,      (phi(x, p, q) - v) / s = 0,      s = max(1, |v|)
//! ```
//!
//! (`P` the stroboscopic map, `phi` the observable of [`super::zeros`] evaluated on the orbit
//! through `x`) is `n + 1` equations in `n + 2` unknowns: a curve, regular where the orbit is
//! regular in `(x, p, q)` and `phi` is not stationary along its manifold. It is followed by the
//! continuation driver ([`crate::continuation::continue_branch`]) in both directions from the
//! start until either parameter leaves its range (both are
//! [`Bound`](crate::continuation::Bound)s: the last point is corrected onto the bound), the
//! steps underflow, or the point limit is reached; each end carries the reason.
//!
//! # The Jacobian
//!
//! The orbit rows are exact: `[Phi - I | dP/dp | dP/dq]`, the monodromy and both parameter
//! sensitivities from the variational equations, so the orbit part converges quadratically.
//! The observable row is not differentiated analytically (a gait observable is an integral
//! over the reconstructed path, its derivative would need the second variational equations):
//! it is the gradient of the *corrected* observable, `phi` restricted to the manifold
//! `{H = 0}`. With `u_1, u_2` an orthonormal basis of the kernel of the orbit rows (the
//! tangent space of the manifold at `Y`), the row is `r = sum_i d_i u_i`, `d_i` the central
//! difference `(phi(Y + h u_i) - phi(Y - h u_i)) / (2 h)`, `h = 1e-5 (1 + |Y|_inf)`: four
//! evaluations of `phi` instead of `2 (n + 2)` for the whole gradient. On the manifold
//! `r . dY = dphi` for every tangent `dY`, so the Newton step is that of the exact Jacobian up to
//! `O(|H|)` and the difference error `O(h^2)`: the corrector converges quadratically down to
//! the accuracy of the differences (a contraction of about `1e-8` per iteration).
//!
//! Reference: the continuation of user-defined functions in two parameters as in E. J. Doedel
//! et al., AUTO-07p manual (2007), `ICP` with `UZR` and `UZSTOP`; W. J. F. Govaerts, Numerical
//! Methods for Bifurcations of Dynamical Equilibria (SIAM, 2000), ch. 9, for the defining system.

use super::bifurcation::OrbitSpecialKind;
use super::branch::{OrbitBranch, OrbitSpecialPoint};
use super::codim2::CurveOptions;
use super::error::OrbitError;
use super::floquet::floquet;
use super::stroboscopic::Stroboscopic;
use super::summary::SummaryOptions;
use super::zeros::UserZero;
use crate::continuation::options::{evaluation_window, set_curve_params};
use crate::continuation::{ContinuationProblem, ProblemError, SpecialKind, Stability, continue_branch};
use crate::linalg::c64;
use crate::linalg::kernel_of_wide;
use crate::parameter::parameter_index;
use sleigh_generated::Model;

/// Where a zero curve starts: the orbit `state0` at `value` of the parameter `param` (the
/// model's other parameters as they are), on which the observable has its value.
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroStart {
    /// The name of the first parameter.
    pub param: String,
    /// Its value at the start.
    pub value: f64,
    /// The orbit's state at the section time.
    pub state0: Vec<f64>,
}

impl ZeroStart {
    /// The start at the user zero `special` (a `UZ` point) of the orbit branch `branch`.
    pub fn at(branch: &OrbitBranch, special: &OrbitSpecialPoint) -> Result<ZeroStart, OrbitError> {
        if !matches!(special.kind, OrbitSpecialKind::UZ(_)) {
            return Err(OrbitError::invalid(format!(
                "a zero curve starts at a UZ point, not at an {} point",
                special.kind.label()
            )));
        }
        Ok(ZeroStart {
            param: branch.param_name.clone(),
            value: special.param,
            state0: special.state0.clone(),
        })
    }
}

/// A point of a zero curve.
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroCurvePoint {
    /// The first parameter.
    pub param: f64,
    /// The second parameter.
    pub param2: f64,
    /// The orbit's state at the section time.
    pub state0: Vec<f64>,
    /// The observable on the orbit (the zero's value, to the corrector's tolerance).
    pub observable: f64,
    /// The Floquet multipliers, `(re, im)` by decreasing modulus.
    pub multipliers: Vec<c64>,
    /// Every multiplier strictly inside the unit circle.
    pub stable: bool,
    /// Signed arclength from the start, in `(x, p, q)`.
    pub arclength: f64,
}

/// An end of a zero curve.
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroCurveEnd {
    /// The first parameter there.
    pub param: f64,
    /// The second parameter there.
    pub param2: f64,
    /// The orbit there.
    pub state0: Vec<f64>,
    /// Why the curve ends there.
    pub note: Option<String>,
}

/// A user zero continued in two parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct ZeroCurve {
    /// The name of the first parameter.
    pub param_name: String,
    /// The name of the second parameter.
    pub param2_name: String,
    /// Ordered along the curve.
    pub points: Vec<ZeroCurvePoint>,
    /// Both ends, by arclength.
    pub ends: Vec<ZeroCurveEnd>,
    /// Variational runs of the map.
    pub map_evaluations: usize,
}

/// Follow the user zero `zero` from `start` as a curve in (`start.param`, `param2`), from the
/// model's current `param2`, each observable evaluated with the sampling `summary`.
///
/// `model` is left with its parameters as they were on entry.
pub fn continue_zero<M: Model + ?Sized>(
    model: &mut M,
    start: &ZeroStart,
    param2: &str,
    zero: &UserZero,
    options: &CurveOptions,
    summary: &SummaryOptions,
) -> Result<ZeroCurve, OrbitError> {
    let p = parameter_index(&*model, &start.param)?;
    let q = parameter_index(&*model, param2)?;
    if p == q {
        return Err(OrbitError::invalid("the two parameters of a curve must differ"));
    }
    let saved = model.params().to_vec();
    let result = run(model, start, p, q, zero, options, summary);
    model.set_params(&saved);
    result.map(|mut c| {
        c.param_name = start.param.clone();
        c.param2_name = param2.into();
        c
    })
}

fn run<M: Model + ?Sized>(
    model: &mut M,
    start: &ZeroStart,
    p: usize,
    q: usize,
    zero: &UserZero,
    options: &CurveOptions,
    summary: &SummaryOptions,
) -> Result<ZeroCurve, OrbitError> {
    let n = model.dim();
    if start.state0.len() != n {
        return Err(OrbitError::invalid(format!(
            "the start state has {} components, the model {n}",
            start.state0.len()
        )));
    }
    let ((lo, hi), (lo2, hi2)) = (options.range, options.range2);
    let q0 = model.params()[q];
    if !(start.value >= lo && start.value <= hi && q0 >= lo2 && q0 <= hi2) {
        return Err(OrbitError::invalid(format!(
            "the start ({}, {q0}) lies outside the ranges [{lo}, {hi}] x [{lo2}, {hi2}]",
            start.value
        )));
    }
    model.set_param(p, start.value);
    let copts = &options.continuation;
    let mut problem = ZeroProblem {
        strobe: Stroboscopic::new(&*model, &options.orbit)?,
        model,
        p,
        q,
        n,
        window: [
            evaluation_window(options.range, copts.max_step),
            evaluation_window(options.range2, copts.max_step),
        ],
        zero,
        scale: zero.value.abs().max(1.0),
        summary,
        spread_limit: options.orbit.spread_limit,
        liouville_limit: options.orbit.liouville_limit,
        cache: None,
        accepted: Vec::new(),
        evaluations: 0,
    };
    let mut y0 = start.state0.clone();
    y0.extend([start.value, q0]);
    let branch = continue_branch(&mut problem, &y0, &copts.for_curve(n, options.range, options.range2))?;
    let observable = |y: &[f64]| {
        problem
            .accepted
            .iter()
            .rev()
            .find(|(r, _)| r.as_slice() == y)
            .map_or(f64::NAN, |a| a.1)
    };
    let points = branch
        .points
        .iter()
        .map(|bp| {
            let stability = bp.stability.as_ref();
            ZeroCurvePoint {
                param: bp.y[n],
                param2: bp.y[n + 1],
                state0: bp.y[..n].to_vec(),
                observable: observable(&bp.y),
                multipliers: stability.map(|s| s.eigenvalues.clone()).unwrap_or_default(),
                stable: stability.is_some_and(|s| s.stable),
                arclength: bp.arclength,
            }
        })
        .collect();
    let ends = branch
        .special_points
        .into_iter()
        .filter(|s| s.kind == SpecialKind::EP)
        .map(|s| ZeroCurveEnd {
            param: s.y[n],
            param2: s.y[n + 1],
            state0: s.y[..n].to_vec(),
            note: s.note,
        })
        .collect();
    Ok(ZeroCurve {
        param_name: String::new(),
        param2_name: String::new(),
        points,
        ends,
        map_evaluations: problem.evaluations,
    })
}

/// The last evaluation, by exact `Y`: the residual, and the Jacobian with the monodromy
/// when they were asked for.
struct Cached {
    y: Vec<f64>,
    h: Vec<f64>,
    jacobian: Option<(Vec<f64>, Vec<f64>, f64)>,
}

/// The system of the module doc as a continuation problem.
struct ZeroProblem<'a, M: Model + ?Sized> {
    model: &'a mut M,
    strobe: Stroboscopic,
    p: usize,
    q: usize,
    n: usize,
    window: [(f64, f64); 2],
    zero: &'a UserZero,
    scale: f64,
    summary: &'a SummaryOptions,
    spread_limit: f64,
    liouville_limit: f64,
    cache: Option<Cached>,
    /// The observable at every point whose stability the driver asked for.
    accepted: Vec<(Vec<f64>, f64)>,
    evaluations: usize,
}

impl<M: Model + ?Sized> ZeroProblem<'_, M> {
    /// `phi` on the orbit through `y = (x, p, q)` (the model set to `p`, `q`).
    fn observable(&mut self, y: &[f64]) -> Result<f64, OrbitError> {
        let n = self.n;
        set_curve_params(&mut *self.model, [self.p, self.q], self.window, &y[n..n + 2]).map_err(OrbitError::invalid)?;
        let period = self.strobe.return_time(&*self.model)?;
        let value = self
            .zero
            .observable
            .evaluate(&*self.model, &y[..n + 1], self.strobe.t0(), period, self.summary)?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(OrbitError::invalid(format!(
                "{} is not defined on this orbit",
                self.zero.name
            )))
        }
    }

    fn evaluate(&mut self, y: &[f64], with_jacobian: bool) -> Result<&Cached, OrbitError> {
        let hit = self
            .cache
            .as_ref()
            .is_some_and(|c| c.y == y && (c.jacobian.is_some() || !with_jacobian));
        if !hit {
            let cached = self.compute(y, with_jacobian)?;
            self.cache = Some(cached);
        }
        self.cache
            .as_ref()
            .ok_or_else(|| OrbitError::invalid("internal: zero curve cache empty"))
    }

    fn compute(&mut self, y: &[f64], with_jacobian: bool) -> Result<Cached, OrbitError> {
        let (n, m1) = (self.n, self.n + 2);
        if y.len() != m1 {
            return Err(OrbitError::invalid("zero curve point has the wrong size"));
        }
        let phi = self.observable(y)?;
        let x = &y[..n];
        let mut h = vec![0.0; n + 1];
        h[n] = (phi - self.zero.value) / self.scale;
        if !with_jacobian {
            let x1 = self.strobe.map(&*self.model, x)?;
            for i in 0..n {
                h[i] = x1[i] - x[i];
            }
            return Ok(Cached {
                y: y.to_vec(),
                h,
                jacobian: None,
            });
        }
        let first = self.strobe.map_with_variations(&*self.model, x, Some(self.p))?;
        let second = self.strobe.map_with_variations(&*self.model, x, Some(self.q))?;
        self.evaluations += 2;
        let mut jac = vec![0.0; (n + 1) * m1];
        for i in 0..n {
            h[i] = first.x1[i] - x[i];
            let row = &mut jac[i * m1..(i + 1) * m1];
            row[..n].copy_from_slice(&first.monodromy[i * n..(i + 1) * n]);
            row[i] -= 1.0;
            row[n] = first.dp.as_ref().map_or(f64::NAN, |d| d[i]);
            row[n + 1] = second.dp.as_ref().map_or(f64::NAN, |d| d[i]);
        }
        // The gradient of the corrected observable along the orbit's manifold (module doc).
        let (tangents, _) = kernel_of_wide(&jac[..n * m1], n, m1).map_err(|error| OrbitError::Linalg {
            context: "the tangent space of the orbit in (x, p, q)".into(),
            error,
        })?;
        let step = 1e-5 * (1.0 + y.iter().fold(0.0_f64, |m, v| m.max(v.abs())));
        for u in &tangents {
            let shifted = |sign: f64| -> Vec<f64> { y.iter().zip(u).map(|(a, b)| a + sign * step * b).collect() };
            let d = (self.observable(&shifted(1.0))? - self.observable(&shifted(-1.0))?) / (2.0 * step);
            for (r, ui) in jac[n * m1..].iter_mut().zip(u) {
                *r += d * ui / self.scale;
            }
        }
        // The differences moved the model's parameters: back to this point's.
        set_curve_params(&mut *self.model, [self.p, self.q], self.window, &y[n..n + 2]).map_err(OrbitError::invalid)?;
        Ok(Cached {
            y: y.to_vec(),
            h,
            jacobian: Some((jac, first.monodromy, first.liouville_defect)),
        })
    }
}

fn problem_error(e: OrbitError) -> ProblemError {
    ProblemError::new(e.to_string())
}

impl<M: Model + ?Sized> ContinuationProblem for ZeroProblem<'_, M> {
    fn dim(&self) -> usize {
        self.n + 2
    }

    fn param_index(&self) -> usize {
        self.n + 1
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        let c = self.evaluate(y, true).map_err(problem_error)?;
        h.copy_from_slice(&c.h);
        let (j, _, _) = c
            .jacobian
            .as_ref()
            .ok_or_else(|| ProblemError::new("internal: zero curve Jacobian missing"))?;
        jac.copy_from_slice(j);
        Ok(())
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        h.copy_from_slice(&self.evaluate(y, false).map_err(problem_error)?.h);
        Ok(())
    }

    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        let (n, spread, liouville) = (self.n, self.spread_limit, self.liouville_limit);
        let (scale, value) = (self.scale, self.zero.value);
        let c = self.evaluate(y, true).map_err(problem_error)?;
        let phi = c.h[n] * scale + value;
        let (_, monodromy, defect) = c
            .jacobian
            .as_ref()
            .ok_or_else(|| ProblemError::new("internal: zero curve monodromy missing"))?;
        let fl = floquet(monodromy, n, *defect, f64::NAN, spread, liouville).map_err(problem_error)?;
        self.accepted.push((y.to_vec(), phi));
        Ok(Some(Stability {
            eigenvalues: fl.multipliers,
            stable: fl.stable,
        }))
    }
}
