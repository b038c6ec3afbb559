//! Dense linear algebra for the analysis (systems of a few to a few hundred unknowns): thin,
//! checked wrappers over faer on row-major slices, the layout of the [`sleigh_generated::Model`]
//! contract.
//!
//! - [`dense`]: products, transposes, dot products and norms on row-major slices, the one copy
//!   of each for the crate.
//! - [`lu`](Lu): `P A = L U` with partial pivoting, a Hager-Higham estimate of the reciprocal
//!   condition number, and the determinant as sign and logarithm; singular systems are refused
//!   with the estimate rather than solved into garbage. Up to 8 x 8 (Newton and bordered
//!   systems) on the stack by our own elimination, faer's blocked routine above.
//! - [`eigen`](fn@eigen): eigenvalues (and unit right eigenvectors) of a real matrix by the real Schur
//!   form, sorted deterministically (decreasing real part, then decreasing imaginary part).
//! - [`francis`]: eigenvalues alone of small matrices (up to 12 x 12) by Hessenberg reduction
//!   and the Francis double-shift iteration on the stack, several times faster than the general
//!   routine at these sizes.
//! - [`householder`](null_space_of_row): orthonormal bases of `ker v^T` and `span v` for one row `v^T` (one
//!   reflector), used to restrict Jacobians to an energy level.
//! - [`qr`](qr_square): `Q` and the diagonal of `R` of a square matrix by Householder QR, used to
//!   re-orthonormalise tangent vectors for Lyapunov exponents.
//! - [`kernel`](kernel_of_wide): an orthonormal kernel basis of a wide matrix from the QR decomposition of its
//!   transpose, used for the first tangent of a continuation.
//!
//! Every input is checked for size and finiteness (faer asserts on sizes, and iterates on NaN),
//! and every faer failure is mapped to [`LinalgError`], which implements `std::error::Error`.

pub mod dense;
mod eigen;
pub(crate) mod error;
pub mod francis;
mod householder;
mod kernel;
mod lu;
mod qr;

/// A complex number (faer's `c64`, num-complex's `Complex<f64>`): eigenvalues, Floquet
/// multipliers, eigenvectors and normal-form coefficients across the crate.
pub use faer::c64;

/// Complex values as `[re, im]` pairs, the layout of the JSON of the command line and of the
/// Python results.
pub fn pairs(values: &[c64]) -> Vec<[f64; 2]> {
    values.iter().map(|c| [c.re, c.im]).collect()
}

pub use eigen::{EigenDecomposition, eigen, eigen_order, eigenvalues};
pub use error::LinalgError;
pub use householder::{RowComplement, null_space_of_row};
pub use kernel::kernel_of_wide;
pub use lu::{Lu, LuReport, SINGULAR_RCOND, solve};
pub use qr::qr_square;
