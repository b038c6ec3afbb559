//! The first cycle of a branch of limit cycles of an autonomous model, shared by `sleigh
//! continue-cycle` and `sleigh.continue_cycle`: the cycle near a guess (shooting with the period
//! free, [`find_cycle`]), or the cycle born at the K-th Hopf point of the branch of equilibria
//! through a start (as `continue-equilibria --start` finds it).
//!
//! At a Hopf point `(x*, p*)` with critical pair `+- i omega` and first Lyapunov coefficient
//! `l1 != 0`, the cycles near it have amplitude `a ~ sqrt(-mu'(p*) (p - p*) / l1)` (Kuznetsov,
//! *Elements of Applied Bifurcation Theory*, 3rd ed., Thm. 3.4 and Sec. 3.5), `mu'` the
//! transversality `d Re lambda / dp`; [`cycle_from_hopf`] inverts this for the amplitude asked
//! for (by default `0.01 (1 + |x*|_inf)`) and corrects the predicted cycle by shooting. Without
//! `l1` (a degenerate or unknown normal form) there is no amplitude law and no start. The first
//! cycle must lie in the continuation's range, and the branch is continued away from `p*`,
//! towards larger cycles.

use crate::continued::Front;
use sleigh_analysis::continuation::Direction;
use sleigh_analysis::cycle::{Cycle, CycleContinuationOptions, HopfCycle, HopfPoint, cycle_from_hopf, find_cycle};
use sleigh_analysis::periodic::OrbitError;
use sleigh_analysis::steady::{
    BranchOptions, SteadyError, SteadyOptions, SteadySpecialKind, SteadySpecialPoint, continue_steady, find_equilibrium,
};
use sleigh_generated::Model;

/// Where the first cycle comes from.
#[derive(Clone, Copy, Debug)]
pub enum CycleFrom<'a> {
    /// The cycle through (near) `guess`, with period near `period` (default: the first return).
    Guess {
        /// A state on or near the cycle.
        guess: &'a [f64],
        /// A guess of the period.
        period: Option<f64>,
    },
    /// The cycle born at the `k`-th (1, 2, ... by arclength) H point of the equilibrium branch
    /// through `start`, of the normal form's amplitude `amplitude` (default `0.01 (1 + |x*|)`).
    Hopf {
        /// Which H point.
        k: usize,
        /// An equilibrium (or a guess of it, polished by Newton) on the branch.
        start: &'a [f64],
        /// The amplitude `2 |z|` of the first cycle in the normal form.
        amplitude: Option<f64>,
    },
}

/// Why the first cycle could not be found: an error of the analysis (each front classifies
/// these as it does elsewhere), or a failure of the start's own checks.
#[derive(Clone, Debug)]
pub enum StartError {
    /// Finding the equilibrium or continuing its branch failed.
    Steady(SteadyError),
    /// Finding the cycle failed.
    Cycle(OrbitError),
    /// The start asked for does not exist (no such H point, a first cycle outside the range).
    Input(String),
    /// The start exists but its numbers fail (no first Lyapunov coefficient).
    Numerical(String),
}

/// The first cycle, and at a Hopf start the H point and what the normal form predicted.
#[derive(Clone, Debug)]
pub struct CycleStart {
    /// The cycle the branch is continued from.
    pub cycle: Cycle,
    /// The H point and the normal form's first cycle (`None` for a start from a guess).
    pub hopf: Option<(SteadySpecialPoint, HopfCycle)>,
}

/// A setting as the front spells it.
fn spelled(front: Front, cli: &'static str, python: &'static str) -> &'static str {
    match front {
        Front::Cli => cli,
        Front::Python => python,
    }
}

/// The first cycle of the branch in the parameter `param` (its index) over `range` (checked by
/// the caller to contain its value), with `options.cycle` for the shooting; at a Hopf start,
/// `options.continuation.direction` is set to lead away from the H point.
pub fn start_cycle(
    model: &mut dyn Model,
    from: CycleFrom<'_>,
    param: usize,
    range: (f64, f64),
    options: &mut CycleContinuationOptions,
    front: Front,
) -> Result<CycleStart, StartError> {
    let (k, start, amplitude) = match from {
        CycleFrom::Guess { guess, period } => {
            let cycle = find_cycle(&*model, guess, period, &options.cycle).map_err(StartError::Cycle)?;
            return Ok(CycleStart { cycle, hopf: None });
        }
        CycleFrom::Hopf { k, start, amplitude } => (k, start, amplitude),
    };
    let name = model.info().parameter_names[param].clone();
    let which = match front {
        Front::Cli => format!("continue-cycle --from-hopf {k}"),
        Front::Python => format!("continue_cycle(from_hopf={k})"),
    };
    let eq = find_equilibrium(&*model, start, &SteadyOptions::default()).map_err(StartError::Steady)?;
    let branch =
        continue_steady(model, &eq.state, param, range, &BranchOptions::default()).map_err(StartError::Steady)?;
    let hs: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SteadySpecialKind::H)
        .collect();
    let Some(h) = k.checked_sub(1).and_then(|i| hs.get(i)) else {
        return Err(StartError::Input(format!(
            "{which}: the equilibrium branch through {:?} in {name} over [{}, {}] has {} H point(s); see them \
             with {}",
            eq.state,
            range.0,
            range.1,
            hs.len(),
            spelled(
                front,
                "`sleigh continue-equilibria --start`",
                "`sleigh.continue_equilibria(start=...)`"
            )
        )));
    };
    let data = h
        .hopf
        .as_ref()
        .ok_or_else(|| StartError::Numerical("internal: an H point without its normal form".into()))?;
    let l1 = data.lyapunov.clone().map_err(|why| {
        StartError::Numerical(format!(
            "{which}: the first Lyapunov coefficient at {name} = {} is unknown ({why}): the normal form gives \
             no amplitude; start from {} instead",
            h.param,
            spelled(front, "--guess and --period", "guess= and period=")
        ))
    })?;
    let point = HopfPoint {
        state: h.state.clone(),
        param,
        value: h.param,
        omega: data.frequency,
        l1,
    };
    let amplitude = amplitude.unwrap_or(0.01 * (1.0 + point.state.iter().fold(0.0, |s: f64, v| s.max(v.abs()))));
    let hc = cycle_from_hopf(model, &point, amplitude, &options.cycle).map_err(StartError::Cycle)?;
    if !(range.0 <= hc.param_value && hc.param_value <= range.1) {
        let shown = match front {
            Front::Cli => format!("--range {}:{}", range.0, range.1),
            Front::Python => format!("range=({}, {})", range.0, range.1),
        };
        return Err(StartError::Input(format!(
            "{}: the first cycle (amplitude {amplitude}) lies at {name} = {}, outside {shown}; widen the range or \
             lower {}",
            spelled(front, "continue-cycle --from-hopf", "continue_cycle(from_hopf=...)"),
            hc.param_value,
            spelled(front, "--amplitude", "amplitude=")
        )));
    }
    // Away from the H point: towards larger cycles.
    options.continuation.direction = if hc.param_value > point.value {
        Direction::Forward
    } else {
        Direction::Backward
    };
    Ok(CycleStart {
        cycle: hc.cycle.clone(),
        hopf: Some(((*h).clone(), hc)),
    })
}
