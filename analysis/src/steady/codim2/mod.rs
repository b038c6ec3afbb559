//! Two-parameter curves of folds (LP) and Hopf points (H) of equilibria, with the cusp (CP),
//! Bogdanov-Takens (BT), generalized Hopf (GH), zero-Hopf (ZH) and Hopf-Hopf (HH) points on
//! them.
//!
//! # The curves
//!
//! In `y = (x, p, q)` the minimally augmented system (Govaerts, *Numerical Methods for
//! Bifurcations of Dynamical Equilibria*, 2000, ch. 4; Kuznetsov, *Elements of Applied
//! Bifurcation Theory*, 3rd ed., sec. 10.2-10.3)
//!
//! ```text
//!     F(x; p, q) = 0,      g(x, p, q) = 0
//! ```
//!
//! with `g` the bordered test of singularity of `M = J` (fold curves) or `M = 2J (.) I` (Hopf
//! curves) of [`super::augmented`], is `n + 1` equations in `n + 2` unknowns: a curve, regular
//! at a generic fold or Hopf point. It is followed by the continuation driver
//! ([`crate::continuation::continue_branch`]) in both directions from the start until either
//! parameter leaves its range (both are [`Bound`](crate::continuation::Bound)s), the steps
//! underflow, or the point limit is reached; after each accepted point the borders are
//! replaced by that point's unit null vectors (the driver's `accept` hook), which keeps the
//! bordered matrix well conditioned and orients `v`, `w` continuously (`c^T v = b^T w = 1`).
//!
//! Hopf curves use the bialternate product rather than the bordered `J^2 + kappa I` system
//! with `kappa = omega^2` as an unknown: it is the same system that already locates the H
//! points of a branch ([`super::hopf`]), it has the shape of the fold curve's (one scalar `g`,
//! `n + 2` unknowns, so the two kinds share this problem), and it needs no starting `omega`.
//! Its price is `m = n (n - 1) / 2` rows (a bordered LU of that order per corrector iteration,
//! which grows as `n^6`: beyond some tens of states these curves are slow), and
//! that it vanishes at neutral saddles too, which is why the curve ends where the critical pair
//! stops being `+- i omega` (past a BT point).
//!
//! # Codimension-two points
//!
//! Sign changes of test functions between points, located on the arclength by the Illinois
//! method with re-correction ([`crate::continuation::locate`]):
//!
//! - CP (fold curves): the quadratic normal-form coefficient `a = 1/2 <p, B(q, q)>` vanishes;
//!   the test is its numerator `w^T B(v, v)` with the unit, continuously oriented null vectors
//!   `v`, `w` of `J`, and `B(v, v) = D_v J v` by a central difference of the analytic Jacobian.
//! - BT: on fold curves the zero eigenvalue becomes double (a Jordan block, `w^T v = 0`: the
//!   fold system stays regular there, the kernel being one dimensional); on Hopf curves
//!   `kappa = omega^2 -> 0`, where the curve ends (see above).
//! - GH (Hopf curves): the first Lyapunov coefficient `l1` ([`super::lyapunov`]) through zero.
//! - ZH and HH, from the spectrum (`spectral`): on fold curves two of the other eigenvalues
//!   sum to zero; on Hopf curves one of the others vanishes (ZH) or two of them sum to zero
//!   (HH). A zero of a pair-sum product whose pair is not on the imaginary axis is a neutral
//!   saddle, where nothing bifurcates, and is not reported.
//!
//! # The files
//!
//! `kind`: the kinds of curves and of their special points; `curve`: the settings and the
//! output; `spectral`: the tests from the eigenvalues; `borders`: the borders of the bordered
//! test and their upkeep; `problem`: the curve as a continuation problem; `driver`: the run;
//! `level`: the same curves for the equilibria of a conservative model on energy levels (the
//! unfolded system with the restricted spectrum, in a parameter and the energy).

mod borders;
mod curve;
mod driver;
mod kind;
mod level;
mod problem;
mod spectral;

pub use curve::{SteadyCurve, SteadyCurveOptions, SteadyCurvePoint, SteadyCurveSpecialPoint, SteadyCurveStart};
pub use driver::{continue_steady_curve, continue_steady_curve_from};
pub use kind::{SteadyCurveKind, SteadyCurveSpecialKind};
pub use level::{continue_level_curve, level_tests};
