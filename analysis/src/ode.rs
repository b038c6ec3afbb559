//! A plain ODE `x' = f(t, x; p)` written in Rust, as a [`Model`]: the whole analysis (integrate,
//! shooting and continuation of periodic orbits, Floquet multipliers, equilibria through
//! [`crate::steady`], curves of bifurcations) without writing the methods of [`Model`] by hand.
//!
//! As a reduced mechanical model it is the system with `N = I`; the split `g + f` of the
//! right-hand side into an autonomous and an explicitly time-dependent part, which only
//! diagnostics read (the forcing-period check of the command line), is the one at `t = 0`:
//! `g(x) = f(0, x)`, `f(t, x) - f(0, x)` the time-dependent rest. An autonomous ODE thus has no
//! forcing, and a `T`-periodic one a `T`-periodic forcing.
//!
//! # Derivatives
//!
//! The state Jacobian `df/dx` and the parameter Jacobian `df/dp` are the closures given to
//! [`Ode::with_jacobian`] and [`Ode::with_parameter_jacobian`] when there are, central
//! differences otherwise: `(f(x + h e_j) - f(x - h e_j)) / 2h` with
//! `h = eps^(1/3) max(1, |x_j|)`, the step that balances the `h^2` truncation against the
//! `eps / h` rounding error, for an error of order `eps^(2/3)` (about `1e-11` relative). Newton
//! still converges with such a Jacobian (linearly, at a rate of that order), and Floquet
//! multipliers and test functions carry the same relative error; the analytic closures give
//! the exact derivative of the numerical map and quadratic convergence. The differences
//! allocate their scratch vectors on every call, where generated models allocate nothing.
//!
//! # Energy
//!
//! [`Model::energy`] is what the analyses of an energy level ([`crate::equilibria`]) and the
//! energy range of orbit summaries read: the closure of [`Ode::with_energy`], NaN without one.
//! Its rate along the flow, [`Model::power`], is the directional difference
//! `(E(x + h f) - E(x - h f)) / 2h` unless [`Ode::with_power`] gives it.
//!
//! # Example
//!
//! The linear oscillator `x'' + c x' + k x = 0` has the equilibrium `0`, with the eigenvalues
//! `-c/2 +- i sqrt(k - c^2/4)`:
//!
//! ```
//! use sleigh_analysis::ode::Ode;
//! use sleigh_analysis::steady::{SteadyOptions, find_equilibrium};
//!
//! let model = Ode::new("oscillator", &["x", "v"], &[("c", 0.2), ("k", 1.0)], |_t, x, p, out| {
//!     out[0] = x[1];
//!     out[1] = -p[0] * x[1] - p[1] * x[0];
//! })?;
//! let rest = find_equilibrium(&model, &[0.1, 0.0], &SteadyOptions::default())?;
//! assert!(rest.state.iter().all(|x| x.abs() < 1e-12));
//! for l in &rest.spectrum.eigenvalues {
//!     assert!((l.re + 0.1).abs() < 1e-8 && (l.im.abs() - 0.99f64.sqrt()).abs() < 1e-8);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use sleigh_generated::{Model, ModelInfo, Parts};
use std::fmt;

/// A vector field or one of its Jacobians: `(t, x, p, out)`, `out` row-major.
type Field = Box<dyn Fn(f64, &[f64], &[f64], &mut [f64]) + Send + Sync>;
/// The energy `(x, p) -> E`.
type Energy = Box<dyn Fn(&[f64], &[f64]) -> f64 + Send + Sync>;
/// The power `(t, x, p) -> dE/dt`.
type Power = Box<dyn Fn(f64, &[f64], &[f64]) -> f64 + Send + Sync>;

/// A plain ODE `x' = f(t, x; p)` with named states and parameters, as a [`Model`] (see the
/// module documentation for what each method of [`Model`] is here).
pub struct Ode {
    info: ModelInfo,
    params: Vec<f64>,
    parts: Parts,
    rhs: Field,
    jacobian: Option<Field>,
    parameter_jacobian: Option<Field>,
    energy: Option<Energy>,
    power: Option<Power>,
}

/// Names an [`Ode`] cannot be built with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum OdeError {
    /// No state component: there is nothing to integrate.
    NoState,
    /// A state or parameter name that is empty or given twice.
    BadName {
        /// `"state"` or `"parameter"`.
        what: &'static str,
        /// The name as given.
        name: String,
    },
    /// [`Ode::with_forcing_frequency`] names none of the parameters.
    UnknownForcingFrequency {
        /// The name as given.
        name: String,
        /// The parameter names of the ODE.
        available: Vec<String>,
    },
}

impl fmt::Display for OdeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OdeError::NoState => write!(f, "an ODE needs at least one state name"),
            OdeError::BadName { what, name } if name.is_empty() => {
                write!(f, "a {what} name is empty: give every {what} a name")
            }
            OdeError::BadName { what, name } => {
                write!(f, "the {what} name `{name}` is given twice: names must be unique")
            }
            OdeError::UnknownForcingFrequency { name, available } => write!(
                f,
                "the forcing frequency `{name}` is none of the parameters (they are: {})",
                available.join(", ")
            ),
        }
    }
}

impl std::error::Error for OdeError {}

/// The names as owned strings, each non-empty and given once.
fn unique_names(what: &'static str, names: impl Iterator<Item = String>) -> Result<Vec<String>, OdeError> {
    let mut out: Vec<String> = Vec::new();
    for name in names {
        if name.is_empty() || out.contains(&name) {
            return Err(OdeError::BadName { what, name });
        }
        out.push(name);
    }
    Ok(out)
}

/// The central-difference step for a coordinate of size `x` (see the module documentation).
fn step(x: f64) -> f64 {
    f64::EPSILON.cbrt() * x.abs().max(1.0)
}

impl Ode {
    /// The ODE `x' = rhs(t, x, p)` called `name`, with the states `states` (the order of `x`)
    /// and the parameters `(name, value)` (the order of `p`, and their starting values).
    /// `rhs` writes `f` into its last argument, of the length of `states`.
    ///
    /// # Errors
    /// [`OdeError`] when there is no state, or a name is empty or repeated.
    pub fn new(
        name: &str,
        states: &[&str],
        parameters: &[(&str, f64)],
        rhs: impl Fn(f64, &[f64], &[f64], &mut [f64]) + Send + Sync + 'static,
    ) -> Result<Ode, OdeError> {
        if states.is_empty() {
            return Err(OdeError::NoState);
        }
        let state_names = unique_names("state", states.iter().map(|s| s.to_string()))?;
        let parameter_names = unique_names("parameter", parameters.iter().map(|(p, _)| p.to_string()))?;
        let values: Vec<f64> = parameters.iter().map(|(_, v)| *v).collect();
        let info = ModelInfo {
            name: name.into(),
            parameter_docs: vec![String::new(); values.len()],
            parameter_defaults: values.clone(),
            state_names,
            parameter_names,
            ..ModelInfo::default()
        };
        Ok(Ode {
            info,
            params: values,
            parts: Parts::ALL,
            rhs: Box::new(rhs),
            jacobian: None,
            parameter_jacobian: None,
            energy: None,
            power: None,
        })
    }

    /// The analytic `df/dx(t, x, p)`, `dim x dim` row-major, in place of central differences.
    pub fn with_jacobian(mut self, jacobian: impl Fn(f64, &[f64], &[f64], &mut [f64]) + Send + Sync + 'static) -> Ode {
        self.jacobian = Some(Box::new(jacobian));
        self
    }

    /// The analytic `df/dp(t, x, p)`, `dim x parameter count` row-major, in place of central
    /// differences.
    pub fn with_parameter_jacobian(
        mut self,
        jacobian: impl Fn(f64, &[f64], &[f64], &mut [f64]) + Send + Sync + 'static,
    ) -> Ode {
        self.parameter_jacobian = Some(Box::new(jacobian));
        self
    }

    /// An energy `E(x, p)`: what [`Model::energy`] returns (NaN without one).
    pub fn with_energy(mut self, energy: impl Fn(&[f64], &[f64]) -> f64 + Send + Sync + 'static) -> Ode {
        self.energy = Some(Box::new(energy));
        self
    }

    /// The rate `dE/dt(t, x, p)` of the energy along the flow, in place of the directional
    /// difference of [`Ode::with_energy`]'s `E`.
    pub fn with_power(mut self, power: impl Fn(f64, &[f64], &[f64]) -> f64 + Send + Sync + 'static) -> Ode {
        self.power = Some(Box::new(power));
        self
    }

    /// The parameter that is the frequency `Omega` of a `2 pi / Omega`-periodic dependence on
    /// `t`: the period of the stroboscopic map of [`crate::periodic`].
    ///
    /// # Errors
    /// [`OdeError::UnknownForcingFrequency`] when `name` is none of the parameters.
    pub fn with_forcing_frequency(mut self, name: &str) -> Result<Ode, OdeError> {
        if self.info.parameter_index(name).is_none() {
            return Err(OdeError::UnknownForcingFrequency {
                name: name.into(),
                available: self.info.parameter_names.clone(),
            });
        }
        self.info.forcing_frequency = Some(name.into());
        Ok(self)
    }

    /// A one-line description, [`ModelInfo::description`].
    pub fn with_description(mut self, description: &str) -> Ode {
        self.info.description = description.into();
        self
    }

    /// `df/dp_index` at `(t, x)` by central differences, into `out` (dim).
    fn parameter_difference(&self, t: f64, x: &[f64], index: usize, out: &mut [f64]) {
        let n = x.len();
        let mut p = self.params.clone();
        let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
        let h = step(p[index]);
        p[index] = self.params[index] + h;
        (self.rhs)(t, x, &p, &mut plus);
        p[index] = self.params[index] - h;
        (self.rhs)(t, x, &p, &mut minus);
        for i in 0..n {
            out[i] = (plus[i] - minus[i]) / (2.0 * h);
        }
    }
}

impl Model for Ode {
    fn info(&self) -> &ModelInfo {
        &self.info
    }
    fn params(&self) -> &[f64] {
        &self.params
    }
    fn set_params(&mut self, values: &[f64]) {
        self.params.copy_from_slice(values)
    }
    // An ODE has no dissipative or applied part to drop: `Parts` is recorded, `f` unchanged.
    fn parts(&self) -> Parts {
        self.parts
    }
    fn set_parts(&mut self, parts: Parts) {
        self.parts = parts
    }
    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        let n = state.len();
        out[..n * n].fill(0.0);
        for i in 0..n {
            out[i * n + i] = 1.0;
        }
    }
    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        (self.rhs)(0.0, state, &self.params, out)
    }
    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let mut at_zero = vec![0.0; state.len()];
        (self.rhs)(t, state, &self.params, out);
        (self.rhs)(0.0, state, &self.params, &mut at_zero);
        for (o, z) in out.iter_mut().zip(&at_zero) {
            *o -= z;
        }
    }
    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        (self.rhs)(t, state, &self.params, out)
    }
    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        if let Some(jacobian) = &self.jacobian {
            return jacobian(t, state, &self.params, out);
        }
        let n = state.len();
        let mut x = state.to_vec();
        let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            let h = step(state[j]);
            x[j] = state[j] + h;
            (self.rhs)(t, &x, &self.params, &mut plus);
            x[j] = state[j] - h;
            (self.rhs)(t, &x, &self.params, &mut minus);
            x[j] = state[j];
            for i in 0..n {
                out[i * n + j] = (plus[i] - minus[i]) / (2.0 * h);
            }
        }
    }
    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, state, rhs);
        self.jacobian(t, state, jac);
    }
    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        if let Some(jacobian) = &self.parameter_jacobian {
            return jacobian(t, state, &self.params, out);
        }
        let (n, count) = (state.len(), self.params.len());
        let mut column = vec![0.0; n];
        for k in 0..count {
            self.parameter_difference(t, state, k, &mut column);
            for i in 0..n {
                out[i * count + k] = column[i];
            }
        }
    }
    fn param_derivative(&self, t: f64, state: &[f64], rhs: &[f64], index: usize, out: &mut [f64]) {
        if self.parameter_jacobian.is_some() {
            let (n, count) = (state.len(), self.params.len());
            let mut all = vec![0.0; n * count];
            self.param_jacobian(t, state, &mut all);
            for i in 0..n {
                out[i] = all[i * count + index];
            }
        } else {
            let _ = rhs;
            self.parameter_difference(t, state, index, out)
        }
    }
    fn energy(&self, state: &[f64]) -> f64 {
        self.energy.as_ref().map_or(f64::NAN, |e| e(state, &self.params))
    }
    fn power(&self, t: f64, state: &[f64]) -> f64 {
        if let Some(power) = &self.power {
            return power(t, state, &self.params);
        }
        let Some(energy) = &self.energy else {
            return f64::NAN;
        };
        let mut f = vec![0.0; state.len()];
        (self.rhs)(t, state, &self.params, &mut f);
        let speed = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if speed == 0.0 {
            return 0.0;
        }
        // The step moves the state by the difference step of its largest component.
        let h = step(state.iter().fold(0.0f64, |m, v| m.max(v.abs()))) / speed;
        let along = |s: f64| -> Vec<f64> { state.iter().zip(&f).map(|(x, v)| x + s * v).collect() };
        (energy(&along(h), &self.params) - energy(&along(-h), &self.params)) / (2.0 * h)
    }
    fn group_rates(&self, _state: &[f64], _group: &[f64], _out: &mut [f64]) {}
    fn outputs(&self, _state: &[f64], _group: &[f64], _out: &mut [f64]) {}
}
