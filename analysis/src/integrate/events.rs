//! Event location: the first time at which a user function `g(t, x(t))` changes sign.
//!
//! After each accepted step `[t, t_new]`, `g` is evaluated at the new point. A sign change in
//! the requested direction (rising: `g(t) < 0 <= g(t_new)`, falling: `g(t) > 0 >= g(t_new)`)
//! brackets a root of `tau -> g(tau, y(tau))`, with `y` the order-7 dense output of the step, and
//! Brent's method (inverse quadratic interpolation safeguarded by bisection, Brent 1973, the
//! `zeroin` algorithm) locates it to a few units of rounding in `t`. The accuracy of the event
//! time is then set by the dense output: `|dt| ~ |dy| |dg/dy| / |dg/dt|`.
//!
//! A starting point with `g(t0) = 0` is not an event (so a run can restart on a section). Two
//! sign changes within one step cancel and are missed: limit `h_max` when the event function
//! oscillates faster than the solution.

use super::driver::{Control, Observer, Step};
use super::error::{IntegrationError, NonFiniteQuantity};
use sleigh_generated::Model;

/// Which sign changes of the event function count (the continuation's
/// [`Direction`](crate::continuation::Direction) is the way along a branch).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Crossing {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
    /// Either.
    #[default]
    Either,
}

impl Crossing {
    /// Whether `g` going from `g0` to `g1` is a crossing in this direction.
    pub fn crosses(self, g0: f64, g1: f64) -> bool {
        let rising = g0 < 0.0 && g1 >= 0.0;
        let falling = g0 > 0.0 && g1 <= 0.0;
        match self {
            Crossing::Rising => rising,
            Crossing::Falling => falling,
            Crossing::Either => rising || falling,
        }
    }
}

/// Brent's root finder on `[a, b]` with `f(a)`, `f(b)` of opposite signs (or `f(b) = 0`); stops
/// when the bracket is below `2 eps |x| + xtol / 2`. Brent's method needs at most about `k^2`
/// evaluations where bisection needs `k` (here `k <= 64` for a step of `f64` times), and smooth
/// functions converge superlinearly in 10 to 20; the cap of 1000 iterations only bounds the work
/// on pathological functions, which then get the best estimate so far.
pub(crate) fn brent<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    xtol: f64,
) -> Result<f64, E> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..1000 {
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // Secant step.
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                // Inverse quadratic interpolation.
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b)?;
    }
    Ok(b)
}

/// The observer that stops the integration at the first event.
pub(crate) struct EventLocator<F> {
    event: F,
    direction: Crossing,
    g_prev: f64,
    /// The event time, once found.
    pub found: Option<f64>,
    /// The state at the event.
    pub x_event: Vec<f64>,
}

impl<F: FnMut(f64, &[f64]) -> f64> EventLocator<F> {
    pub fn new(event: F, direction: Crossing, n: usize) -> Self {
        EventLocator {
            event,
            direction,
            g_prev: 0.0,
            found: None,
            x_event: vec![0.0; n],
        }
    }
}

fn event_failed(t: f64, x: &[f64]) -> IntegrationError {
    IntegrationError::NonFinite {
        t,
        x: x.to_vec(),
        what: NonFiniteQuantity::EventFunction,
    }
}

impl<F: FnMut(f64, &[f64]) -> f64> Observer for EventLocator<F> {
    fn start(&mut self, t0: f64, x0: &[f64]) -> Result<Control, IntegrationError> {
        self.g_prev = (self.event)(t0, x0);
        if !self.g_prev.is_finite() {
            return Err(event_failed(t0, x0));
        }
        Ok(Control::Continue)
    }

    fn step<M: Model + ?Sized>(&mut self, step: &mut Step<'_, M>) -> Result<Control, IntegrationError> {
        let g_new = (self.event)(step.t_new, step.x_new);
        if !g_new.is_finite() {
            return Err(event_failed(step.t_new, step.x_new));
        }
        let g_old = std::mem::replace(&mut self.g_prev, g_new);
        if !self.direction.crosses(g_old, g_new) {
            return Ok(Control::Continue);
        }
        if g_new == 0.0 {
            self.x_event.copy_from_slice(step.x_new);
            self.found = Some(step.t_new);
            return Ok(Control::Stop);
        }
        let xtol = 2.0 * f64::EPSILON * step.t.abs().max(step.t_new.abs());
        let (t, t_new) = (step.t, step.t_new);
        let event = &mut self.event;
        let x_event = &mut self.x_event;
        let root = brent(
            |tau| {
                step.interpolate(tau, x_event)?;
                let g = event(tau, x_event);
                if g.is_finite() {
                    Ok(g)
                } else {
                    Err(event_failed(tau, x_event))
                }
            },
            t,
            t_new,
            g_old,
            g_new,
            xtol,
        )?;
        step.interpolate(root, &mut self.x_event)?;
        self.found = Some(root);
        Ok(Control::Stop)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_roots_to_rounding() {
        let f = |x: f64| Ok::<_, ()>(x.cos() - x);
        let root = brent(f, 0.0, 1.0, 1.0, 1.0f64.cos() - 1.0, 0.0);
        let root = root.unwrap_or(f64::NAN);
        assert!((root - 0.739_085_133_215_160_6).abs() < 1e-15, "{root}");
        // A root at an end point.
        let root = brent(|x: f64| Ok::<_, ()>(x - 2.0), 1.0, 2.0, -1.0, 0.0, 0.0);
        assert_eq!(root, Ok(2.0));
        // A non-smooth function still converges (by bisection).
        let g = |x: f64| Ok::<_, ()>(if x < 0.3 { -1.0 } else { 1.0 });
        let root = brent(g, 0.0, 1.0, -1.0, 1.0, 0.0).unwrap_or(f64::NAN);
        assert!((root - 0.3).abs() < 1e-15, "{root}");
    }

    #[test]
    fn directions() {
        assert!(Crossing::Rising.crosses(-1.0, 0.0));
        assert!(!Crossing::Rising.crosses(1.0, -1.0));
        assert!(Crossing::Falling.crosses(1.0, -1.0));
        assert!(!Crossing::Either.crosses(0.0, 1.0));
        assert!(Crossing::Either.crosses(1.0, -1.0) && Crossing::Either.crosses(-1.0, 1.0));
    }
}
