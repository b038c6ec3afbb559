//! Step-size selection: the initial step (Hairer's algorithm) and the DOP853 controller.
//!
//! Controller (`dop853.f`, with Lund's stabilisation exponent `beta`): after a trial step of size
//! `h` with error norm `err`,
//!
//! ```text
//!     fac  = err^(1/8 - 0.2 beta) / err_prev^beta / safety,   clamped to [1/max_factor, 1/min_factor]
//!     h_new = h / fac
//! ```
//!
//! where `err_prev = max(err, 1e-4)` of the last accepted step. After a rejection the step only
//! shrinks (by at most `min_factor`), and the step accepted right after a rejection may not grow.
//!
//! Initial step (`hinit` of `dop853.f`, order `p = 8`): with `d0 = ||x0||`, `d1 = ||f(t0, x0)||`
//! in the tolerance-weighted norm, an explicit Euler step of size `h = 0.01 d0 / d1` estimates
//! the second derivative `d2`; the step is `min(100 h, (0.01 / max(d1, d2))^(1/p), h_max)`.

use super::options::{StepControl, Tolerances};
use sleigh_generated::Model;

/// State of the step-size controller between steps.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Controller {
    expo1: f64,
    beta: f64,
    safety: f64,
    /// `1 / min_factor`: the largest divisor of `h`.
    inv_min: f64,
    /// `1 / max_factor`: the smallest divisor of `h`.
    inv_max: f64,
    err_prev: f64,
    /// Whether the last attempt was rejected.
    rejected: bool,
}

impl Controller {
    pub fn new(c: &StepControl) -> Self {
        Controller {
            expo1: 1.0 / 8.0 - 0.2 * c.beta,
            beta: c.beta,
            safety: c.safety,
            inv_min: 1.0 / c.min_factor,
            inv_max: 1.0 / c.max_factor,
            err_prev: 1e-4,
            rejected: false,
        }
    }

    /// `err^(1/8 - 0.2 beta)`; for `beta = 0` by three square roots, several times cheaper than
    /// `powf` (which costs as much as a few stages of a small model).
    #[inline]
    fn fac11(&self, err: f64) -> f64 {
        if self.beta == 0.0 {
            err.sqrt().sqrt().sqrt()
        } else {
            err.powf(self.expo1)
        }
    }

    /// The next step after an accepted step of size `h` with error norm `err <= 1`, at most
    /// `h_max` in absolute value.
    pub fn accepted(&mut self, h: f64, err: f64, h_max: f64) -> f64 {
        let fac11 = self.fac11(err);
        // beta = 0 (the default) needs no second power.
        let lund = if self.beta == 0.0 {
            1.0
        } else {
            self.err_prev.powf(self.beta)
        };
        let fac = (fac11 / lund / self.safety).clamp(self.inv_max, self.inv_min);
        let mut h_new = h / fac;
        self.err_prev = err.max(1e-4);
        if h_new.abs() > h_max {
            h_new = h_max.copysign(h);
        }
        if self.rejected {
            h_new = h_new.abs().min(h.abs()).copysign(h);
        }
        self.rejected = false;
        h_new
    }

    /// The retry step after a step of size `h` was rejected with error norm `err > 1` (`+inf`
    /// gives the largest reduction).
    pub fn rejected(&mut self, h: f64, err: f64) -> f64 {
        let fac11 = self.fac11(err);
        self.rejected = true;
        h / self.inv_min.min(fac11 / self.safety)
    }

    /// The retry step after a trial step produced non-finite values: the largest reduction.
    pub fn failed(&mut self, h: f64) -> f64 {
        self.rejected = true;
        h / self.inv_min
    }
}

/// Hairer's initial step size for an order-8 method, with the sign of `dir`, at most `h_max` and
/// `span` in absolute value. `f0 = f(t0, x0)`; `y1`, `f1` are scratch of length `n`. Returns the
/// number of right-hand side evaluations made with the step.
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<M: Model + ?Sized>(
    m: &M,
    t0: f64,
    x0: &[f64],
    f0: &[f64],
    dir: f64,
    h_max: f64,
    span: f64,
    tol: &Tolerances,
    y1: &mut [f64],
    f1: &mut [f64],
) -> (f64, usize) {
    const ORDER: f64 = 8.0;
    let scale = |r: usize| (tol.atol + tol.rtol * x0[r].abs()).max(f64::MIN_POSITIVE);
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for r in 0..x0.len() {
        let sk = scale(r);
        dnf += (f0[r] / sk).powi(2);
        dny += (x0[r] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 || !(dnf * dny).is_finite() {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max).min(span);
    for r in 0..x0.len() {
        y1[r] = x0[r] + dir * h * f0[r];
    }
    m.rhs(t0 + dir * h, y1, f1);
    let mut der2 = 0.0;
    for r in 0..x0.len() {
        der2 += ((f1[r] - f0[r]) / scale(r)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if !der12.is_finite() {
        // The Euler probe left the domain of the model: be cautious.
        h * 1e-3
    } else if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / ORDER)
    };
    let mut h = (100.0 * h).min(h1).min(h_max).min(span);
    if !(h.is_finite() && h > 0.0) {
        h = span * 1e-6;
    }
    (h.copysign(dir), 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controller_grows_and_shrinks_within_bounds() {
        let mut c = Controller::new(&StepControl::default());
        // A tiny error lets the step grow by the maximal factor.
        assert!((c.accepted(1.0, 0.0, f64::INFINITY) - 6.0).abs() < 1e-12);
        // A huge error shrinks it by at most 1/min_factor.
        let h = c.rejected(1.0, 1e30);
        assert!((h - 0.333).abs() < 1e-12);
        // Right after a rejection the step does not grow.
        assert!(c.accepted(0.5, 1e-6, f64::INFINITY) <= 0.5);
        // Signs are kept, h_max respected.
        assert!((c.accepted(-1.0, 1e-8, 2.0) + 2.0).abs() < 1e-12);
        // An error of one with the default safety factor shrinks the step a little.
        let h = c.accepted(1.0, 1.0, f64::INFINITY);
        assert!((h - 0.9).abs() < 1e-12, "{h}");
    }
}
