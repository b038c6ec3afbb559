//! Is a parameter the frequency of a model's forcing, and is its period resolvable? The checks
//! every stroboscopic computation (orbits, their branches and curves, basins) makes before it
//! starts, shared by the command line and the Python front. A message names the setting by the
//! `flag` the caller gives (`--forcing-param` on the command line, `forcing_param=` in Python).
//!
//! The forcing `f(t, x)` must depend on time (else the model is autonomous and has no
//! stroboscopic map) and repeat after `T = 2 pi / Omega`, checked at three times and three
//! states around the guess. The period must exceed the model's time scale: the Jacobian of the
//! shooting residual is `Phi - I`, about `T J`, so when `T |J|_inf` is below
//! [`MIN_PERIOD_SCALE`] the integration error (tolerances near `1e-12`) swamps it and every
//! state near the guess passes for an orbit.

use sleigh_analysis::periodic::OrbitOptions;
use sleigh_generated::Model;
use std::f64::consts::TAU;
use std::fmt;

/// Why a forcing setting cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum ForcingError {
    /// The setting is wrong: no such parameter, not the forcing's frequency, no forcing at all.
    Input(String),
    /// The setting is valid but the period is too short for the integrator to resolve.
    Numerical(String),
}

impl fmt::Display for ForcingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ForcingError::Input(m) | ForcingError::Numerical(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for ForcingError {}

/// The forcing-frequency parameter: the one `given` by the caller, else the one the model
/// declares (`[model] forcing_frequency` in its spec).
pub fn forcing_param(model: &dyn Model, given: Option<&str>, flag: &str) -> Result<String, ForcingError> {
    let info = model.info();
    given
        .or(info.forcing_frequency.as_deref())
        .map(str::to_string)
        .ok_or_else(|| {
            ForcingError::Input(format!(
                "model `{}` declares no forcing frequency ([model] forcing_frequency in its spec); name the \
                 parameter that is one with {flag} ({})",
                info.name,
                info.parameter_names.join(", ")
            ))
        })
}

/// The orbit options of a `periods`-periodic orbit forced through the parameter `forcing`
/// (or the model's declared one, [`forcing_param`]), after [`check_forcing`] at `guess` and the
/// check that the period is resolvable.
pub fn orbit_options(
    model: &dyn Model,
    guess: &[f64],
    periods: usize,
    forcing: Option<&str>,
    flag: &str,
) -> Result<OrbitOptions, ForcingError> {
    if periods == 0 {
        return Err(ForcingError::Input(
            "the number of forcing periods K must be at least 1".into(),
        ));
    }
    let forcing = &forcing_param(model, forcing, flag)?;
    let Some(k) = model.info().parameter_index(forcing) else {
        return Err(ForcingError::Input(format!(
            "model `{}` has no forcing-frequency parameter `{forcing}`; name it with {flag} ({})",
            model.info().name,
            model.info().parameter_names.join(", ")
        )));
    };
    check_forcing(model, forcing, guess, flag)?;
    let omega = model.params()[k];
    if omega > 0.0 {
        check_resolvable(model, guess, periods as f64 * TAU / omega, forcing)?;
    }
    Ok(OrbitOptions::default()
        .with_periods(periods)
        .with_forcing_param(forcing))
}

/// Refuses a forcing parameter that is not the frequency of the model's forcing: the forcing
/// f(t, x) must depend on time (else there is no stroboscopic map to speak of: the model is
/// autonomous) and repeat after 2 pi / Omega, checked at a few times and states around `state`.
pub fn check_forcing(model: &dyn Model, param: &str, state: &[f64], flag: &str) -> Result<(), ForcingError> {
    let info = model.info();
    let Some(k) = info.parameter_index(param) else {
        return Ok(());
    };
    let omega = model.params()[k];
    if !(omega > 0.0 && omega.is_finite()) {
        return Err(ForcingError::Input(format!(
            "{flag} {param}: its value {omega} must be a positive frequency"
        )));
    }
    let period = TAU / omega;
    let n = model.dim();
    let states: Vec<Vec<f64>> = [0.0, 0.3, -0.7]
        .iter()
        .map(|shift| {
            state
                .iter()
                .enumerate()
                .map(|(i, x)| x + shift * (1.0 + i as f64 * 0.1))
                .collect()
        })
        .collect();
    let (mut f0, mut f1) = (vec![0.0; n], vec![0.0; n]);
    let (mut varies, mut worst) = (false, 0.0f64);
    for x in &states {
        let mut first: Option<Vec<f64>> = None;
        for c in [0.13, 0.41, 0.77] {
            let t = c * period;
            model.forcing(t, x, &mut f0);
            model.forcing(t + period, x, &mut f1);
            let scale = f0.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            let gap = f0.iter().zip(&f1).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            worst = worst.max(gap / scale);
            match &first {
                None => first = Some(f0.clone()),
                Some(f) => varies |= f.iter().zip(&f0).any(|(a, b)| (a - b).abs() > 1e-12 * scale),
            }
        }
    }
    if !varies {
        return Err(ForcingError::Input(format!(
            "model `{}` has no time-dependent forcing, so it has no forcing period and {flag} {param} \
             means nothing; periodic orbits and basins need a periodically forced model (use `equilibria` for this one)",
            info.name
        )));
    }
    if worst.is_nan() || worst > 1e-8 {
        return Err(ForcingError::Input(format!(
            "{flag} {param}: the forcing of `{}` does not repeat after 2 pi / {param} = {period:.6e} \
             (it changes by {worst:.1e} relative), so {param} is not its frequency; name the forcing frequency with {flag}",
            info.name
        )));
    }
    Ok(())
}

/// Refuses a period too short for the shooting: the Jacobian of the map's residual is
/// Phi - I, about T J, so when T |J| is below [`MIN_PERIOD_SCALE`] the integration error
/// (tolerances near 1e-12) swamps it and every state near the guess passes for an orbit.
fn check_resolvable(model: &dyn Model, guess: &[f64], period: f64, forcing: &str) -> Result<(), ForcingError> {
    let n = model.dim();
    let (mut rhs, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
    model.rhs_and_jacobian(0.0, guess, &mut rhs, &mut jac);
    let norm = jac
        .chunks(n.max(1))
        .map(|row| row.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0f64, f64::max);
    let scale = period * norm;
    // A zero Jacobian at the guess says nothing about the model's time scale.
    if norm > 0.0 && scale.is_finite() && scale < MIN_PERIOD_SCALE {
        return Err(ForcingError::Numerical(format!(
            "the period {period:.3e} (2 pi K / {forcing}) is too short for the integrator: T |J| = {scale:.1e} \
             is below {MIN_PERIOD_SCALE:e}, so the map over one period cannot be told from the identity and any \
             state would pass for an orbit; lower {forcing}"
        )));
    }
    Ok(())
}

/// The smallest `T |J|_inf` (the forcing period times the infinity norm of the Jacobian at the
/// guess) for which the stroboscopic map over one period is resolved by the integrator: below it,
/// `P(x) - x` is swamped by the integration error.
pub const MIN_PERIOD_SCALE: f64 = 1e-6;
