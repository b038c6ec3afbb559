//! Errors of the symbolic layer.
//!
//! Every operation that is not total on exact expressions (a negative power of an exact zero, the
//! logarithm of a non-positive constant, an even root of a negative constant, an exponent that is
//! not a rational constant) reports a [`SymbolicError`] instead of panicking, and so does every
//! fallible operation run in a scope whose [`super::budget`] is exhausted.

use std::fmt;

use super::budget::{self, Exceeded};

/// Why a symbolic operation has no exact result.
#[derive(Clone, Debug, PartialEq)]
pub enum SymbolicError {
    /// Division by an exact zero, or a negative power of one.
    DivisionByZero,
    /// `pow` with an exponent that is not a constant rational number.
    NonRationalExponent,
    /// `ln` of an exact zero or of a negative constant.
    LogOfNonPositive,
    /// An even root (sqrt, fourth root, ...) of a negative constant: not a real number.
    FractionalPowerOfNegative,
    /// An exponent outside the range the representation stores (monomial exponents are `i32`).
    ExponentOverflow,
    /// The budget of the current scope is exhausted (see [`super::budget`]).
    TooLarge(Exceeded),
}

impl fmt::Display for SymbolicError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let SymbolicError::TooLarge(x) = self {
            return write!(f, "the expression {x}");
        }
        let msg = match self {
            SymbolicError::DivisionByZero => "division by an exact zero",
            SymbolicError::NonRationalExponent => "exponent is not a constant rational number",
            SymbolicError::LogOfNonPositive => "logarithm of zero or of a negative constant",
            SymbolicError::FractionalPowerOfNegative => "even root of a negative constant",
            SymbolicError::ExponentOverflow => "exponent out of the representable range",
            SymbolicError::TooLarge(_) => "",
        };
        f.write_str(msg)
    }
}

impl std::error::Error for SymbolicError {}

/// The first error met by a lenient (total) internal operation.
///
/// The arithmetic core is total: where an exact result does not exist it keeps a visible marker
/// (for instance the atom `0^-1`) and records why here. Public fallible operations turn a recorded
/// error into `Err`; total ones (`mul`, `subs`) ignore it.
pub(crate) type Flag = Option<SymbolicError>;

/// Records `e` unless an earlier error is already recorded (the first cause is the useful one).
pub(crate) fn raise(flag: &mut Flag, e: SymbolicError) {
    if flag.is_none() {
        *flag = Some(e);
    }
}

/// Turns a lenient result into a `Result` according to the recorded flag. An exhausted budget
/// comes first: after it, the value is a placeholder and any other recorded error may be an
/// artefact of placeholders.
pub(crate) fn checked<T>(value: T, flag: Flag) -> Result<T, SymbolicError> {
    budget::check().map_err(SymbolicError::TooLarge)?;
    match flag {
        Some(e) => Err(e),
        None => Ok(value),
    }
}
