//! Lowering: the derived equations as straight-line kernels, the common form of the Rust emitter
//! and the interpreter.
//!
//! A [`Program`] holds one kernel per runtime question (forces, Jacobian pieces, parameter
//! derivatives, energy, power, reconstruction, outputs) and a constants kernel evaluated once per
//! parameter set. Output arrays (row-major, see `sleigh_generated::assemble`):
//!
//! - `forces`: `n` (the k x k velocity block `N_vv`; the shape rows of `N` are unit rows),
//!   `g_conservative`, `g_dissipative`, `g_applied`, `f_time` (dim);
//! - `jacobian`: those, plus `dg_*` and `df_time` (dim x dim) and `dn`, the nonzero entries of
//!   `dN_vv/dxi` listed in [`Program::dn_index`];
//! - `param_jacobian`: `forces`' arrays, plus `dg_*_dp`, `df_time_dp` (dim x P) and `dn_dp`,
//!   listed in [`Program::dn_dp_index`];
//! - `param_columns[j]`: `n`, then `dg_*_dp`, `df_time_dp` for the one parameter `p_j` (dim x 1)
//!   and its entries of `dn_dp`, listed in [`ParamColumn::dn_index`]. Sensitivity equations need
//!   one column per stage, where the right-hand side is known already (the stage derivative), so
//!   the column takes it as an input instead of recomputing the forces;
//! - `energy` (1), `power`: `dissipative`, `applied`, `time` (1 each);
//! - `group_rates` (group count), `outputs` (output count);
//! - `constants`: `k` (constant count), from raw parameters.

mod factor;
mod tape;

pub use tape::{Input, Kernel, Op, OutputArray, Tape, Val};

use crate::mechanics::Derived;
use crate::symbolic::{Expr, Symbol};
use factor::{Constants, Lowerer};
use sleigh_generated::ModelInfo;

/// The kernel of the derivative of the right-hand side with respect to one parameter.
pub struct ParamColumn {
    pub kernel: Kernel,
    /// `(a, b, 0)` of each output of `dn_dp`: `d N_vv[a][b] / d p_j`.
    pub dn_index: Vec<(usize, usize, usize)>,
}

/// Everything needed to emit or interpret one model.
pub struct Program {
    pub info: ModelInfo,
    pub dim: usize,
    /// State positions of the quasi-velocities: the rows of `N_vv`.
    pub velocity_indices: Vec<usize>,
    /// `(a, b, j)` of each output of `dn`: `d N_vv[a][b] / d xi_j`.
    pub dn_index: Vec<(usize, usize, usize)>,
    /// `(a, b, j)` of each output of `dn_dp`: `d N_vv[a][b] / d p_j`.
    pub dn_dp_index: Vec<(usize, usize, usize)>,
    pub param_count: usize,
    pub constant_count: usize,
    pub constants: Kernel,
    pub forces: Kernel,
    pub jacobian: Kernel,
    pub param_jacobian: Kernel,
    pub param_columns: Vec<ParamColumn>,
    pub energy: Kernel,
    pub power: Kernel,
    pub group_rates: Kernel,
    pub outputs: Kernel,
}

struct Builder<'a> {
    derived: &'a Derived,
    constants: Constants,
}

fn array(name: &'static str, exprs: &[Expr], lowerer: &mut Lowerer) -> OutputArray {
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

/// The nonzero entries of `d n_vv / d z` with their `(a, b, j)` positions.
fn block_gradient(n_vv: &[Vec<Expr>], z: &[Symbol]) -> (Vec<(usize, usize, usize)>, Vec<Expr>) {
    let mut index = Vec::new();
    let mut values = Vec::new();
    for (a, row) in n_vv.iter().enumerate() {
        for (b, e) in row.iter().enumerate() {
            for (j, s) in z.iter().enumerate() {
                let d = e.diff(*s);
                if !d.is_zero() {
                    index.push((a, b, j));
                    values.push(d);
                }
            }
        }
    }
    (index, values)
}

/// `d v_i / d z_j` as a row-major `len(v) x len(z)` array.
fn gradient(v: &[Expr], z: &[Symbol]) -> Vec<Expr> {
    v.iter().flat_map(|e| z.iter().map(move |s| e.diff(*s))).collect()
}

pub fn lower(derived: &Derived, info: ModelInfo) -> Program {
    let eq = &derived.equations;
    let dim = eq.state.len();
    let params: Vec<Symbol> = (0..derived.symbols.param_count())
        .map(|i| derived.symbols.param(i))
        .collect();
    let vel = &eq.velocity_indices;
    let n_vv: Vec<Vec<Expr>> = vel
        .iter()
        .map(|&a| vel.iter().map(|&b| eq.n[a][b].clone()).collect())
        .collect();
    let n: Vec<Expr> = n_vv.iter().flatten().cloned().collect();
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
    jac.push(("dg_conservative", gradient(&eq.g_conservative, &eq.state)));
    jac.push(("dg_dissipative", gradient(&eq.g_dissipative, &eq.state)));
    jac.push(("dg_applied", gradient(&eq.g_applied, &eq.state)));
    jac.push(("df_time", gradient(&eq.f_time, &eq.state)));
    let (dn_index, dn) = block_gradient(&n_vv, &eq.state);
    jac.push(("dn", dn));
    let jacobian = b.kernel(jac);

    let np = params.len();
    let dp_parts = [
        ("dg_conservative_dp", gradient(&eq.g_conservative, &params)),
        ("dg_dissipative_dp", gradient(&eq.g_dissipative, &params)),
        ("dg_applied_dp", gradient(&eq.g_applied, &params)),
        ("df_time_dp", gradient(&eq.f_time, &params)),
    ];
    let (dn_dp_index, dn_dp) = block_gradient(&n_vv, &params);
    let mut pj = force_arrays();
    pj.extend(dp_parts.iter().map(|(name, v)| (*name, v.clone())));
    pj.push(("dn_dp", dn_dp.clone()));
    let param_jacobian = b.kernel(pj);
    // Column j of each dim x P array, and the dN entries of p_j.
    let param_columns = (0..np)
        .map(|j| {
            let mut arrays = vec![("n", n.clone())];
            arrays.extend(
                dp_parts
                    .iter()
                    .map(|(name, v)| (*name, v.iter().skip(j).step_by(np).cloned().collect())),
            );
            let (dn_index, dn): (Vec<_>, Vec<_>) = dn_dp_index
                .iter()
                .zip(&dn_dp)
                .filter(|((_, _, c), _)| *c == j)
                .map(|(&(a, b, _), e)| ((a, b, 0), e.clone()))
                .unzip();
            arrays.push(("dn_dp", dn));
            ParamColumn {
                kernel: b.kernel(arrays),
                dn_index,
            }
        })
        .collect();

    let energy = b.kernel(vec![("energy", vec![eq.energy.clone()])]);
    let power = b.kernel(vec![
        ("dissipative", vec![derived.power_dissipative.clone()]),
        ("applied", vec![derived.power_applied.clone()]),
        ("time", vec![derived.power_time.clone()]),
    ]);
    let group_rates = b.kernel(vec![("group_rates", eq.group_rates.clone())]);
    let outputs = b.kernel(vec![("outputs", eq.outputs.clone())]);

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
        dn_index,
        dn_dp_index,
        param_count: params.len(),
        constant_count,
        constants,
        forces,
        jacobian,
        param_jacobian,
        param_columns,
        energy,
        power,
        group_rates,
        outputs,
    }
}
