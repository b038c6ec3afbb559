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
