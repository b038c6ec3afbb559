//! A curve of folds (LP) or Hopf points (H) of equilibria in two parameters, from a guess of an
//! equilibrium, shared by `sleigh continue-equilibrium-curve` and
//! `sleigh.continue_equilibrium_curve`: the equilibrium near the guess (Newton), its branch in
//! the first parameter, the first point of the kind asked for on it, and that point followed in
//! both parameters ([`continue_steady_curve_from`]: the minimally augmented systems of Govaerts,
//! *Numerical Methods for Bifurcations of Dynamical Equilibria*, SIAM 2000, Ch. 4, with the
//! codimension-two points CP, BT, GH, ZH, HH located on the way). Each parameter must be the
//! model's and its range must contain its current value, where the branch and the curve start.

use crate::continued::{self, Front};
use sleigh_analysis::steady::{
    BranchOptions, SteadyCurve, SteadyCurveOptions, SteadyError, SteadyOptions, SteadySpecialKind, SteadySpecialPoint,
    continue_steady, continue_steady_curve_from, find_equilibrium,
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

/// The point the curve starts from (on the branch in `param`) and the curve.
pub fn equilibrium_curve(
    model: &mut dyn Model,
    s: &CurveSettings<'_>,
    front: Front,
) -> Result<(SteadySpecialPoint, SteadyCurve), CurveError> {
    let (kind, param, param2, range, range2) = match front {
        Front::Cli => ("--type", "--param", "--param2", "--range", "--range2"),
        Front::Python => ("kind", "param", "param2", "range", "range2"),
    };
    let wanted = match s.kind {
        "LP" => SteadySpecialKind::LP,
        "H" => SteadySpecialKind::H,
        other => return Err(CurveError::Input(format!("{kind}: `{other}` is not one of LP, H"))),
    };
    if s.param == s.param2 {
        return Err(CurveError::Input(format!(
            "{param} and {param2} are both `{}`: a curve needs two different parameters",
            s.param
        )));
    }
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
