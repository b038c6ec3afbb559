//! What only Neimark-Sacker curves have: the NS system in `(x, p, q, kappa)` with its two
//! solved entries of `G` ([`crate::periodic::neimark_sacker`]), the strong resonances (levels of
//! `kappa`, landed on by the driver; R1 and R2, where the system is singular, refined by the
//! fold or flip system with a double multiplier), the products over the other multipliers that
//! detect LPNS and PDNS, and the end of the curve where it leaves the NS points.

use super::kind::{CurveKind, CurveSpecialKind};
use super::problem::CurveProblem;
use crate::continuation::point::PointState;
use crate::continuation::{ProblemLocation, TestLevel};
use crate::linalg::c64;
use crate::newton::{NewtonOptions, solve};
use crate::periodic::error::OrbitError;
use crate::periodic::extended::{ExtendedKind, ShootingJacobian, extended_eval, initial_borders, monodromy};
use crate::periodic::locate::{hermite, hermite_level};
use crate::periodic::neimark_sacker::NsSystem;
use sleigh_generated::Model;

impl<M: Model + ?Sized> CurveProblem<'_, M> {
    /// `[H; G_i; G_j]` of the NS curve at `y = (x, p, q, kappa)`, its Jacobian, all of `G`.
    pub(super) fn ns_system(&mut self, y: &[f64], jacobian: bool) -> Result<NsSystem, OrbitError> {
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
        let (_, jac) = ShootingJacobian::shooting(self, y0, false)?;
        let borders = initial_borders(&monodromy(&jac, n, m), n, kind)?;
        let eval = |y: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), OrbitError> {
            // With the sensitivities at once: the Jacobian at this point is asked for next
            // unless Newton stops here.
            ShootingJacobian::shooting(self, y, true)?;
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

    /// The level of `cos theta` on which test `i` vanishes (the strong resonances of NS
    /// curves): the driver lands on it directly, as on a range bound.
    pub(super) fn resonance_level(&self, i: usize) -> Option<TestLevel> {
        if self.kind != CurveKind::NS {
            return None;
        }
        let level = self.kind.tests().get(i)?.resonance()?;
        Some(TestLevel {
            index: self.n + 2,
            level,
            name: "cos theta".into(),
        })
    }

    /// R1 and R2 of an NS curve where the landing on their level failed: at R1 and R2 the
    /// pair is double and the system degenerates (G no longer separates c T from the product
    /// of the pair: a residual of 1e-8 allowed c = -5e-4 on the Duffing curve, whose NS points
    /// all have c = 0), so the corrector keeps its own tolerance and may stall there. The NS
    /// system's points on either side are regular, so the cubic through both points and
    /// tangents gives an estimate, which the fold (flip) system with w^T v = 0, regular there,
    /// refines.
    pub(super) fn locate_double_multiplier(
        &mut self,
        prev: &PointState,
        next: &PointState,
        s_next: f64,
        i: usize,
    ) -> Option<ProblemLocation> {
        let n = self.n;
        let kind = *self.kind.tests().get(i)?;
        let critical = match kind {
            CurveSpecialKind::R1 => ExtendedKind::LP,
            CurveSpecialKind::R2 => ExtendedKind::PD,
            _ => return None,
        };
        if self.kind != CurveKind::NS {
            return None;
        }
        let level = kind.resonance()?;
        let sigma = hermite_level(&prev.y, &prev.tangent, &next.y, &next.tangent, n + 2, level);
        let estimate = hermite(&prev.y, &prev.tangent, &next.y, &next.tangent, sigma);
        Some(match self.refine_double_multiplier(&estimate[..n + 2], critical) {
            Ok((mut y, iterations)) => {
                y.push(level);
                let s = y
                    .iter()
                    .zip(&prev.y)
                    .zip(&prev.tangent)
                    .map(|((u, v), t)| (u - v) * t)
                    .sum();
                let note = format!(
                    "the {} system with w^T v = 0 (a double multiplier {level:+}) from the cubic estimate of the \
                     step: {iterations} Newton iterations",
                    if critical == ExtendedKind::LP { "fold" } else { "flip" }
                );
                ProblemLocation {
                    y,
                    s,
                    converged: true,
                    residual: f64::NAN,
                    evaluations: iterations,
                    note,
                }
            }
            Err(e) => {
                let note = format!(
                    "estimated on the cubic through the neighbouring points of the curve (the Neimark-Sacker \
                     system is singular at the double multiplier {level:+}; the fold/flip system with w^T v = 0 \
                     failed: {e}): accurate to about the fourth power of the step, {s_next:.1e}"
                );
                ProblemLocation {
                    y: estimate,
                    s: sigma * s_next,
                    converged: false,
                    residual: f64::NAN,
                    evaluations: 0,
                    note,
                }
            }
        })
    }

    /// Why the NS curve ends before its corrected point `y`, if it does: `y` is no NS point
    /// (see `ns_spurious`), or the pair of multipliers became real.
    pub(super) fn ns_end(&mut self, y: &[f64]) -> Option<String> {
        if let Some(why) = self.ns_spurious(y) {
            return Some(why);
        }
        let kappa = *y.get(self.n + 2).filter(|k| k.abs() > 1.0)?;
        // Past R1 or R2 the pair is real, mu and 1/mu: the system goes on through neutral
        // saddles, which are no bifurcation.
        let resonance = if kappa > 0.0 { "1:1 (R1)" } else { "1:2 (R2)" };
        Some(format!(
            "the {resonance} resonance: the pair of multipliers became real there (cos theta = {kappa:.6} at the next \
             point), the Neimark-Sacker curve ends"
        ))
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
pub(super) fn others_product(multipliers: &[c64], kappa: f64, target: f64) -> f64 {
    let sin = (1.0 - kappa * kappa).max(0.0).sqrt();
    let mut rest: Vec<c64> = multipliers.to_vec();
    for im in [sin, -sin] {
        if let Some(k) = (0..rest.len()).min_by(|&a, &b| {
            let d = |m: c64| (m - c64::new(kappa, im)).norm();
            d(rest[a]).total_cmp(&d(rest[b]))
        }) {
            rest.remove(k);
        }
    }
    rest.into_iter().fold(c64::ONE, |acc, m| acc * (m - target)).re
}
