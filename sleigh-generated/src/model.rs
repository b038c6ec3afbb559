//! The [`Model`] trait and the static description of a model.

/// Which force contributions a model includes.
///
/// The conservative part (kinetic and potential energy, constraints) is always present.
/// Dropping `dissipation` removes the Rayleigh terms; dropping `forcing` removes every applied
/// generalized force, autonomous or time dependent. Equilibria "of the conservative part" are
/// computed with both off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Parts {
    /// Whether the Rayleigh (dissipative) force `-S^T dR/dq_dot` is included.
    pub dissipation: bool,
    /// Whether the applied generalized forces of `[forces]` are included, and with them the
    /// whole explicitly time-dependent part `f(t, xi)`.
    pub forcing: bool,
}

impl Parts {
    /// Every part: the model as the spec states it, and the [`Default`].
    pub const ALL: Parts = Parts {
        dissipation: true,
        forcing: true,
    };
    /// The conservative part alone: no dissipation, no applied force, `f = 0`; the energy is
    /// then conserved along the flow of a model whose constraints do not move.
    pub const CONSERVATIVE: Parts = Parts {
        dissipation: false,
        forcing: false,
    };
}

impl Default for Parts {
    fn default() -> Self {
        Parts::ALL
    }
}

/// The roles of a locomotion model's quantities, by name (the spec's `[locomotion]`): the
/// analysis reads the turning rate and the path in the plane from these, never from a name
/// such as `theta` itself. Each role is optional, and a summary reports only what its roles
/// allow.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Locomotion {
    /// A state component whose time average is the mean turning rate (the sleigh's `w1`).
    pub heading_rate: Option<String>,
    /// A group coordinate, the heading angle: its change over a period, per period, is the
    /// mean turning rate when there is no `heading_rate`.
    pub heading: Option<String>,
    /// Two outputs, the `(x, y)` of a point of the body in the plane (the contact point).
    pub position: Option<[String; 2]>,
}

/// A discrete symmetry of the reduced equations, proved by the generator: if `xi(t)` is a
/// solution, so is `R xi(t + tau)`, with `R R = I` and `tau` a multiple of the forcing period.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Symmetry {
    /// The name the spec gives it (`[[symmetry]] name`).
    pub name: String,
    /// `R`, row-major `dim x dim`, in state order (exact rationals of the spec, rounded).
    pub matrix: Vec<f64>,
    /// `tau` in forcing periods: `0.5` for a half-period shift, `0` for none.
    pub time_shift: f64,
}

impl Symmetry {
    /// `R x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        (0..n)
            .map(|i| (0..n).map(|j| self.matrix[i * n + j] * x[j]).sum())
            .collect()
    }
}

/// What a model is: names, parameter defaults, the provenance of its equations.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelInfo {
    /// snake_case model name from the spec.
    pub name: String,
    /// One line from `[model] description`; empty when the spec has none.
    pub description: String,
    /// Reduced state names, in state order.
    pub state_names: Vec<String>,
    /// Indices (into the state) of the quasi-velocities; the other states are shape variables,
    /// whose rows of `N` are unit rows.
    pub velocity_indices: Vec<usize>,
    /// Parameter names in spec order: the order of [`Model::params`] and of the columns of
    /// [`Model::param_jacobian`].
    pub parameter_names: Vec<String>,
    /// The default value of each parameter, from the spec, in the same order: the values a
    /// model starts with.
    pub parameter_defaults: Vec<f64>,
    /// What each parameter is (its `doc` in the spec), in the same order; empty strings for
    /// parameters without one.
    pub parameter_docs: Vec<String>,
    /// Group (symmetry) coordinates reconstructed by [`Model::group_rates`].
    pub group_names: Vec<String>,
    /// Observables computed by [`Model::outputs`].
    pub output_names: Vec<String>,
    /// The constraints whose multipliers [`Model::constraint_forces`] computes, in spec order;
    /// empty for a model without them.
    pub constraint_names: Vec<String>,
    /// The parameter that is the frequency `Omega` of the periodic forcing (period
    /// `2 pi / Omega`), when the spec declares one (`[model] forcing_frequency`).
    pub forcing_frequency: Option<String>,
    /// Which quantities are the heading and the position in the plane.
    pub locomotion: Locomotion,
    /// Hex hash of the spec text the equations were derived from.
    pub spec_hash: String,
    /// The declared discrete symmetry (`[[symmetry]]`), proved on the equations.
    pub symmetry: Option<Symmetry>,
}

impl ModelInfo {
    /// The dimension of the reduced state `xi`: quasi-velocities plus shape variables.
    pub fn dim(&self) -> usize {
        self.state_names.len()
    }

    /// The index of the parameter called `name` (into [`Model::params`]), `None` when the model
    /// has no such parameter.
    pub fn parameter_index(&self, name: &str) -> Option<usize> {
        self.parameter_names.iter().position(|p| p == name)
    }

    /// The index of the state component called `name`, `None` when the state has none.
    pub fn state_index(&self, name: &str) -> Option<usize> {
        self.state_names.iter().position(|s| s == name)
    }

    /// Index of the group coordinate `name` (in [`ModelInfo::group_names`]).
    pub fn group_index(&self, name: &str) -> Option<usize> {
        self.group_names.iter().position(|s| s == name)
    }

    /// Index of the output `name` (in [`ModelInfo::output_names`]).
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.output_names.iter().position(|s| s == name)
    }
}

/// A reduced mechanical model `N(xi) xi' = g(xi) + f(t, xi)`.
///
/// All slices must have the sizes the layout conventions of the crate state; the methods do not
/// allocate. A singular `N` makes `rhs` and its derivatives NaN rather than panicking, so that
/// integrators can report where it happened.
pub trait Model: Send + Sync {
    /// The static description: names, parameter defaults, the spec hash.
    fn info(&self) -> &ModelInfo;

    /// The dimension of the reduced state, [`ModelInfo::dim`].
    fn dim(&self) -> usize {
        self.info().dim()
    }

    /// Current parameter values, in [`ModelInfo::parameter_names`] order.
    fn params(&self) -> &[f64];

    /// Replace all parameter values (recomputes every parameter-only subexpression).
    fn set_params(&mut self, values: &[f64]);

    /// Set one parameter by index (into [`ModelInfo::parameter_names`]).
    ///
    /// # Panics
    /// When `index` is not below the parameter count.
    fn set_param(&mut self, index: usize, value: f64) {
        let mut values = self.params().to_vec();
        values[index] = value;
        self.set_params(&values);
    }

    /// The force contributions currently included ([`Parts::ALL`] for a new model).
    fn parts(&self) -> Parts;

    /// Include or drop the dissipative and applied forces in every later evaluation.
    fn set_parts(&mut self, parts: Parts);

    /// `N(xi)`, dim x dim.
    fn mass_matrix(&self, state: &[f64], out: &mut [f64]);

    /// The autonomous generalized force `g(xi)` (with the current [`Parts`]).
    fn autonomous_force(&self, state: &[f64], out: &mut [f64]);

    /// The explicitly time-dependent generalized force `f(t, xi)` (zero without forcing).
    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]);

    /// `xi' = N^-1 (g + f)`.
    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]);

    /// `d rhs / d xi`, dim x dim.
    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]);

    /// `rhs` and `jacobian` together, sharing the factorization of `N`.
    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]);

    /// `d rhs / d p`, dim x parameter count.
    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]);

    /// `d rhs / d p_index`, one column of [`Model::param_jacobian`] (dim), given `rhs`, the
    /// right-hand side at `(t, state)`: what sensitivity equations need at every stage, where
    /// the stage derivative is at hand (`d rhs/dp = N^-1 (d(g + f)/dp - (dN/dp)[rhs])`).
    /// Generated and interpreted models evaluate that column alone; this default extracts it
    /// from the whole matrix, with a temporary allocation, and ignores `rhs`.
    fn param_derivative(&self, t: f64, state: &[f64], rhs: &[f64], index: usize, out: &mut [f64]) {
        let _ = rhs;
        let (dim, count) = (self.dim(), self.params().len());
        let mut all = vec![0.0; dim * count];
        self.param_jacobian(t, state, &mut all);
        for (i, o) in out[..dim].iter_mut().enumerate() {
            *o = all[i * count + index];
        }
    }

    /// `rhs`, `jacobian` and the column `d rhs / d p_index` together: what a stage of the
    /// variational and sensitivity equations needs. Generated models share the factorization
    /// of `N` among the three; this default calls [`Model::rhs_and_jacobian`] and
    /// [`Model::param_derivative`].
    fn rhs_jacobian_param(
        &self,
        t: f64,
        state: &[f64],
        index: usize,
        rhs: &mut [f64],
        jac: &mut [f64],
        dfdp: &mut [f64],
    ) {
        self.rhs_and_jacobian(t, state, rhs, jac);
        self.param_derivative(t, state, rhs, index, dfdp);
    }

    /// Total mechanical energy (kinetic + potential) of the reduced state. For a model whose
    /// constraints move with time (`t` in its kinematics: a belt) the energy depends on `t`
    /// explicitly; this is then its value at `t = 0`, and [`Model::energy_at`] the one to use.
    fn energy(&self, state: &[f64]) -> f64;

    /// The energy at time `t` (the same as [`Model::energy`] unless the constraints move).
    fn energy_at(&self, t: f64, state: &[f64]) -> f64 {
        let _ = t;
        self.energy(state)
    }

    /// `grad E(state)` into `out` (dim): the gradient of [`Model::energy`] in the state.
    /// Generated and interpreted models evaluate its exact derivative; this default, for a
    /// model written by hand, takes sixth-order central differences of the energy
    /// ([`crate::difference`], about `1e-12` relative).
    fn energy_gradient(&self, state: &[f64], out: &mut [f64]) {
        crate::difference::energy_gradient(self, state, out)
    }

    /// The Hessian of [`Model::energy`] in the state into `out` (dim x dim, row-major,
    /// symmetric). Generated and interpreted models evaluate it exactly; this default takes
    /// second differences of the energy ([`crate::difference`], about `1e-7` relative).
    fn energy_hessian(&self, state: &[f64], out: &mut [f64]) {
        crate::difference::energy_hessian(self, state, out)
    }

    /// `dE/dt` along the flow at `(t, xi)`: the power of the dissipative and applied forces, and
    /// of the constraint forces where affine constraints prescribe a motion.
    fn power(&self, t: f64, state: &[f64]) -> f64;

    /// Time derivatives of the group coordinates (the reconstruction equations). For a model
    /// whose constraints move with time, at `t = 0` (see [`Model::group_rates_at`]).
    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]);

    /// The reconstruction equations at time `t`.
    fn group_rates_at(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        let _ = t;
        self.group_rates(state, group, out)
    }

    /// The observables of the spec's `[outputs]` table at `(xi, group)`.
    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]);

    /// The multiplier `lambda` of each constraint of [`ModelInfo::constraint_names`] at
    /// `(t, xi, group)` (with the current [`Parts`]): the Lagrange-d'Alembert equations are
    /// `M q'' = F + W^T lambda` with `W` the constraint rows exactly as the spec writes them, so
    /// the sign and the scale of each multiplier are those of its row. A row written in the
    /// body's frame (the sleigh's knife edge) gives a multiplier independent of the group
    /// coordinates; one written in the world's frame (the rolling disk's `x_dot = R cos(phi)
    /// theta_dot`) a multiplier that turns with the heading. A model without constraints has
    /// none, and this default writes nothing.
    fn constraint_forces(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        let _ = (t, state, group, out);
    }
}

impl<M: Model + ?Sized> Model for Box<M> {
    fn info(&self) -> &ModelInfo {
        (**self).info()
    }
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn params(&self) -> &[f64] {
        (**self).params()
    }
    fn set_params(&mut self, values: &[f64]) {
        (**self).set_params(values)
    }
    fn set_param(&mut self, index: usize, value: f64) {
        (**self).set_param(index, value)
    }
    fn parts(&self) -> Parts {
        (**self).parts()
    }
    fn set_parts(&mut self, parts: Parts) {
        (**self).set_parts(parts)
    }
    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        (**self).mass_matrix(state, out)
    }
    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        (**self).autonomous_force(state, out)
    }
    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        (**self).forcing(t, state, out)
    }
    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        (**self).rhs(t, state, out)
    }
    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        (**self).jacobian(t, state, out)
    }
    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        (**self).rhs_and_jacobian(t, state, rhs, jac)
    }
    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        (**self).param_jacobian(t, state, out)
    }
    fn param_derivative(&self, t: f64, state: &[f64], rhs: &[f64], index: usize, out: &mut [f64]) {
        (**self).param_derivative(t, state, rhs, index, out)
    }
    fn rhs_jacobian_param(
        &self,
        t: f64,
        state: &[f64],
        index: usize,
        rhs: &mut [f64],
        jac: &mut [f64],
        dfdp: &mut [f64],
    ) {
        (**self).rhs_jacobian_param(t, state, index, rhs, jac, dfdp)
    }
    fn energy(&self, state: &[f64]) -> f64 {
        (**self).energy(state)
    }
    fn energy_at(&self, t: f64, state: &[f64]) -> f64 {
        (**self).energy_at(t, state)
    }
    fn energy_gradient(&self, state: &[f64], out: &mut [f64]) {
        (**self).energy_gradient(state, out)
    }
    fn energy_hessian(&self, state: &[f64], out: &mut [f64]) {
        (**self).energy_hessian(state, out)
    }
    fn power(&self, t: f64, state: &[f64]) -> f64 {
        (**self).power(t, state)
    }
    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        (**self).group_rates(state, group, out)
    }
    fn group_rates_at(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        (**self).group_rates_at(t, state, group, out)
    }
    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        (**self).outputs(state, group, out)
    }
    fn constraint_forces(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        (**self).constraint_forces(t, state, group, out)
    }
}
