//! Two-parameter continuation of folds (LP), flips (PD) and Neimark-Sacker points (NS) of
//! forced periodic orbits, with cusp detection on fold curves and the resonances on NS curves.
//!
//! # The curve
//!
//! In `Y = (x, p, q)` the minimally augmented system ([`super::extended`])
//!
//! ```text
//!     H(Y) = P(x; p, q) - x = 0,      g(Y) = 0       (g from the bordered Phi -+ I)
//! ```
//!
//! is `n + 1` equations in `n + 2` unknowns: a curve in the `(p, q)` plane (with its orbit),
//! regular at a generic fold or flip. Its Jacobian
//! `[Phi - I | dP/dp | dP/dq; dg/dY]` takes three shooting Jacobians (at `x` and `x +- h v`, the
//! directional difference of [`super::extended`]), each with the sensitivities to both
//! parameters. The curve is followed by the continuation driver
//! ([`crate::continuation::continue_branch`]: tangent predictor, corrector on the hyperplane,
//! step control) in both directions from the start until either parameter leaves its range
//! (both are [`Bound`](crate::continuation::Bound)s: the last point is corrected exactly onto
//! the bound), the steps underflow, or the point limit is reached; each end is an EP whose
//! note says why. After each accepted point the borders are replaced by that point's unit null
//! vectors `v`, `w` (the driver's [`accept`](crate::continuation::ContinuationProblem::accept)
//! hook), which keeps the bordered matrix well conditioned and the orientation of `v`, `w`
//! continuous; each side begins with the start's own borders (not those the other side ended
//! with, against which the null vectors can come out reversed at the start and fake an R1 or a
//! cusp at the first step).
//!
//! An NS curve is followed the same way in `Y = (x, p, q, kappa)`, `kappa = cos theta` of the
//! critical pair: `H = 0` with two entries of the bordered `G` of [`super::neimark_sacker`]
//! (`n + 2` equations in `n + 3` unknowns). Its Jacobian has the exact shooting rows and the
//! forward-difference gradients of `G` (one run per state component and parameter); after each
//! point the borders are replaced by the orthonormalized kernel estimates there. A point where
//! the two chosen entries vanish but not the other two is no NS point: the side ends there.
//!
//! # Codimension-two points
//!
//! - CP (cusp, on fold curves): two folds meet and the fold's quadratic normal-form
//!   coefficient `a = w^T D^2 P[v, v] / (2 w^T v)` vanishes. The criterion is a sign change of its
//!   numerator `w^T (D_v Phi) v` (unit, continuously oriented `v`, `w`), evaluated from the
//!   same directional difference as the Jacobian; the zero is located on the arclength by the
//!   Illinois method with re-correction ([`crate::continuation::locate`]). At a cusp the curve
//!   is smooth in `(x, p, q)` while its projection on the `(p, q)` plane has a cusp (both
//!   parameter components of the tangent vanish there); the numerator does not see a 1:1
//!   resonance (where `w^T v` vanishes instead).
//! - LPPD (fold-flip): another multiplier crosses `-1` on a fold curve, or `+1` on a flip
//!   curve: a sign change of `det(Phi + I)`, respectively `det(Phi - I)`, from the multipliers.
//! - R1 on fold curves, R2 on flip curves: the critical multiplier becomes double (a Jordan
//!   block, where an NS curve ends): a sign change of `w^T v` of the unit, continuously
//!   oriented null vectors. The fold or flip system stays regular there (the kernel stays one
//!   dimensional), so these are located to the arclength tolerance, unlike on the NS curve.
//! - On NS curves: the strong resonances R1 (`kappa = 1`, the pair meets at +1) and R2
//!   (`kappa = -1`), where the curve ends (beyond, the same system describes neutral saddles,
//!   real multipliers `mu`, `1/mu`, which are no bifurcation), R3 (`kappa = -1/2`), R4
//!   (`kappa = 0`), and LPNS / PDNS, another multiplier at +1 / -1: sign changes of
//!   `prod (mu - 1)`, `prod (mu + 1)` over the multipliers other than the critical pair; CH
//!   (Chenciner), a sign change of the first Lyapunov coefficient ([`super::lyapunov`]),
//!   located on the arclength.
//!
//! # The files
//!
//! `kind`: the kinds of curves and of their special points; `curve`: the settings and the
//! output; `problem`: the curve as a continuation problem (fold and flip curves); `ns`: what
//! only NS curves have (their system, the resonances and the landing on them, the end of the
//! curve); `driver`: the run through the continuation driver.

mod curve;
mod driver;
mod kind;
mod ns;
mod problem;

pub use curve::{BifurcationCurve, CurveOptions, CurvePoint, CurveSpecialPoint, CurveStart};
pub use driver::{
    continue_bifurcation, continue_bifurcation_from, continue_bifurcation_from_with_spare,
    continue_bifurcation_with_spare,
};
pub use kind::{CurveKind, CurveSpecialKind};
