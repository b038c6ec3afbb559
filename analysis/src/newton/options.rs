//! Settings of Newton's method.

/// Tolerances and limits of [`super::solve()`].
///
/// Convergence is declared when `|F(x)|_inf <= residual_tol`, or when a full (undamped) Newton
/// step was small, `|dx|_inf <= step_tol (1 + |x|_inf)`: quadratic convergence then makes the
/// error of the new iterate of the order of the square of that step.
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonOptions {
    /// Maximum number of Newton steps (Jacobian factorizations).
    pub max_iterations: usize,
    /// Absolute tolerance on the max norm of the residual.
    pub residual_tol: f64,
    /// Relative tolerance on the max norm of a full step.
    pub step_tol: f64,
    /// Backtracking line search on `|F|_inf`: a step `x + lambda dx` is accepted when
    /// `|F(x + lambda dx)| <= (1 - 1e-4 lambda) |F(x)|`, halving `lambda` otherwise. Off: every
    /// full step is taken (the right choice for a continuation corrector, where a failure
    /// should shrink the continuation step instead).
    pub damped: bool,
    /// Maximum number of halvings of `lambda` in one line search (at most 60 are done).
    pub max_backtracks: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            max_iterations: 50,
            residual_tol: 1e-10,
            step_tol: 1e-12,
            damped: true,
            max_backtracks: 30,
        }
    }
}

impl NewtonOptions {
    /// Undamped Newton with few iterations: a corrector that fails fast.
    pub fn corrector() -> Self {
        NewtonOptions {
            max_iterations: 10,
            residual_tol: 1e-12,
            step_tol: 1e-12,
            damped: false,
            max_backtracks: 0,
        }
    }

    /// These options with at most `n` Newton steps.
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }

    /// These options with the absolute residual tolerance `tol` on `|F|_inf`.
    pub fn with_residual_tol(mut self, tol: f64) -> Self {
        self.residual_tol = tol;
        self
    }

    /// These options with the relative step tolerance `tol` (see [`NewtonOptions::step_tol`]).
    pub fn with_step_tol(mut self, tol: f64) -> Self {
        self.step_tol = tol;
        self
    }

    /// These options with the backtracking line search on (`true`) or off (see
    /// [`NewtonOptions::damped`]).
    pub fn with_damping(mut self, damped: bool) -> Self {
        self.damped = damped;
        self
    }
}
