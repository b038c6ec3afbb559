//! Periodic orbits of a conservative model on an energy level: the period free, the energy
//! fixed, by the unfolding-parameter technique; their multipliers restricted to the level;
//! their families in a parameter at fixed energy or in the energy; their start at a Hopf point
//! of the equilibria of the level.
//!
//! # Why an unfolding parameter
//!
//! With the energy `E` conserved (the model in its conservative parts), cycles come in
//! one-parameter families (the energy varies along them), and the autonomous shooting system
//! of [`crate::cycle::shooting`] plus the condition `E(x_0) = E0` has `n M + 2` equations in
//! `n M + 1` unknowns, with a Jacobian of rank `n M + 1`: `grad E^T (Phi - I) = 0` and
//! `grad E . f = 0`, so the rows of the matching equations miss the direction across the
//! levels. Following Muñoz-Almaraz, Freire, Galán, Doedel and Vanderbauwhede (*Continuation of
//! periodic orbits in conservative and Hamiltonian systems*, Physica D 181 (2003) 1-38), the
//! field is unfolded, `x' = f(x) + sigma grad E(x)` (module `unfolded`), with `sigma` one more
//! unknown. Then:
//!
//! - along a solution `dE/dt = sigma |grad E|^2`, so on a cycle `sigma = 0`: the computed cycles
//!   are the model's, and `sigma` at the solution is reported as a check;
//! - the Jacobian `[[Phi - I, f, d phi/d sigma], [u^T, 0, 0], [grad E^T, 0, 0]]` is regular when
//!   the multiplier 1 of the monodromy restricted to the level is simple (a kernel vector
//!   `(v, tau, s)` has `s int |grad E|^2 = 0` from the `grad E` component of the first rows,
//!   then `v` on the level with `(Phi - I) v = -tau f`, which forces `v` along `f` and the phase
//!   row `v = 0`) — whether or not the period varies with the energy (an isochronous family is
//!   regular too).
//!
//! The equations, their continuation in a parameter or the energy and the test functions are
//! those of the module `problem`; the restricted multipliers, the two trivial ones identified (along the
//! flow and across the levels) and reported as accuracy diagnostics, those of [`floquet`].
//! A cycle from a guess: [`find_level_cycle`]; a family: [`continue_level_cycle`]; the first
//! cycle at a Hopf point of the level's equilibria: [`level_cycle_from_hopf`].
//!
//! # Example: the pendulum
//!
//! `theta'' = -sin theta` on the level `E = v^2/2 - cos theta = -cos theta_max` has the period
//! `4 K(sin(theta_max / 2))` (`analysis/tests/level_cycles.rs` checks it to `1e-9` with `K`
//! by the arithmetic-geometric mean, `tests/cli.rs` through `sleigh cycle --energy`).

pub mod branch;
pub mod cycle;
pub mod floquet;
pub mod hopf;
pub(crate) mod problem;
pub(crate) mod unfolded;

pub use branch::{LevelCycleBranch, LevelCyclePoint, LevelCycleSpecialPoint, continue_level_cycle};
pub use cycle::{LevelCycle, find_level_cycle};
pub use floquet::{LevelFloquet, NEUTRAL_BAND};
pub use hopf::{LevelHopfPoint, level_cycle_from_hopf};
