//! Continuation of equilibrium families on an energy level, and the branch records of the CLI's
//! `continue-equilibria` JSON.

use super::error::EquilibriumError;
use super::family::{EquilibriumFamily, FamilyParameter};
use super::search::{SearchOptions, find_equilibria};
use super::stability::{StabilityKind, classify};
use crate::continuation::corrector::correct;
use crate::continuation::{Branch, BranchEnd, ContinuationOptions, SpecialKind, continue_branch};
use crate::linalg::c64;
use crate::newton::NewtonOptions;
use sleigh_generated::{Model, Parts};

/// Settings of [`continue_equilibrium`].
#[derive(Clone, Debug, PartialEq)]
pub struct FamilyOptions {
    /// The engine's settings, with the range of the continued parameter.
    pub continuation: ContinuationOptions,
    /// Relative tolerance of the stability classification.
    pub stability_tol: f64,
    /// Detect and locate Hopf points (test function `"H"`).
    pub hopf: bool,
}

impl FamilyOptions {
    /// The range of the continued parameter.
    pub fn with_range(mut self, min: f64, max: f64) -> Self {
        self.continuation = self.continuation.with_range(min, max);
        self
    }
}

impl Default for FamilyOptions {
    fn default() -> Self {
        FamilyOptions {
            continuation: ContinuationOptions {
                initial_step: 1e-2,
                min_step: 1e-9,
                max_step: 0.5,
                max_points: 5000,
                ..ContinuationOptions::default()
            },
            stability_tol: 1e-8,
            hopf: true,
        }
    }
}

/// A point of an equilibrium branch.
#[derive(Clone, Debug, PartialEq)]
pub struct EquilibriumPoint {
    /// The continued parameter (a model parameter, or the energy).
    pub param: f64,
    /// The equilibrium state `xi`, in the model's state order.
    pub state: Vec<f64>,
    /// Whether every restricted eigenvalue has real part below the tolerance band (`stability ==
    /// Stable`).
    pub stable: bool,
    /// The stability class on the energy level, from the restricted eigenvalues.
    pub stability: StabilityKind,
    /// Restricted eigenvalues.
    pub eigenvalues: Vec<c64>,
    /// The unfolding multiplier `mu` (zero up to rounding).
    pub multiplier: f64,
    /// Signed pseudo-arclength from the start point (negative on the backward side).
    pub arclength: f64,
}

/// A special point of an equilibrium branch: LP (two equilibria of the level collide), BP, EP,
/// or H (a complex pair of restricted eigenvalues on the imaginary axis).
#[derive(Clone, Debug, PartialEq)]
pub struct EquilibriumSpecialPoint {
    /// LP, BP, EP, or `User("H")` for a Hopf point (neutral saddles are not reported).
    pub kind: SpecialKind,
    /// The continued parameter at the located point.
    pub param: f64,
    /// The equilibrium state `xi` there.
    pub state: Vec<f64>,
    /// The restricted eigenvalues there, as `(re, im)` sorted by decreasing real part.
    pub eigenvalues: Vec<c64>,
    /// Whether every restricted eigenvalue has real part below the tolerance band there.
    pub stable: bool,
    /// `|H|_inf` of the unfolded system at the located point.
    pub residual: f64,
    /// The located test function's value (the minimally augmented `g` for a refined fold).
    pub test_value: f64,
    /// Whether the location met its tolerance (end points: always).
    pub converged: bool,
    /// How the point was located, or why its location is less accurate than asked, or (for an end
    /// point) why the branch ended.
    pub note: Option<String>,
    /// Signed pseudo-arclength from the start point, which orders it among the points.
    pub arclength: f64,
}

/// A change of stability between two consecutive points.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityChange {
    /// Between `points[index - 1]` and `points[index]`.
    pub index: usize,
    /// The class before the change (at `points[index - 1]`).
    pub from: StabilityKind,
    /// The class after the change (at `points[index]`).
    pub to: StabilityKind,
    /// The parameter of the special point that explains it (LP or H), else the midpoint.
    pub param: f64,
    /// The kind of the special point that explains it (LP or H), or `None` when none was located
    /// between the two points (`param` is then their midpoint).
    pub at: Option<SpecialKind>,
}

/// A continued family of equilibria.
#[derive(Clone, Debug, PartialEq)]
pub struct EquilibriumBranch {
    /// The continued quantity: a model parameter (by index) or the energy level.
    pub parameter: FamilyParameter,
    /// The fixed energy level (the starting level when continuing in the energy).
    pub energy: f64,
    /// The points, ordered along the branch: the backward side from its end, the start, the
    /// forward side.
    pub points: Vec<EquilibriumPoint>,
    /// Located LP, BP, EP and H points, sorted by arclength.
    pub special_points: Vec<EquilibriumSpecialPoint>,
    /// Every change of the stability class between consecutive points.
    pub stability_changes: Vec<StabilityChange>,
    /// Why each side ended.
    pub ends: Vec<BranchEnd>,
    /// Index of the start point in `points`.
    pub start_index: usize,
}

/// Restores parameters and parts of the model when the continuation is done, whatever happens.
pub(crate) struct Restore<'a, M: Model + ?Sized> {
    pub(crate) model: &'a mut M,
    pub(crate) params: Vec<f64>,
    pub(crate) parts: Parts,
}

impl<M: Model + ?Sized> Drop for Restore<'_, M> {
    fn drop(&mut self) {
        self.model.set_params(&self.params);
        self.model.set_parts(self.parts);
    }
}

/// Continue the family of equilibria through `state` (an equilibrium on the level `energy` at
/// the model's current parameters) in the parameter named `parameter` (or the energy, see
/// [`FamilyParameter::named`]) over the range of the options, in both directions (or as the
/// options say). The model's parameters and parts are restored afterwards.
pub fn continue_equilibrium<M: Model + ?Sized>(
    model: &mut M,
    state: &[f64],
    energy: f64,
    parameter: &str,
    options: &FamilyOptions,
) -> Result<EquilibriumBranch, EquilibriumError> {
    let parameter = FamilyParameter::named(&*model, parameter)?;
    let n = model.dim();
    if state.len() != n || !state.iter().all(|v| v.is_finite()) || !energy.is_finite() {
        return Err(EquilibriumError::InvalidInput {
            message: format!("the start must be {n} finite numbers and the energy finite"),
        });
    }
    let p0 = match parameter {
        FamilyParameter::Model(k) => model.params()[k],
        FamilyParameter::Energy => energy,
    };
    let guard = Restore {
        params: model.params().to_vec(),
        parts: model.parts(),
        model,
    };
    guard.model.set_parts(Parts::CONSERVATIVE);
    let mut family = EquilibriumFamily::new(
        &mut *guard.model,
        parameter,
        energy,
        options.stability_tol,
        options.hopf,
    );
    let mut y0 = state.to_vec();
    y0.push(0.0);
    y0.push(p0);
    let branch = continue_branch(&mut family, &y0, &options.continuation)?;
    Ok(convert(&branch, parameter, energy, n, options.stability_tol))
}

/// The engine's branch as an equilibrium branch.
fn convert(branch: &Branch, parameter: FamilyParameter, energy: f64, n: usize, tol: f64) -> EquilibriumBranch {
    let eig_of =
        |s: &Option<crate::continuation::Stability>| s.as_ref().map(|s| s.eigenvalues.clone()).unwrap_or_default();
    let points: Vec<EquilibriumPoint> = branch
        .points
        .iter()
        .map(|p| {
            let eigenvalues = eig_of(&p.stability);
            let stability = classify(&eigenvalues, tol);
            EquilibriumPoint {
                param: p.param,
                state: p.y[..n].to_vec(),
                stable: stability == StabilityKind::Stable,
                stability,
                eigenvalues,
                multiplier: p.y[n],
                arclength: p.arclength,
            }
        })
        .collect();
    let special_points: Vec<EquilibriumSpecialPoint> = branch
        .special_points
        .iter()
        .filter_map(|s| {
            let eigenvalues = eig_of(&s.stability);
            if s.kind == SpecialKind::User("H".into()) && !is_hopf(&eigenvalues) {
                // A neutral saddle (two real eigenvalues +-r): no stability change, not reported.
                return None;
            }
            Some(EquilibriumSpecialPoint {
                kind: s.kind.clone(),
                param: s.param,
                state: s.y[..n].to_vec(),
                stable: classify(&eigenvalues, tol) == StabilityKind::Stable,
                eigenvalues,
                residual: s.residual,
                test_value: s.test_value,
                converged: s.converged,
                note: s.note.clone(),
                arclength: s.arclength,
            })
        })
        .collect();
    let mut stability_changes = Vec::new();
    for i in 1..points.len() {
        let (a, b) = (&points[i - 1], &points[i]);
        if a.stability != b.stability {
            let explained = special_points.iter().find(|s| {
                (s.kind == SpecialKind::LP || s.kind == SpecialKind::User("H".into()))
                    && s.arclength >= a.arclength
                    && s.arclength <= b.arclength
            });
            stability_changes.push(StabilityChange {
                index: i,
                from: a.stability,
                to: b.stability,
                param: explained.map(|s| s.param).unwrap_or(0.5 * (a.param + b.param)),
                at: explained.map(|s| s.kind.clone()),
            });
        }
    }
    EquilibriumBranch {
        parameter,
        energy,
        points,
        special_points,
        stability_changes,
        ends: branch.ends.clone(),
        start_index: branch.start_index,
    }
}

/// A complex pair on the imaginary axis (relative to the spectral scale).
fn is_hopf(eigenvalues: &[c64]) -> bool {
    let scale = eigenvalues.iter().map(|l| l.norm()).fold(1e-300, f64::max);
    eigenvalues
        .iter()
        .any(|l| l.im.abs() > 1e-8 * scale && l.re.abs() <= 1e-6 * scale)
}

/// Does `branch` pass through the equilibrium `state` at the parameter value `p0`? Checked by
/// correcting, at `p = p0`, the linear interpolation of every pair of consecutive points that
/// brackets `p0`, and comparing to `dedup_tol`.
fn passes_through<M: Model + ?Sized>(
    model: &mut M,
    branch: &EquilibriumBranch,
    state: &[f64],
    p0: f64,
    options: &FamilyOptions,
    dedup_tol: f64,
) -> bool {
    let n = state.len();
    let scale = 1.0 + state.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
    let close = |x: &[f64]| x.iter().zip(state).all(|(a, b)| (a - b).abs() <= dedup_tol * scale);
    let mut family = EquilibriumFamily::new(model, branch.parameter, branch.energy, options.stability_tol, false);
    let newton = NewtonOptions::corrector();
    let mut e_p = vec![0.0; n + 2];
    e_p[n + 1] = 1.0;
    for w in branch.points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if (a.param - p0) * (b.param - p0) > 0.0 {
            continue;
        }
        if a.param == p0 && close(&a.state) || b.param == p0 && close(&b.state) {
            return true;
        }
        let theta = if b.param != a.param {
            (p0 - a.param) / (b.param - a.param)
        } else {
            0.0
        };
        let mut guess: Vec<f64> = a.state.iter().zip(&b.state).map(|(x, y)| x + theta * (y - x)).collect();
        guess.push(0.0);
        guess.push(p0);
        if let Ok(sol) = correct(&mut family, &guess, &e_p, p0, &newton)
            && close(&sol.x[..n])
        {
            return true;
        }
    }
    false
}

/// Continue every family found by [`find_equilibria`] on the level `energy` at the model's
/// current parameters, skipping equilibria that lie on a branch already computed (two
/// equilibria joined through a fold are one branch).
pub fn continue_equilibria<M: Model + ?Sized>(
    model: &mut M,
    energy: f64,
    parameter: &str,
    search: &SearchOptions,
    options: &FamilyOptions,
) -> Result<Vec<EquilibriumBranch>, EquilibriumError> {
    let name = parameter;
    let parameter = FamilyParameter::named(&*model, name)?;
    let report = find_equilibria(model, energy, search)?;
    let p0 = match parameter {
        FamilyParameter::Model(k) => model.params()[k],
        FamilyParameter::Energy => energy,
    };
    let mut branches: Vec<EquilibriumBranch> = Vec::new();
    for eq in &report.equilibria {
        let covered = {
            let guard = Restore {
                params: model.params().to_vec(),
                parts: model.parts(),
                model: &mut *model,
            };
            guard.model.set_parts(Parts::CONSERVATIVE);
            branches
                .iter()
                .any(|b| passes_through(&mut *guard.model, b, &eq.state, p0, options, search.dedup_tol))
        };
        if covered {
            continue;
        }
        branches.push(continue_equilibrium(model, &eq.state, energy, name, options)?);
    }
    Ok(branches)
}
