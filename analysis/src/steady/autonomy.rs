//! Whether the right-hand side is autonomous, checked numerically.
//!
//! A model with its forcing on has `rhs(t, x) = N^-1 (g(x) + f(t, x))`, and an equilibrium
//! needs `f` constant in time. The check compares `rhs(t, x)` with `rhs(0, x)` at a few times
//! spread without a common period (so no periodic forcing vanishes at all of them), at the state
//! the computation starts from; a difference above `1e-12 (1 + |rhs(0, x)|_inf)` is time
//! dependence. A forcing that happens to vanish at that state (`A cos(Omega t) x` at `x = 0`)
//! does not hinder an equilibrium there.

use super::error::SteadyError;
use sleigh_generated::Model;

/// Times of the check: irrational ratios, from short to long.
const TIMES: [f64; 5] = [0.1234, 0.9871, 2.6457, 7.2111, 31.6228];

/// `Ok` when `rhs(t, state)` does not change with `t` (see the module doc).
pub fn check_autonomous<M: Model + ?Sized>(model: &M, state: &[f64]) -> Result<(), SteadyError> {
    let n = model.dim();
    let mut at_zero = vec![0.0; n];
    model.rhs(0.0, state, &mut at_zero);
    let scale = 1.0 + at_zero.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
    let mut at_t = vec![0.0; n];
    for &time in &TIMES {
        model.rhs(time, state, &mut at_t);
        let difference = at_t
            .iter()
            .zip(&at_zero)
            .fold(0.0, |a: f64, (x, y)| a.max((x - y).abs()));
        if difference > 1e-12 * scale {
            return Err(SteadyError::TimeDependent {
                time,
                difference,
                state: state.to_vec(),
            });
        }
    }
    Ok(())
}
