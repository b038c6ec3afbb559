//! The output of a continuation run: the points of the branch, its special points, and why it
//! ended on each side.

use super::options::Direction;
use super::problem::Stability;
use std::fmt;

/// A computed point of the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint {
    /// The point: the unknowns of `H(y) = 0`, the continuation parameter at `param_index`.
    pub y: Vec<f64>,
    /// Unit tangent, oriented along the forward direction of the whole branch.
    pub tangent: Vec<f64>,
    /// `y[param_index]`.
    pub param: f64,
    /// Signed pseudo-arclength from the start point (negative on the backward side).
    pub arclength: f64,
    /// `|H(y)|_inf`.
    pub residual: f64,
    /// The problem's stability verdict and eigenvalues at the point, if it judges stability.
    pub stability: Option<Stability>,
    /// Corrector iterations.
    pub iterations: usize,
    /// The problem's test functions at the point (see
    /// [`ContinuationProblem::test_functions`](super::ContinuationProblem::test_functions)).
    pub test_values: Vec<f64>,
}

/// The type of a special point, labelled as AUTO-07p does.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SpecialKind {
    /// Limit point (fold) in the parameter.
    LP,
    /// Branch point (two branches cross).
    BP,
    /// End point of the computed branch.
    EP,
    /// A zero of one of the problem's test functions, with its label.
    User(String),
}

impl SpecialKind {
    /// `"LP"`, `"BP"`, `"EP"`, or the problem's label.
    pub fn label(&self) -> &str {
        match self {
            SpecialKind::LP => "LP",
            SpecialKind::BP => "BP",
            SpecialKind::EP => "EP",
            SpecialKind::User(s) => s,
        }
    }
}

impl fmt::Display for SpecialKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// A located special point.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecialPoint {
    /// LP, BP, EP, or the label of one of the problem's test functions.
    pub kind: SpecialKind,
    /// The located point: the unknowns of `H(y) = 0`.
    pub y: Vec<f64>,
    /// The unit tangent there, oriented along the forward direction of the branch.
    pub tangent: Vec<f64>,
    /// `y[param_index]` at the located point.
    pub param: f64,
    /// Signed pseudo-arclength from the start point, which orders it among the points.
    pub arclength: f64,
    /// `|H(y)|_inf` at the located point.
    pub residual: f64,
    /// The located test function's value there (for a refined fold, the minimally augmented
    /// `g`; for an end point, 0; NaN for a point located by the problem or on a level, where
    /// it is not evaluated).
    pub test_value: f64,
    /// The problem's stability verdict at the located point, if it judges stability.
    pub stability: Option<Stability>,
    /// True when the location met its tolerance (end points: always).
    pub converged: bool,
    /// Trial corrections (plus extended-system iterations for a refined fold).
    pub evaluations: usize,
    /// How the point was located, or why its location is less accurate than asked, or (for
    /// an end point) why the branch ended.
    pub note: Option<String>,
}

/// Why one side of a branch ended.
#[derive(Clone, Debug, PartialEq)]
pub enum EndReason {
    /// The parameter (or the bounded component `name`, see
    /// [`Bound`](super::options::Bound)) reached the end of its range; the last point is on the
    /// bound.
    RangeEnd {
        /// The limit reached (`param_min`, `param_max` or a [`Bound`](super::options::Bound)'s).
        bound: f64,
        /// Which component reached it: `"parameter"` (the continuation parameter) or the bound's
        /// name.
        name: String,
    },
    /// The point limit of the run was reached.
    MaxPoints {
        /// The limit, [`ContinuationOptions::max_points`](super::ContinuationOptions::max_points).
        points: usize,
    },
    /// Steps kept failing until the step size fell below its minimum.
    StepUnderflow {
        /// The halved step that fell below `min_step`.
        step: f64,
        /// Why the last attempted step failed (a corrector failure, a turn too sharp, ...).
        last_failure: String,
    },
    /// The branch came back to its start point.
    ClosedLoop,
    /// The problem ended the branch: the point reached is not of the kind it follows (see
    /// [`ContinuationProblem::ends_before`](super::ContinuationProblem::ends_before)), or its
    /// state could not follow it (see
    /// [`ContinuationProblem::accept`](super::ContinuationProblem::accept)).
    ProblemEnd {
        /// The problem's reason.
        message: String,
    },
    /// An unrecoverable failure (a problem evaluation error at an accepted point, a failed
    /// landing on the range bound).
    Failure {
        /// What failed, and where.
        message: String,
    },
}

impl fmt::Display for EndReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EndReason::RangeEnd { bound, name } => write!(f, "range end: {name} reached {bound}"),
            EndReason::MaxPoints { points } => write!(f, "maximum number of points ({points}) reached"),
            EndReason::StepUnderflow { step, last_failure } => {
                write!(f, "step size underflow (step {step:.2e}); last failure: {last_failure}")
            }
            EndReason::ProblemEnd { message } => f.write_str(message),
            EndReason::ClosedLoop => write!(f, "closed loop: the branch returned to its start point"),
            EndReason::Failure { message } => write!(f, "failure: {message}"),
        }
    }
}

/// The end of one side of the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchEnd {
    /// [`Direction::Forward`] or [`Direction::Backward`].
    pub direction: Direction,
    /// Why it ended.
    pub reason: EndReason,
    /// Points computed on this side (the start excluded).
    pub points: usize,
}

/// A continued branch.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// Ordered along the branch: the backward side (from its end), the start, the forward side.
    pub points: Vec<BranchPoint>,
    /// Sorted by arclength; end points (EP) included.
    pub special_points: Vec<SpecialPoint>,
    /// One entry per side computed.
    pub ends: Vec<BranchEnd>,
    /// The index of the continuation parameter in `y`.
    pub param_index: usize,
    /// Index of the start point in `points`.
    pub start_index: usize,
}

impl Branch {
    /// The special points of one kind.
    pub fn special(&self, kind: &SpecialKind) -> impl Iterator<Item = &SpecialPoint> {
        let kind = kind.clone();
        self.special_points.iter().filter(move |s| s.kind == kind)
    }
}
