//! Families of cycles on an energy level: continued in a model parameter at fixed energy, or in
//! the energy at fixed parameters, with the special points of [`crate::cycle::branch`] (LP and
//! BP from the engine, PD and NS from the restricted multipliers). In a Hamiltonian system the
//! restricted multipliers come in pairs on the unit circle, where `psi_NS` vanishes identically:
//! NS labels are then meaningless, and they are kept only where the Neimark-Sacker check accepts
//! the pair.

use super::cycle::LevelCycle;
use super::floquet::LevelFloquet;
use super::problem::LevelCycleProblem;
use crate::continuation::{Bound, BranchEnd, SpecialKind, continue_branch};
use crate::cycle::branch::{CycleContinuationOptions, cycle_kind};
use crate::equilibria::branch::Restore;
use crate::equilibria::{FamilyParameter, StabilityKind};
use crate::linalg::c64;
use crate::periodic::bifurcation::is_neimark_sacker;
use crate::periodic::{OrbitError, OrbitSpecialKind};
use sleigh_generated::{Model, Parts};

/// A cycle of a family on an energy level.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelCyclePoint {
    /// The continued quantity: the model parameter, or the energy.
    pub param: f64,
    /// The energy level.
    pub energy: f64,
    /// The period.
    pub period: f64,
    /// The state where the phase condition holds.
    pub state0: Vec<f64>,
    /// The unfolding parameter (zero up to the corrector's tolerance).
    pub sigma: f64,
    /// The `n - 1` multipliers on the level, by decreasing modulus, the flow's trivial one
    /// included.
    pub multipliers: Vec<c64>,
    /// Index of the flow's trivial multiplier.
    pub trivial: usize,
    /// `|mu_flow - 1|`.
    pub trivial_defect: f64,
    /// `|mu_level - 1|`, the multiplier across the levels.
    pub level_defect: f64,
    /// From the restricted multipliers.
    pub stability: StabilityKind,
    /// Pseudo-arclength from the start.
    pub arclength: f64,
    /// `|residual|_inf` of the level shooting equations.
    pub residual: f64,
}

/// A special point of a level family.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelCycleSpecialPoint {
    /// LP, BP, PD, NS, or EP for an end.
    pub kind: OrbitSpecialKind,
    /// The cycle there.
    pub point: LevelCyclePoint,
    /// The located test function's value (0 for end points).
    pub test_value: f64,
    /// The location met its tolerance (end points: true).
    pub located: bool,
    /// How it was located, or why the branch ended.
    pub note: Option<String>,
}

/// A family of cycles on an energy level.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelCycleBranch {
    /// What was continued.
    pub parameter: FamilyParameter,
    /// Ordered along the branch.
    pub points: Vec<LevelCyclePoint>,
    /// By arclength, end points included.
    pub special_points: Vec<LevelCycleSpecialPoint>,
    /// Why each direction ended.
    pub ends: Vec<BranchEnd>,
    /// The index in `points` of the start.
    pub start_index: usize,
    /// Variational runs.
    pub evaluations: usize,
}

fn point(y: &[f64], n: usize, energy: f64, fl: &LevelFloquet, arclength: f64, residual: f64) -> LevelCyclePoint {
    let s = y.len() - 2;
    LevelCyclePoint {
        param: y[s + 1],
        energy,
        period: y[s - 1],
        state0: y[..n].to_vec(),
        sigma: y[s],
        multipliers: fl.restricted.floquet.multipliers.clone(),
        trivial: fl.restricted.trivial,
        trivial_defect: fl.restricted.trivial_defect,
        level_defect: fl.level_defect,
        stability: fl.stability,
        arclength,
        residual,
    }
}

/// Follow the family through `start` in `parameter` (a model parameter at the start's energy,
/// or the energy at its parameters) with the segments of `options.cycle`. The model's
/// parameters and parts are restored.
pub fn continue_level_cycle<M: Model + ?Sized>(
    model: &mut M,
    start: &LevelCycle,
    parameter: FamilyParameter,
    options: &CycleContinuationOptions,
) -> Result<LevelCycleBranch, OrbitError> {
    let n = model.dim();
    if start.segments != options.cycle.segments || start.params.len() != model.params().len() {
        return Err(OrbitError::invalid(format!(
            "the start cycle was computed over {} segment(s), the continuation uses {}",
            start.segments, options.cycle.segments
        )));
    }
    let guard = Restore {
        params: model.params().to_vec(),
        parts: model.parts(),
        model,
    };
    guard.model.set_params(&start.params);
    guard.model.set_parts(Parts::CONSERVATIVE);
    let p0 = match parameter {
        FamilyParameter::Model(k) => start.params.get(k).copied().unwrap_or(f64::NAN),
        FamilyParameter::Energy => start.energy,
    };
    let c = &options.continuation;
    if !(p0 >= c.param_min && p0 <= c.param_max) {
        return Err(OrbitError::invalid(format!(
            "the start value {p0} lies outside the range [{}, {}]",
            c.param_min, c.param_max
        )));
    }
    let mut problem = LevelCycleProblem::new(
        &mut *guard.model,
        parameter,
        start.energy,
        &start.state0,
        &options.cycle,
    )?;
    let mut y0 = problem.starts(&start.state0, start.period)?;
    let s = y0.len();
    y0.push(start.sigma);
    y0.push(p0);
    let mut copts = options.continuation.clone();
    copts.bounds.push(Bound {
        index: s - 1,
        min: 0.0,
        max: options.max_period,
        name: "the period".into(),
    });
    let branch = continue_branch(&mut problem, &y0, &copts)?;
    let level = |y: &[f64]| match parameter {
        FamilyParameter::Model(_) => start.energy,
        FamilyParameter::Energy => y[s + 1],
    };
    let mut points = Vec::with_capacity(branch.points.len());
    for bp in &branch.points {
        let fl = problem.floquet_at(&bp.y)?;
        points.push(point(&bp.y, n, level(&bp.y), &fl, bp.arclength, bp.residual));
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
        special_points.push(LevelCycleSpecialPoint {
            kind,
            point: point(&sp.y, n, level(&sp.y), &fl, sp.arclength, sp.residual),
            test_value: sp.test_value,
            located: sp.converged || sp.kind == SpecialKind::EP,
            note: sp.note.clone(),
        });
    }
    Ok(LevelCycleBranch {
        parameter,
        points,
        special_points,
        ends: branch.ends.clone(),
        start_index: branch.start_index,
        evaluations: problem.evaluations(),
    })
}
