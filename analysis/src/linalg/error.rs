//! The error of the dense linear-algebra wrappers.

use std::fmt;

/// Why a dense linear-algebra operation could not give a trustworthy answer.
///
/// faer's own error types (its eigenvalue solver reports `EvdError::NoConvergence`, which is not
/// a `std::error::Error`) are mapped here, so that every failure of this crate has a message.
#[derive(Clone, Debug, PartialEq)]
pub enum LinalgError {
    /// A slice does not have the length the stated dimensions require.
    Dimension {
        /// What was checked: a matrix, a vector, an index.
        what: &'static str,
        /// The length (or bound) the dimensions require.
        expected: usize,
        /// The length (or index) given.
        found: usize,
    },
    /// An input contains NaN or an infinity (faer would propagate or loop on it).
    NonFinite {
        /// The input that does.
        what: &'static str,
    },
    /// The matrix is singular to working precision: its estimated reciprocal 1-norm condition
    /// number is below machine epsilon (exactly 0 when a pivot vanished).
    Singular {
        /// The estimated reciprocal condition number.
        rcond: f64,
    },
    /// A vector that must span a direction is zero.
    ZeroVector {
        /// The vector that is zero.
        what: &'static str,
    },
    /// The iterative eigenvalue solver (QR algorithm) did not converge.
    NoConvergence {
        /// The computation: eigenvalues alone, or with eigenvectors.
        what: &'static str,
    },
}

impl fmt::Display for LinalgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinalgError::Dimension { what, expected, found } => {
                write!(f, "{what}: expected {expected} entries, found {found}")
            }
            LinalgError::NonFinite { what } => write!(f, "{what} contains NaN or infinite entries"),
            LinalgError::Singular { rcond } => write!(
                f,
                "matrix singular to working precision (reciprocal condition number {rcond:.2e}); \
                 the point is degenerate (a fold or branch point?) or the problem is ill-posed"
            ),
            LinalgError::ZeroVector { what } => write!(f, "{what} is the zero vector"),
            LinalgError::NoConvergence { what } => {
                write!(
                    f,
                    "{what}: the eigenvalue iteration did not converge (badly scaled or non-finite matrix?)"
                )
            }
        }
    }
}

impl std::error::Error for LinalgError {}

/// Check that `a` holds `expected` entries.
pub fn check_len(what: &'static str, a: &[f64], expected: usize) -> Result<(), LinalgError> {
    if a.len() == expected {
        Ok(())
    } else {
        Err(LinalgError::Dimension {
            what,
            expected,
            found: a.len(),
        })
    }
}

/// Check that every entry of `a` is finite.
pub fn check_finite(what: &'static str, a: &[f64]) -> Result<(), LinalgError> {
    if a.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(LinalgError::NonFinite { what })
    }
}
