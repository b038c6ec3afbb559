//! Settings of a continuation run.

use crate::newton::NewtonOptions;
use std::fmt;
use std::sync::Arc;

/// Which way to go from the start point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Along the tangent whose parameter component is positive (at a start on a fold, whose
    /// first non-zero component is positive).
    Forward,
    /// The opposite way.
    Backward,
    /// Forward, then backward from the same start (skipped if the forward run closed a loop).
    Both,
}

/// A component of `y` kept within a range like the continuation parameter: a curve in two
/// parameters ends where either leaves its range.
#[derive(Clone, Debug, PartialEq)]
pub struct Bound {
    /// The component of `y`.
    pub index: usize,
    /// The lower end of the range.
    pub min: f64,
    /// The upper end of the range.
    pub max: f64,
    /// How the range end names it (`"parameter 2"`).
    pub name: String,
}

/// What the run tells an [`Observer`] as it goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunEvent {
    /// A point was accepted on the branch.
    Point,
    /// A special point was detected (and located) in the last step.
    Special,
}

/// A callback told of every accepted point and special point of a run, as it happens: for a
/// progress display (the command line's, on a terminal). The default tells no one.
#[derive(Clone, Default)]
pub struct Observer(Option<Arc<dyn Fn(RunEvent) + Send + Sync>>);

impl Observer {
    /// An observer that calls `tell` with each event.
    pub fn new(tell: impl Fn(RunEvent) + Send + Sync + 'static) -> Self {
        Observer(Some(Arc::new(tell)))
    }

    pub(crate) fn tell(&self, event: RunEvent) {
        if let Some(tell) = &self.0 {
            tell(event)
        }
    }
}

impl fmt::Debug for Observer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.0.is_some() {
            "Observer(..)"
        } else {
            "Observer(none)"
        })
    }
}

// Options compare equal when they tell the same callback (or none): a closure has no value to
// compare.
impl PartialEq for Observer {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        }
    }
}

/// Step control, limits and location settings of [`super::continue_branch`].
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuationOptions {
    /// First arclength step.
    pub initial_step: f64,
    /// The run ends (end point "step size underflow") when a failing step must be halved below
    /// this.
    pub min_step: f64,
    /// Largest arclength step.
    pub max_step: f64,
    /// Factor applied to the step after a corrector that converged in at most
    /// `fast_iterations` iterations.
    pub step_growth: f64,
    /// The corrector iterations at or below which the next step grows by `step_growth`.
    pub fast_iterations: usize,
    /// Accepted points per direction (the start point not counted); with the step underflow
    /// and the location limits, this bounds the work of a run.
    pub max_points: usize,
    /// Limits of the continuation parameter; the run ends with a corrected point exactly on the
    /// limit it crosses.
    pub param_min: f64,
    /// Upper limit of the continuation parameter.
    pub param_max: f64,
    /// Further bounded components, with the same landing on the bound they cross.
    pub bounds: Vec<Bound>,
    /// Which way to go from the start.
    pub direction: Direction,
    /// The pseudo-arclength corrector (undamped Newton that fails fast by default).
    pub corrector: NewtonOptions,
    /// Largest angle (radians) between consecutive tangents; a step turning more is retried
    /// with half the step (guards against jumping between branches).
    pub max_tangent_angle: f64,
    /// Largest corrector displacement `|y - y_pred|_2` relative to the step.
    pub max_correction: f64,
    /// Absolute tolerance on the arclength of a located special point (the parameter error is
    /// at most this times `|dp/ds| <= 1`, and for folds of order its square).
    pub location_tol: f64,
    /// Most trial corrections of the search for one special point.
    pub max_location_evaluations: usize,
    /// Detect folds (sign changes of the parameter component of the tangent).
    pub detect_folds: bool,
    /// Polish located folds with the minimally augmented system (see [`fold`](crate::continuation::fold_test)).
    pub refine_folds: bool,
    /// Detect branch points (sign changes of `det [dH/dy; t^T]`).
    pub detect_branch_points: bool,
    /// End a run that comes back to its start point (a closed branch).
    pub detect_loops: bool,
    /// Told of each accepted point and special point (progress).
    pub observer: Observer,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            initial_step: 1e-2,
            min_step: 1e-8,
            max_step: 0.1,
            step_growth: 1.5,
            fast_iterations: 3,
            max_points: 1000,
            param_min: f64::NEG_INFINITY,
            param_max: f64::INFINITY,
            bounds: Vec::new(),
            direction: Direction::Both,
            corrector: NewtonOptions::corrector(),
            max_tangent_angle: 0.5,
            max_correction: 0.5,
            location_tol: 1e-12,
            max_location_evaluations: 60,
            detect_folds: true,
            refine_folds: true,
            detect_branch_points: true,
            detect_loops: true,
            observer: Observer::default(),
        }
    }
}

impl ContinuationOptions {
    /// These options with the continuation parameter in `[min, max]`.
    pub fn with_range(mut self, min: f64, max: f64) -> Self {
        self.param_min = min;
        self.param_max = max;
        self
    }

    /// These options with the initial, minimal and maximal arclength steps.
    pub fn with_steps(mut self, initial: f64, min: f64, max: f64) -> Self {
        self.initial_step = initial;
        self.min_step = min;
        self.max_step = max;
        self
    }

    /// These options going the given way from the start.
    pub fn with_direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// These options with at most `n` accepted points per direction.
    pub fn with_max_points(mut self, n: usize) -> Self {
        self.max_points = n;
        self
    }

    /// These settings for a curve of codimension-one points in two parameters, the components
    /// `index` and `index + 1` of `y`: both are bounds of the driver (the engine's own
    /// parameter has none, so that a range end names which parameter it reached), and folds,
    /// branch points and loops of the curve are no special points of it.
    pub fn for_curve(&self, index: usize, range: (f64, f64), range2: (f64, f64)) -> ContinuationOptions {
        let bound = |index: usize, range: (f64, f64), name: &str| Bound {
            index,
            min: range.0,
            max: range.1,
            name: name.into(),
        };
        ContinuationOptions {
            param_min: f64::NEG_INFINITY,
            param_max: f64::INFINITY,
            bounds: vec![
                bound(index, range, "parameter 1"),
                bound(index + 1, range2, "parameter 2"),
            ],
            detect_folds: false,
            refine_folds: false,
            detect_branch_points: false,
            detect_loops: false,
            ..self.clone()
        }
    }

    /// A sentence naming the first unusable setting, if any.
    pub(crate) fn validate(&self) -> Result<(), String> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(positive(self.min_step) && positive(self.initial_step) && positive(self.max_step)) {
            return Err("step sizes must be finite and positive".into());
        }
        if !(self.min_step <= self.initial_step && self.initial_step <= self.max_step) {
            return Err(format!(
                "steps must satisfy min <= initial <= max (got {:e} <= {:e} <= {:e})",
                self.min_step, self.initial_step, self.max_step
            ));
        }
        if !(self.step_growth.is_finite() && self.step_growth >= 1.0) {
            return Err("step growth must be at least 1".into());
        }
        if self.param_min.is_nan() || self.param_max.is_nan() || self.param_min > self.param_max {
            return Err(format!(
                "empty parameter range [{}, {}]",
                self.param_min, self.param_max
            ));
        }
        if let Some(b) = self
            .bounds
            .iter()
            .find(|b| b.min.is_nan() || b.max.is_nan() || b.min > b.max)
        {
            return Err(format!("empty range [{}, {}] of {}", b.min, b.max, b.name));
        }
        if !(self.max_tangent_angle > 0.0 && self.max_correction > 0.0 && self.location_tol >= 0.0) {
            return Err("angle, correction and location tolerances must be positive".into());
        }
        Ok(())
    }
}

/// `range` widened by `margin` and a tenth of its width: where a curve's corrector may still
/// evaluate the model (beyond, a point is refused as running away).
pub(crate) fn evaluation_window(range: (f64, f64), margin: f64) -> (f64, f64) {
    let w = range.1 - range.0;
    let m = margin + if w.is_finite() { 0.1 * w } else { 0.0 };
    (range.0 - m, range.1 + m)
}

/// Sets the two parameters of a curve, `indices`, to `values` (the last two unknowns of a curve
/// point), refusing a value outside its [`evaluation_window`] (a corrector running away).
pub(crate) fn set_curve_params<M: sleigh_generated::Model + ?Sized>(
    model: &mut M,
    indices: [usize; 2],
    windows: [(f64, f64); 2],
    values: &[f64],
) -> Result<(), String> {
    for ((idx, win), &v) in indices.into_iter().zip(windows).zip(values) {
        if !v.is_finite() || v < win.0 || v > win.1 {
            return Err(format!(
                "parameter value {v} is far outside its range (window [{}, {}])",
                win.0, win.1
            ));
        }
        if model.params()[idx] != v {
            model.set_param(idx, v);
        }
    }
    Ok(())
}
