//! Equilibria of the conservative part of a model on an energy level, their stability on the
//! level, and their continuation in a parameter or in the energy.
//!
//! # Isolating equilibria on a level
//!
//! Without dissipation and forcing (`Parts::CONSERVATIVE`) the energy `E` is conserved:
//! `grad E(xi) . rhs(xi) = 0` for every state. Equilibria then come in one-parameter families
//! (the energy varies along them), and `rhs(xi) = 0` together with `E(xi) = E0` is `n + 1`
//! equations in `n` unknowns whose Jacobian is singular. The regular *unfolded* system adds one
//! unknown `mu` ([`system`]):
//!
//! ```text
//! rhs(xi) + mu grad E(xi) = 0,      E(xi) - E0 = 0.
//! ```
//!
//! At a solution `mu = 0`: dotting the first equation with `grad E` gives
//! `mu |grad E|^2 = 0`. This holds for any vector field `a(xi)` in place of `grad E` with
//! `a . grad E != 0`, so the computed equilibria satisfy `rhs = 0` exactly (to Newton's
//! tolerance) whatever the accuracy of `grad E` ([`energy`](energy_gradient): the model's own, exact
//! for generated and interpreted models, a difference accurate to about `1e-12` relative for a
//! model written by hand). The Jacobian `[[J, grad E], [grad E^T, 0]]` is regular exactly when the
//! restricted Jacobian below is.
//!
//! # Stability on the level
//!
//! `grad E^T J = 0` at an equilibrium, so `J` maps into `ker grad E^T`; with an orthonormal
//! basis `Q` of it (one Householder reflector), the `n - 1` eigenvalues of `Q^T J Q` are the
//! restricted ones (the trivial zero of the family direction removed) ([`stability`](classify)). Stable:
//! every real part below `-tol`; the nonholonomic sleigh has such asymptotically stable motions
//! without any damping.
//!
//! # The search ([`search`](find_equilibria), [`starts`])
//!
//! Newton (damped) on the unfolded system from a deterministic set of starts covering the
//! energy surface: a grid of each shape variable over its interval (default `[-pi, pi]`, 13
//! values), times a grid of unit directions in quasi-velocity space (the boundary of the cube
//! `[-1, 1]^k` with 7 values per axis, 218 directions for `k = 3`), each scaled by the `s > 0`
//! with `E(q, s v) = E0`. Converged points with `|rhs|` small are deduplicated (max-norm
//! distance `1e-6 (1 + |x|)`), kept if their shape lies in the search box, and sorted
//! lexicographically. For the two-link sleigh at `eps = 0.15`, `E = 300` this is 2834 starts
//! and gives the 10 equilibria of the box (2 straight, 8 buckled); 8 more with the spring
//! wound past a half turn (`delta = +-(2 pi - delta*)`) exist outside it.
//!
//! # Families ([`family`](EquilibriumFamily), [`branch`](continue_equilibria))
//!
//! `y = (xi, mu, p)` with `p` a model parameter at fixed energy or the energy itself, followed
//! by [`crate::continuation`]. Folds (LP) of this system are exactly where two equilibria of the
//! level collide (a restricted eigenvalue crosses zero); they are located by the engine and
//! polished by its minimally augmented system. Stability is recorded at every point, changes
//! are listed, and Hopf points of the restricted spectrum are located with the test function
//! `prod_(i<j) (lambda_i + lambda_j)`.

pub(crate) mod branch;
pub(crate) mod energy;
mod equilibrium;
mod error;
pub(crate) mod family;
mod search;
mod stability;
pub mod starts;
pub mod system;

pub use branch::{
    EquilibriumBranch, EquilibriumPoint, EquilibriumSpecialPoint, FamilyOptions, StabilityChange, continue_equilibria,
    continue_equilibrium,
};
pub use energy::{energy_gradient, energy_hessian};
pub use equilibrium::{Equilibrium, describe, polish_equilibrium};
pub use error::EquilibriumError;
pub use family::{ENERGY, EquilibriumFamily, FamilyParameter};
pub use search::{SearchOptions, SearchReport, find_equilibria};
pub use stability::{StabilityKind, classify, hopf_test, restricted_eigenvalues};
