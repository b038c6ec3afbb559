//! The QR iteration of the module doc, with its options and result.

use super::error::LyapunovError;
use crate::integrate::{Integrator, Options};
use crate::linalg::qr_square;
use crate::steady::autonomy::check_autonomous;
use sleigh_generated::Model;

/// What a Lyapunov run integrates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LyapunovOptions {
    /// The run starts at `t = 0`; `[0, transient]` is integrated without variations and
    /// discarded.
    pub transient: f64,
    /// The re-orthonormalisation interval `tau` (the last interval ends at `t_end`, so it may be
    /// shorter).
    pub interval: f64,
    /// The end of the run: the exponents are averages over `[transient, t_end]`.
    pub t_end: f64,
    /// Tolerances and step limit of every integration (the step limit is per interval).
    pub integration: Options,
}

impl LyapunovOptions {
    /// A run to `t_end` with no transient, `tau = 1` and the default integration options.
    pub fn new(t_end: f64) -> Self {
        LyapunovOptions {
            transient: 0.0,
            interval: 1.0,
            t_end,
            integration: Options::default(),
        }
    }
}

/// The running estimate at the end of one interval.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// The end of the interval.
    pub t: f64,
    /// The exponents averaged over `[transient, t]`, in descending order.
    pub exponents: Vec<f64>,
    /// The state at `t` (with `tau` a forcing period: the stroboscopic samples).
    pub state: Vec<f64>,
}

/// The exponent of the flow direction of an autonomous model (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowExponent {
    /// `ln(|f(x(t_end))| / |f(x(transient))|) / (t_end - transient)`.
    pub exponent: f64,
    /// The index, in [`Spectrum::exponents`], of the exponent nearest to it: the zero exponent.
    pub index: usize,
}

/// A Lyapunov spectrum with its diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// Descending.
    pub exponents: Vec<f64>,
    /// Their sum.
    pub sum: f64,
    /// The time average of `tr J` over the same run.
    pub mean_trace: f64,
    /// `sum - mean_trace`: zero up to the integration error (Liouville).
    pub liouville_difference: f64,
    /// The end of the averaging.
    pub t: f64,
    /// The length of the averaging, `t - transient`.
    pub averaged_time: f64,
    /// The state at `t`.
    pub state: Vec<f64>,
    /// For an autonomous model away from an equilibrium; `None` for a forced model.
    pub flow: Option<FlowExponent>,
    /// One estimate per interval.
    pub running: Vec<Estimate>,
    /// Accepted integration steps of the whole run (transient included).
    pub steps: usize,
}

/// Descending copy of `sums / span`.
fn averaged(sums: &[f64], span: f64) -> Vec<f64> {
    let mut v: Vec<f64> = sums.iter().map(|s| s / span).collect();
    v.sort_by(|a, b| b.total_cmp(a));
    v
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn check(model_dim: usize, x0: &[f64], o: &LyapunovOptions) -> Result<(), LyapunovError> {
    if x0.len() != model_dim {
        return Err(LyapunovError::invalid(format!(
            "the state has {} entries but the model has {model_dim}",
            x0.len()
        )));
    }
    if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
        return Err(LyapunovError::invalid(format!("entry {i} of the state is {}", x0[i])));
    }
    if !(o.transient.is_finite() && o.transient >= 0.0) {
        return Err(LyapunovError::invalid(format!(
            "the transient must be a finite time >= 0, got {}",
            o.transient
        )));
    }
    if !(o.t_end.is_finite() && o.t_end > o.transient) {
        return Err(LyapunovError::invalid(format!(
            "the end time {} must be finite and later than the transient {} (the exponents are \
             averages over the time between them)",
            o.t_end, o.transient
        )));
    }
    if !(o.interval.is_finite() && o.interval > 0.0) {
        return Err(LyapunovError::invalid(format!(
            "the re-orthonormalisation interval must be a finite time > 0, got {}",
            o.interval
        )));
    }
    let intervals = (o.t_end - o.transient) / o.interval;
    if intervals > 1e8 {
        return Err(LyapunovError::invalid(format!(
            "{intervals:.3e} intervals of {} between {} and {}: more than 1e8; use a longer interval",
            o.interval, o.transient, o.t_end
        )));
    }
    Ok(())
}

/// The Lyapunov spectrum of `model` along the trajectory from `x0` at `t = 0` (see the module
/// doc).
pub fn lyapunov_spectrum<M: Model + ?Sized>(
    model: &M,
    x0: &[f64],
    options: &LyapunovOptions,
) -> Result<Spectrum, LyapunovError> {
    let n = model.dim();
    check(n, x0, options)?;
    let opts = &options.integration;
    let mut integrator = Integrator::for_model(model);
    let mut steps = 0;
    let mut x = if options.transient > 0.0 {
        let run = integrator
            .flow(model, 0.0, x0, options.transient, opts)
            .map_err(|error| LyapunovError::Integration {
                phase: "the transient",
                error,
                partial: None,
            })?;
        steps += run.stats.accepted_steps;
        run.x
    } else {
        x0.to_vec()
    };
    let t0 = options.transient;
    let autonomous = check_autonomous(model, &x).is_ok();
    let mut f = vec![0.0; n];
    model.rhs(t0, &x, &mut f);
    let flow_start = norm(&f);

    let mut q: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
    let mut m = vec![0.0; n * n];
    let mut sums = vec![0.0; n];
    let mut trace = 0.0;
    let mut running: Vec<Estimate> = Vec::new();
    let mut t = t0;
    let total = options.t_end - t0;
    // A whole number of intervals up to rounding (t_end = K T from the caller) is that many,
    // not one more of length 1e-13, which no step could integrate.
    let ratio = total / options.interval;
    let count = if (ratio - ratio.round()).abs() <= 1e-9 * ratio {
        ratio.round()
    } else {
        ratio.ceil()
    }
    .max(1.0) as usize;
    let partial = |running: &[Estimate], sums: &[f64], trace: f64, steps: usize| {
        running.last().map(|last| {
            Box::new(finish(
                sums,
                trace,
                last.t - t0,
                last.clone(),
                None,
                running.to_vec(),
                steps,
            ))
        })
    };
    for k in 1..=count {
        // Interval ends from t0 directly, so rounding does not accumulate over many intervals.
        let t1 = if k == count {
            options.t_end
        } else {
            t0 + options.interval * k as f64
        };
        let run = match integrator.flow_with_variations(model, t, &x, t1, opts, None) {
            Ok(run) => run,
            Err(error) => {
                return Err(LyapunovError::Integration {
                    phase: "the averaging",
                    error,
                    partial: partial(&running, &sums, trace, steps),
                });
            }
        };
        steps += run.stats.accepted_steps;
        // M = Phi Q: the tangent vectors at t1.
        for i in 0..n {
            for j in 0..n {
                m[i * n + j] = (0..n).map(|l| run.phi[i * n + l] * q[l * n + j]).sum();
            }
        }
        let reorthonormalised = qr_square(&m, n).and_then(|(qn, d)| {
            let logs: Vec<f64> = d.iter().map(|r| r.abs().ln()).collect();
            if logs.iter().all(|v| v.is_finite()) {
                Ok((qn, logs))
            } else {
                Err(crate::linalg::LinalgError::ZeroVector {
                    what: "a tangent vector (a diagonal entry of R)",
                })
            }
        });
        let (qn, logs) = match reorthonormalised {
            Ok(v) => v,
            Err(error) => {
                return Err(LyapunovError::Orthonormalisation {
                    t: t1,
                    error,
                    partial: partial(&running, &sums, trace, steps),
                });
            }
        };
        q = qn;
        for (s, l) in sums.iter_mut().zip(&logs) {
            *s += l;
        }
        trace += run.trace_integral;
        x = run.x;
        t = t1;
        running.push(Estimate {
            t,
            exponents: averaged(&sums, t - t0),
            state: x.clone(),
        });
    }
    model.rhs(t, &x, &mut f);
    let flow_end = norm(&f);
    let flow_rate = (autonomous && flow_start > 0.0 && flow_end > 0.0).then(|| (flow_end / flow_start).ln() / total);
    let last = running.last().cloned().unwrap_or_else(|| Estimate {
        t,
        exponents: averaged(&sums, total),
        state: x.clone(),
    });
    Ok(finish(&sums, trace, total, last, flow_rate, running, steps))
}

/// The result from the accumulated logarithms `sums` and trace integral over `span`.
fn finish(
    sums: &[f64],
    trace: f64,
    span: f64,
    last: Estimate,
    flow_rate: Option<f64>,
    running: Vec<Estimate>,
    steps: usize,
) -> Spectrum {
    let exponents = averaged(sums, span);
    let sum = sums.iter().sum::<f64>() / span;
    let mean_trace = trace / span;
    let flow = flow_rate.map(|exponent| FlowExponent {
        exponent,
        index: (0..exponents.len())
            .min_by(|&a, &b| {
                (exponents[a] - exponent)
                    .abs()
                    .total_cmp(&(exponents[b] - exponent).abs())
            })
            .unwrap_or(0),
    });
    Spectrum {
        exponents,
        sum,
        mean_trace,
        liouville_difference: sum - mean_trace,
        t: last.t,
        averaged_time: span,
        state: last.state,
        flow,
        running,
        steps,
    }
}
