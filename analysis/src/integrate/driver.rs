//! The integration loop: step-size selection, acceptance, FSAL, exact arrival at `t1`, failure
//! detection, and the hooks through which sampling and event location see each accepted step.
//!
//! All buffers live in [`Workspace`], sized once for a state dimension and parameter count; the
//! loop itself allocates nothing (errors allocate the copy of the last good state they carry).
//!
//! Failure policy: a trial step whose stages, solution or variational part are not finite is
//! rejected like a step with a too large error, with the largest step reduction. Only when the
//! step size has shrunk below the resolution of `t` (`|h| <= 10 eps |t|`, as in `dop853.f`) does
//! the run stop, reporting non-finite values if that is what the last rejection saw and a step
//! size underflow otherwise. With fixed steps there is no retry: non-finite values stop the run
//! at once.

use super::control::{Controller, initial_step};
use super::dense::Dense;
use super::dop853::Stages;
use super::error::{IntegrationError, NonFiniteQuantity};
use super::options::{Options, Stats};
use super::variational::Variations;
use sleigh_generated::Model;

/// What an observer asks of the loop after a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Control {
    Continue,
    Stop,
}

/// An accepted step `[t, t_new]` as observers see it, with on-demand dense output.
pub(crate) struct Step<'a, M: ?Sized> {
    model: &'a M,
    pub t: f64,
    pub t_new: f64,
    h: f64,
    pub x: &'a [f64],
    pub x_new: &'a [f64],
    stages: &'a mut Stages,
    dense: &'a mut Dense,
    dense_ready: bool,
    stats: &'a mut Stats,
}

impl<M: Model + ?Sized> Step<'_, M> {
    /// The dense output at `tau` (which should lie in the step) into `out`. The first call
    /// evaluates the three extra stages of the continuous extension.
    pub fn interpolate(&mut self, tau: f64, out: &mut [f64]) -> Result<(), IntegrationError> {
        if !self.dense_ready {
            self.dense
                .prepare(
                    self.model,
                    self.t,
                    self.h,
                    self.x,
                    self.x_new,
                    &mut self.stages.k,
                    self.stats,
                )
                .map_err(|what| IntegrationError::NonFinite {
                    t: self.t,
                    x: self.x.to_vec(),
                    what,
                })?;
            self.dense_ready = true;
        }
        // The last step ends exactly at t1, which may differ from t + h by rounding: map the
        // step [t, t_new] onto s in [0, 1].
        let s = (tau - self.t) / (self.t_new - self.t);
        self.dense.eval(s, out);
        Ok(())
    }
}

/// Something that watches an integration: sampling, event location.
pub(crate) trait Observer {
    /// The initial point, before any step.
    fn start(&mut self, t0: f64, x0: &[f64]) -> Result<Control, IntegrationError>;
    /// After each accepted step.
    fn step<M: Model + ?Sized>(&mut self, step: &mut Step<'_, M>) -> Result<Control, IntegrationError>;
}

/// An observer that watches nothing.
pub(crate) struct NoObserver;

impl Observer for NoObserver {
    fn start(&mut self, _: f64, _: &[f64]) -> Result<Control, IntegrationError> {
        Ok(Control::Continue)
    }
    fn step<M: Model + ?Sized>(&mut self, _: &mut Step<'_, M>) -> Result<Control, IntegrationError> {
        Ok(Control::Continue)
    }
}

/// How the run ended (when it did not fail).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RunEnd {
    /// Time of the state in [`Workspace::x`] (`t1` unless an observer stopped the run).
    pub t: f64,
    /// Whether an observer stopped the run.
    pub stopped: bool,
    pub stats: Stats,
}

/// The outcome of one trial step.
enum Attempt {
    Accepted { err: f64 },
    Rejected { err: f64 },
    Failed(NonFiniteQuantity),
}

/// All buffers of an integration.
#[derive(Clone, Debug)]
pub(crate) struct Workspace {
    pub n: usize,
    pub np: usize,
    /// Current state; after a run, the final state.
    pub x: Vec<f64>,
    x_new: Vec<f64>,
    stages: Stages,
    dense: Dense,
    pub var: Variations,
}

impl Workspace {
    pub fn new(n: usize, np: usize) -> Self {
        Workspace {
            n,
            np,
            x: vec![0.0; n],
            x_new: vec![0.0; n],
            stages: Stages::new(n),
            dense: Dense::new(n),
            var: Variations::new(n),
        }
    }

    /// Resizes for another model (allocates only when the sizes change).
    fn fit(&mut self, n: usize, np: usize) {
        if n != self.n || np != self.np {
            *self = Workspace::new(n, np);
        }
    }

    /// One trial step of size `h` from `(t, x)`: the state stages, the error test, and for an
    /// acceptable step the FSAL stage and the variational update (pending until committed).
    #[allow(clippy::too_many_arguments)]
    fn attempt<M: Model + ?Sized>(
        &mut self,
        m: &M,
        t: f64,
        h: f64,
        t_new: f64,
        opts: &Options,
        with_jac: bool,
        stats: &mut Stats,
    ) -> Attempt {
        if let Err(what) = self.stages.trial(m, t, h, &self.x, &mut self.x_new, with_jac, stats) {
            return Attempt::Failed(what);
        }
        let err = match opts.fixed_steps {
            Some(_) => 0.0,
            None => self.stages.error_norm(&self.x, &self.x_new, h, &opts.tol),
        };
        if err > 1.0 {
            return Attempt::Rejected { err };
        }
        if let Err(what) = self.stages.fsal(m, t_new, &self.x_new, with_jac, stats) {
            return Attempt::Failed(what);
        }
        if with_jac {
            let s = &self.stages;
            if let Err(what) = self.var.step(h, s.param.map(|_| &s.dp[..]), &s.jac, &s.trace) {
                return Attempt::Failed(what);
            }
        }
        Attempt::Accepted { err }
    }

    /// Integrates from `(t0, x0)` to `t1`; with `variations` the variational equations are
    /// integrated too (`Some(param)` also the sensitivity to that parameter).
    #[allow(clippy::too_many_arguments)]
    pub fn run<M: Model + ?Sized, O: Observer>(
        &mut self,
        m: &M,
        t0: f64,
        x0: &[f64],
        t1: f64,
        opts: &Options,
        variations: Option<Option<usize>>,
        observer: &mut O,
    ) -> Result<RunEnd, IntegrationError> {
        let n = m.dim();
        let np = m.params().len();
        let invalid = |reason: String| Err(IntegrationError::InvalidInput { reason });
        if x0.len() != n {
            return invalid(format!("x0 has {} entries but the model's state has {n}", x0.len()));
        }
        if !(t0.is_finite() && t1.is_finite()) {
            return invalid(format!("the times must be finite (t0 = {t0}, t1 = {t1})"));
        }
        if let Some(reason) = opts.invalid_reason() {
            return invalid(reason);
        }
        if let Some(Some(k)) = variations
            && k >= np
        {
            return invalid(format!(
                "parameter index {k} is out of range (the model has {np} parameters)"
            ));
        }
        if !x0.iter().all(|v| v.is_finite()) {
            return Err(IntegrationError::NonFinite {
                t: t0,
                x: x0.to_vec(),
                what: NonFiniteQuantity::InitialState,
            });
        }
        self.fit(n, np);
        let with_jac = variations.is_some();
        self.x.copy_from_slice(x0);
        self.var.reset();
        self.stages.param = variations.flatten();
        let mut stats = Stats::default();
        let mut end = RunEnd {
            t: t0,
            stopped: false,
            stats,
        };
        if observer.start(t0, x0)? == Control::Stop {
            end.stopped = true;
            return Ok(end);
        }
        if t1 == t0 {
            return Ok(end);
        }

        let failed = |t: f64, x: &[f64], what| IntegrationError::NonFinite { t, x: x.to_vec(), what };
        self.stages
            .first(m, t0, x0, with_jac, &mut stats)
            .map_err(|what| failed(t0, x0, what))?;

        let dir = (t1 - t0).signum();
        let span = (t1 - t0).abs();
        let mut controller = Controller::new(&opts.control);
        let mut h = match (opts.fixed_steps, opts.h0) {
            (Some(_), _) => 0.0,
            (None, Some(h0)) => h0.abs().min(opts.h_max).min(span).copysign(dir),
            (None, None) => {
                // The buffer x_new and a dense-output stage are free before the first step.
                let (k0, rest) = self.stages.k.split_at_mut(n);
                let (h, evals) = initial_step(
                    m,
                    t0,
                    x0,
                    k0,
                    dir,
                    opts.h_max,
                    span,
                    &opts.tol,
                    &mut self.x_new,
                    &mut rest[12 * n..13 * n],
                );
                stats.rhs_evals += evals;
                h
            }
        };

        let mut t = t0;
        let mut attempts = 0usize;
        let mut last_failure: Option<NonFiniteQuantity> = None;
        loop {
            if attempts >= opts.max_steps {
                return Err(IntegrationError::MaxStepsExceeded {
                    t,
                    x: self.x.clone(),
                    max_steps: opts.max_steps,
                });
            }
            let (last, t_new) = match opts.fixed_steps {
                Some(steps) => {
                    let done = stats.accepted_steps + 1;
                    // Times from t0 directly, so that rounding does not accumulate.
                    let t_new = if done >= steps {
                        t1
                    } else {
                        t0 + (t1 - t0) * (done as f64 / steps as f64)
                    };
                    h = t_new - t;
                    (done >= steps, t_new)
                }
                None => {
                    // Stretch the last step by up to 1 % rather than leave a sliver (dop853.f).
                    let last = (t + 1.01 * h - t1) * dir >= 0.0;
                    if last {
                        h = t1 - t;
                    }
                    (last, if last { t1 } else { t + h })
                }
            };
            if h == 0.0 || !h.is_finite() || 0.1 * h.abs() <= t.abs() * f64::EPSILON {
                return Err(match last_failure {
                    Some(what) => failed(t, &self.x, what),
                    None => IntegrationError::StepSizeUnderflow {
                        t,
                        h,
                        x: self.x.clone(),
                    },
                });
            }
            attempts += 1;

            let err = match self.attempt(m, t, h, t_new, opts, with_jac, &mut stats) {
                Attempt::Accepted { err } => err,
                Attempt::Rejected { err } => {
                    last_failure = None;
                    stats.rejected_steps += 1;
                    h = controller.rejected(h, err);
                    continue;
                }
                Attempt::Failed(what) => {
                    if opts.fixed_steps.is_some() {
                        return Err(failed(t, &self.x, what));
                    }
                    last_failure = Some(what);
                    stats.rejected_steps += 1;
                    h = controller.failed(h);
                    continue;
                }
            };
            last_failure = None;
            stats.accepted_steps += 1;

            let control = {
                let mut step = Step {
                    model: m,
                    t,
                    t_new,
                    h,
                    x: &self.x,
                    x_new: &self.x_new,
                    stages: &mut self.stages,
                    dense: &mut self.dense,
                    dense_ready: false,
                    stats: &mut stats,
                };
                observer.step(&mut step)?
            };

            std::mem::swap(&mut self.x, &mut self.x_new);
            t = t_new;
            self.stages.shift_fsal(with_jac);
            if with_jac {
                self.var.commit();
            }
            if control == Control::Stop || last {
                return Ok(RunEnd {
                    t,
                    stopped: control == Control::Stop,
                    stats,
                });
            }
            if opts.fixed_steps.is_none() {
                h = controller.accepted(h, err, opts.h_max);
            }
        }
    }
}
