//! What a caller chooses about an integration (tolerances, step limits, the step-size
//! controller) and what it learns about the run afterwards (statistics).

/// Mixed absolute/relative tolerance on the state: component `i` of the local error estimate is
/// measured against `atol + rtol * max(|x_i|, |x_new_i|)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance: the allowed local error per unit of `|x_i|`.
    pub rtol: f64,
    /// Absolute tolerance, in the units of the state: what matters for components near zero.
    pub atol: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
        }
    }
}

/// Parameters of the DOP853 step-size controller.
///
/// After a step with error norm `err` the new step is `h * clamp(safety * err^(-1/8 + 0.2 beta) *
/// err_prev^beta, min_factor, max_factor)`; `beta = 0` is the elementary controller that
/// `dop853.f` uses by default, `beta` about `0.04` the stabilised (PI) variant of Lund.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepControl {
    /// Factor (at most 1) on the step ratio the error estimate predicts, so that the next step is
    /// likely accepted.
    pub safety: f64,
    /// Smallest ratio `h_new / h` (`fac1` of `dop853.f`).
    pub min_factor: f64,
    /// Largest ratio `h_new / h` (`fac2` of `dop853.f`).
    pub max_factor: f64,
    /// Exponent on the previous error norm `err_prev`: 0 for the elementary controller, about
    /// 0.04 for the PI controller (smoother step sequences).
    pub beta: f64,
}

impl Default for StepControl {
    fn default() -> Self {
        StepControl {
            safety: 0.9,
            min_factor: 0.333,
            max_factor: 6.0,
            beta: 0.0,
        }
    }
}

/// Options of an integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Tolerances on the local error estimate of each step (unused with `fixed_steps`).
    pub tol: Tolerances,
    /// Largest number of attempted (accepted + rejected) steps.
    pub max_steps: usize,
    /// Initial step size (its sign is ignored); `None` selects it by Hairer's algorithm.
    pub h0: Option<f64>,
    /// Largest step size (absolute value).
    pub h_max: f64,
    /// The step-size controller (unused with `fixed_steps`).
    pub control: StepControl,
    /// `Some(n)`: take `n` equal steps with no error control (for convergence studies and for
    /// checking that a result does not depend on the mesh; `n` may not exceed `max_steps`);
    /// `None`: adaptive steps.
    pub fixed_steps: Option<usize>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tol: Tolerances::default(),
            max_steps: 100_000,
            h0: None,
            h_max: f64::INFINITY,
            control: StepControl::default(),
            fixed_steps: None,
        }
    }
}

impl Options {
    /// Default options with the given tolerances.
    pub fn with_tol(rtol: f64, atol: f64) -> Self {
        Options {
            tol: Tolerances { rtol, atol },
            ..Options::default()
        }
    }

    /// Default options with `n` fixed equal steps.
    pub fn fixed(n: usize) -> Self {
        Options {
            fixed_steps: Some(n),
            ..Options::default()
        }
    }

    /// Why these options cannot be used, if they cannot.
    pub(crate) fn invalid_reason(&self) -> Option<String> {
        let Tolerances { rtol, atol } = self.tol;
        if !(rtol.is_finite() && atol.is_finite() && rtol >= 0.0 && atol >= 0.0) {
            return Some(format!(
                "tolerances must be finite and non-negative (rtol = {rtol}, atol = {atol})"
            ));
        }
        if self.fixed_steps.is_none() && rtol == 0.0 && atol == 0.0 {
            return Some("rtol and atol are both zero: no error tolerance to aim for".into());
        }
        if self.fixed_steps == Some(0) {
            return Some("fixed_steps must be at least 1".into());
        }
        if let Some(n) = self.fixed_steps
            && n > self.max_steps
        {
            return Some(format!("fixed_steps ({n}) exceeds max_steps ({})", self.max_steps));
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return Some(format!("h_max must be positive (it is {})", self.h_max));
        }
        if let Some(h0) = self.h0
            && !(h0.is_finite() && h0 != 0.0)
        {
            return Some(format!("h0 must be finite and non-zero (it is {h0})"));
        }
        let c = self.control;
        let sane = c.safety > 0.0
            && c.safety <= 1.0
            && c.min_factor > 0.0
            && c.min_factor < 1.0
            && c.max_factor > 1.0
            && c.max_factor.is_finite()
            && (0.0..=0.2).contains(&c.beta);
        if !sane {
            return Some(format!(
                "step control needs 0 < safety <= 1, 0 < min_factor < 1 < max_factor < inf and 0 <= beta <= 0.2 (got {c:?})"
            ));
        }
        None
    }
}

/// Work done by an integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps whose error estimate met the tolerances (every step, with `fixed_steps`).
    pub accepted_steps: usize,
    /// Steps rejected for a too large error estimate or for non-finite values.
    pub rejected_steps: usize,
    /// Evaluations of the right-hand side (including those made through `rhs_and_jacobian`).
    pub rhs_evals: usize,
    /// Evaluations of the state Jacobian (through `rhs_and_jacobian`).
    pub jacobian_evals: usize,
    /// Evaluations of one parameter column `d f/d p_k` (with the stage Jacobians).
    pub param_derivative_evals: usize,
}
