//! Lyapunov exponents of any model, forced or not: the whole spectrum by re-orthonormalisation
//! of the variational equations.
//!
//! # Method
//!
//! Along a trajectory `x(t)` of `x' = f(t, x)` the tangent flow `Phi(t, t0)` (the solution of
//! `Phi' = J Phi`, [`crate::integrate`]) stretches a `k`-dimensional parallelepiped by a factor
//! that grows like `exp((lambda_1 + ... + lambda_k) t)` for almost every one (Oseledets'
//! multiplicative ergodic theorem). The exponents follow from the volumes, which the QR method
//! of Benettin, Galgani, Giorgilli & Strelcyn (*Meccanica* 15, 1980, pp. 9-20 and 21-30) keeps
//! representable: starting from `Q_0 = I`, over each interval `[t_k, t_k + tau]`
//!
//! ```text
//!     Phi(t_k + tau, t_k) Q_k = Q_{k+1} R_{k+1}      (Householder QR, crate::linalg::qr),
//!     lambda_j(t) = 1/(t - t_0) sum_k ln |(R_k)_jj|,
//! ```
//!
//! so the columns of `Q` stay orthonormal however fast they would otherwise collapse onto the
//! most expanding direction, and `ln |R_jj|` is the growth of the `j`-th volume over the
//! `(j-1)`-th. This is the "discrete QR" method; Geist, Parlitz & Lauterborn (*Prog. Theor.
//! Phys.* 83, 1990, pp. 875-893) compare it with the continuous variants and find it the most
//! accurate and efficient for small systems. `Phi` over one interval is the exact Jacobian of
//! the numerical flow for the steps taken, so the exponents are those of the discrete map the
//! integrator computes, which converge to the flow's with its tolerance. The interval `tau`
//! only has to be short enough that `Phi` does not overflow and its columns stay
//! distinguishable in floating point (spread `exp((lambda_1 - lambda_n) tau)` well below
//! `1e16`); it does not change the limit.
//!
//! # Diagnostics
//!
//! - Liouville: `sum_j ln |R_jj| = ln |det Phi|` over each interval, and
//!   `det Phi = exp(int tr J dt)`, so the sum of the exponents equals the time average of
//!   `tr J` along the same run exactly (whatever the convergence of the single exponents);
//!   the quadrature of `tr J` is made on the same steps, independently of `Phi`, and their
//!   difference ([`Spectrum::liouville_difference`]) measures the accuracy of the variational
//!   integration.
//! - Convergence: the running estimate (the exponents at the end of every interval) is kept,
//!   so the caller can see whether it has settled.
//! - The flow direction: for an autonomous model `f(x(t))` is itself a tangent vector,
//!   `f(x(t)) = Phi(t, t0) f(x(t0))`, so `ln(|f(x(t))| / |f(x(t0))|) / (t - t0)` is the
//!   exponent of that direction, which tends to 0 on any bounded trajectory that stays away
//!   from equilibria. The exponent of the spectrum nearest to it is identified as the zero
//!   exponent ([`FlowExponent`]).
//!
//! The running start-up (a transient integrated without variations and discarded) keeps
//! the estimate from being dominated by the approach to the attractor.

mod error;
mod spectrum;

pub use error::LyapunovError;
pub use spectrum::{Estimate, FlowExponent, LyapunovOptions, Spectrum, lyapunov_spectrum};
