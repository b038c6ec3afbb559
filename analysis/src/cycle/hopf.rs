//! The first cycle of the branch born at a Hopf point, from the normal form.
//!
//! At a Hopf point `(x*, p*)` with `J q = i omega q`, `|q| = 1`, the adjoint `p` normalized by
//! `<p, q> = 1`, the restriction to the centre manifold in `z = <p, x - x*>` is, to third
//! order (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., sec. 3.5),
//!
//! ```text
//!     z' = (alpha(p) + i omega) z + c1 z |z|^2,     Re c1 = omega l1,
//! ```
//!
//! with `alpha(p) = Re lambda(p)`, `alpha(p*) = 0`, `alpha' = d alpha/dp` (the transversality,
//! computed here) and `l1` the first Lyapunov coefficient of [`crate::steady::lyapunov`] (same
//! normalization of `q`). So `|z|' = (alpha + omega l1 |z|^2) |z|`: a cycle of radius
//! `|z|^2 = -alpha / (omega l1)` exists where `alpha l1 < 0`, i.e. for
//! `p - p* = -omega l1 |z|^2 / alpha'` (on the side where the equilibrium is unstable when
//! `l1 < 0`, supercritical; on its stable side when `l1 > 0`, subcritical), and
//!
//! ```text
//!     x(t) = x* + 2 Re(z q e^(i omega t)) + O(|z|^2),     T = 2 pi / omega + O(|z|^2).
//! ```
//!
//! For an amplitude `a = 2 |z|` (the largest `|x - x*|` along the cycle to leading order) the
//! guess at `t = 0` is `x* + a Re q` with period `2 pi / omega`, at `p* + dp`; shooting
//! ([`super::find_cycle`]) corrects it, and the continuation ([`super::continue_cycle`]) goes on
//! away from the Hopf point. `alpha'` is the central difference of `Re lambda` along the
//! equilibrium branch, `x*(p* +- h) = x* +- h dx*/dp` with `dx*/dp = -J^-1 df/dp`.
//!
//! Refused: `|l1|` below [`crate::steady::lyapunov::DEGENERATE_L1`] (a generalized Hopf point
//! or a centre: the cubic term does not fix the amplitude) and `alpha'` near zero (the pair
//! does not cross the axis).

use super::options::CycleOptions;
use super::shooting::{Cycle, find_cycle};
use crate::linalg::c64;
use crate::linalg::{Lu, eigenvalues};
use crate::normal_form::critical_pair;
use crate::periodic::OrbitError;
use crate::steady::lyapunov::DEGENERATE_L1;
use sleigh_generated::Model;
use std::f64::consts::PI;

/// A Hopf point of an equilibrium branch.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfPoint {
    /// The equilibrium `x*`.
    pub state: Vec<f64>,
    /// The index of the branch's parameter.
    pub param: usize,
    /// The parameter's value `p*` at the Hopf point.
    pub value: f64,
    /// `omega` of the critical pair `+- i omega`.
    pub omega: f64,
    /// The first Lyapunov coefficient (with `|q| = 1`).
    pub l1: f64,
}

/// The first cycle of the branch and what the normal form predicted.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfCycle {
    /// Computed at the model's parameters with `p = p* + dp`.
    pub cycle: Cycle,
    /// `p* + dp`.
    pub param_value: f64,
    /// `d Re lambda / dp` at the Hopf point.
    pub transversality: f64,
    /// The amplitude `a = 2 |z|` asked for.
    pub amplitude: f64,
    /// `2 pi / omega`.
    pub predicted_period: f64,
}

fn degenerate(message: String) -> OrbitError {
    OrbitError::NoCycle { message }
}

/// The Jacobian of the vector field at `x`.
fn jacobian<M: Model + ?Sized>(model: &M, x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut j = vec![0.0; n * n];
    model.jacobian(0.0, x, &mut j);
    j
}

/// `d Re lambda / dp` of the eigenvalue nearest `lambda` along the equilibrium branch.
fn transversality<M: Model + ?Sized>(model: &mut M, h: &HopfPoint, lambda: c64) -> Result<f64, OrbitError> {
    let n = h.state.len();
    let np = model.params().len();
    let mut fp = vec![0.0; n * np];
    model.param_jacobian(0.0, &h.state, &mut fp);
    let j = jacobian(&*model, &h.state);
    let lu = Lu::factor(&j, n).map_err(|e| OrbitError::Linalg {
        context: "the Jacobian at the Hopf point (dx*/dp)".into(),
        error: e,
    })?;
    let mut dxdp: Vec<f64> = (0..n).map(|i| -fp[i * np + h.param]).collect();
    lu.solve(&mut dxdp).map_err(|e| OrbitError::Linalg {
        context: "the Jacobian at the Hopf point is singular (a Bogdanov-Takens or fold-Hopf point)".into(),
        error: e,
    })?;
    let step = 1e-5 * (1.0 + h.value.abs());
    let mut re = [0.0; 2];
    for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
        model.set_param(h.param, h.value + sign * step);
        let x: Vec<f64> = h.state.iter().zip(&dxdp).map(|(a, d)| a + sign * step * d).collect();
        let values = eigenvalues(&jacobian(&*model, &x), n).map_err(|e| OrbitError::Linalg {
            context: "the spectrum next to the Hopf point".into(),
            error: e,
        })?;
        let near = values
            .iter()
            .min_by(|&a, &b| (a - lambda).norm().total_cmp(&(b - lambda).norm()))
            .copied()
            .unwrap_or(c64::new(f64::NAN, f64::NAN));
        re[k] = near.re;
    }
    model.set_param(h.param, h.value);
    Ok((re[0] - re[1]) / (2.0 * step))
}

/// The cycle of amplitude about `amplitude` born at the Hopf point `h` (see the module doc).
/// The model's parameters are left as they were on entry.
pub fn cycle_from_hopf<M: Model + ?Sized>(
    model: &mut M,
    h: &HopfPoint,
    amplitude: f64,
    options: &CycleOptions,
) -> Result<HopfCycle, OrbitError> {
    let n = model.dim();
    if h.state.len() != n || h.param >= model.params().len() || !(amplitude > 0.0 && amplitude.is_finite()) {
        return Err(OrbitError::invalid(format!(
            "a Hopf start needs a state of {n} values, a parameter index below {} and a positive amplitude \
             (got {amplitude})",
            model.params().len()
        )));
    }
    if !(h.l1.abs() > DEGENERATE_L1) {
        return Err(degenerate(format!(
            "the Hopf point at parameter {} = {} is degenerate (first Lyapunov coefficient {:.3e}, |l1| <= \
             {DEGENERATE_L1:.0e}): the cubic normal form does not fix the cycle's amplitude; start from a guess on \
             a cycle with --guess and --period instead",
            model.info().parameter_names[h.param],
            h.value,
            h.l1
        )));
    }
    let saved = model.params().to_vec();
    model.set_param(h.param, h.value);
    let result = from_normal_form(model, h, amplitude, options);
    model.set_params(&saved);
    result
}

fn from_normal_form<M: Model + ?Sized>(
    model: &mut M,
    h: &HopfPoint,
    amplitude: f64,
    options: &CycleOptions,
) -> Result<HopfCycle, OrbitError> {
    let n = h.state.len();
    let pair =
        critical_pair(&jacobian(&*model, &h.state), n, c64::new(0.0, h.omega)).map_err(|e| OrbitError::Linalg {
            context: "the critical eigenvectors at the Hopf point".into(),
            error: e,
        })?;
    let omega = pair.lambda.im;
    if !(omega > 0.0) {
        return Err(degenerate(format!(
            "the critical pair at the Hopf point is real (omega = {omega}): not a Hopf point"
        )));
    }
    let slope = transversality(model, h, pair.lambda)?;
    if !(slope.abs() > 1e-8) {
        return Err(degenerate(format!(
            "the critical pair does not cross the imaginary axis (d Re lambda/dp = {slope:.3e}): not a \
             transversal Hopf point"
        )));
    }
    let z = amplitude / 2.0;
    let param_value = h.value - omega * h.l1 * z * z / slope;
    let guess: Vec<f64> = h.state.iter().zip(&pair.q).map(|(x, q)| x + amplitude * q.re).collect();
    let predicted_period = 2.0 * PI / omega;
    model.set_param(h.param, param_value);
    let cycle = find_cycle(&*model, &guess, Some(predicted_period), options)?;
    Ok(HopfCycle {
        cycle,
        param_value,
        transversality: slope,
        amplitude,
        predicted_period,
    })
}
