//! What a caller chooses about a cycle computation: the shooting segments, the integration and
//! Newton settings (those of forced orbits), and the limits that tell a cycle from an
//! equilibrium and a sensible period from a collapsing or exploding one.

use crate::periodic::OrbitOptions;

/// Settings of [`super::find_cycle`] and of every cycle evaluated on a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleOptions {
    /// Integration, Newton, escape bound, accuracy limits and monodromy sub-intervals; its
    /// `periods`, `forcing_param` and `t0` do not apply (the model is autonomous, the period an
    /// unknown).
    pub orbit: OrbitOptions,
    /// Shooting segments `M` (1: single shooting).
    pub segments: usize,
    /// A state with `|f(x)|_inf <= equilibrium_tol (1 + |x|_inf)` is an equilibrium, not a
    /// point of a cycle (the phase condition and the trivial multiplier need `f(x) != 0`).
    pub equilibrium_tol: f64,
    /// Newton refuses periods outside `[T_guess / period_ratio, T_guess period_ratio]`: beyond
    /// that the period collapses to 0 (the iterates fall onto an equilibrium) or blows up (a
    /// homoclinic orbit, or no cycle at all).
    pub period_ratio: f64,
    /// Without a period guess, the first return to the section through the guess is looked for
    /// up to this time.
    pub max_return_time: f64,
}

impl Default for CycleOptions {
    fn default() -> Self {
        CycleOptions {
            orbit: OrbitOptions::default(),
            segments: 1,
            equilibrium_tol: 1e-8,
            period_ratio: 20.0,
            max_return_time: 1e4,
        }
    }
}

impl CycleOptions {
    /// The same options with `m` shooting segments (1: single shooting).
    pub fn with_segments(mut self, m: usize) -> Self {
        self.segments = m;
        self
    }

    /// Both integration tolerances.
    pub fn with_tol(mut self, rtol: f64, atol: f64) -> Self {
        self.orbit = self.orbit.with_tol(rtol, atol);
        self
    }

    /// A sentence naming the first unusable setting, if any.
    pub(crate) fn validate(&self) -> Result<(), String> {
        if self.segments == 0 {
            return Err("a cycle needs at least one shooting segment".into());
        }
        if !(self.equilibrium_tol >= 0.0 && self.period_ratio > 1.0 && self.max_return_time > 0.0) {
            return Err(
                "equilibrium_tol must be non-negative, period_ratio exceed 1 and max_return_time be positive".into(),
            );
        }
        self.orbit.validate()
    }
}
