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
//! parameters. The curve is followed by pseudo-arclength steps of the continuation engine
//! ([`crate::continuation::step`]: tangent predictor, corrector on the hyperplane, step
//! control) in both directions from the start until either parameter leaves its range (the
//! last point is corrected exactly onto the bound), the steps underflow, or the point limit is
//! reached; each end is an EP whose note says why. After each accepted point the borders are
//! replaced by that point's unit null vectors `v`, `w`, which keeps the bordered matrix well
//! conditioned and the orientation of `v`, `w` continuous.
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

use super::bifurcation::test_values;
use super::error::OrbitError;
use super::extended::{Borders, ExtendedKind, extended_eval, initial_borders, monodromy};
use super::floquet::floquet;
use super::locate::{hermite, hermite_level};
use super::lyapunov::ns_lyapunov_coefficient;
use super::neimark_sacker::{NsBorders, NsSystem};
use super::options::OrbitOptions;
use super::stroboscopic::{Stroboscopic, parameter_index};
use crate::continuation::corrector::correct;
use crate::continuation::events::TestKind;
use crate::continuation::locate::locate;
use crate::continuation::point::{PointState, evaluate_point};
use crate::continuation::predictor::curvature;
use crate::continuation::step::step;
use crate::continuation::tangent::initial_tangent;
use crate::continuation::{ContinuationOptions, ContinuationProblem, ProblemError};
use crate::newton::{NewtonOptions, solve};
use sleigh_generated::Model;

/// The label of a point of a bifurcation curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurveSpecialKind {
    /// Cusp: two folds meet.
    CP,
    /// Fold-flip: multipliers +1 and -1 together.
    LPPD,
    /// 1:1 resonance on an NS curve (the pair meets at +1).
    R1,
    /// 1:2 resonance (the pair meets at -1).
    R2,
    /// 1:3 resonance (`theta = 2 pi / 3`).
    R3,
    /// 1:4 resonance (`theta = pi / 2`).
    R4,
    /// Fold-NS: another multiplier at +1 on an NS curve.
    LPNS,
    /// Flip-NS: another multiplier at -1 on an NS curve.
    PDNS,
    /// Chenciner (generalized NS): the first Lyapunov coefficient of the NS point vanishes.
    CH,
    /// End point of the computed curve.
    EP,
}

impl CurveSpecialKind {
    pub fn label(&self) -> &'static str {
        match self {
            CurveSpecialKind::CP => "CP",
            CurveSpecialKind::LPPD => "LPPD",
            CurveSpecialKind::R1 => "R1",
            CurveSpecialKind::R2 => "R2",
            CurveSpecialKind::R3 => "R3",
            CurveSpecialKind::R4 => "R4",
            CurveSpecialKind::LPNS => "LPNS",
            CurveSpecialKind::PDNS => "PDNS",
            CurveSpecialKind::CH => "CH",
            CurveSpecialKind::EP => "EP",
        }
    }
}

/// The codimension-two points detected on fold, flip and NS curves (in the order of the
/// test functions).
const FOLD_CURVE_TESTS: [CurveSpecialKind; 3] = [CurveSpecialKind::CP, CurveSpecialKind::LPPD, CurveSpecialKind::R1];
const FLIP_CURVE_TESTS: [CurveSpecialKind; 2] = [CurveSpecialKind::LPPD, CurveSpecialKind::R2];
const NS_CURVE_TESTS: [CurveSpecialKind; 7] = [
    CurveSpecialKind::R1,
    CurveSpecialKind::R2,
    CurveSpecialKind::R3,
    CurveSpecialKind::R4,
    CurveSpecialKind::LPNS,
    CurveSpecialKind::PDNS,
    CurveSpecialKind::CH,
];

/// Which codimension-one points a curve follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurveKind {
    /// Folds (LP).
    Fold,
    /// Flips (PD).
    Flip,
    /// Neimark-Sacker points (NS).
    NeimarkSacker,
}

impl CurveKind {
    pub fn label(&self) -> &'static str {
        match self {
            CurveKind::Fold => "LP",
            CurveKind::Flip => "PD",
            CurveKind::NeimarkSacker => "NS",
        }
    }

    /// The codimension-two points detected on the curve, in the order of its test functions.
    fn tests(self) -> &'static [CurveSpecialKind] {
        match self {
            CurveKind::Fold => &FOLD_CURVE_TESTS,
            CurveKind::Flip => &FLIP_CURVE_TESTS,
            CurveKind::NeimarkSacker => &NS_CURVE_TESTS,
        }
    }

    /// The value of the test function of `which` among `values` (those of a point), if the
    /// curve has that test.
    fn test_value(self, values: &[f64], which: CurveSpecialKind) -> Option<f64> {
        let k = self.tests().iter().position(|&t| t == which)?;
        values.get(k).copied()
    }

    /// The minimally augmented system of a fold or flip.
    fn extended(self) -> Option<ExtendedKind> {
        match self {
            CurveKind::Fold => Some(ExtendedKind::Fold),
            CurveKind::Flip => Some(ExtendedKind::Flip),
            CurveKind::NeimarkSacker => None,
        }
    }
}

impl From<ExtendedKind> for CurveKind {
    fn from(kind: ExtendedKind) -> Self {
        match kind {
            ExtendedKind::Fold => CurveKind::Fold,
            ExtendedKind::Flip => CurveKind::Flip,
        }
    }
}

/// Settings of [`continue_bifurcation`].
#[derive(Clone, Debug, PartialEq)]
pub struct CurveOptions {
    pub orbit: OrbitOptions,
    /// Range of the first parameter.
    pub range: (f64, f64),
    /// Range of the second parameter.
    pub range2: (f64, f64),
    /// Step control, corrector and location settings (its own parameter range is not used:
    /// `range` and `range2` are).
    pub continuation: ContinuationOptions,
}

impl Default for CurveOptions {
    fn default() -> Self {
        CurveOptions {
            orbit: OrbitOptions::default(),
            range: (f64::NEG_INFINITY, f64::INFINITY),
            range2: (f64::NEG_INFINITY, f64::INFINITY),
            continuation: ContinuationOptions {
                initial_step: 0.05,
                min_step: 1e-6,
                max_step: 1.0,
                max_points: 300,
                corrector: NewtonOptions {
                    max_iterations: 6,
                    residual_tol: 1e-10,
                    step_tol: 1e-12,
                    damped: true,
                    max_backtracks: 1,
                },
                max_tangent_angle: 0.5,
                // Codimension-two points need no more: the cusp test comes from a difference
                // quotient, whose noise would only cost trials below this.
                location_tol: 1e-8,
                max_location_evaluations: 25,
                ..ContinuationOptions::default()
            },
        }
    }
}

impl CurveOptions {
    pub fn with_ranges(mut self, range: (f64, f64), range2: (f64, f64)) -> Self {
        self.range = range;
        self.range2 = range2;
        self
    }

    pub fn with_orbit(mut self, orbit: OrbitOptions) -> Self {
        self.orbit = orbit;
        self
    }
}

/// A point of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    pub param: f64,
    pub param2: f64,
    pub state0: Vec<f64>,
    pub multipliers: Vec<(f64, f64)>,
    pub liouville_defect: f64,
    /// Signed arclength from the start (in `(x, p, q)`).
    pub arclength: f64,
    /// The cusp test numerator `w^T (D_v Phi) v` (fold curves).
    pub quadratic: f64,
    /// `cos theta` of the critical pair `e^(+-i theta)` (NS curves).
    pub kappa: Option<f64>,
    /// The first Lyapunov coefficient `d` of the NS point (NS curves; see
    /// [`super::lyapunov`]): negative where the torus born there attracts.
    pub first_lyapunov: Option<f64>,
}

/// A special point of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveSpecialPoint {
    pub kind: CurveSpecialKind,
    pub param: f64,
    pub param2: f64,
    pub state0: Vec<f64>,
    pub multipliers: Vec<(f64, f64)>,
    pub arclength: f64,
    pub located: bool,
    pub note: Option<String>,
}

/// A curve of folds or flips in two parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct BifurcationCurve {
    pub kind: CurveKind,
    pub param_name: String,
    pub param2_name: String,
    /// Ordered along the curve.
    pub points: Vec<CurvePoint>,
    /// By arclength; end points included.
    pub special_points: Vec<CurveSpecialPoint>,
    /// Variational runs of the map.
    pub map_evaluations: usize,
}

impl BifurcationCurve {
    pub fn special(&self, kind: CurveSpecialKind) -> impl Iterator<Item = &CurveSpecialPoint> {
        self.special_points.iter().filter(move |s| s.kind == kind)
    }
}

/// The last shooting evaluation, by exact `Y`.
struct ShootCache {
    y: Vec<f64>,
    with_params: bool,
    h: Vec<f64>,
    jac: Vec<f64>,
    liouville_defect: f64,
}

/// The extended system in `(x, p, q)` as a continuation problem.
pub struct CurveProblem<'a, M: Model + ?Sized> {
    model: &'a mut M,
    strobe: Stroboscopic,
    kind: CurveKind,
    p: usize,
    q: usize,
    n: usize,
    borders: Borders,
    /// The NS system's borders and defining pair (NS curves).
    ns: Option<NsBorders>,
    window: [(f64, f64); 2],
    /// The last few evaluations (the Jacobian's two shifted ones must not evict the point's own).
    cache: Vec<ShootCache>,
    /// `(Y, quadratic, w^T v)` of the last Jacobian evaluation (fold and flip curves).
    tests_at: Option<(Vec<f64>, f64, f64)>,
    spread_limit: f64,
    liouville_limit: f64,
    pub evaluations: usize,
}

impl<M: Model + ?Sized> CurveProblem<'_, M> {
    fn set_params(&mut self, y: &[f64]) -> Result<(), OrbitError> {
        let n = self.n;
        for (k, (idx, win)) in [(self.p, self.window[0]), (self.q, self.window[1])]
            .into_iter()
            .enumerate()
        {
            let v = y[n + k];
            if !v.is_finite() || v < win.0 || v > win.1 {
                return Err(OrbitError::invalid(format!(
                    "parameter value {v} is far outside its range (window [{}, {}])",
                    win.0, win.1
                )));
            }
            if self.model.params()[idx] != v {
                self.model.set_param(idx, v);
            }
        }
        Ok(())
    }

    /// Replace the borders by the unit null vectors at `y` (NS: the kernel estimates).
    fn update_borders(&mut self, y: &[f64]) -> Result<(), OrbitError> {
        let Some(kind) = self.kind.extended() else {
            let ns = self
                .ns
                .clone()
                .ok_or_else(|| OrbitError::invalid("internal: NS borders missing"))?;
            self.ns = Some(ns.updated(self, y)?);
            return Ok(());
        };
        let borders = self.borders.clone();
        let e = extended_eval(self, y, kind, &borders, false)?;
        let unit = |v: &[f64]| -> Option<Vec<f64>> {
            let s = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            (s > 0.0 && s.is_finite()).then(|| v.iter().map(|x| x / s).collect())
        };
        if let (Some(c), Some(b)) = (unit(&e.test.v), unit(&e.test.w)) {
            self.borders = Borders { b, c };
        }
        Ok(())
    }

    fn multipliers_at(&mut self, y: &[f64]) -> Result<(Vec<(f64, f64)>, f64), OrbitError> {
        let n = self.n;
        let y = &y[..n + 2];
        let (_, jac) = super::extended::ShootingJacobian::shooting(self, y, false)?;
        let phi = monodromy(&jac, n, n + 2);
        let defect = self
            .cache
            .iter()
            .find(|c| c.y == y)
            .map_or(f64::NAN, |c| c.liouville_defect);
        // Only the multipliers and the relative defect are used here: no trace integral.
        let fl = floquet(&phi, n, defect, f64::NAN, self.spread_limit, self.liouville_limit)?;
        Ok((fl.multipliers, defect))
    }
}

impl<M: Model + ?Sized> CurveProblem<'_, M> {
    /// `[H; G_i; G_j]` of the NS curve at `y = (x, p, q, kappa)`, its Jacobian, all of `G`.
    fn ns_system(&mut self, y: &[f64], jacobian: bool) -> Result<NsSystem, OrbitError> {
        let ns = self
            .ns
            .clone()
            .ok_or_else(|| OrbitError::invalid("internal: NS borders missing"))?;
        ns.system(self, y, jacobian)
    }

    /// A point `(x, p, q)` with a double multiplier +1 (`Fold`: R1) or -1 (`Flip`: R2) near
    /// `y0`: Newton on `[H; g; w^T v] = 0` (`g` the bordered test of `Phi -+ I`, `v`, `w` its
    /// unit null vectors, orthogonal where the multiplier is double), with the borders of
    /// `y0` held fixed and the gradient of `w^T v` by forward differences. Returns the point
    /// and the iterations.
    fn refine_double_multiplier(&mut self, y0: &[f64], kind: ExtendedKind) -> Result<(Vec<f64>, usize), OrbitError> {
        let n = self.n;
        let m = n + 2;
        let (_, jac) = super::extended::ShootingJacobian::shooting(self, y0, false)?;
        let borders = initial_borders(&monodromy(&jac, n, m), n, kind)?;
        let eval = |y: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), OrbitError> {
            // With the sensitivities at once: the Jacobian at this point is asked for next
            // unless Newton stops here.
            super::extended::ShootingJacobian::shooting(self, y, true)?;
            let e = extended_eval(self, y, kind, &borders, jac.is_some())?;
            f[..n].copy_from_slice(&e.h);
            f[n] = e.test.g;
            f[n + 1] = e.wv;
            if let Some(jac) = jac {
                let full = e
                    .jac
                    .ok_or_else(|| OrbitError::invalid("internal: extended Jacobian missing"))?;
                jac[..(n + 1) * m].copy_from_slice(&full);
                for k in 0..m {
                    let hk = 1e-7 * (1.0 + y[k].abs());
                    let mut yk = y.to_vec();
                    yk[k] += hk;
                    jac[(n + 1) * m + k] = (extended_eval(self, &yk, kind, &borders, false)?.wv - e.wv) / hk;
                }
            }
            Ok(())
        };
        let options = NewtonOptions {
            max_iterations: DOUBLE_MULTIPLIER_ITERATIONS,
            residual_tol: 0.0,
            step_tol: 1e-11,
            damped: false,
            max_backtracks: 0,
        };
        let sol = solve(eval, y0, &options).map_err(|error| OrbitError::Newton {
            context: "the double-multiplier system (fold or flip with w^T v = 0)".into(),
            error,
        })?;
        Ok((sol.x, sol.iterations))
    }

    /// Why `y` (a corrected point of an NS curve) is not a Neimark-Sacker point, if it is not:
    /// the two entries of `G` that are not solved for must vanish as well.
    fn ns_spurious(&mut self, y: &[f64]) -> Option<String> {
        let pair = self.ns.as_ref()?.pair;
        let g = match self.ns_system(y, false) {
            Ok(system) => system.g,
            Err(e) => return Some(e.to_string()),
        };
        let other = (0..4)
            .filter(|&e| e != pair.0 && e != pair.1)
            .map(|e| g[e].abs())
            .fold(0.0, f64::max);
        (other.is_nan() || other > NS_OTHER_ENTRIES_TOL).then(|| {
            format!(
                "the Neimark-Sacker system is solved but the other entries of G are {other:.1e} there: no pair of \
                 multipliers on the unit circle (the curve left the NS points)"
            )
        })
    }
}

/// Newton iterations of the double-multiplier (R1, R2) refinement.
const DOUBLE_MULTIPLIER_ITERATIONS: usize = 12;

/// The largest the two unsolved entries of `G` may be at a point of an NS curve (the solved
/// ones are below the corrector's tolerance, 1e-10; at a spurious root the others are of
/// order one).
const NS_OTHER_ENTRIES_TOL: f64 = 1e-6;

/// `prod (mu - target)` over the multipliers other than the critical pair nearest to
/// `e^(+-i theta)`, `cos theta = kappa` (real: the others are real or conjugate pairs).
fn others_product(multipliers: &[(f64, f64)], kappa: f64, target: f64) -> f64 {
    let sin = (1.0 - kappa * kappa).max(0.0).sqrt();
    let mut rest: Vec<(f64, f64)> = multipliers.to_vec();
    for im in [sin, -sin] {
        if let Some(k) = (0..rest.len()).min_by(|&a, &b| {
            let d = |m: (f64, f64)| (m.0 - kappa).hypot(m.1 - im);
            d(rest[a]).total_cmp(&d(rest[b]))
        }) {
            rest.remove(k);
        }
    }
    let (mut re, mut im) = (1.0, 0.0);
    for (a, b) in rest {
        (re, im) = (re * (a - target) - im * b, re * b + im * (a - target));
    }
    re
}

impl<M: Model + ?Sized> super::extended::ShootingJacobian for CurveProblem<'_, M> {
    fn state_dim(&self) -> usize {
        self.n
    }

    fn directional_params(&self) -> bool {
        false
    }

    fn shooting(&mut self, y: &[f64], with_params: bool) -> Result<(Vec<f64>, Vec<f64>), OrbitError> {
        let n = self.n;
        if y.len() != n + 2 {
            return Err(OrbitError::invalid("curve point has the wrong size"));
        }
        if let Some(c) = self.cache.iter().find(|c| c.y == y && (c.with_params || !with_params)) {
            return Ok((c.h.clone(), c.jac.clone()));
        }
        self.set_params(y)?;
        let x = &y[..n];
        let first = self
            .strobe
            .map_with_variations(&*self.model, x, with_params.then_some(self.p))?;
        self.evaluations += 1;
        let second = if with_params {
            self.evaluations += 1;
            Some(self.strobe.map_with_variations(&*self.model, x, Some(self.q))?)
        } else {
            None
        };
        let m1 = n + 2;
        let mut jac = vec![0.0; n * m1];
        let h: Vec<f64> = first.x1.iter().zip(x).map(|(a, b)| a - b).collect();
        for i in 0..n {
            jac[i * m1..i * m1 + n].copy_from_slice(&first.monodromy[i * n..(i + 1) * n]);
            jac[i * m1 + i] -= 1.0;
            if let Some(dp) = &first.dp {
                jac[i * m1 + n] = dp[i];
            }
            if let Some(dq) = second.as_ref().and_then(|s| s.dp.as_ref()) {
                jac[i * m1 + n + 1] = dq[i];
            }
        }
        if self.cache.len() >= 3 {
            self.cache.remove(0);
        }
        self.cache.push(ShootCache {
            y: y.to_vec(),
            with_params,
            h: h.clone(),
            jac: jac.clone(),
            liouville_defect: first.liouville_defect,
        });
        Ok((h, jac))
    }
}

fn problem_error(e: OrbitError) -> ProblemError {
    ProblemError::new(e.to_string())
}

impl<M: Model + ?Sized> ContinuationProblem for CurveProblem<'_, M> {
    fn dim(&self) -> usize {
        self.n + 2 + usize::from(self.kind == CurveKind::NeimarkSacker)
    }

    fn param_index(&self) -> usize {
        self.n + 1
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        let Some(kind) = self.kind.extended() else {
            let system = self.ns_system(y, true).map_err(problem_error)?;
            h.copy_from_slice(&system.residual);
            let full = system
                .jacobian
                .ok_or_else(|| ProblemError::new("internal: NS Jacobian missing"))?;
            jac.copy_from_slice(&full);
            return Ok(());
        };
        let borders = self.borders.clone();
        let e = extended_eval(self, y, kind, &borders, true).map_err(problem_error)?;
        h[..self.n].copy_from_slice(&e.h);
        h[self.n] = e.test.g;
        let full = e
            .jac
            .ok_or_else(|| ProblemError::new("internal: extended Jacobian missing"))?;
        jac.copy_from_slice(&full);
        self.tests_at = Some((y.to_vec(), e.quadratic.unwrap_or(f64::NAN), e.wv));
        Ok(())
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        // With the sensitivities already: Newton asks for the Jacobian at this point next
        // unless it has converged, and then the tangent needs it.
        super::extended::ShootingJacobian::shooting(self, &y[..self.n + 2], true).map_err(problem_error)?;
        let Some(kind) = self.kind.extended() else {
            h.copy_from_slice(&self.ns_system(y, false).map_err(problem_error)?.residual);
            return Ok(());
        };
        let borders = self.borders.clone();
        let e = extended_eval(self, y, kind, &borders, false).map_err(problem_error)?;
        h[..self.n].copy_from_slice(&e.h);
        h[self.n] = e.test.g;
        Ok(())
    }

    fn test_function_names(&self) -> Vec<String> {
        self.kind.tests().iter().map(|k| k.label().into()).collect()
    }

    fn test_functions(&mut self, y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        let (mults, _) = self.multipliers_at(y).map_err(problem_error)?;
        let [lp, pd, _] = test_values(&mults);
        match self.kind {
            CurveKind::NeimarkSacker => {
                let kappa = y[self.n + 2];
                // Past R1 or R2 (|cos theta| > 1, the step that ends the curve) there is no
                // complex pair and no Lyapunov coefficient: NaN, which no sign change matches.
                let lyapunov = if kappa.abs() < 1.0 {
                    ns_lyapunov_coefficient(self, &y[..self.n + 2], kappa).map_err(problem_error)?
                } else {
                    f64::NAN
                };
                Ok(vec![
                    kappa - 1.0,
                    kappa + 1.0,
                    kappa + 0.5,
                    kappa,
                    others_product(&mults, kappa, 1.0),
                    others_product(&mults, kappa, -1.0),
                    lyapunov,
                ])
            }
            CurveKind::Fold | CurveKind::Flip => {
                let (quadratic, wv) = match &self.tests_at {
                    Some((ty, a, wv)) if ty.as_slice() == y => (*a, *wv),
                    _ => {
                        let (borders, kind) = (self.borders.clone(), self.kind.extended());
                        let kind = kind.ok_or_else(|| ProblemError::new("internal: not a fold or flip curve"))?;
                        // The quadratic coefficient needs the Jacobian's directional difference.
                        let fold = kind == ExtendedKind::Fold;
                        let e = extended_eval(self, y, kind, &borders, fold).map_err(problem_error)?;
                        (e.quadratic.unwrap_or(f64::NAN), e.wv)
                    }
                };
                Ok(if self.kind == CurveKind::Fold {
                    vec![quadratic, pd, wv]
                } else {
                    vec![lp, wv]
                })
            }
        }
    }
}

/// Follow the fold (`Fold`), flip (`Flip`) or Neimark-Sacker point (`NeimarkSacker`) through
/// the special point `(state0, p*)` of a branch in `param`, as a curve in (`param`, `param2`)
/// from the model's current `param2`.
///
/// `model` is left with its parameters as they were on entry.
#[allow(clippy::too_many_arguments)]
pub fn continue_bifurcation<M: Model + ?Sized>(
    model: &mut M,
    state0: &[f64],
    param_value: f64,
    kind: impl Into<CurveKind>,
    param: &str,
    param2: &str,
    options: &CurveOptions,
) -> Result<BifurcationCurve, OrbitError> {
    let kind = kind.into();
    let p = parameter_index(&*model, param)?;
    let q = parameter_index(&*model, param2)?;
    if p == q {
        return Err(OrbitError::invalid("the two parameters of a curve must differ"));
    }
    let saved = model.params().to_vec();
    let result = run_curve(model, state0, param_value, kind, p, q, options);
    model.set_params(&saved);
    result.map(|mut c| {
        c.param_name = param.into();
        c.param2_name = param2.into();
        c
    })
}

fn window(range: (f64, f64), margin: f64) -> (f64, f64) {
    let w = range.1 - range.0;
    let m = margin + if w.is_finite() { 0.1 * w } else { 0.0 };
    (range.0 - m, range.1 + m)
}

fn run_curve<M: Model + ?Sized>(
    model: &mut M,
    state0: &[f64],
    p0: f64,
    kind: CurveKind,
    p: usize,
    q: usize,
    options: &CurveOptions,
) -> Result<BifurcationCurve, OrbitError> {
    let n = model.dim();
    if state0.len() != n {
        return Err(OrbitError::invalid(format!(
            "the start state has {} components, the model {n}",
            state0.len()
        )));
    }
    let (lo, hi) = options.range;
    let (lo2, hi2) = options.range2;
    if lo.is_nan() || hi.is_nan() || lo > hi || lo2.is_nan() || hi2.is_nan() || lo2 > hi2 {
        return Err(OrbitError::invalid("empty parameter range"));
    }
    let q0 = model.params()[q];
    if !(p0 >= lo && p0 <= hi && q0 >= lo2 && q0 <= hi2) {
        return Err(OrbitError::invalid(format!(
            "the start ({p0}, {q0}) lies outside the ranges [{lo}, {hi}] x [{lo2}, {hi2}]"
        )));
    }
    let copts = &options.continuation;
    model.set_param(p, p0);
    let strobe = Stroboscopic::new(&*model, &options.orbit)?;
    let mut y0 = state0.to_vec();
    y0.push(p0);
    y0.push(q0);
    let mut problem = CurveProblem {
        model,
        strobe,
        kind,
        p,
        q,
        n,
        borders: Borders {
            b: vec![0.0; n],
            c: vec![0.0; n],
        },
        ns: None,
        window: [
            window(options.range, copts.max_step),
            window(options.range2, copts.max_step),
        ],
        cache: Vec::new(),
        tests_at: None,
        spread_limit: options.orbit.spread_limit,
        liouville_limit: options.orbit.liouville_limit,
        evaluations: 0,
    };
    // Borders from the eigenvectors of the critical multiplier at the start.
    match kind.extended() {
        Some(extended) => {
            let (_, jac) = super::extended::ShootingJacobian::shooting(&mut problem, &y0, false)?;
            problem.borders = initial_borders(&monodromy(&jac, n, n + 2), n, extended)?;
        }
        None => {
            // The defining pair is chosen for the system without the column of q, the
            // parameter the start is corrected at.
            let start = NsBorders::at(&mut problem, &y0, Some(n + 1))?;
            problem.ns = Some(start.borders);
            y0.push(start.kappa);
        }
    }
    let dim = problem.dim();
    // Correct the start at fixed q: the square system [H; g; q - q0] in (x, p, q[, kappa]).
    let mut e_q = vec![0.0; dim];
    e_q[n + 1] = 1.0;
    let start_newton = NewtonOptions {
        max_iterations: 20,
        residual_tol: copts.corrector.residual_tol,
        step_tol: copts.corrector.step_tol,
        damped: true,
        max_backtracks: 10,
    };
    let sol = correct(&mut problem, &y0, &e_q, q0, &start_newton).map_err(|error| OrbitError::Newton {
        context: "correcting the start of the bifurcation curve".into(),
        error,
    })?;
    problem.update_borders(&sol.x)?;
    let m1 = dim;
    let mut h = vec![0.0; m1 - 1];
    let mut jac = vec![0.0; (m1 - 1) * m1];
    problem
        .residual_and_jacobian(&sol.x, &mut h, &mut jac)
        .map_err(|e| OrbitError::invalid(e.message))?;
    let (t0, _) = initial_tangent(&jac, m1, n + 1).map_err(|error| OrbitError::Linalg {
        context: "the first tangent of the bifurcation curve".into(),
        error,
    })?;
    let start = evaluate_point(&mut problem, sol.x, &t0, sol.iterations).map_err(|e| OrbitError::invalid(e.message))?;

    let mut sides = Vec::new();
    for forward in [true, false] {
        let init = if forward { start.clone() } else { start.reversed() };
        // Each side starts from the start's borders.
        problem.update_borders(&start.y)?;
        sides.push(run_side(&mut problem, init, options));
    }
    let [fwd, bwd]: [Side; 2] = match sides.try_into() {
        Ok(s) => s,
        Err(_) => return Err(OrbitError::invalid("internal: two sides expected")),
    };
    let mut points = Vec::new();
    let mut specials = Vec::new();
    for mut pt in bwd.points.into_iter().rev() {
        pt.arclength = -pt.arclength;
        points.push(pt);
    }
    for mut sp in bwd.specials {
        sp.arclength = -sp.arclength;
        specials.push(sp);
    }
    let (mults, defect) = problem.multipliers_at(&start.y).unwrap_or_default();
    points.push(CurvePoint {
        param: start.y[n],
        param2: start.y[n + 1],
        state0: start.y[..n].to_vec(),
        multipliers: mults,
        liouville_defect: defect,
        arclength: 0.0,
        quadratic: kind
            .test_value(&start.tests.user, CurveSpecialKind::CP)
            .unwrap_or(f64::NAN),
        kappa: start.y.get(n + 2).copied(),
        first_lyapunov: kind.test_value(&start.tests.user, CurveSpecialKind::CH),
    });
    points.extend(fwd.points);
    specials.extend(fwd.specials);
    specials.sort_by(|a, b| a.arclength.total_cmp(&b.arclength));
    Ok(BifurcationCurve {
        kind,
        param_name: String::new(),
        param2_name: String::new(),
        points,
        special_points: specials,
        map_evaluations: problem.evaluations,
    })
}

struct Side {
    points: Vec<CurvePoint>,
    specials: Vec<CurveSpecialPoint>,
}

fn crosses(a: f64, b: f64) -> bool {
    a.is_finite() && b.is_finite() && ((a > 0.0 && b <= 0.0) || (a < 0.0 && b >= 0.0))
}

fn curve_point<M: Model + ?Sized>(problem: &mut CurveProblem<'_, M>, s: &PointState, arclength: f64) -> CurvePoint {
    let n = problem.n;
    let (multipliers, liouville_defect) = problem.multipliers_at(&s.y).unwrap_or((Vec::new(), f64::NAN));
    CurvePoint {
        param: s.y[n],
        param2: s.y[n + 1],
        state0: s.y[..n].to_vec(),
        multipliers,
        liouville_defect,
        arclength,
        quadratic: problem
            .kind
            .test_value(&s.tests.user, CurveSpecialKind::CP)
            .unwrap_or(f64::NAN),
        kappa: s.y.get(n + 2).copied(),
        first_lyapunov: problem.kind.test_value(&s.tests.user, CurveSpecialKind::CH),
    }
}

fn end_point<M: Model + ?Sized>(
    problem: &mut CurveProblem<'_, M>,
    s: &PointState,
    arclength: f64,
    note: String,
) -> CurveSpecialPoint {
    let n = problem.n;
    let multipliers = problem.multipliers_at(&s.y).map(|m| m.0).unwrap_or_default();
    CurveSpecialPoint {
        kind: CurveSpecialKind::EP,
        param: s.y[n],
        param2: s.y[n + 1],
        state0: s.y[..n].to_vec(),
        multipliers,
        arclength,
        located: true,
        note: Some(note),
    }
}

/// The `cos theta` of a strong resonance.
fn resonance(kind: CurveSpecialKind) -> Option<f64> {
    match kind {
        CurveSpecialKind::R1 => Some(1.0),
        CurveSpecialKind::R2 => Some(-1.0),
        CurveSpecialKind::R3 => Some(-0.5),
        CurveSpecialKind::R4 => Some(0.0),
        _ => None,
    }
}

/// One side of the curve from `init` (oriented along its tangent).
fn run_side<M: Model + ?Sized>(problem: &mut CurveProblem<'_, M>, init: PointState, options: &CurveOptions) -> Side {
    let n = problem.n;
    let copts = &options.continuation;
    let bounds = [options.range, options.range2];
    let mut cur = init;
    let mut ds = copts.initial_step;
    let mut arclength = 0.0;
    let mut points = Vec::new();
    let mut specials = Vec::new();
    let tests = problem.kind.tests();
    let note = loop {
        if points.len() >= copts.max_points {
            break format!("maximum number of points ({}) reached", copts.max_points);
        }
        let next = match step(problem, &cur, ds, copts) {
            Ok(next) => next,
            Err(why) => {
                ds *= 0.5;
                if ds < copts.min_step {
                    break format!("step size underflow (step {ds:.2e}); last failure: {why}");
                }
                continue;
            }
        };
        // The first parameter bound the step crosses, by the fraction of the step.
        let mut crossing: Option<(f64, usize, f64)> = None;
        for (k, &(blo, bhi)) in bounds.iter().enumerate() {
            let (a, b) = (cur.y[n + k], next.y[n + k]);
            let bound = if b > bhi {
                bhi
            } else if b < blo {
                blo
            } else {
                continue;
            };
            let theta = if b != a {
                ((bound - a) / (b - a)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            if crossing.is_none_or(|c| theta < c.0) {
                crossing = Some((theta, k, bound));
            }
        }
        let (next, end) = match crossing {
            Some((theta, k, bound)) => {
                if (cur.y[n + k] - bound).abs() <= 1e-14 * (1.0 + bound.abs()) {
                    break format!("range end: parameter {} reached {bound}", k + 1);
                }
                let guess: Vec<f64> = cur.y.iter().zip(&next.y).map(|(a, b)| a + theta * (b - a)).collect();
                let mut e = vec![0.0; cur.y.len()];
                e[n + k] = 1.0;
                let landed = correct(&mut *problem, &guess, &e, bound, &copts.corrector)
                    .map_err(|e| e.to_string())
                    .and_then(|sol| {
                        evaluate_point(&mut *problem, sol.x, &cur.tangent, sol.iterations).map_err(|e| e.to_string())
                    });
                match landed {
                    Ok(p) => (p, Some(format!("range end: parameter {} reached {bound}", k + 1))),
                    Err(why) => {
                        ds *= 0.5;
                        if ds < copts.min_step {
                            break format!("step size underflow landing on the range bound: {why}");
                        }
                        continue;
                    }
                }
            }
            None => (next, None),
        };
        let s_next: f64 = next
            .y
            .iter()
            .zip(&cur.y)
            .zip(&cur.tangent)
            .map(|((a, b), t)| (a - b) * t)
            .sum();
        for (i, &kind) in tests.iter().enumerate() {
            let (a, b) = (
                cur.tests.user.get(i).copied().unwrap_or(f64::NAN),
                next.tests.user.get(i).copied().unwrap_or(f64::NAN),
            );
            if !crosses(a, b) {
                continue;
            }
            // A resonance is a value of the unknown kappa: the corrector lands on it directly
            // (as on a range bound), from the point of the step where the test interpolates to
            // zero; the arclength search is the fallback.
            let ns_curve = problem.kind == CurveKind::NeimarkSacker;
            let landed = resonance(kind).filter(|_| ns_curve).and_then(|level| {
                let theta = a / (a - b);
                let guess: Vec<f64> = cur.y.iter().zip(&next.y).map(|(u, v)| u + theta * (v - u)).collect();
                let mut e = vec![0.0; cur.y.len()];
                e[n + 2] = 1.0;
                // At R1 and R2 the pair is double and the system degenerates (G no longer
                // separates c T from the product of the pair: a residual of 1e-8 allowed c =
                // -5e-4 on the Duffing curve, whose NS points all have c = 0), so the corrector
                // keeps its own tolerance; where it stalls, the arclength search reports its
                // last trial and says so.
                let sol = correct(&mut *problem, &guess, &e, level, &copts.corrector).ok()?;
                let s = sol
                    .x
                    .iter()
                    .zip(&cur.y)
                    .zip(&cur.tangent)
                    .map(|((u, v), t)| (u - v) * t)
                    .sum::<f64>();
                Some((
                    sol.x,
                    s,
                    format!("landed on cos theta = {level} in {} Newton iterations", sol.iterations),
                ))
            });
            let degenerate = ns_curve && matches!(kind, CurveSpecialKind::R1 | CurveSpecialKind::R2);
            let (y, s, converged, note) = match landed {
                Some((y, s, note)) => (y, s, true, note),
                None if degenerate => {
                    // The NS system is singular at the double multiplier; its points on either
                    // side are regular, so the cubic through both points and tangents gives an
                    // estimate, which the fold (flip) system with w^T v = 0, regular there,
                    // refines.
                    let level = resonance(kind).unwrap_or(f64::NAN);
                    let sigma = hermite_level(&cur.y, &cur.tangent, &next.y, &next.tangent, n + 2, level);
                    let estimate = hermite(&cur.y, &cur.tangent, &next.y, &next.tangent, sigma);
                    let critical = if kind == CurveSpecialKind::R1 {
                        ExtendedKind::Fold
                    } else {
                        ExtendedKind::Flip
                    };
                    match problem.refine_double_multiplier(&estimate[..n + 2], critical) {
                        Ok((mut y, iterations)) => {
                            y.push(level);
                            let s = y
                                .iter()
                                .zip(&cur.y)
                                .zip(&cur.tangent)
                                .map(|((u, v), t)| (u - v) * t)
                                .sum();
                            let note = format!(
                                "the {} system with w^T v = 0 (a double multiplier {level:+}) from the cubic \
                                 estimate of the step: {iterations} Newton iterations",
                                if critical == ExtendedKind::Fold { "fold" } else { "flip" }
                            );
                            (y, s, true, note)
                        }
                        Err(e) => {
                            let note = format!(
                                "estimated on the cubic through the neighbouring points of the curve (the \
                                 Neimark-Sacker system is singular at the double multiplier {level:+}; the fold/flip \
                                 system with w^T v = 0 failed: {e}): accurate to about the fourth power of the step, \
                                 {s_next:.1e}"
                            );
                            (estimate, sigma * s_next, false, note)
                        }
                    }
                }
                None => {
                    let located = locate(&mut *problem, &cur, &next, s_next, TestKind::User(i), copts);
                    let note = located.note.unwrap_or_else(|| {
                        format!(
                            "located on the arclength in {} re-corrected trials",
                            located.evaluations
                        )
                    });
                    (located.point.y, located.s, located.converged, note)
                }
            };
            let multipliers = problem.multipliers_at(&y).map(|m| m.0).unwrap_or_default();
            specials.push(CurveSpecialPoint {
                kind,
                param: y[n],
                param2: y[n + 1],
                state0: y[..n].to_vec(),
                multipliers,
                arclength: arclength + s,
                located: converged,
                note: Some(note),
            });
        }
        if let Some(why) = problem.ns_spurious(&next.y) {
            break why;
        }
        if let Some(&kappa) = next.y.get(n + 2).filter(|k| k.abs() > 1.0) {
            // Past R1 or R2 the pair is real, mu and 1/mu: the system goes on through neutral
            // saddles, which are no bifurcation.
            let resonance = if kappa > 0.0 { "1:1 (R1)" } else { "1:2 (R2)" };
            break format!(
                "the {resonance} resonance: the pair of multipliers became real there (cos theta = {kappa:.6} at the \
                 next point), the Neimark-Sacker curve ends"
            );
        }
        arclength += s_next;
        let fast = next.iterations <= copts.fast_iterations;
        points.push(curve_point(problem, &next, arclength));
        if problem.update_borders(&next.y).is_err() {
            cur = next;
            break "the bordering vectors could not be updated (the critical multiplier is no longer simple?)".into();
        }
        let mut next = next;
        next.curvature = curvature(&cur.tangent, &next.tangent, s_next);
        cur = next;
        if let Some(note) = end {
            break note;
        }
        if fast {
            ds = (ds * copts.step_growth).min(copts.max_step);
        }
    };
    let ep = end_point(problem, &cur, arclength, note);
    specials.push(ep);
    Side { points, specials }
}
