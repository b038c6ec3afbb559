//! `codegen`: a sleigh model spec to reduced equations, to Rust or to an interpreter.
//!
//! Three layers, each usable alone:
//! - [`symbolic`]: canonical expressions (polynomials over kernels in Fourier form), exact
//!   rational coefficients, differentiation, substitution;
//! - [`mechanics`]: kinetic energy, Maggi's projection, symmetry reduction, energy and power, with
//!   every check of the spec contract;
//! - [`lower`], [`emit`] and [`interpret`](mod@interpret): straight-line kernels, their Rust
//!   source, and their direct evaluation.
//!
//! A build script generates compiled models with [`Config`]:
//!
//! ```no_run
//! // In a build.rs:
//! codegen::Config::new().compile_specs(&["models/two_link_sleigh.toml"]).unwrap();
//! ```

pub mod config;
pub mod emit;
pub mod interpret;
pub mod lower;
pub mod mechanics;
pub mod strategy;
pub mod structured;
pub mod symbolic;

pub use config::{Config, Error};
pub use interpret::Interpreted;
pub use lower::{Program, StructuredProgram};
pub use strategy::Strategy;

use model_spec::{Diagnostic, Spec};
use sleigh_generated::{Locomotion, ModelInfo, Symmetry};
use std::sync::Arc;

/// Why [`generate`] produced no Rust source.
#[derive(Debug)]
pub enum GenerateError {
    /// The spec breaks the contract of the mechanics (a mass matrix that is not symmetric,
    /// kinematics that violate a constraint, an expression too large, ...), located in the spec.
    Spec(Diagnostic),
    /// The emitted tokens did not form a Rust file: a bug in the emitter.
    Emit(String),
}

impl std::fmt::Display for GenerateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GenerateError::Spec(d) => write!(f, "{d}"),
            GenerateError::Emit(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for GenerateError {}

/// FNV-1a (64 bit) of the spec text, in hex: names the exact source of generated code.
pub fn hash(text: &str) -> String {
    let h = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{h:016x}")
}

pub(crate) fn emit_type_name(name: &str) -> String {
    emit::camel_case(name)
}

/// Derives and lowers a spec in the expanded form: the common input of emission and
/// interpretation.
pub fn program(spec: &Spec) -> Result<Program, Diagnostic> {
    let derived = mechanics::derive(spec)?;
    let symmetry = derived.symmetry.as_ref().map(|s| Symmetry {
        name: s.name.clone(),
        matrix: s.matrix.iter().flatten().map(symbolic::rational::to_f64).collect(),
        time_shift: s.time_shift,
    });
    let info = model_info(spec, derived.equations.velocity_indices.clone(), symmetry);
    Ok(lower::lower(&derived, info))
}

/// The description of `spec`'s model, whose quasi-velocities sit at `velocity_indices`.
pub(crate) fn model_info(spec: &Spec, velocity_indices: Vec<usize>, symmetry: Option<Symmetry>) -> ModelInfo {
    let red = &spec.reduction;
    let roles = &spec.locomotion;
    let state_names = red
        .state
        .iter()
        .map(|(e, _)| match e {
            model_spec::StateEntry::Velocity(i) => red.velocities[*i].name.clone(),
            model_spec::StateEntry::Shape(i) => red.shape[*i].name.clone(),
        })
        .collect();
    ModelInfo {
        name: spec.name.clone(),
        description: spec.description.clone(),
        state_names,
        velocity_indices,
        parameter_names: spec.parameters.iter().map(|p| p.name.clone()).collect(),
        parameter_defaults: spec.parameters.iter().map(|p| p.value).collect(),
        parameter_docs: spec.parameters.iter().map(|p| p.doc.clone()).collect(),
        group_names: red
            .group
            .iter()
            .map(|(i, _)| spec.coordinates[*i].name.clone())
            .collect(),
        output_names: spec.outputs.iter().map(|o| o.name.clone()).collect(),
        constraint_names: spec.constraints.iter().map(|c| c.name.clone()).collect(),
        forcing_frequency: spec.forcing_frequency.as_ref().map(|p| p.name.clone()),
        locomotion: Locomotion {
            heading_rate: roles.heading_rate.as_ref().map(|n| n.name.clone()),
            heading: roles.heading.as_ref().map(|n| n.name.clone()),
            position: roles.position.as_ref().map(|p| p.clone().map(|n| n.name)),
        },
        spec_hash: hash(&spec.source),
        symmetry,
    }
}

/// A spec derived and lowered in the form a [`Strategy`] chose.
pub enum Chosen {
    /// Every entry of `N`, `g` and their derivatives written out.
    Expanded(Box<Program>),
    /// The spec's pieces, assembled at run time.
    Structured(Arc<StructuredProgram>),
}

/// The program of `spec` in the form `strategy` chooses (see [`Strategy`]).
pub fn choose(spec: &Spec, strategy: Strategy) -> Result<Chosen, Diagnostic> {
    use mechanics::Refusal;
    let structured = match strategy {
        Strategy::Expanded => return Ok(Chosen::Expanded(Box::new(program(spec)?))),
        Strategy::Automatic if !strategy::prefers_structured(spec) => {
            return Ok(Chosen::Expanded(Box::new(program(spec)?)));
        }
        Strategy::Automatic | Strategy::Structured => structured::program(spec),
    };
    match structured {
        Ok(p) => Ok(Chosen::Structured(p)),
        Err(Refusal::Spec(d)) => Err(d),
        Err(Refusal::Unsupported(_)) if strategy == Strategy::Automatic => {
            Ok(Chosen::Expanded(Box::new(program(spec)?)))
        }
        Err(Refusal::Unsupported(why)) => Err(spec.diagnostic(
            mechanics::kinetic_span(spec),
            format!("the structured strategy cannot generate this spec: {why}"),
            Some("generate it with the expanded strategy (`--strategy expanded`, or `automatic`)".into()),
        )),
    }
}

/// The generated Rust module for a spec, formatted; the header names `spec.file`.
pub fn generate(spec: &Spec) -> Result<String, GenerateError> {
    generate_named(spec, &spec.file)
}

/// As [`generate`], naming the spec as `shown` in the header.
pub fn generate_named(spec: &Spec, shown: &str) -> Result<String, GenerateError> {
    generate_with(spec, shown, Strategy::Automatic)
}

/// As [`generate_named`], in the form `strategy` chooses.
pub fn generate_with(spec: &Spec, shown: &str, strategy: Strategy) -> Result<String, GenerateError> {
    match choose(spec, strategy).map_err(GenerateError::Spec)? {
        Chosen::Expanded(program) => emit::emit(&program, shown),
        Chosen::Structured(program) => emit::emit_structured(&program, shown),
    }
    .map_err(GenerateError::Emit)
}

/// An interpreted model for a spec read at run time, in the form the automatic strategy
/// chooses (the form its compiled twin has).
pub fn interpret(spec: &Spec) -> Result<Interpreted, Diagnostic> {
    interpret_with(spec, Strategy::Automatic)
}

/// An interpreted model for a spec, in the form `strategy` chooses.
pub fn interpret_with(spec: &Spec, strategy: Strategy) -> Result<Interpreted, Diagnostic> {
    Ok(match choose(spec, strategy)? {
        Chosen::Expanded(program) => Interpreted::new(Arc::new(*program)),
        Chosen::Structured(program) => Interpreted::structured(program),
    })
}
