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
    pub stats: Stats,
}

/// The end of a run with variational equations.
#[derive(Clone, Debug, PartialEq)]
pub struct VariationalFlow {
    pub t: f64,
    pub x: Vec<f64>,
    /// `dx(t)/dx0`, row-major `dim x dim`: the exact Jacobian of the numerical flow map for the
    /// steps taken (the monodromy matrix when `t - t0` is a period).
    pub phi: Vec<f64>,
    /// `dx(t)/dp_k` for the requested parameter `k`.
    pub dxdp: Option<Vec<f64>>,
    /// `int_{t0}^{t} tr J dt`, by the same quadrature: `det phi ~ exp(trace_integral)`.
    pub trace_integral: f64,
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
    pub stats: Stats,
}

impl VariationalFlow {
    /// `det phi`, by LU factorization with partial pivoting.
    pub fn det_phi(&self) -> f64 {
        let n = self.x.len();
        let mut lu = self.phi.clone();
        let mut piv = vec![0usize; n];
        // A zero pivot leaves a zero on the diagonal, so the product below is then 0.
        sleigh_generated::linalg::lu_factor(&mut lu, n, &mut piv);
        let swaps = piv.iter().enumerate().filter(|(k, p)| *k != **p).count();
        let det: f64 = (0..n).map(|i| lu[i * n + i]).product();
        if swaps % 2 == 1 { -det } else { det }
    }

    /// Liouville check `det phi / exp(trace_integral) - 1`: of the order of the integration
    /// error for a healthy run.
    pub fn liouville_defect(&self) -> f64 {
        self.det_phi() * (-self.trace_integral).exp() - 1.0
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
