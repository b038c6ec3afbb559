//! The start and the settings of a bifurcation curve, and the computed curve.

use super::kind::{CurveKind, CurveSpecialKind};
use crate::continuation::ContinuationOptions;
use crate::linalg::c64;
use crate::newton::NewtonOptions;
use crate::periodic::branch::{OrbitBranch, OrbitSpecialPoint};
use crate::periodic::error::OrbitError;
use crate::periodic::options::OrbitOptions;
use crate::periodic::symmetric::SymmetryBreaking;

/// Where a bifurcation curve starts: the point `state0` of kind `kind` at `value` of the
/// parameter `param` (the model's other parameters as they are).
#[derive(Clone, Debug, PartialEq)]
pub struct CurveStart {
    /// Which curve: of LP, PD, NS or (symmetry-breaking) BP points.
    pub kind: CurveKind,
    /// The name of the first parameter, in which the start is a special point of a branch.
    pub param: String,
    /// The first parameter's value at the start.
    pub value: f64,
    /// The critical orbit's state at the section time.
    pub state0: Vec<f64>,
}

impl CurveStart {
    /// The start at the special point `special` (LP, PD or NS) of the orbit branch `branch`.
    pub fn at(branch: &OrbitBranch, special: &OrbitSpecialPoint) -> Result<CurveStart, OrbitError> {
        let kind = CurveKind::of(special.kind).ok_or_else(|| {
            OrbitError::invalid(format!(
                "a bifurcation curve starts at an LP, PD or NS point, not at an {} point",
                special.kind.label()
            ))
        })?;
        Ok(CurveStart {
            kind,
            param: branch.param_name.clone(),
            value: special.param,
            state0: special.state0.clone(),
        })
    }
}

impl CurveStart {
    /// The start at the located symmetry-breaking pitchfork `bp` of the symmetric family in
    /// the parameter `param` (see [`crate::periodic::pitchforks_on_branch`]).
    pub fn pitchfork(param: &str, bp: &SymmetryBreaking) -> CurveStart {
        CurveStart {
            kind: CurveKind::BP,
            param: param.into(),
            value: bp.param,
            state0: bp.state.clone(),
        }
    }
}

/// Settings of [`continue_bifurcation`](super::continue_bifurcation).
#[derive(Clone, Debug, PartialEq)]
pub struct CurveOptions {
    /// The map, shooting and Floquet settings of the critical orbits.
    pub orbit: OrbitOptions,
    /// Range of the first parameter.
    pub range: (f64, f64),
    /// Range of the second parameter.
    pub range2: (f64, f64),
    /// Step control, corrector and location settings (its own parameter range and bounds are
    /// replaced by `range` and `range2`; folds, branch points and loops of the curve itself are
    /// not detected, nor are its fold and branch-point tests used).
    pub continuation: ContinuationOptions,
}

impl Default for CurveOptions {
    fn default() -> Self {
        CurveOptions {
            orbit: OrbitOptions::default(),
            range: (f64::NEG_INFINITY, f64::INFINITY),
            range2: (f64::NEG_INFINITY, f64::INFINITY),
            continuation: ContinuationOptions {
                initial_step: 0.05,
                min_step: 1e-6,
                max_step: 1.0,
                max_points: 300,
                corrector: NewtonOptions {
                    max_iterations: 6,
                    residual_tol: 1e-10,
                    step_tol: 1e-12,
                    damped: true,
                    max_backtracks: 1,
                },
                max_tangent_angle: 0.5,
                // Codimension-two points need no more: the cusp test comes from a difference
                // quotient, whose noise would only cost trials below this.
                location_tol: 1e-8,
                max_location_evaluations: 25,
                ..ContinuationOptions::default()
            },
        }
    }
}

impl CurveOptions {
    /// These options with the ranges of the first and the second parameter.
    pub fn with_ranges(mut self, range: (f64, f64), range2: (f64, f64)) -> Self {
        self.range = range;
        self.range2 = range2;
        self
    }

    /// These options with the map, shooting and Floquet settings `orbit`.
    pub fn with_orbit(mut self, orbit: OrbitOptions) -> Self {
        self.orbit = orbit;
        self
    }
}

/// A point of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    /// The first parameter.
    pub param: f64,
    /// The second parameter.
    pub param2: f64,
    /// The critical orbit's state at the section time.
    pub state0: Vec<f64>,
    /// Its Floquet multipliers, `(re, im)` (on a pitchfork curve the squares of the
    /// eigenvalues of `DG`, one of which is `-1`).
    pub multipliers: Vec<c64>,
    /// The relative Liouville defect `|det Phi exp(-int tr J) - 1|` of its monodromy.
    pub liouville_defect: f64,
    /// Signed arclength from the start (in `(x, p, q)`).
    pub arclength: f64,
    /// The cusp test numerator `w^T (D_v Phi) v` (fold curves).
    pub quadratic: f64,
    /// `cos theta` of the critical pair `e^(+-i theta)` (NS curves).
    pub kappa: Option<f64>,
    /// The first Lyapunov coefficient `d` of the NS point (NS curves; see
    /// [`lyapunov`](crate::periodic::ns_lyapunov_coefficient)): negative where the torus born there attracts.
    pub first_lyapunov: Option<f64>,
}

/// A special point of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveSpecialPoint {
    /// CP, LPPD, R1 to R4, LPNS, PDNS, CH or EP.
    pub kind: CurveSpecialKind,
    /// The first parameter at the located point.
    pub param: f64,
    /// The second parameter there.
    pub param2: f64,
    /// The critical orbit's state at the section time there.
    pub state0: Vec<f64>,
    /// Its Floquet multipliers, `(re, im)`.
    pub multipliers: Vec<c64>,
    /// Signed arclength from the start, which orders it among the points.
    pub arclength: f64,
    /// The location met its tolerance (end points: true).
    pub located: bool,
    /// How it was located, or why the curve ended there (EP).
    pub note: Option<String>,
}

/// A curve of folds or flips in two parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct BifurcationCurve {
    /// Which codimension-one points the curve follows.
    pub kind: CurveKind,
    /// The name of the first parameter.
    pub param_name: String,
    /// The name of the second parameter.
    pub param2_name: String,
    /// Ordered along the curve.
    pub points: Vec<CurvePoint>,
    /// By arclength; end points included.
    pub special_points: Vec<CurveSpecialPoint>,
    /// Variational runs of the map.
    pub map_evaluations: usize,
}

impl BifurcationCurve {
    /// The special points of one kind.
    pub fn special(&self, kind: CurveSpecialKind) -> impl Iterator<Item = &CurveSpecialPoint> {
        self.special_points.iter().filter(move |s| s.kind == kind)
    }
}
