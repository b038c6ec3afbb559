//! Mechanics: from a validated spec to the reduced equations `N(xi) xi' = g(xi) + f(t, xi)`.
//!
//! The road: kinetic energy (mass matrix, expression or bodies) -> kinematics `q_dot = S nu` and
//! the constraint check `W S = 0` -> Maggi's projection -> symmetry reduction -> energy and power
//! -> the Jacobians of the forces and of `N`.
//! Every check of the spec contract that needs algebra happens here, with a located diagnostic:
//! symmetric mass matrix, quadratic `T` and `R`, linear constraints and kinematics, `W S = 0`,
//! solvable shape variables, group coordinates that drop out, and `N` nonsingular at the
//! parameter defaults.

mod convert;
mod jacobian;
mod kinematics;
mod kinetic;
mod maggi;
mod nonsingular;
mod reduction;
mod symbols;

pub use jacobian::Jacobians;
pub use reduction::ReducedEquations;
pub use symbols::SymbolTable;

use crate::symbolic::Expr;
use model_spec::{Diagnostic, Spec};

/// The derived model: reduced equations plus everything needed to emit or interpret them.
pub struct Derived {
    pub symbols: SymbolTable,
    pub equations: ReducedEquations,
    /// Power of the dissipative, autonomous applied and time-dependent forces:
    /// `P_part = sum over velocity states of xi_a * part_a`.
    pub power_dissipative: Expr,
    pub power_applied: Expr,
    pub power_time: Expr,
    /// The Jacobians of the forces and of `N_vv`, in the state and in the parameters.
    pub jacobians: Jacobians,
    pub parameter_defaults: Vec<f64>,
}

pub fn derive(spec: &Spec) -> Result<Derived, Diagnostic> {
    let symbols = SymbolTable::new(spec);
    let conv = convert::Converter::new(spec, &symbols)?;
    let kin = kinetic::kinetic_energy(&conv)?;
    let kinem = kinematics::kinematics(&conv)?;
    kinematics::check_constraints(&conv, &kinem)?;
    let projected = maggi::project(&conv, &kin, &kinem)?;
    let equations = reduction::reduce(&conv, &kinem, &projected)?;
    let power = |part: &[Expr]| {
        equations.velocity_indices.iter().fold(Expr::zero(), |acc, &i| {
            acc.add(&Expr::symbol(equations.state[i]).mul(&part[i]))
        })
    };
    let params: Vec<_> = (0..symbols.param_count()).map(|i| symbols.param(i)).collect();
    let jacobians = jacobian::jacobians(&equations, &params);
    let derived = Derived {
        power_dissipative: power(&equations.g_dissipative),
        power_applied: power(&equations.g_applied),
        power_time: power(&equations.f_time),
        jacobians,
        parameter_defaults: spec.parameters.iter().map(|p| p.value).collect(),
        equations,
        symbols,
    };
    nonsingular::check(spec, &derived)?;
    Ok(derived)
}
