//! Emission: a [`Program`](crate::lower::Program) as Rust source through `quote`, formatted
//! with `prettyplease`.
//!
//! The output is deterministic (everything iterates in canonical or index order), straight-line,
//! allocation-free (fixed-size arrays) and self-describing: an `@generated` header names the spec
//! file and the hash of its text.

mod idents;
mod kernel;
mod model;
mod pieces;

pub use idents::camel_case;
pub use model::emit;
pub use pieces::emit_structured;
