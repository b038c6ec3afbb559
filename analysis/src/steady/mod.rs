//! Equilibria of the full right-hand side of any model, dissipative, forced or not: Newton from
//! a guess, stability from the whole spectrum, continuation in a parameter with folds, branch
//! points and Hopf points located, and the first Lyapunov coefficient at every Hopf point.
//!
//! Unlike [`crate::equilibria`] (the conservative part on an energy level), nothing is dropped:
//! an equilibrium is a zero of `rhs(x) = N(x)^-1 (g(x) + f(t, x))` with every part the model has
//! on. A forced model has equilibria only when its forcing does not depend on time: the
//! right-hand side is compared at a few times first ([`autonomy`]), and a time-dependent one is
//! refused with the advice to set the forcing amplitude to zero.
//!
//! # One equilibrium ([`equilibrium`](find_equilibrium), [`spectrum`](Spectrum))
//!
//! Damped Newton on `rhs(0, x) = 0` with the model's analytic Jacobian `J`; the equilibrium's
//! class (stable node or focus, saddle, unstable node or focus, non-hyperbolic) and the number
//! of eigenvalues of `J` in each half plane and on the axis.
//!
//! # Branches ([`problem`], [`branch`](continue_steady))
//!
//! `y = (x, p)` with `H(y) = rhs(x; p)`, followed by [`crate::continuation`]. Its test
//! functions, none of which depends on which eigenvalue is nearest the axis:
//!
//! - LP (fold): `t_p`, the parameter component of the tangent, then the engine's minimally
//!   augmented system `[H; g_LP] = 0` with `g_LP` the bordered test of singularity of `J`;
//! - BP (branch point): the sign of `det [dH/dy; t^T]`;
//! - H (Hopf): `det(2J (.) I) = prod_(i<j) (lambda_i + lambda_j)` ([`bialternate`]), which
//!   vanishes where two eigenvalues sum to zero. A zero is a Hopf point when the pair is
//!   `+- i omega`, a neutral saddle (reported as such, `NSA`) otherwise; both are polished by
//!   Newton on `[H; g_H] = 0` with `g_H` the bordered test of singularity of `2J (.) I`
//!   ([`hopf`]).
//!
//! # The first Lyapunov coefficient ([`lyapunov`])
//!
//! Kuznetsov's formula with the multilinear forms `B`, `C` by differences of the analytic
//! Jacobian; `l1 < 0` supercritical, `l1 > 0` subcritical, normalized by `|q| = 1` (the normal
//! form `z' = (mu + i) z + s z |z|^2` in real coordinates has `l1 = 2 s`).
//!
//! # Curves in two parameters ([`continue_steady_curve`])
//!
//! Folds and Hopf points continued in a second parameter by the same minimally augmented
//! systems ([`augmented`]), with the cusp, Bogdanov-Takens, generalized Hopf, zero-Hopf and
//! Hopf-Hopf points on them; and for the equilibria of a conservative model on energy levels
//! ([`crate::equilibria`]), the curves of their folds and Hopf points of the restricted spectrum
//! in a parameter and the energy ([`continue_level_curve`]).

pub mod augmented;
pub mod autonomy;
pub mod bialternate;
mod branch;
mod codim2;
mod equilibrium;
mod error;
pub mod hopf;
pub mod lyapunov;
pub mod problem;
mod spectrum;

pub use branch::{
    BranchOptions, HopfData, SteadyBranch, SteadyPoint, SteadySpecialKind, SteadySpecialPoint, continue_steady,
};
pub use codim2::{
    SteadyCurve, SteadyCurveKind, SteadyCurveOptions, SteadyCurvePoint, SteadyCurveSpecialKind,
    SteadyCurveSpecialPoint, SteadyCurveStart, continue_level_curve, continue_steady_curve, continue_steady_curve_from,
    level_tests,
};
pub use equilibrium::{SteadyOptions, SteadyState, find_equilibrium};
pub use error::SteadyError;
pub use spectrum::{Spectrum, SteadyKind};
