//! Continuation of a family of cycles of an autonomous model in one parameter, with its special
//! points: LP and BP from the engine, PD and NS from the non-trivial multipliers (see
//! [`super::problem`]), each located on the arclength of its step (every trial point corrected
//! onto the branch, to `location_tol` in arclength); zeros of `psi_NS` at two real multipliers
//! with product 1 (neutral saddles, no bifurcation) are dropped. Each end is an EP point whose
//! note says why the branch ended.

use super::floquet::CycleFloquet;
use super::options::CycleOptions;
use super::problem::CycleProblem;
use super::shooting::Cycle;
use crate::continuation::{Bound, BranchEnd, ContinuationOptions, SpecialKind, continue_branch};
use crate::linalg::c64;
use crate::newton::NewtonOptions;
use crate::periodic::bifurcation::is_neimark_sacker;
use crate::periodic::{OrbitError, OrbitSpecialKind};
use sleigh_generated::Model;

/// Settings of [`continue_cycle`].
#[derive(Clone, Debug, PartialEq)]
pub struct CycleContinuationOptions {
    /// Shooting and Floquet settings of every cycle on the branch.
    pub cycle: CycleOptions,
    /// The engine's settings: range, steps, point limit, corrector, location.
    pub continuation: ContinuationOptions,
    /// The branch ends where the period exceeds this (a homoclinic approach).
    pub max_period: f64,
    /// Smallest `|Im mu| / |mu|` of a complex pair for an NS label.
    pub ns_rel_im: f64,
}

impl Default for CycleContinuationOptions {
    fn default() -> Self {
        CycleContinuationOptions {
            cycle: CycleOptions::default(),
            continuation: ContinuationOptions {
                initial_step: 0.05,
                min_step: 1e-7,
                max_step: 0.5,
                max_points: 300,
                corrector: NewtonOptions {
                    max_iterations: 6,
                    residual_tol: 1e-10,
                    step_tol: 1e-12,
                    damped: true,
                    max_backtracks: 2,
                },
                max_tangent_angle: 0.5,
                location_tol: 1e-10,
                ..ContinuationOptions::default()
            },
            max_period: 1e4,
            ns_rel_im: 1e-6,
        }
    }
}

impl CycleContinuationOptions {
    /// The same options with the parameter bounded to `[lo, hi]`.
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.continuation = self.continuation.with_range(lo, hi);
        self
    }
}

/// A cycle of the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct CyclePoint {
    /// The value of the continued parameter.
    pub param: f64,
    /// The cycle's period `T`.
    pub period: f64,
    /// The state on the cycle where the phase condition holds.
    pub state0: Vec<f64>,
    /// Every multiplier, by decreasing modulus, the trivial one included.
    pub multipliers: Vec<c64>,
    /// Index of the trivial multiplier.
    pub trivial: usize,
    /// `|mu_trivial - 1|`.
    pub trivial_defect: f64,
    /// From the non-trivial multipliers.
    pub stable: bool,
    /// `det Phi / exp(int tr J dt) - 1` over the period: the accuracy of the monodromy.
    pub liouville_defect: f64,
    /// The pseudo-arclength along the branch from its start.
    pub arclength: f64,
    /// `|residual|_inf` of the shooting equations at the accepted point.
    pub residual: f64,
}

/// A special point of the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleSpecialPoint {
    /// LP, BP, PD, NS, or EP for an end of the branch.
    pub kind: OrbitSpecialKind,
    /// The cycle there.
    pub point: CyclePoint,
    /// The located test function's value (0 for end points).
    pub test_value: f64,
    /// The location met its tolerance (end points: true).
    pub located: bool,
    /// How it was located, or why the branch ended (EP).
    pub note: Option<String>,
}

/// A branch of cycles in one parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleBranch {
    /// The index of the continued parameter in the model's parameters.
    pub param_index: usize,
    /// Ordered along the branch.
    pub points: Vec<CyclePoint>,
    /// By arclength; end points included.
    pub special_points: Vec<CycleSpecialPoint>,
    /// Why each direction of the branch ended.
    pub ends: Vec<BranchEnd>,
    /// The index in `points` of the starting cycle.
    pub start_index: usize,
    /// Variational runs (the cost of the run).
    pub evaluations: usize,
}

impl CycleBranch {
    /// The special points of one kind.
    pub fn special(&self, kind: OrbitSpecialKind) -> impl Iterator<Item = &CycleSpecialPoint> {
        self.special_points.iter().filter(move |s| s.kind == kind)
    }
}

/// The orbit label of an engine's special point of a cycle branch (LP, BP, PD, NS, EP).
pub(crate) fn cycle_kind(kind: &SpecialKind) -> Option<OrbitSpecialKind> {
    match kind.label() {
        "LP" => Some(OrbitSpecialKind::LP),
        "BP" => Some(OrbitSpecialKind::BP),
        "PD" => Some(OrbitSpecialKind::PD),
        "NS" => Some(OrbitSpecialKind::NS),
        "EP" => Some(OrbitSpecialKind::EP),
        _ => None,
    }
}

fn point(y: &[f64], n: usize, fl: &CycleFloquet, arclength: f64, residual: f64) -> CyclePoint {
    let size = y.len() - 1;
    CyclePoint {
        param: y[size],
        period: y[size - 1],
        state0: y[..n].to_vec(),
        multipliers: fl.floquet.multipliers.clone(),
        trivial: fl.trivial,
        trivial_defect: fl.trivial_defect,
        stable: fl.floquet.stable,
        liouville_defect: fl.floquet.liouville_defect,
        arclength,
        residual,
    }
}

/// Follow the family of cycles through `start` (computed at the model's current parameters,
/// with the segments of `options.cycle`) in the parameter at index `param`. `model` is left
/// with its parameters as they were on entry.
pub fn continue_cycle<M: Model + ?Sized>(
    model: &mut M,
    start: &Cycle,
    param: usize,
    options: &CycleContinuationOptions,
) -> Result<CycleBranch, OrbitError> {
    let saved = model.params().to_vec();
    let result = follow(model, start, param, options);
    model.set_params(&saved);
    result
}

fn follow<M: Model + ?Sized>(
    model: &mut M,
    start: &Cycle,
    param: usize,
    options: &CycleContinuationOptions,
) -> Result<CycleBranch, OrbitError> {
    let n = model.dim();
    let m = options.cycle.segments;
    if start.segments != m || start.params.len() != model.params().len() {
        return Err(OrbitError::invalid(format!(
            "the start cycle was computed over {} segment(s), the continuation uses {m}",
            start.segments
        )));
    }
    model.set_params(&start.params);
    let p0 = start.params.get(param).copied().unwrap_or(f64::NAN);
    let c = &options.continuation;
    if !(p0 >= c.param_min && p0 <= c.param_max) {
        return Err(OrbitError::invalid(format!(
            "the start value {} = {p0} lies outside the range [{}, {}]",
            model.info().parameter_names.get(param).map_or("?", |s| s.as_str()),
            c.param_min,
            c.param_max
        )));
    }
    // The segment starts of the converged cycle: x_0 and its images over T/M, 2T/M, ...
    let mut z = start.state0.clone();
    if m > 1 {
        let mut strobe = crate::periodic::Stroboscopic::autonomous(&*model, &options.cycle.orbit, start.period)?;
        for j in 1..m {
            strobe.set_span(start.period * j as f64 / m as f64)?;
            z.extend(strobe.map(&*model, &start.state0)?);
        }
    }
    z.push(start.period);
    let mut y0 = z.clone();
    y0.push(p0);
    let mut copts = options.continuation.clone();
    copts.bounds.push(Bound {
        index: n * m,
        min: 0.0,
        max: options.max_period,
        name: "the period".into(),
    });
    let mut problem = CycleProblem::new(model, param, &z, &options.cycle)?;
    let branch = continue_branch(&mut problem, &y0, &copts)?;
    let mut points = Vec::with_capacity(branch.points.len());
    for bp in &branch.points {
        let fl = problem.floquet_at(&bp.y)?;
        points.push(point(&bp.y, n, &fl, bp.arclength, bp.residual));
    }
    let mut special_points = Vec::new();
    for sp in &branch.special_points {
        let Some(kind) = cycle_kind(&sp.kind) else {
            continue;
        };
        let Ok(fl) = problem.floquet_at(&sp.y) else {
            continue;
        };
        if kind == OrbitSpecialKind::NS && !is_neimark_sacker(&fl.nontrivial(), options.ns_rel_im) {
            continue;
        }
        special_points.push(CycleSpecialPoint {
            kind,
            point: point(&sp.y, n, &fl, sp.arclength, sp.residual),
            test_value: sp.test_value,
            located: sp.converged || sp.kind == SpecialKind::EP,
            note: sp.note.clone(),
        });
    }
    Ok(CycleBranch {
        param_index: param,
        points,
        special_points,
        ends: branch.ends.clone(),
        start_index: branch.start_index,
        evaluations: problem.evaluations(),
    })
}
