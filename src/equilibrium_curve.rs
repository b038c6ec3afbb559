//! A curve of folds (LP) or Hopf points (H) of equilibria in two parameters, from a guess of an
//! equilibrium, shared by `sleigh continue-equilibrium-curve` and
//! `sleigh.continue_equilibrium_curve`: the equilibrium near the guess (Newton), its branch in
//! the first parameter, the first point of the kind asked for on it, and that point followed in
//! both parameters ([`continue_steady_curve_from`]: the minimally augmented systems of Govaerts,
//! *Numerical Methods for Bifurcations of Dynamical Equilibria*, SIAM 2000, Ch. 4, with the
//! codimension-two points CP, BT, GH, ZH, HH located on the way). Each parameter must be the
//! model's and its range must contain its current value, where the branch and the curve start.
//!
//! With an energy level ([`level_equilibrium_curve`]) the same for the equilibria of the
//! conservative part on that level: the family through the guess in the first parameter at the
//! fixed level, its first LP or H point of the restricted spectrum, and the curve in (the first
//! parameter, the second), either of which may be the energy ([`continue_level_curve`]).

use crate::continued::{self, Front};
use sleigh_analysis::continuation::SpecialKind;
use sleigh_analysis::equilibria::{
    EquilibriumError, EquilibriumSpecialPoint, FamilyOptions, continue_equilibrium, polish_equilibrium,
};
use sleigh_analysis::steady::{
    BranchOptions, SteadyCurve, SteadyCurveOptions, SteadyError, SteadyOptions, SteadySpecialKind, SteadySpecialPoint,
    continue_level_curve, continue_steady, continue_steady_curve_from, find_equilibrium,
};
use sleigh_generated::Model;

/// Why the curve could not be computed: an error of the analysis (each front classifies it as
/// it does elsewhere), bad settings, or a branch without the point asked for.
#[derive(Clone, Debug)]
pub enum CurveError {
    /// Finding the equilibrium, continuing its branch or following the curve failed.
    Steady(SteadyError),
    /// A setting is wrong.
    Input(String),
    /// The branch has no point of the kind asked for.
    Numerical(String),
}

/// The settings of a curve, as given by a user.
#[derive(Clone, Copy, Debug)]
pub struct CurveSettings<'a> {
    /// A guess of an equilibrium on the branch that has the point.
    pub start: &'a [f64],
    /// The branch's parameter (the curve's first).
    pub param: &'a str,
    /// The curve's second parameter.
    pub param2: &'a str,
    /// `LP` or `H`.
    pub kind: &'a str,
    /// The interval of `param`.
    pub range: (f64, f64),
    /// The interval of `param2`.
    pub range2: (f64, f64),
}

/// How each front spells `param`, `param2`, `range`, `range2`.
fn spellings(front: Front) -> (&'static str, &'static str, &'static str, &'static str) {
    match front {
        Front::Cli => ("--param", "--param2", "--range", "--range2"),
        Front::Python => ("param", "param2", "range", "range2"),
    }
}

/// `LP` or `H`, with the two parameters checked to differ.
fn checked_kind<'a>(s: &CurveSettings<'a>, front: Front) -> Result<&'a str, CurveError> {
    let kind = match front {
        Front::Cli => "--type",
        Front::Python => "kind",
    };
    let (param, param2, _, _) = spellings(front);
    if !matches!(s.kind, "LP" | "H") {
        return Err(CurveError::Input(format!("{kind}: `{}` is not one of LP, H", s.kind)));
    }
    if s.param == s.param2 {
        return Err(CurveError::Input(format!(
            "{param} and {param2} are both `{}`: a curve needs two different parameters",
            s.param
        )));
    }
    Ok(s.kind)
}

fn level_error(e: EquilibriumError) -> CurveError {
    match e {
        EquilibriumError::InvalidInput { message } => CurveError::Input(format!("equilibria: {message}")),
        other => CurveError::Numerical(other.to_string()),
    }
}

/// The point the curve of level equilibria starts from (on the family through `s.start` in
/// `param` on the level `energy`) and the curve; either parameter may be `energy` (its range
/// then contains `energy`).
pub fn level_equilibrium_curve(
    model: &mut dyn Model,
    s: &CurveSettings<'_>,
    energy: f64,
    front: Front,
) -> Result<(EquilibriumSpecialPoint, SteadyCurve), CurveError> {
    let (param, param2, range, range2) = spellings(front);
    let wanted = match checked_kind(s, front)? {
        "LP" => SpecialKind::LP,
        _ => SpecialKind::User("H".into()),
    };
    if !energy.is_finite() {
        return Err(CurveError::Input(format!("energy: {energy} is not a finite number")));
    }
    for (name, r, spelled) in [
        (s.param, s.range, (param, range)),
        (s.param2, s.range2, (param2, range2)),
    ] {
        continued::family_parameter(&*model, energy, name, r, front, spelled).map_err(CurveError::Input)?;
    }
    let options = FamilyOptions::default().with_range(s.range.0, s.range.1);
    let eq =
        polish_equilibrium(model, s.start, energy, &Default::default(), options.stability_tol).map_err(level_error)?;
    let branch = continue_equilibrium(model, &eq.state, energy, s.param, &options).map_err(level_error)?;
    let Some(start) = branch.special_points.iter().find(|p| p.kind == wanted) else {
        return Err(CurveError::Numerical(format!(
            "no {} point on the family of equilibria of the level E = {energy} in {} over [{}, {}]: \
             nothing to follow",
            s.kind, s.param, s.range.0, s.range.1
        )));
    };
    let curve_options = SteadyCurveOptions::on_levels().with_ranges(s.range, s.range2);
    let curve = continue_level_curve(model, &branch, start, s.param2, &curve_options).map_err(CurveError::Steady)?;
    Ok((start.clone(), curve))
}

/// The point the curve starts from (on the branch in `param`) and the curve.
pub fn equilibrium_curve(
    model: &mut dyn Model,
    s: &CurveSettings<'_>,
    front: Front,
) -> Result<(SteadySpecialPoint, SteadyCurve), CurveError> {
    let (param, param2, range, range2) = spellings(front);
    let wanted = match checked_kind(s, front)? {
        "LP" => SteadySpecialKind::LP,
        _ => SteadySpecialKind::H,
    };
    let mut k = 0;
    for (name, r, spelled) in [
        (s.param2, s.range2, (param2, range2)),
        (s.param, s.range, (param, range)),
    ] {
        let hint = match front {
            Front::Cli => format!("; set it with --set {name}=VALUE"),
            Front::Python => format!("; set it with model.with_params({name}=...)"),
        };
        k = continued::parameter_in_range(model.info(), model.params(), name, r, front, spelled, ("", &hint))
            .map_err(CurveError::Input)?;
    }
    let eq = find_equilibrium(&*model, s.start, &SteadyOptions::default()).map_err(CurveError::Steady)?;
    let branch =
        continue_steady(model, &eq.state, k, s.range, &BranchOptions::default()).map_err(CurveError::Steady)?;
    let Some(start) = branch.special_points.iter().find(|p| p.kind == wanted) else {
        return Err(CurveError::Numerical(format!(
            "no {} point on the branch in {} over [{}, {}]: nothing to follow",
            s.kind, s.param, s.range.0, s.range.1
        )));
    };
    let options = SteadyCurveOptions::default().with_ranges(s.range, s.range2);
    let curve = continue_steady_curve_from(model, &branch, start, s.param2, &options).map_err(CurveError::Steady)?;
    Ok((start.clone(), curve))
}
