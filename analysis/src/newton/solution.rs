//! What a converged Newton iteration returns.

/// A root of `F` with the history of the iteration.
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonSolution {
    /// The root: the last iterate, where a tolerance was met.
    pub x: Vec<f64>,
    /// `F(x)` at the solution.
    pub residual: Vec<f64>,
    /// `|F(x)|_inf` at the solution.
    pub residual_norm: f64,
    /// `|F|_inf` at every iterate, the initial guess first (so `iterations + 1` entries).
    pub history: Vec<f64>,
    /// `|dx|_inf` of every Newton step taken (before damping).
    pub step_norms: Vec<f64>,
    /// Damping factor `lambda` of every step taken (1 for a full step).
    pub damping: Vec<f64>,
    /// Newton steps taken.
    pub iterations: usize,
    /// Estimated reciprocal condition number of the last Jacobian factored (1 when none was).
    pub rcond: f64,
}

impl NewtonSolution {
    /// The last iterate of a failed iteration taken as the root, for a caller that knows it is
    /// one to the accuracy of `F` (a stall at the noise floor). A failure keeps neither `F` nor
    /// the steps, so `residual`, `step_norms` and `damping` are empty and `rcond` is 0.
    pub fn accepted(error: super::NewtonError) -> Self {
        NewtonSolution {
            residual_norm: error.last_residual().unwrap_or(f64::NAN),
            x: error.x,
            residual: Vec::new(),
            history: error.history,
            step_norms: Vec::new(),
            damping: Vec::new(),
            iterations: error.iterations,
            rcond: 0.0,
        }
    }
}
