//! The sleigh model spec: a declarative TOML description of a constrained mechanical system,
//! read into a checked [`Spec`].
//!
//! This crate owns the schema (every section of `spec-format.md`, nothing silently ignored),
//! the expression language (exact rational numbers, `^` at mathematical precedence, the
//! functions sin cos tan exp ln sqrt in call and method form), name resolution with per-place
//! rules on which kinds of names may appear, and diagnostics that carry file, line and column.
//! It does no mechanics: symmetry of the mass matrix, quadratic energies, W S = 0 and the like
//! are checked by later stages, which report through [`Spec::diagnostic`].
//!
//! ```
//! use model_spec::{parse_expression, Spec};
//!
//! let e = parse_expression("-x^2").unwrap();
//! assert_eq!(e.to_string(), "-x^2");
//!
//! let err = Spec::parse("m.toml", "[model]\nname = \"Bad Name\"\n").unwrap_err();
//! assert_eq!((err.line, err.column), (2, 9));
//! assert!(err.to_string().starts_with("m.toml:2:9: model name `Bad Name` is not snake_case"));
//! ```

mod ast;
mod diagnostic;
mod lexer;
mod number;
mod parser;
mod print;
mod resolve;
mod schema;
mod span;
mod spec;
mod suggest;

pub use ast::{BinOp, Expr, ExprKind, Func, Name, RawExpr, RawKind};
pub use diagnostic::Diagnostic;
pub use num_rational::BigRational;
pub use parser::{ExprError, MAX_DEPTH, MAX_NESTING, MAX_TERMS, parse_expression};
pub use span::Span;
pub use spec::{
    Body, Constraint, ConstraintForm, Definition, Force, Kinetic, Locomotion, Named, Output, Parameter, Reduction,
    Shape, Spec, StateEntry, Symmetry,
};
