//! Test functions and their sign changes between consecutive points.
//!
//! - fold (LP): `t_p`, the parameter component of the unit tangent. It changes sign where the
//!   branch turns back in the parameter, i.e. where `dH/dx` (the Jacobian without the parameter
//!   column) is singular while `[dH/dy; t^T]` is not.
//! - branch point (BP): `det [dH/dy; t^T]` (see [`super::tangent`]), which changes sign where two
//!   branches cross. Its magnitude can over- or underflow for large systems, so it is kept as a
//!   sign and a logarithm; locating it uses `sign exp(log|det| - log|det_0|)`, relative to the
//!   value at the start of the bracket.
//! - the problem's own test functions (user types), e.g. Hopf or stability boundaries.
//!
//! A zero crossing is "the sign at the earlier point is strictly non-zero and the sign at the
//! later one is opposite or zero", so a test that is exactly zero at a point is reported once.

/// The values of every test function at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct TestValues {
    /// `t_p`, the parameter component of the unit tangent: changes sign at a fold.
    pub fold: f64,
    /// The sign of `det [dH/dy; t^T]` (-1, 0 or 1): changes at a branch point.
    pub det_sign: f64,
    /// `ln |det [dH/dy; t^T]|`, kept apart from the sign so that it neither over- nor underflows.
    pub log_abs_det: f64,
    /// The problem's test functions, in the order of
    /// [`test_function_names`](super::ContinuationProblem::test_function_names) (a non-finite
    /// value never counts as a sign change).
    pub user: Vec<f64>,
}

/// Which test function changed sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TestKind {
    /// The fold test `t_p`.
    Fold,
    /// The branch-point test, the sign of the bordered determinant.
    BranchPoint,
    /// The problem's test function of this index.
    User(usize),
}

impl TestValues {
    /// The value of a test as a continuous function, the determinant taken relative to
    /// `reference_log` (`ln |det|` at the bracket start).
    pub fn value(&self, kind: TestKind, reference_log: f64) -> f64 {
        match kind {
            TestKind::Fold => self.fold,
            TestKind::BranchPoint => {
                if self.det_sign == 0.0 {
                    0.0
                } else {
                    self.det_sign * (self.log_abs_det - reference_log).exp()
                }
            }
            TestKind::User(i) => self.user.get(i).copied().unwrap_or(f64::NAN),
        }
    }
}

fn crosses(a: f64, b: f64) -> bool {
    (a > 0.0 && b <= 0.0) || (a < 0.0 && b >= 0.0)
}

/// The tests that change sign from `prev` to `next`.
pub fn crossings(prev: &TestValues, next: &TestValues, folds: bool, branch_points: bool) -> Vec<TestKind> {
    let mut out = Vec::new();
    if folds && crosses(prev.fold, next.fold) {
        out.push(TestKind::Fold);
    }
    if branch_points && crosses(prev.det_sign, next.det_sign) {
        out.push(TestKind::BranchPoint);
    }
    for (i, (a, b)) in prev.user.iter().zip(&next.user).enumerate() {
        if a.is_finite() && b.is_finite() && crosses(*a, *b) {
            out.push(TestKind::User(i));
        }
    }
    out
}
