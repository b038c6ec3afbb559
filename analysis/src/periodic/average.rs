//! Where a start settles: the time average of one state component over one forcing period,
//! after `K` periods of transient,
//!
//! ```text
//!     <x_j> = (1/T) int_{K T}^{(K+1) T} x_j(t) dt        (trapezoidal rule on the dense output)
//! ```
//!
//! the observable that tells the gaits apart in basin maps (mean turning rate: straight or
//! turning) without computing the orbit a start converges to.

use crate::integrate::{IntegrationError, Integrator, Options};
use sleigh_generated::Model;

/// `<x_component>` over `[K T, (K + 1) T]` from `x0` at `t = 0`, with `samples` trapezoids.
pub fn settled_mean<M: Model + ?Sized>(
    model: &M,
    x0: &[f64],
    period: f64,
    periods: usize,
    component: usize,
    samples: usize,
    options: &Options,
) -> Result<f64, IntegrationError> {
    let samples = samples.max(1);
    let mut integrator = Integrator::for_model(model);
    let t1 = period * periods as f64;
    let times: Vec<f64> = (0..=samples).map(|k| t1 + period * k as f64 / samples as f64).collect();
    let mut values = Vec::with_capacity(samples + 1);
    let flow = integrator.flow(model, 0.0, x0, t1, options)?;
    integrator.sample(model, t1, &flow.x, &times, options, |_, x| values.push(x[component]))?;
    let sum: f64 = values.windows(2).map(|w| 0.5 * (w[0] + w[1])).sum();
    Ok(sum / samples as f64)
}
