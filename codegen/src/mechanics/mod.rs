//! Mechanics: from a validated spec to the reduced equations `N(xi) xi' = g(xi) + f(t, xi)`.
//!
//! The road: kinetic energy (mass matrix, expression or bodies) -> kinematics `q_dot = S nu` and
//! the constraint check `W S = 0` -> Maggi's projection -> symmetry reduction -> energy and power
//! -> the Jacobians of the forces and of `N`.
//! Every check of the spec contract that needs algebra happens here, with a located diagnostic:
//! symmetric mass matrix, quadratic `T` and `R`, linear constraints and kinematics, `W S = 0`,
//! kinematics that span exactly the velocities the constraints allow, solvable shape variables,
//! group coordinates that drop out, `N` nonsingular at the parameter defaults, and a declared
//! discrete symmetry that the equations have (the module `symmetry`). Each identity
//! is decided exactly where the algebra allows and otherwise numerically, and refused only with
//! a witness (the module `identity`).
//!
//! The whole derivation runs under a size [`Budget`] (see [`crate::symbolic::budget`]): a spec
//! whose expressions, equations or Jacobians would grow beyond it gets a located "expression too
//! large" diagnostic instead of unbounded time and memory (the module `too_large` says where each excess
//! is blamed).

mod convert;
mod freedom;
mod identity;
mod jacobian;
mod kinematics;
mod kinetic;
mod maggi;
mod multipliers;
mod nonsingular;
mod pieces;
mod reduction;
mod symbols;
mod symmetry;
mod too_large;

pub use jacobian::Jacobians;
pub use multipliers::Multipliers;
pub use nonsingular::not_positive_definite;
pub use pieces::{DerivedPieces, Refusal, check_assembled, derive_pieces};
pub use reduction::ReducedEquations;
pub use symbols::SymbolTable;
pub use symmetry::ProvedSymmetry;

use crate::symbolic::Expr;
use crate::symbolic::budget::{self, Budget};
use model_spec::{Diagnostic, Kinetic, Span, Spec};
use too_large::{Reporter, Subject};

/// The derived model: reduced equations plus everything needed to emit or interpret them.
pub struct Derived {
    /// The symbols every expression below is written in, with their names.
    pub symbols: SymbolTable,
    /// `N`, the force parts, the energy, the reconstruction and the outputs in the reduced state.
    pub equations: ReducedEquations,
    /// The power of the dissipative forces, `sum over velocity states a of xi_a g_dis_a`,
    /// including the dissipative terms that moving constraints send to `f`.
    pub power_dissipative: Expr,
    /// The power of the autonomous applied forces, `sum_a xi_a g_app_a`.
    pub power_applied: Expr,
    /// The power of the time-dependent applied forces: `sum_a xi_a f_a` without the terms of
    /// `f` that moving constraints bring, which are no work of an applied force (their work is
    /// the drift power of [`ReducedEquations::drift_power`]).
    pub power_time: Expr,
    /// The Jacobians of the forces and of `N_vv`, in the state and in the parameters.
    pub jacobians: Jacobians,
    /// The spec's parameter values, in parameter order: where the numerical checks (such as
    /// `N` nonsingular) are made.
    pub parameter_defaults: Vec<f64>,
    /// The declared discrete symmetry, proved on the equations (the module `symmetry`).
    pub symmetry: Option<ProvedSymmetry>,
}

/// Derives the reduced equations and their Jacobians under the default [`Budget`].
pub fn derive(spec: &Spec) -> Result<Derived, Diagnostic> {
    derive_within(spec, Budget::DEFAULT)
}

/// Derives under `budget`: an excess is a located "expression too large" diagnostic.
pub fn derive_within(spec: &Spec, limits: Budget) -> Result<Derived, Diagnostic> {
    let reporter = Reporter::default();
    let outcome = budget::within(limits, || steps(spec, limits, &reporter));
    match outcome {
        Ok(result) => result,
        // Every step ends at a checkpoint, so a report exists; the fallback only keeps this total.
        Err(x) => Err(reporter.take().unwrap_or_else(|| {
            too_large::diagnostic(
                spec,
                kinetic_span(spec),
                Subject::Derived("the equations of motion derived from this kinetic energy"),
                x,
            )
        })),
    }
}

fn steps(spec: &Spec, limits: Budget, reporter: &Reporter) -> Result<Derived, Diagnostic> {
    let symbols = SymbolTable::new(spec);
    let conv = convert::Converter::new(spec, &symbols, reporter, limits)?;
    let kin = kinetic::kinetic_energy(&conv)?;
    let kinem = kinematics::kinematics(&conv)?;
    let constraint_rows = kinematics::check_constraints(&conv, &kinem)?;
    freedom::check(&conv, &kinem, &constraint_rows)?;
    let projected = maggi::project(&conv, &kin, &kinem, &constraint_rows)?;
    let equations = reduction::reduce(&conv, &kinem, &projected)?;
    let symmetry = symmetry::prove(&conv, &equations)?;
    let power = |part: &[Expr]| {
        equations.velocity_indices.iter().fold(Expr::zero(), |acc, &i| {
            acc.add(&Expr::symbol(equations.state[i]).mul(&part[i]))
        })
    };
    // The work of the forces as the spec gives them: the dissipative terms that moving
    // constraints sent to f count as dissipation, and the conservative ones are no work at all
    // (the constraint forces' work is the drift power).
    let timed_dissipation = power(&equations.timed_dissipative);
    let power_dissipative = power(&equations.g_dissipative).add(&timed_dissipation);
    let power_applied = power(&equations.g_applied);
    let power_time = power(&equations.f_time)
        .sub(&power(&equations.timed_conservative))
        .sub(&timed_dissipation);
    conv.fits(
        kinetic_span(spec),
        Subject::Derived("the power of the forces derived from this kinetic energy"),
    )?;
    let jacobians = jacobian::jacobians(&conv, &equations)?;
    let derived = Derived {
        power_dissipative,
        power_applied,
        power_time,
        jacobians,
        parameter_defaults: spec.parameters.iter().map(|p| p.value).collect(),
        symmetry,
        equations,
        symbols,
    };
    nonsingular::check(spec, &derived)?;
    Ok(derived)
}

/// Where the kinetic energy is given: the origin of the equations of motion, blamed for what
/// grows in them when no single other item is to blame.
pub(crate) fn kinetic_span(spec: &Spec) -> Span {
    match &spec.kinetic {
        Kinetic::MassMatrix { span, .. } => *span,
        Kinetic::Expression(e) => e.span,
        Kinetic::Bodies(b) => b.first().map(|b| b.span).unwrap_or_default(),
    }
}
