//! The start and the settings of a curve of equilibria in two parameters, and the computed
//! curve.

use super::kind::{SteadyCurveKind, SteadyCurveSpecialKind};
use crate::continuation::ContinuationOptions;
use crate::linalg::c64;
use crate::newton::NewtonOptions;
use crate::steady::{SteadyError, SteadySpecialPoint};

/// Where a curve starts: the equilibrium `state` of kind `kind` at `value` of the parameter
/// `param` (the model's other parameters as they are).
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyCurveStart {
    /// Whether the start is a fold or a Hopf point.
    pub kind: SteadyCurveKind,
    /// The name of the first parameter.
    pub param: String,
    /// Its value at the start.
    pub value: f64,
    /// The equilibrium at the start.
    pub state: Vec<f64>,
}

impl SteadyCurveStart {
    /// The start at the special point `special` (LP or H) of a branch in the parameter named
    /// `param`.
    pub fn at(param: &str, special: &SteadySpecialPoint) -> Result<SteadyCurveStart, SteadyError> {
        let kind = SteadyCurveKind::of(special.kind).ok_or_else(|| SteadyError::InvalidInput {
            message: format!(
                "a curve of equilibria starts at an LP or H point, not at an {} point",
                special.kind.label()
            ),
        })?;
        Ok(SteadyCurveStart {
            kind,
            param: param.into(),
            value: special.param,
            state: special.state.clone(),
        })
    }
}

/// Settings of [`continue_steady_curve`](super::continue_steady_curve).
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyCurveOptions {
    /// Range of the first parameter.
    pub range: (f64, f64),
    /// Range of the second parameter.
    pub range2: (f64, f64),
    /// Relative tolerance of the half planes (see [`Spectrum`](crate::steady::Spectrum)), and of the
    /// imaginary axis for telling a zero-Hopf or Hopf-Hopf point from a neutral saddle.
    pub stability_tol: f64,
    /// Step control, corrector and location settings (its own parameter range and bounds are
    /// replaced by `range` and `range2`; folds, branch points and loops of the curve itself are
    /// not detected).
    pub continuation: ContinuationOptions,
}

impl Default for SteadyCurveOptions {
    fn default() -> Self {
        SteadyCurveOptions {
            range: (f64::NEG_INFINITY, f64::INFINITY),
            range2: (f64::NEG_INFINITY, f64::INFINITY),
            stability_tol: 1e-8,
            continuation: ContinuationOptions {
                initial_step: 1e-2,
                min_step: 1e-9,
                max_step: 0.1,
                max_points: 2000,
                corrector: NewtonOptions {
                    max_iterations: 8,
                    residual_tol: 1e-12,
                    step_tol: 1e-13,
                    damped: true,
                    max_backtracks: 2,
                },
                // The cusp test is a difference quotient (relative noise about 1e-10): a
                // tighter arclength would only cost trials.
                location_tol: 1e-10,
                ..ContinuationOptions::default()
            },
        }
    }
}

impl SteadyCurveOptions {
    /// The defaults of curves of equilibria on energy levels
    /// ([`continue_level_curve`](super::continue_level_curve)): the undamped corrector of the
    /// families of level equilibria, which stops on a small Newton step where the residual
    /// reaches its rounding floor (`|rhs|` and `E` of order `1e2`-`1e3` leave `|H|` near
    /// `1e-12`, where a damped step can no longer decrease it), and steps up to 1 (the energy,
    /// of order `1e2` for the sleigh, dominates the arclength; steps of `0.1` in it would take
    /// thousands of points).
    pub fn on_levels() -> Self {
        let mut options = SteadyCurveOptions::default();
        options.continuation.corrector = NewtonOptions::corrector();
        options.continuation.max_step = 1.0;
        options
    }

    /// The same options with the ranges of both parameters.
    pub fn with_ranges(mut self, range: (f64, f64), range2: (f64, f64)) -> Self {
        self.range = range;
        self.range2 = range2;
        self
    }
}

/// A point of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyCurvePoint {
    /// The first parameter's value.
    pub param: f64,
    /// The second parameter's value.
    pub param2: f64,
    /// The equilibrium.
    pub state: Vec<f64>,
    /// The eigenvalues of `J`, as [`crate::steady::Spectrum`] orders them.
    pub eigenvalues: Vec<c64>,
    /// Signed arclength from the start (in `(x, p, q)`).
    pub arclength: f64,
    /// The values of the curve's test functions, in the order of
    /// [`SteadyCurve::tests`] (see the [`steady`](crate::steady) module doc for what each is).
    pub tests: Vec<f64>,
}

/// A special point of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyCurveSpecialPoint {
    /// CP, BT, GH, ZH, HH, or EP for an end of the curve.
    pub kind: SteadyCurveSpecialKind,
    /// The first parameter's value.
    pub param: f64,
    /// The second parameter's value.
    pub param2: f64,
    /// The equilibrium there.
    pub state: Vec<f64>,
    /// The eigenvalues of `J` there.
    pub eigenvalues: Vec<c64>,
    /// Signed arclength from the start.
    pub arclength: f64,
    /// The test function there (0 for ends).
    pub test_value: f64,
    /// The location met its tolerance (ends: true).
    pub located: bool,
    /// How it was located, or why the curve ended (EP).
    pub note: Option<String>,
}

/// A curve of folds or Hopf points of equilibria in two parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyCurve {
    /// Fold or Hopf curve.
    pub kind: SteadyCurveKind,
    /// The codimension-two points detected on it, in the order of each point's `tests`
    /// ([`SteadyCurveKind::tests`] for a curve of the full system; fewer on an energy level).
    pub tests: Vec<SteadyCurveSpecialKind>,
    /// The name of the first parameter.
    pub param_name: String,
    /// The name of the second parameter.
    pub param2_name: String,
    /// Ordered along the curve.
    pub points: Vec<SteadyCurvePoint>,
    /// By arclength; end points included.
    pub special_points: Vec<SteadyCurveSpecialPoint>,
}

impl SteadyCurve {
    /// The special points of one kind.
    pub fn special(&self, kind: SteadyCurveSpecialKind) -> impl Iterator<Item = &SteadyCurveSpecialPoint> {
        self.special_points.iter().filter(move |s| s.kind == kind)
    }

    /// The value of the test function of `which` at `point`, if the curve has that test.
    pub fn test_value(&self, point: &SteadyCurvePoint, which: SteadyCurveSpecialKind) -> Option<f64> {
        let k = self.tests.iter().position(|&t| t == which)?;
        point.tests.get(k).copied()
    }
}
