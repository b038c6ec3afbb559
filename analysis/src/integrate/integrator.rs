//! The public entry points: [`Integrator`] and the results of its runs.

use super::driver::{NoObserver, Workspace};
use super::error::IntegrationError;
use super::events::{Crossing, EventLocator};
use super::options::{Options, Stats};
use super::sample::{Even, Sampler, Times};
use sleigh_generated::Model;

/// A DOP853 integrator with its workspace (stages, variational stages, dense output), created once
/// and reused: runs allocate only their results, never per step.
///
/// The workspace is sized for a state dimension and parameter count; a run with a model of other
/// sizes resizes it first.
#[derive(Clone, Debug)]
pub struct Integrator {
    ws: Workspace,
}

/// The end of a plain run.
#[derive(Clone, Debug, PartialEq)]
pub struct Flow {
    /// Final time (the requested end).
    pub t: f64,
    /// Final state.
    pub x: Vec<f64>,
    /// Work done by the run (steps taken and rejected, evaluations).
    pub stats: Stats,
}

/// The end of a run with variational equations.
#[derive(Clone, Debug, PartialEq)]
pub struct VariationalFlow {
    /// Final time (the requested end).
    pub t: f64,
    /// Final state.
    pub x: Vec<f64>,
    /// `dx(t)/dx0`, row-major `dim x dim`: the exact Jacobian of the numerical flow map for the
    /// steps taken (the monodromy matrix when `t - t0` is a period).
    pub phi: Vec<f64>,
    /// `dx(t)/dp_k` for the requested parameter `k`.
    pub dxdp: Option<Vec<f64>>,
    /// `int_{t0}^{t} tr J dt`, by the same quadrature: `det phi ~ exp(trace_integral)`.
    pub trace_integral: f64,
    /// Work done by the run, the variational equations included.
    pub stats: Stats,
}

/// The end of a run that looked for an event.
#[derive(Clone, Debug, PartialEq)]
pub struct EventFlow {
    /// The event time if one was found, otherwise the requested end.
    pub t: f64,
    /// The state at `t` (from the dense output at an event).
    pub x: Vec<f64>,
    /// Whether the run stopped at an event.
    pub event: bool,
    /// Work done by the run, the event location included.
    pub stats: Stats,
}

impl VariationalFlow {
    /// `det phi`, by LU factorization with partial pivoting.
    pub fn det_phi(&self) -> f64 {
        let (sign, log_abs) = self.log_det_phi();
        sign * log_abs.exp()
    }

    /// `(sign, ln |det phi|)` from the LU factors ([`crate::linalg::Lu`]): the sum of the
    /// logarithms of the pivots does not underflow where their product does (a strongly
    /// contracting run over a long span has `det phi` below 1e-308 while every pivot is
    /// representable). A zero pivot gives sign 0 and `-inf`; a non-finite `phi`, NaN.
    fn log_det_phi(&self) -> (f64, f64) {
        match crate::linalg::Lu::factor(&self.phi, self.x.len()) {
            Ok(lu) => (lu.det_sign(), lu.log_abs_det()),
            Err(_) => (f64::NAN, f64::NAN),
        }
    }

    /// Liouville check `det phi / exp(trace_integral) - 1`: of the order of the integration
    /// error for a healthy run. Formed as `exp(ln det phi - trace_integral) - 1` (with `expm1`),
    /// so that neither factor over- or underflows: the ratio is near 1 whenever the run is
    /// accurate, however small `det phi` and `exp(trace_integral)` are.
    pub fn liouville_defect(&self) -> f64 {
        let (sign, log_abs) = self.log_det_phi();
        let s = log_abs - self.trace_integral;
        if sign > 0.0 { s.exp_m1() } else { sign * s.exp() - 1.0 }
    }
}

impl Integrator {
    /// A workspace for a `dim`-dimensional state and `nparams` parameters.
    pub fn new(dim: usize, nparams: usize) -> Self {
        Integrator {
            ws: Workspace::new(dim, nparams),
        }
    }

    /// A workspace sized for `model`.
    pub fn for_model<M: Model + ?Sized>(model: &M) -> Self {
        Integrator::new(model.dim(), model.params().len())
    }

    /// The state at `t1` of the solution through `(t0, x0)` (`t1 < t0` integrates backwards).
    pub fn flow<M: Model + ?Sized>(
        &mut self,
        model: &M,
        t0: f64,
        x0: &[f64],
        t1: f64,
        opts: &Options,
    ) -> Result<Flow, IntegrationError> {
        let end = self.ws.run(model, t0, x0, t1, opts, None, &mut NoObserver)?;
        Ok(Flow {
            t: end.t,
            x: self.ws.x.clone(),
            stats: end.stats,
        })
    }

    /// The state at `t1` with the monodromy `dx(t1)/dx0`, the trace integral and, for
    /// `param = Some(k)`, the sensitivity `dx(t1)/dp_k`, all on the steps of the state.
    pub fn flow_with_variations<M: Model + ?Sized>(
        &mut self,
        model: &M,
        t0: f64,
        x0: &[f64],
        t1: f64,
        opts: &Options,
        param: Option<usize>,
    ) -> Result<VariationalFlow, IntegrationError> {
        let end = self.ws.run(model, t0, x0, t1, opts, Some(param), &mut NoObserver)?;
        let var = &self.ws.var;
        Ok(VariationalFlow {
            t: end.t,
            x: self.ws.x.clone(),
            phi: var.phi.clone(),
            dxdp: param.map(|_| var.s.clone()),
            trace_integral: var.trace,
            stats: end.stats,
        })
    }

    /// Calls `observer(t, x(t))` for each of `times` (monotone in one direction from `t0`; a
    /// time equal to `t0` reports `x0`) and returns the state at the last one. Between output
    /// times the dense output is used: the steps are those of [`Integrator::flow`] to the last
    /// time.
    pub fn sample<M: Model + ?Sized>(
        &mut self,
        model: &M,
        t0: f64,
        x0: &[f64],
        times: &[f64],
        opts: &Options,
        observer: impl FnMut(f64, &[f64]),
    ) -> Result<Flow, IntegrationError> {
        if let Some(reason) = Sampler::invalid_reason(t0, times) {
            return Err(IntegrationError::InvalidInput { reason });
        }
        let t1 = times.last().copied().unwrap_or(t0);
        let mut observer = observer;
        self.sample_with(model, t0, x0, t1, times, opts, |t, x| {
            observer(t, x);
            true
        })
    }

    /// [`Integrator::sample`] at the `intervals + 1` evenly spaced times
    /// `t0 + (t1 - t0) k / intervals`, computed as they are reached: any number of samples in
    /// constant memory. `observer` returns false to stop early; the flow returned is then the
    /// state where it stopped.
    #[allow(clippy::too_many_arguments)]
    pub fn sample_evenly<M: Model + ?Sized>(
        &mut self,
        model: &M,
        t0: f64,
        x0: &[f64],
        t1: f64,
        intervals: usize,
        opts: &Options,
        observer: impl FnMut(f64, &[f64]) -> bool,
    ) -> Result<Flow, IntegrationError> {
        let times = Even { t0, t1, intervals };
        if let Some(reason) = times.invalid_reason() {
            return Err(IntegrationError::InvalidInput { reason });
        }
        let last = times.get(intervals).unwrap_or(t1);
        self.sample_with(model, t0, x0, last, times, opts, observer)
    }

    #[allow(clippy::too_many_arguments)]
    fn sample_with<M: Model + ?Sized>(
        &mut self,
        model: &M,
        t0: f64,
        x0: &[f64],
        t1: f64,
        times: impl Times,
        opts: &Options,
        observer: impl FnMut(f64, &[f64]) -> bool,
    ) -> Result<Flow, IntegrationError> {
        let dir = if t1 >= t0 { 1.0 } else { -1.0 };
        let mut sampler = Sampler::new(times, dir, observer, model.dim());
        let end = self.ws.run(model, t0, x0, t1, opts, None, &mut sampler)?;
        Ok(Flow {
            t: end.t,
            x: self.ws.x.clone(),
            stats: end.stats,
        })
    }

    /// Integrates towards `t1` and stops at the first sign change of `event(t, x)` in
    /// `direction` (rising: from negative to non-negative; falling: from positive to
    /// non-positive). Sign changes are detected at step ends and located by Brent's method on
    /// the order-7 dense output, to a few units of rounding in `t` (the accuracy of the event
    /// time is then that of the dense output). A start with `event(t0, x0) = 0` is not an event;
    /// two sign changes within one step cancel (limit `h_max` for fast event functions).
    #[allow(clippy::too_many_arguments)]
    pub fn flow_until_event<M: Model + ?Sized>(
        &mut self,
        model: &M,
        t0: f64,
        x0: &[f64],
        t1: f64,
        opts: &Options,
        direction: Crossing,
        event: impl FnMut(f64, &[f64]) -> f64,
    ) -> Result<EventFlow, IntegrationError> {
        let mut locator = EventLocator::new(event, direction, model.dim());
        let end = self.ws.run(model, t0, x0, t1, opts, None, &mut locator)?;
        Ok(match locator.found {
            Some(t) => EventFlow {
                t,
                x: locator.x_event,
                event: true,
                stats: end.stats,
            },
            None => EventFlow {
                t: end.t,
                x: self.ws.x.clone(),
                event: false,
                stats: end.stats,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flow(phi: Vec<f64>, trace_integral: f64) -> VariationalFlow {
        let n = (phi.len() as f64).sqrt() as usize;
        VariationalFlow {
            t: 1.0,
            x: vec![0.0; n],
            phi,
            dxdp: None,
            trace_integral,
            stats: Stats::default(),
        }
    }

    /// A contraction by 1e-200 per direction over the run: det phi = 1e-600 underflows and
    /// exp(-int tr J) = 1e600 overflows, yet the Liouville ratio is exactly representable.
    #[test]
    fn liouville_defect_of_a_strong_contraction_is_finite() {
        let c = 1e-200_f64;
        let exact = 3.0 * c.ln();
        let f = flow(vec![c, 0.0, 0.0, 0.0, c, 0.0, 0.0, 0.0, c], exact);
        assert_eq!(f.det_phi(), 0.0);
        assert!(f.liouville_defect().abs() < 1e-13, "{}", f.liouville_defect());
        // A defect that is really there (det phi 1 % above exp(int tr J)) is kept.
        let g = flow(vec![c, 0.0, 0.0, 0.0, c, 0.0, 0.0, 0.0, 1.01 * c], exact);
        assert!((g.liouville_defect() - 0.01).abs() < 1e-12, "{}", g.liouville_defect());
    }

    /// Signs: a reflection has det phi = -1, so the ratio to exp(int tr J) = 1 is -1, defect -2;
    /// a singular phi has defect -1.
    #[test]
    fn liouville_defect_keeps_the_sign_and_singularity() {
        let reflection = flow(vec![0.0, 1.0, 1.0, 0.0], 0.0);
        assert_eq!(reflection.det_phi(), -1.0);
        assert!((reflection.liouville_defect() + 2.0).abs() < 1e-15);
        let singular = flow(vec![1.0, 2.0, 2.0, 4.0], 0.0);
        assert_eq!(singular.liouville_defect(), -1.0);
    }
}
