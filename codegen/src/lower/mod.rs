//! Lowering: the derived equations as straight-line kernels, the common form of the Rust emitter
//! and the interpreter.
//!
//! A [`Program`] holds one kernel per runtime question (forces, Jacobian pieces, parameter
//! derivatives, energy, power, reconstruction, outputs) and a constants kernel evaluated once per
//! parameter set. Every expression, derivatives included, comes from the mechanics
//! ([`crate::mechanics::Jacobians`]): lowering only rewrites them, so its work is linear in their
//! size, apart from the search for pairs of kernels to fold into products (quadratic in the
//! length of a group of terms with one state monomial; see `factor`), which keeps the relative
//! accuracy of sums that cancel. Output arrays (row-major, see `sleigh_generated::assemble`):
//!
//! - `forces`: `n` (the k x k velocity block `N_vv`; the shape rows of `N` are unit rows),
//!   `g_conservative`, `g_dissipative`, `g_applied`, `f_time` (dim);
//! - `jacobian`: those, plus `dg_*` and `df_time` (dim x dim) and `dn`, the nonzero entries of
//!   `dN_vv/dxi` listed in [`Program::dn_index`];
//! - `mass`: `n` alone;
//! - `param_columns[j]`: `dg_*_dp`, `df_time_dp` for the one parameter `p_j` (dim x 1) and its
//!   entries of `dn_dp`, listed in [`ParamColumn::dn_index`]. Sensitivity equations need one
//!   column per stage, where the right-hand side is known already (the stage derivative), so a
//!   column is assembled from `mass`, its kernel and that right-hand side; the whole parameter
//!   Jacobian is its columns side by side (one kernel per column keeps the generated code as
//!   large as a single kernel of all of them would be);
//! - `energy` (1), `power`: `dissipative`, `applied`, `time` (1 each), and for affine kinematics
//!   `drift` (1) and `drift_rates` (dim), the power of the constraint forces along the drift as
//!   `drift + drift_rates . rhs`;
//! - `group_rates` (group count), `outputs` (output count);
//! - `energy_gradient`: `gradient` (dim); `energy_hessian`: `hessian` (dim x dim), the exact
//!   derivatives of `energy` in the state (lowered last, so that the hoisted constants of the
//!   kernels above keep their places);
//! - `constraints`: the pieces of the multipliers (see `crate::mechanics::Multipliers`),
//!   `metric` (m x m), `rates` (m x k), `conservative`, `dissipative`, `applied`, `time` (m);
//! - `constants`: `k` (constant count), from raw parameters.

mod factor;
mod pieces;
mod tape;

pub(crate) use pieces::lower_pieces;
pub use pieces::{PIECES, StructuredProgram};

pub use tape::{Input, Kernel, Op, OutputArray, Tape, Val};

use crate::mechanics::Derived;
use crate::symbolic::{Expr, Symbol};
use factor::{Constants, Lowerer};
use sleigh_generated::ModelInfo;

/// The kernel of the derivative of the right-hand side with respect to one parameter.
pub struct ParamColumn {
    /// Outputs `dg_conservative_dp`, `dg_dissipative_dp`, `dg_applied_dp`, `df_time_dp` (dim
    /// each) and `dn_dp`.
    pub kernel: Kernel,
    /// `(a, b, 0)` of each output of `dn_dp`: `d N_vv[a][b] / d p_j`.
    pub dn_index: Vec<(usize, usize, usize)>,
}

/// Everything needed to emit or interpret one model.
pub struct Program {
    /// The model's names, parameter defaults and spec hash.
    pub info: ModelInfo,
    /// The dimension of the reduced state.
    pub dim: usize,
    /// State positions of the quasi-velocities: the rows of `N_vv`.
    pub velocity_indices: Vec<usize>,
    /// `(a, b, j)` of each output of `dn`: `d N_vv[a][b] / d xi_j`.
    pub dn_index: Vec<(usize, usize, usize)>,
    /// The number of parameters: every [`Input::Param`]`(i)` has `i < param_count`.
    pub param_count: usize,
    /// The number of hoisted parameter-only subexpressions, the length of the output of
    /// `constants`: every [`Input::Constant`]`(i)` has `i < constant_count` (but for the NaN
    /// marker `u32::MAX`).
    pub constant_count: usize,
    /// From the raw parameters to the hoisted constants `k`; run once per parameter set.
    pub constants: Kernel,
    /// `N_vv` and the four force parts at `(t, xi)`: what the right-hand side needs.
    pub forces: Kernel,
    /// The outputs of `forces` and their derivatives in the state, with `dn` listed in
    /// [`Program::dn_index`]: what the Jacobian needs.
    pub jacobian: Kernel,
    /// `N_vv` alone.
    pub mass: Kernel,
    /// One per parameter, in parameter order: the derivatives of the forces and of `N_vv`
    /// in that parameter.
    pub param_columns: Vec<ParamColumn>,
    /// The total energy `T + V` at `(t, xi)`.
    pub energy: Kernel,
    /// The power of the dissipative, applied and time-dependent forces, and of the drift for
    /// affine kinematics.
    pub power: Kernel,
    /// The reconstruction equations, at `(t, xi, group)`.
    pub group_rates: Kernel,
    /// The observables of `[outputs]`, at `(xi, group)`.
    pub outputs: Kernel,
    /// `grad E` at `(t, xi)`.
    pub energy_gradient: Kernel,
    /// The Hessian of `E` in the state at `(t, xi)`.
    pub energy_hessian: Kernel,
    /// The number of constraints, m.
    pub constraint_count: usize,
    /// The pieces of the constraint forces at `(t, xi, group)`.
    pub constraints: Kernel,
}

struct Builder<'a> {
    derived: &'a Derived,
    constants: Constants,
}

pub(crate) fn array(name: &'static str, exprs: &[Expr], lowerer: &mut Lowerer) -> OutputArray {
    let entries = exprs
        .iter()
        .enumerate()
        .filter(|(_, e)| !e.is_zero())
        .map(|(i, e)| (i, lowerer.lower(e)))
        .collect();
    OutputArray {
        name,
        len: exprs.len(),
        entries,
    }
}

/// Where each symbol of the reduced equations is read from; `None` for parameters (hoisted).
fn classifier(d: &Derived) -> impl Fn(Symbol) -> Option<Input> + '_ {
    move |s: Symbol| {
        if d.symbols.is_param(s) {
            return None;
        }
        if s == d.symbols.time() {
            return Some(Input::Time);
        }
        if let Some(i) = d.equations.state.iter().position(|x| *x == s) {
            return Some(Input::State(i as u16));
        }
        if let Some(i) = d.equations.group.iter().position(|x| *x == s) {
            return Some(Input::Group(i as u16));
        }
        // Mechanics guarantees no other symbol survives reduction; reading it as time would
        // be wrong, so it is a literal NaN that shows up in any test.
        Some(Input::Constant(u32::MAX))
    }
}

impl Builder<'_> {
    fn kernel(&mut self, arrays: Vec<(&'static str, Vec<Expr>)>) -> Kernel {
        let classify = classifier(self.derived);
        let classify: &dyn Fn(Symbol) -> Option<Input> = &classify;
        let mut lowerer = Lowerer::new(&mut self.constants, classify);
        let outputs = arrays
            .into_iter()
            .map(|(name, exprs)| array(name, &exprs, &mut lowerer))
            .collect();
        Kernel {
            tape: lowerer.tape,
            outputs,
        }
    }
}

/// The kernels of `derived`, with `info` describing the model: see the module docs for what
/// each computes.
pub(crate) fn lower(derived: &Derived, info: ModelInfo) -> Program {
    let eq = &derived.equations;
    let dim = eq.state.len();
    let params: Vec<Symbol> = (0..derived.symbols.param_count())
        .map(|i| derived.symbols.param(i))
        .collect();
    let vel = &eq.velocity_indices;
    let jac_parts = &derived.jacobians;
    let n: Vec<Expr> = vel
        .iter()
        .flat_map(|&a| vel.iter().map(move |&b| eq.n[a][b].clone()))
        .collect();
    let force_arrays = || {
        vec![
            ("n", n.clone()),
            ("g_conservative", eq.g_conservative.clone()),
            ("g_dissipative", eq.g_dissipative.clone()),
            ("g_applied", eq.g_applied.clone()),
            ("f_time", eq.f_time.clone()),
        ]
    };
    let mut b = Builder {
        derived,
        constants: Constants::default(),
    };
    let forces = b.kernel(force_arrays());

    let mut jac = force_arrays();
    jac.push(("dg_conservative", jac_parts.dg_conservative.clone()));
    jac.push(("dg_dissipative", jac_parts.dg_dissipative.clone()));
    jac.push(("dg_applied", jac_parts.dg_applied.clone()));
    jac.push(("df_time", jac_parts.df_time.clone()));
    jac.push(("dn", jac_parts.dn.clone()));
    let jacobian = b.kernel(jac);

    // One kernel per parameter: what sensitivity equations need at every stage, given the
    // right-hand side there. `N_vv` comes from its own kernel, shared by all columns.
    let mass = b.kernel(vec![("n", n.clone())]);
    let np = params.len();
    let column = |v: &[Expr], j: usize| -> Vec<Expr> { v.iter().skip(j).step_by(np.max(1)).cloned().collect() };
    let param_columns = (0..np)
        .map(|j| {
            let (dn_index, dn): (Vec<_>, Vec<_>) = jac_parts
                .dn_dp_index
                .iter()
                .zip(&jac_parts.dn_dp)
                .filter(|((_, _, c), _)| *c == j)
                .map(|(&(a, b, _), e)| ((a, b, 0), e.clone()))
                .unzip();
            let arrays = vec![
                ("dg_conservative_dp", column(&jac_parts.dg_conservative_dp, j)),
                ("dg_dissipative_dp", column(&jac_parts.dg_dissipative_dp, j)),
                ("dg_applied_dp", column(&jac_parts.dg_applied_dp, j)),
                ("df_time_dp", column(&jac_parts.df_time_dp, j)),
                ("dn_dp", dn),
            ];
            ParamColumn {
                kernel: b.kernel(arrays),
                dn_index,
            }
        })
        .collect();

    let energy = b.kernel(vec![("energy", vec![eq.energy.clone()])]);
    let mut power_arrays = vec![
        ("dissipative", vec![derived.power_dissipative.clone()]),
        ("applied", vec![derived.power_applied.clone()]),
        ("time", vec![derived.power_time.clone()]),
    ];
    if let Some((c0, c)) = &eq.drift_power {
        power_arrays.push(("drift", vec![c0.clone()]));
        power_arrays.push(("drift_rates", c.clone()));
    }
    let power = b.kernel(power_arrays);
    let group_rates = b.kernel(vec![("group_rates", eq.group_rates.clone())]);
    let outputs = b.kernel(vec![("outputs", eq.outputs.clone())]);
    let energy_gradient = b.kernel(vec![("gradient", jac_parts.energy_gradient.clone())]);
    let energy_hessian = b.kernel(vec![("hessian", jac_parts.energy_hessian.clone())]);
    let mult = &eq.multipliers;
    let constraints = b.kernel(vec![
        ("metric", mult.metric.clone()),
        ("rates", mult.rates.clone()),
        ("conservative", mult.conservative.clone()),
        ("dissipative", mult.dissipative.clone()),
        ("applied", mult.applied.clone()),
        ("time", mult.time.clone()),
    ]);

    let (tape, entries) = factor::lower_constants(&b.constants, params.len());
    let constant_count = b.constants.exprs.len();
    let constants = Kernel {
        tape,
        outputs: vec![OutputArray {
            name: "k",
            len: constant_count,
            entries,
        }],
    };
    Program {
        info,
        dim,
        velocity_indices: vel.clone(),
        dn_index: jac_parts.dn_index.clone(),
        param_count: params.len(),
        constant_count,
        constants,
        forces,
        jacobian,
        mass,
        param_columns,
        energy,
        power,
        group_rates,
        outputs,
        energy_gradient,
        energy_hessian,
        constraint_count: mult.conservative.len(),
        constraints,
    }
}
