//! Sampling: the state at a list of output times, from the dense output of the steps that
//! contain them (the steps themselves are chosen by the error control alone, so sampling does
//! not change the solution).

use super::driver::{Control, Observer, Step};
use super::error::IntegrationError;
use sleigh_generated::Model;

/// The output times, by index. A list of times is one; evenly spaced times are computed as they
/// are reached, so that a million samples do not need a million-entry list first.
pub(crate) trait Times {
    fn get(&self, i: usize) -> Option<f64>;
}

impl Times for &[f64] {
    fn get(&self, i: usize) -> Option<f64> {
        <[f64]>::get(self, i).copied()
    }
}

/// The `intervals + 1` times `t0 + (t1 - t0) k / intervals`, `k = 0..=intervals`.
pub(crate) struct Even {
    pub t0: f64,
    pub t1: f64,
    pub intervals: usize,
}

impl Times for Even {
    fn get(&self, k: usize) -> Option<f64> {
        (k <= self.intervals).then(|| self.t0 + (self.t1 - self.t0) * k as f64 / self.intervals as f64)
    }
}

impl Even {
    /// Why these times cannot be sampled, if they cannot.
    pub fn invalid_reason(&self) -> Option<String> {
        if self.intervals == 0 {
            return Some("the number of sampling intervals must be at least 1".into());
        }
        // The largest product computed is (t1 - t0) * intervals; if it is finite, every time is.
        if !(self.t0.is_finite() && ((self.t1 - self.t0) * self.intervals as f64).is_finite()) {
            return Some(format!(
                "the output times from {} to {} in {} intervals are not all finite",
                self.t0, self.t1, self.intervals
            ));
        }
        None
    }
}

/// The observer that reports the state at each of `times` (sorted in the direction of
/// integration; the last one is where the integration ends). `report` returns false to stop
/// the integration there.
pub(crate) struct Sampler<T, F> {
    times: T,
    dir: f64,
    next: usize,
    report: F,
    buf: Vec<f64>,
}

impl<T: Times, F: FnMut(f64, &[f64]) -> bool> Sampler<T, F> {
    pub fn new(times: T, dir: f64, report: F, n: usize) -> Self {
        Sampler {
            times,
            dir,
            next: 0,
            report,
            buf: vec![0.0; n],
        }
    }
}

impl Sampler<(), ()> {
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

impl<T: Times, F: FnMut(f64, &[f64]) -> bool> Observer for Sampler<T, F> {
    fn start(&mut self, t0: f64, x0: &[f64]) -> Result<Control, IntegrationError> {
        while let Some(tau) = self.times.get(self.next) {
            if tau != t0 {
                break;
            }
            self.next += 1;
            if !(self.report)(tau, x0) {
                return Ok(Control::Stop);
            }
        }
        Ok(Control::Continue)
    }

    fn step<M: Model + ?Sized>(&mut self, step: &mut Step<'_, M>) -> Result<Control, IntegrationError> {
        while let Some(tau) = self.times.get(self.next) {
            if (tau - step.t_new) * self.dir > 0.0 {
                break;
            }
            let go_on = if tau == step.t_new {
                (self.report)(tau, step.x_new)
            } else {
                step.interpolate(tau, &mut self.buf)?;
                (self.report)(tau, &self.buf)
            };
            self.next += 1;
            if !go_on {
                return Ok(Control::Stop);
            }
        }
        Ok(Control::Continue)
    }
}
