//! Sampling: the state at a list of output times, from the dense output of the steps that
//! contain them (the steps themselves are chosen by the error control alone, so sampling does
//! not change the solution).

use super::driver::{Control, Observer, Step};
use super::error::IntegrationError;
use sleigh_generated::Model;

/// The observer that reports the state at each of `times` (sorted in the direction of
/// integration; the last one is where the integration ends).
pub(crate) struct Sampler<'a, F> {
    times: &'a [f64],
    dir: f64,
    next: usize,
    report: F,
    buf: Vec<f64>,
}

impl<'a, F: FnMut(f64, &[f64])> Sampler<'a, F> {
    pub fn new(times: &'a [f64], dir: f64, report: F, n: usize) -> Self {
        Sampler {
            times,
            dir,
            next: 0,
            report,
            buf: vec![0.0; n],
        }
    }

    /// Why `times` cannot be sampled from `t0`, if it cannot.
    pub fn invalid_reason(t0: f64, times: &[f64]) -> Option<String> {
        if let Some(bad) = times.iter().find(|t| !t.is_finite()) {
            return Some(format!("output time {bad} is not finite"));
        }
        let &t_end = times.last()?;
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        let mut prev = t0;
        for &t in times {
            if (t - prev) * dir < 0.0 {
                return Some(format!(
                    "output times must run monotonically from t0 = {t0} towards the last one ({t_end}); {t} comes after {prev}"
                ));
            }
            prev = t;
        }
        None
    }
}

impl<F: FnMut(f64, &[f64])> Observer for Sampler<'_, F> {
    fn start(&mut self, t0: f64, x0: &[f64]) -> Result<Control, IntegrationError> {
        while let Some(&tau) = self.times.get(self.next) {
            if tau != t0 {
                break;
            }
            (self.report)(tau, x0);
            self.next += 1;
        }
        Ok(Control::Continue)
    }

    fn step<M: Model + ?Sized>(&mut self, step: &mut Step<'_, M>) -> Result<Control, IntegrationError> {
        while let Some(&tau) = self.times.get(self.next) {
            if (tau - step.t_new) * self.dir > 0.0 {
                break;
            }
            if tau == step.t_new {
                (self.report)(tau, step.x_new);
            } else {
                step.interpolate(tau, &mut self.buf)?;
                (self.report)(tau, &self.buf);
            }
            self.next += 1;
        }
        Ok(Control::Continue)
    }
}
