//! The stroboscopic (period) map of a forced system and its derivatives.
//!
//! For `xi' = F(t, xi; p)` with forcing of frequency `Omega` (period `T = 2 pi / Omega`) the
//! map over `K` forcing periods from the section time `t0` is
//!
//! ```text
//!     P(x; p) = phi(t1; t0, x, p),      t1 = t0 + K T = t0 + 2 pi K / Omega,
//! ```
//!
//! where `phi(t; t0, x, p)` is the flow. A `K T`-periodic orbit is a fixed point `P(x) = x`:
//! no oscillator is appended and no phase condition is needed, because the forcing fixes the
//! phase; there is therefore no trivial multiplier either.
//!
//! Derivatives, all from one run of the variational equations on the steps of the state
//! ([`crate::integrate::Integrator::flow_with_variations`]):
//!
//! - `dP/dx = Phi(t1)`, the monodromy matrix (`Phi' = J Phi`, `Phi(t0) = I`);
//! - for a parameter `p` that is not the forcing frequency, `dP/dp = S(t1)` with
//!   `S' = J S + dF/dp`, `S(t0) = 0`;
//! - for `p = Omega` the end time moves as well: `dt1/dOmega = -2 pi K / Omega^2 =
//!   -(t1 - t0)/Omega`, so by the chain rule
//!
//! ```text
//!     dP/dOmega = S(t1) + F(t1, P(x)) dt1/dOmega,
//! ```
//!
//!   where `S` is the sensitivity at fixed end time: `dF/dOmega` taken at fixed `t` (for
//!   `A sin(Omega t)` it is `A t cos(Omega t)`, which `Model::param_jacobian` returns). This is
//!   exact — no finite difference and no `dF/dt` is needed (which the model contract does not
//!   provide): the explicit time dependence enters only through `param_jacobian` at the stage
//!   times, and the moving end through one evaluation of `F`. It is equivalent to integrating
//!   the rescaled system `d xi/ds = F(s/Omega, xi)/Omega` on the fixed interval `[0, 2 pi K]`
//!   and differentiating in `Omega` there.
//! - `int_{t0}^{t1} tr J dt`, for Liouville's check `det Phi = exp(int tr J)`.
//!
//! The variational equations are integrated over `L` equal sub-intervals of the return time
//! (`monodromy_segments`), each from `Phi = I`, and composed: `Phi = Phi_(L-1) ... Phi_0`,
//! `S(t1) = sum_j Phi_(L-1) ... Phi_(j+1) S_j`. Each factor is the exact derivative of its
//! segment's numerical flow, so the product is that of the whole map. The reason is
//! conditioning: a strongly contracting orbit (the buckled sleigh at `Omega = 21` has a
//! multiplier `5e-8`) has `cond Phi ~ max |mu| / min |mu|`, and any evaluation of `det Phi`
//! from its rounded entries carries a relative error `~ eps cond Phi` (`4e-9` there), which
//! would swamp the Liouville check. With the factors, `det Phi = prod_j det Phi_j` is
//! evaluated from well conditioned matrices (`cond Phi_j ~ cond Phi^(1/L)`), and the defect
//! `|prod_j det Phi_j exp(-tau_j) - 1|` measures the integration, not the rounding of the
//! determinant.
//!
//! The integrator controls the error of the state alone (so that `Phi` is the exact
//! derivative of the numerical map). On the periodic orbit itself the state carries no
//! transient, so nothing in it asks for the steps a natural mode of the linearization needs:
//! a lightly damped oscillator forced well below its natural frequency is integrated with the
//! steps of the forcing, and its monodromy comes out with a relative error far above the
//! tolerance (`2e-8` at `rtol = 1e-12` in the tests). Each segment therefore caps the step size
//! at `kappa / rho` from the eigenvalues of `J` at its start (see
//! [`Stroboscopic::map_with_variations`]).
//!
//! The same map serves the cycles of autonomous models ([`crate::cycle`]): there the return
//! time is not set by a forcing but is an unknown of its own ([`Stroboscopic::autonomous`],
//! [`Stroboscopic::set_span`]), and no parameter moves the end time.
//!
//! Any trajectory that leaves the box `|xi|_inf <= max_state_norm`, or whose integration fails,
//! ends the evaluation with an error that says where it happened.

use super::error::OrbitError;
use super::floquet::checked_liouville_defect;
use super::options::OrbitOptions;
use crate::integrate::{Integrator, Options, Tolerances, VariationalFlow};
use crate::linalg::dense;
use crate::linalg::eigenvalues;
use crate::parameter::parameter_index;
use sleigh_generated::Model;
use std::f64::consts::PI;

/// One evaluation of the map with its derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct MapEval {
    /// The start `x`.
    pub x0: Vec<f64>,
    /// `P(x)`.
    pub x1: Vec<f64>,
    /// `dP/dx`, row-major `n x n` (the monodromy matrix at a fixed point).
    pub monodromy: Vec<f64>,
    /// `dP/dp` for the requested parameter, including the period change when it is the forcing
    /// frequency.
    pub dp: Option<Vec<f64>>,
    /// `int tr J dt` over the return time.
    pub trace_integral: f64,
    /// `|det Phi exp(-int tr J) - 1|`: of the order of the integration error for a healthy run.
    pub liouville_defect: f64,
    /// Accepted integration steps.
    pub steps: usize,
    /// How many times the steps were refined because the Liouville defect exceeded its limit
    /// (0 normally; see [`Stroboscopic::map_with_variations`]).
    pub refinements: usize,
}

/// The composed segment runs before the period-change term.
struct Composed {
    state: Vec<f64>,
    phi: Vec<f64>,
    dp: Option<Vec<f64>>,
    trace_integral: f64,
    liouville_defect: f64,
    steps: usize,
}

/// Refinements of the step-size cap (`K T / 16`, `/ 64`, `/ 256`) tried when the Liouville
/// defect of a run exceeds its limit.
const MAX_REFINEMENTS: usize = 3;

impl MapEval {
    /// The state dimension `n`.
    pub fn dim(&self) -> usize {
        self.x0.len()
    }

    /// `P(x) - x`.
    pub fn residual(&self) -> Vec<f64> {
        self.x1.iter().zip(&self.x0).map(|(a, b)| a - b).collect()
    }
}

/// What sets the return time.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Clock {
    /// `K` periods of the forcing frequency, the parameter at this index.
    Forcing(usize),
    /// A given time: the period of an autonomous model's cycle, an unknown of its own.
    Fixed(f64),
}

/// The stroboscopic map of a model: its settings and a reusable integrator.
#[derive(Clone, Debug)]
pub struct Stroboscopic {
    integrator: Integrator,
    integration: Options,
    clock: Clock,
    periods: usize,
    t0: f64,
    max_norm: f64,
    segments: usize,
    liouville_limit: f64,
}

/// The forcing-frequency parameter: the one the options name, else the one the model declares.
fn forcing_param<'a, M: Model + ?Sized>(model: &'a M, options: &'a OrbitOptions) -> Result<&'a str, OrbitError> {
    let info = model.info();
    options
        .forcing_param
        .as_deref()
        .or(info.forcing_frequency.as_deref())
        .ok_or_else(|| {
            OrbitError::invalid(format!(
                "model `{}` declares no forcing frequency: name the parameter that is one ({}) with \
                 OrbitOptions::with_forcing_param (--forcing-param on the command line), or declare it in the \
                 spec as [model] forcing_frequency",
                info.name,
                info.parameter_names.join(", ")
            ))
        })
}

fn max_norm(v: &[f64]) -> f64 {
    v.iter()
        .fold(0.0, |m: f64, x| if x.is_nan() { f64::NAN } else { m.max(x.abs()) })
}

impl Stroboscopic {
    /// The map of `model` with the settings of `options` (the forcing parameter is resolved
    /// here, once).
    pub fn new<M: Model + ?Sized>(model: &M, options: &OrbitOptions) -> Result<Self, OrbitError> {
        options.validate().map_err(OrbitError::invalid)?;
        let forcing = parameter_index(model, forcing_param(model, options)?)?;
        Ok(Stroboscopic {
            integrator: Integrator::for_model(model),
            integration: options.integration,
            clock: Clock::Forcing(forcing),
            periods: options.periods,
            t0: options.t0,
            max_norm: options.max_state_norm,
            segments: options.monodromy_segments,
            liouville_limit: options.liouville_limit,
        })
    }

    /// The flow map of an autonomous model over the time `span` (`periods` and the forcing of
    /// `options` are not used).
    pub fn autonomous<M: Model + ?Sized>(model: &M, options: &OrbitOptions, span: f64) -> Result<Self, OrbitError> {
        options.validate().map_err(OrbitError::invalid)?;
        let mut map = Stroboscopic {
            integrator: Integrator::for_model(model),
            integration: options.integration,
            clock: Clock::Fixed(1.0),
            periods: 1,
            t0: 0.0,
            max_norm: options.max_state_norm,
            segments: options.monodromy_segments,
            liouville_limit: options.liouville_limit,
        };
        map.set_span(span)?;
        Ok(map)
    }

    /// The return time of an autonomous map ([`Stroboscopic::autonomous`]); refused for a
    /// forced one, whose return time the forcing sets.
    pub fn set_span(&mut self, span: f64) -> Result<(), OrbitError> {
        if !(span.is_finite() && span > 0.0) {
            return Err(OrbitError::invalid(format!(
                "the return time {span} must be finite and positive"
            )));
        }
        match self.clock {
            Clock::Fixed(_) => {
                self.clock = Clock::Fixed(span);
                Ok(())
            }
            Clock::Forcing(_) => Err(OrbitError::invalid(
                "internal: the return time of a forced map is set by its forcing frequency",
            )),
        }
    }

    /// The same map over `k` forcing periods.
    pub fn with_periods(&self, k: usize) -> Self {
        Stroboscopic {
            periods: k.max(1),
            ..self.clone()
        }
    }

    /// `K`, the forcing periods of one map step.
    pub fn periods(&self) -> usize {
        self.periods
    }

    /// The section time `t0`: the map is `xi(t0) -> xi(t0 + K T)`.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// Index of the forcing-frequency parameter (`None` for an autonomous map).
    pub fn forcing_index(&self) -> Option<usize> {
        match self.clock {
            Clock::Forcing(k) => Some(k),
            Clock::Fixed(_) => None,
        }
    }

    /// The integration settings of every map evaluation.
    pub fn integration(&self) -> &Options {
        &self.integration
    }

    /// Integrate with other tolerances from now on.
    pub fn set_tolerances(&mut self, tol: Tolerances) {
        self.integration.tol = tol;
    }

    /// The forcing frequency of `model`, checked to be finite and positive.
    pub fn frequency<M: Model + ?Sized>(&self, model: &M) -> Result<f64, OrbitError> {
        let Clock::Forcing(forcing) = self.clock else {
            return Err(OrbitError::invalid("an autonomous map has no forcing frequency"));
        };
        let omega = model.params().get(forcing).copied().unwrap_or(f64::NAN);
        if omega.is_finite() && omega > 0.0 {
            Ok(omega)
        } else {
            Err(OrbitError::invalid(format!(
                "the forcing frequency {} = {omega} must be finite and positive",
                model.info().parameter_names.get(forcing).map_or("?", |s| s.as_str())
            )))
        }
    }

    /// One forcing period `T = 2 pi / Omega`.
    pub fn forcing_period<M: Model + ?Sized>(&self, model: &M) -> Result<f64, OrbitError> {
        Ok(2.0 * PI / self.frequency(model)?)
    }

    /// The return time `K T` (the given span of an autonomous map).
    pub fn return_time<M: Model + ?Sized>(&self, model: &M) -> Result<f64, OrbitError> {
        match self.clock {
            Clock::Forcing(_) => Ok(self.periods as f64 * self.forcing_period(model)?),
            Clock::Fixed(span) => Ok(span),
        }
    }

    fn check_start<M: Model + ?Sized>(&self, model: &M, x: &[f64]) -> Result<(), OrbitError> {
        if x.len() != model.dim() {
            return Err(OrbitError::invalid(format!(
                "the state has {} components, the model {} ({})",
                x.len(),
                model.dim(),
                model.info().state_names.join(", ")
            )));
        }
        if !x.iter().all(|v| v.is_finite()) {
            return Err(OrbitError::invalid(format!("the state {x:?} is not finite")));
        }
        Ok(())
    }

    fn check_end(&self, t: f64, x: &[f64]) -> Result<(), OrbitError> {
        let norm = max_norm(x);
        if norm.is_finite() && norm <= self.max_norm {
            Ok(())
        } else {
            Err(OrbitError::Escaped {
                t,
                norm,
                bound: self.max_norm,
            })
        }
    }

    /// `P(x)` alone (no variational equations).
    pub fn map<M: Model + ?Sized>(&mut self, model: &M, x: &[f64]) -> Result<Vec<f64>, OrbitError> {
        self.check_start(model, x)?;
        let t1 = self.t0 + self.return_time(model)?;
        let flow = self
            .integrator
            .flow(model, self.t0, x, t1, &self.integration)
            .map_err(|error| OrbitError::Integration {
                context: format!("the stroboscopic map from x = {x:?}"),
                error,
            })?;
        self.check_end(t1, &flow.x)?;
        Ok(flow.x)
    }

    /// The flow from `(ta, x)` to `tb` with its variational equations (a shooting segment);
    /// `param` requests the sensitivity to that parameter at fixed times.
    pub fn segment<M: Model + ?Sized>(
        &mut self,
        model: &M,
        ta: f64,
        x: &[f64],
        tb: f64,
        param: Option<usize>,
    ) -> Result<VariationalFlow, OrbitError> {
        self.check_start(model, x)?;
        let flow = self
            .integrator
            .flow_with_variations(model, ta, x, tb, &self.integration, param)
            .map_err(|error| OrbitError::Integration {
                context: format!("the flow from t = {ta}, x = {x:?} to t = {tb}"),
                error,
            })?;
        self.check_end(tb, &flow.x)?;
        Ok(flow)
    }

    /// `P(x)`, the monodromy, the trace integral and, for `param = Some(k)`, the total
    /// derivative `dP/dp_k` (see the module doc for the forcing frequency and the segments).
    ///
    /// The integrator controls the error of the state only, so along a trajectory that hardly
    /// moves (an unforced equilibrium, an orbit of amplitude near `atol`) its steps need not
    /// resolve the variational equations. The Liouville defect exposes that: when it exceeds
    /// `liouville_limit` (relative for an expanding orbit, absolute for a contracting one:
    /// [`super::floquet::checked_liouville_defect`]), the run is repeated with the step size capped at `K T / 16`, then
    /// `/ 64`, `/ 256`, until it does not ([`MapEval::refinements`] counts the repetitions; a
    /// defect still above the limit is reported as a warning by [`super::floquet()`]).
    pub fn map_with_variations<M: Model + ?Sized>(
        &mut self,
        model: &M,
        x: &[f64],
        param: Option<usize>,
    ) -> Result<MapEval, OrbitError> {
        let n = x.len();
        let span = self.return_time(model)?;
        let t1 = self.t0 + span;
        let saved = self.integration;
        let mut run = self.composed(model, x, param, span);
        // The step control sees the state only: along a trajectory that hardly moves (an
        // unforced equilibrium, a tiny orbit next to atol) it takes steps that resolve nothing
        // of the variational equations. The Liouville defect shows it; refine the steps then.
        let mut refinements = 0;
        while refinements < MAX_REFINEMENTS
            && run.as_ref().is_ok_and(|r| {
                let checked = checked_liouville_defect(r.liouville_defect, r.trace_integral);
                checked.is_nan() || checked > self.liouville_limit
            })
        {
            let cap = span / (16.0 * 4f64.powi(refinements as i32));
            self.integration.h_max = saved.h_max.min(cap);
            refinements += 1;
            run = self.composed(model, x, param, span);
        }
        self.integration = saved;
        let Composed {
            state,
            phi,
            mut dp,
            trace_integral,
            liouville_defect,
            steps,
        } = run?;
        if param.is_some()
            && param == self.forcing_index()
            && let Some(d) = dp.as_mut()
        {
            // dP/dOmega = S(t1) + F(t1, P) dt1/dOmega with dt1/dOmega = -(t1 - t0)/Omega.
            let omega = self.frequency(model)?;
            let mut f = vec![0.0; n];
            model.rhs(t1, &state, &mut f);
            if !f.iter().all(|v| v.is_finite()) {
                return Err(OrbitError::invalid(format!(
                    "the right-hand side is not finite at the end of the period (t = {t1}, x = {state:?})"
                )));
            }
            for (di, fi) in d.iter_mut().zip(&f) {
                *di -= fi * span / omega;
            }
        }
        Ok(MapEval {
            x0: x.to_vec(),
            x1: state,
            monodromy: phi,
            dp,
            trace_integral,
            liouville_defect,
            steps,
            refinements,
        })
    }

    /// A step-size cap that keeps the variational equations resolved where the state alone
    /// would not ask for it (see the module doc): `kappa / rho`, with `rho` the largest
    /// `|lambda|` among the eigenvalues of `J(ta, x)` that do not decay by more than `e^-8` over
    /// the return time `span` (faster decaying modes only contribute multipliers below `3e-4`,
    /// whose relative accuracy does not matter for stability; the Liouville defect still
    /// watches them) and `kappa = (9! rtol)^(1/9)`, the
    /// `h |lambda|` at which the local error of an order-8 step is about `rtol`. Infinite when
    /// no mode qualifies or the Jacobian is unusable.
    fn variational_step_cap<M: Model + ?Sized>(&self, model: &M, ta: f64, x: &[f64], span: f64) -> f64 {
        let n = x.len();
        let mut jac = vec![0.0; n * n];
        model.jacobian(ta, x, &mut jac);
        let Ok(values) = eigenvalues(&jac, n) else {
            return f64::INFINITY;
        };
        let cut = -8.0 / span.abs().max(f64::MIN_POSITIVE);
        let rho = values
            .iter()
            .filter(|l| l.re >= cut)
            .map(|l| l.norm())
            .fold(0.0, f64::max);
        let kappa = (362_880.0 * self.integration.tol.rtol.max(1e-16))
            .powf(1.0 / 9.0)
            .clamp(0.05, 1.0);
        if rho > 0.0 && rho.is_finite() {
            kappa / rho
        } else {
            f64::INFINITY
        }
    }

    /// The segment runs of [`Stroboscopic::map_with_variations`], composed (fixed-time
    /// sensitivity, no period-change term).
    fn composed<M: Model + ?Sized>(
        &mut self,
        model: &M,
        x: &[f64],
        param: Option<usize>,
        span: f64,
    ) -> Result<Composed, OrbitError> {
        let n = x.len();
        let t1 = self.t0 + span;
        let m = self.segments.max(1);
        let mut state = x.to_vec();
        let mut phi: Vec<f64> = Vec::new();
        let mut dp: Option<Vec<f64>> = None;
        let mut trace_integral = 0.0;
        let mut factor = 1.0;
        let mut steps = 0;
        for j in 0..m {
            // Times from t0 directly, the last one exact.
            let ta = self.t0 + span * (j as f64 / m as f64);
            let tb = if j + 1 == m {
                t1
            } else {
                self.t0 + span * ((j + 1) as f64 / m as f64)
            };
            let user_cap = self.integration.h_max;
            self.integration.h_max = user_cap.min(self.variational_step_cap(model, ta, &state, span));
            let flow = self.segment(model, ta, &state, tb, param);
            self.integration.h_max = user_cap;
            let flow = flow?;
            // Phi = Phi_j Phi_(j-1)...; S = Phi_j S + S_j (the sensitivity at fixed times).
            if j == 0 {
                phi = flow.phi.clone();
                dp = flow.dxdp.clone();
            } else {
                if let (Some(d), Some(sj)) = (dp.as_mut(), flow.dxdp.as_ref()) {
                    let mut next = sj.clone();
                    for (r, v) in next.iter_mut().enumerate() {
                        *v += (0..n).map(|c| flow.phi[r * n + c] * d[c]).sum::<f64>();
                    }
                    *d = next;
                }
                phi = dense::matmul(&flow.phi, &phi, n);
            }
            factor *= 1.0 + flow.liouville_defect();
            trace_integral += flow.trace_integral;
            steps += flow.stats.accepted_steps;
            state = flow.x;
        }
        Ok(Composed {
            state,
            phi,
            dp,
            trace_integral,
            liouville_defect: (factor - 1.0).abs(),
            steps,
        })
    }
}
