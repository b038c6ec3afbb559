//! Periodic orbits of forced systems `N(xi) xi' = g(xi) + f(t, xi)` with `f` periodic of
//! frequency `Omega`: shooting, Floquet multipliers, continuation, bifurcations, summaries.
//!
//! # The mathematics
//!
//! A `K T`-periodic orbit (`T = 2 pi / Omega`, `K >= 1`) is a fixed point of the stroboscopic
//! map `P: xi(t0) -> xi(t0 + K T)` ([`stroboscopic`](Stroboscopic)). The forcing fixes the phase, so there is
//! no appended oscillator, no phase condition and no trivial multiplier.
//!
//! - Shooting ([`shooting`](find_orbit)): Newton on `P(x) - x = 0` with Jacobian `Phi - I`, `Phi` the
//!   monodromy from the variational equations on the steps of the state (the exact derivative
//!   of the numerical map, hence quadratic convergence). Multiple shooting over `M` segments
//!   ([`multiple`](find_orbit_multiple)) for strongly contracting or expanding orbits.
//! - Floquet multipliers ([`floquet`](fn@floquet)): the eigenvalues `mu_i` of `Phi`; stable when every
//!   `|mu_i| < 1`. Every result carries the Liouville defect
//!   `|det Phi exp(-int tr J) - 1|` and a warning when `max |mu| / min |mu|` is too large for
//!   single shooting.
//! - Continuation ([`problem`](OrbitProblem), [`branch`](continue_orbit)): `H(x, p) = P(x; p) - x` followed by
//!   pseudo-arclength continuation in any parameter, the forcing frequency included (its
//!   period change handled exactly by the chain rule, see [`stroboscopic`](Stroboscopic)).
//! - Bifurcations ([`bifurcation`](test_values), [`extended`](refine_special)): sign changes of
//!   `det(Phi - I)` (LP, or BP where the branch does not turn), `det(Phi + I)` (PD) and
//!   `prod_(i<j) (mu_i mu_j - 1)` (NS, neutral saddles excluded), located by Newton on their
//!   minimally augmented systems ([`extended`](refine_special) for LP and PD, [`neimark_sacker`](refine_neimark_sacker) for NS), on
//!   the arclength with every trial point re-corrected where those fail.
//! - Symmetric orbits ([`symmetric`](is_symmetric)) of a model with a declared symmetry: fixed
//!   points of the half-period map composed with the reflection, `G`, whose flip is the
//!   symmetry-breaking pitchfork (located on `G`'s minimally augmented system), and the switch
//!   onto the asymmetric pair.
//! - Branch switching at a flip onto the period-`2K` branch ([`switching`](switch_at_flip)), two-parameter
//!   continuation of LP, PD and NS points with cusp detection on fold curves and the strong
//!   resonances, fold-NS and flip-NS points on NS curves ([`codim2`](continue_bifurcation)).
//! - Summaries ([`summary`](summarize), [`path`](reconstruct_path)): energy range, time averages, turning rate, gait class,
//!   and the path in the plane from the reconstruction equations.
//! - User zeros ([`zeros`](locate_user_zeros)): where an observable of the orbits (a gait
//!   observable, a constraint force, the friction utilisation, a state component) takes a
//!   given value along a branch (AUTO's `UZ`), and its curve in two parameters
//!   ([`zero_curve`](continue_zero)), e.g. the slip boundary of a gait.
//!
//! # Example: the forced, damped linear oscillator
//!
//! `x'' + c x' + k x = A cos(Omega t)` has the periodic orbit `x = a cos(Omega t) + b sin(Omega t)`
//! with `a = A (k - Omega^2)/D`, `b = A c Omega/D`, `D = (k - Omega^2)^2 + (c Omega)^2`, and the
//! multipliers `exp(lambda T)` of `lambda = -c/2 +- i sqrt(k - c^2/4)`.
//!
//! ```
//! use sleigh_analysis::periodic::{OrbitOptions, find_orbit};
//! # use sleigh_generated::{Model, ModelInfo, Parts};
//! # struct Osc(ModelInfo, Vec<f64>);
//! # impl Model for Osc {
//! #     fn info(&self) -> &ModelInfo { &self.0 }
//! #     fn params(&self) -> &[f64] { &self.1 }
//! #     fn set_params(&mut self, v: &[f64]) { self.1.copy_from_slice(v) }
//! #     fn parts(&self) -> Parts { Parts::ALL }
//! #     fn set_parts(&mut self, _: Parts) {}
//! #     fn mass_matrix(&self, _: &[f64], out: &mut [f64]) { out.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]) }
//! #     fn autonomous_force(&self, x: &[f64], out: &mut [f64]) {
//! #         out[0] = x[1]; out[1] = -self.1[0] * x[1] - self.1[1] * x[0];
//! #     }
//! #     fn forcing(&self, t: f64, _: &[f64], out: &mut [f64]) { out[0] = 0.0; out[1] = self.1[2] * (self.1[3] * t).cos() }
//! #     fn rhs(&self, t: f64, x: &[f64], out: &mut [f64]) {
//! #         out[0] = x[1];
//! #         out[1] = -self.1[0] * x[1] - self.1[1] * x[0] + self.1[2] * (self.1[3] * t).cos();
//! #     }
//! #     fn jacobian(&self, _: f64, _: &[f64], out: &mut [f64]) { out.copy_from_slice(&[0.0, 1.0, -self.1[1], -self.1[0]]) }
//! #     fn rhs_and_jacobian(&self, t: f64, x: &[f64], f: &mut [f64], j: &mut [f64]) {
//! #         self.rhs(t, x, f); self.jacobian(t, x, j)
//! #     }
//! #     fn param_jacobian(&self, t: f64, x: &[f64], out: &mut [f64]) {
//! #         let p = &self.1;
//! #         out.copy_from_slice(&[0.0, 0.0, 0.0, 0.0, -x[1], -x[0], (p[3] * t).cos(), -p[2] * t * (p[3] * t).sin()]);
//! #     }
//! #     fn energy(&self, x: &[f64]) -> f64 { 0.5 * x[1] * x[1] + 0.5 * self.1[1] * x[0] * x[0] }
//! #     fn power(&self, t: f64, x: &[f64]) -> f64 { -self.1[0] * x[1] * x[1] + self.1[2] * (self.1[3] * t).cos() * x[1] }
//! #     fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
//! #     fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
//! # }
//! # let info = ModelInfo {
//! #     name: "oscillator".into(), description: String::new(), state_names: vec!["x".into(), "v".into()],
//! #     velocity_indices: vec![1], parameter_names: ["c", "k", "A", "Omega"].map(String::from).to_vec(),
//! #     parameter_defaults: vec![0.3, 1.0, 0.7, 1.3], parameter_docs: vec![String::new(); 4],
//! #     group_names: vec![], output_names: vec![], spec_hash: String::new(),
//! #     forcing_frequency: Some("Omega".into()), ..Default::default()
//! # };
//! let (c, k, amp, w) = (0.3, 1.0, 0.7, 1.3);
//! let model = Osc(info, vec![c, k, amp, w]);
//! let orbit = find_orbit(&model, &[0.0, 0.0], &OrbitOptions::default())?;
//! let d = (k - w * w).powi(2) + (c * w).powi(2);
//! assert!((orbit.state0[0] - amp * (k - w * w) / d).abs() < 1e-11);
//! assert!((orbit.state0[1] - amp * c * w * w / d).abs() < 1e-11);
//! // |mu| = exp(-c T / 2) for the complex pair.
//! let t = 2.0 * std::f64::consts::PI / w;
//! for m in orbit.floquet.moduli() {
//!     assert!((m - (-c * t / 2.0).exp()).abs() < 1e-11);
//! }
//! assert!(orbit.floquet.stable && orbit.floquet.liouville_defect < 1e-10);
//! # Ok::<(), sleigh_analysis::periodic::OrbitError>(())
//! ```

mod average;
pub(crate) mod bifurcation;
mod branch;
mod codim2;
mod error;
mod extended;
mod floquet;
mod locate;
mod lyapunov;
mod multiple;
mod neimark_sacker;
mod observables;
mod options;
mod path;
mod problem;
mod shooting;
mod stroboscopic;
mod summary;
pub(crate) mod switching;
mod symmetric;
mod symmetric_branch;
mod zero_curve;
mod zeros;

pub use average::settled_mean;
pub use bifurcation::{OrbitSpecialKind, test_values};
pub use branch::{
    OrbitBranch, OrbitBranchPoint, OrbitContinuationOptions, OrbitSpecialPoint, continue_orbit, continue_orbit_from,
    continue_orbit_with_spare,
};
pub use codim2::{
    BifurcationCurve, CurveKind, CurveOptions, CurvePoint, CurveSpecialKind, CurveSpecialPoint, CurveStart,
    continue_bifurcation, continue_bifurcation_from, continue_bifurcation_from_with_spare,
    continue_bifurcation_with_spare,
};
pub use error::OrbitError;
pub use extended::{Borders, ExtendedKind, bordered_test, initial_borders, refine_special};
pub use floquet::{Floquet, checked_liouville_defect, floquet};
pub use locate::{Located, locate_extended, locate_neimark_sacker, locate_on_arclength, locate_zero_on_arclength};
pub use lyapunov::ns_lyapunov_coefficient;
pub use multiple::{find_orbit_multiple, find_orbit_multiple_from};
pub use neimark_sacker::{NeimarkSacker, refine_neimark_sacker};
pub use observables::{ForcePeak, GaitObservables};
pub use options::OrbitOptions;
pub use path::{Path, reconstruct_path};
pub use problem::OrbitProblem;
pub use shooting::{Orbit, find_orbit, find_orbit_with};
pub use stroboscopic::{MapEval, Stroboscopic};
pub use summary::{
    Gait, OrbitSummary, SummaryOptions, orbit_path, summarize, summarize_branch, summarize_branch_with_spare,
    summarize_state,
};
pub use switching::{DoubledStart, continue_period_doubled, switch_at_flip};
pub use symmetric::{
    AsymmetricPair, HalfMapEval, SYMMETRIC_TOLERANCE, SymmetricProblem, SymmetryBreaking, half_map,
    half_map_eigenvalues, half_period_symmetry, is_symmetric, locate_symmetry_breaking, pitchforks_on_branch,
    switch_at_symmetry_breaking,
};
pub use zero_curve::{ZeroCurve, ZeroCurveEnd, ZeroCurvePoint, ZeroStart, continue_zero};
pub use zeros::{GAIT_OBSERVABLES, Observable, UserZero, locate_user_zeros, parse_zero};
