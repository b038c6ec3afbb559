//! Variational equations on the steps of the state: the monodromy `Phi`, the parameter
//! sensitivity `S`, and the quadrature of `tr J`.
//!
//! Along `x' = f(t, x, p)` the augmented system is
//!
//! ```text
//!     Phi' = J(t, x) Phi,           Phi(t0) = I,     J = df/dx,
//!     S'   = J(t, x) S + df/dp_k,   S(t0)   = 0,
//!     tau' = tr J(t, x),            tau(t0) = 0.
//! ```
//!
//! It is integrated by the same Runge-Kutta formula on the same steps as the state, with the
//! stages of the variational part evaluated at the stage states of the state:
//!
//! ```text
//!     P_i = Phi + h sum_{j<i} a_ij L_j,    L_i = J(t + c_i h, y_i) P_i,    Phi_new = Phi + h sum_i b_i L_i.
//! ```
//!
//! Why this is the exact derivative of the discrete flow. One step is the map
//! `x -> x_new = x + h sum_i b_i k_i(x)` with `y_i = x + h sum_{j<i} a_ij k_j`,
//! `k_i = f(t + c_i h, y_i)`. Differentiating with respect to `x` for a fixed `h`, the chain rule
//! gives `d y_i/dx = I + h sum_j a_ij d k_j/dx` and `d k_i/dx = J(t + c_i h, y_i) d y_i/dx`: these
//! are exactly the recursions for `P_i` and `L_i` above (with `Phi = I`); composing steps
//! multiplies the step derivatives, which the recursion does by starting each step from the
//! current `Phi`. So, for the sequence of steps taken, `Phi` is the Jacobian of the numerical
//! flow map of the state to rounding error, not merely an approximation of the exact
//! monodromy. For that to hold the step sizes must not depend on `Phi`: the error control looks
//! at the state only (and a step rejected for the state is never used for `Phi`). Newton's
//! method on a shooting function built from the same discrete flow therefore converges
//! quadratically. The same argument, with `d k_i/dp = J_i d y_i/dp + df/dp(t + c_i h, y_i)`,
//! makes `S` the exact parameter derivative of the discrete flow.
//!
//! The trace quadrature `tau_new = tau + h sum_i b_i tr J_i` uses the same stages, so that
//! `det Phi(T) ~ exp(tau(T))` (Liouville's formula) checks the whole variational run; the two
//! agree to the accuracy of the integration, not to rounding.
//!
//! The stage Jacobians (and, for `S`, the stage columns `df/dp_k`) are computed with the state
//! stages (by `Model::rhs_and_jacobian`, or `Model::rhs_jacobian_param`, which shares the
//! factorization of `N` among the three); the matrix products are done only for accepted steps.

use super::dop853::combine;
use super::error::NonFiniteQuantity;
use super::tableau::{A, B, STAGES};

/// Buffers and current values of the variational quantities for an `n`-dimensional state.
#[derive(Clone, Debug)]
pub(crate) struct Variations {
    n: usize,
    /// `Phi`, row-major `n x n`.
    pub phi: Vec<f64>,
    phi_new: Vec<f64>,
    /// Stage matrix `P_i` (scratch).
    p: Vec<f64>,
    /// Stage derivatives `L_i`, `l[i * n * n ..]`.
    l: Vec<f64>,
    /// `S = dx/dp`.
    pub s: Vec<f64>,
    s_new: Vec<f64>,
    /// Stage vector `S_i` (scratch).
    sv: Vec<f64>,
    /// Stage derivatives `M_i`, `ms[i * n ..]`.
    ms: Vec<f64>,
    /// `int tr J dt`.
    pub trace: f64,
    trace_new: f64,
}

impl Variations {
    pub fn new(n: usize) -> Self {
        Variations {
            n,
            phi: vec![0.0; n * n],
            phi_new: vec![0.0; n * n],
            p: vec![0.0; n * n],
            l: vec![0.0; STAGES * n * n],
            s: vec![0.0; n],
            s_new: vec![0.0; n],
            sv: vec![0.0; n],
            ms: vec![0.0; STAGES * n],
            trace: 0.0,
            trace_new: 0.0,
        }
    }

    /// `Phi = I`, `S = 0` (its pending value too), `tau = 0`.
    pub fn reset(&mut self) {
        let n = self.n;
        self.phi.fill(0.0);
        for i in 0..n {
            self.phi[i * n + i] = 1.0;
        }
        self.s.fill(0.0);
        self.s_new.fill(0.0);
        self.trace = 0.0;
    }

    /// The variational update of an accepted step of size `h` from `t`, from the stage
    /// Jacobians `jac`, their traces `trace` and, for the sensitivity, the stage columns
    /// `dp = d f/d p_k` of [`super::dop853::Stages`] (`None`: no sensitivity) (evaluated with the stages, sharing the
    /// factorization of `N`). The result is pending until [`Variations::commit`].
    pub fn step(&mut self, h: f64, dp: Option<&[f64]>, jac: &[f64], trace: &[f64]) -> Result<(), NonFiniteQuantity> {
        let n = self.n;
        let nn = n * n;
        for i in 0..STAGES {
            // P_i = Phi + h sum_j a_ij L_j, then L_i = J_i P_i.
            let (done, rest) = self.l.split_at_mut(i * nn);
            combine(&mut self.p, &self.phi, h, &A[i][..i], done, nn);
            matmul(&jac[i * nn..(i + 1) * nn], &self.p, &mut rest[..nn], n);
        }
        // Phi_new = Phi + h sum_i b_i L_i
        combine(&mut self.phi_new, &self.phi, h, &B, &self.l, nn);
        if !self.phi_new.iter().all(|v| v.is_finite()) {
            return Err(NonFiniteQuantity::Variations);
        }
        self.trace_new = self.trace + h * (0..STAGES).map(|i| B[i] * trace[i]).sum::<f64>();
        if let Some(dp) = dp {
            for i in 0..STAGES {
                // S_i = S + h sum_j a_ij M_j
                let (done, rest) = self.ms.split_at_mut(i * n);
                combine(&mut self.sv, &self.s, h, &A[i][..i], done, n);
                // M_i = J_i S_i + df/dp_k(t + c_i h, y_i)
                let ji = &jac[i * nn..(i + 1) * nn];
                for (r, mi) in rest[..n].iter_mut().enumerate() {
                    let row = &ji[r * n..(r + 1) * n];
                    let js: f64 = row.iter().zip(&self.sv).map(|(a, b)| a * b).sum();
                    *mi = js + dp[i * n + r];
                }
            }
            combine(&mut self.s_new, &self.s, h, &B, &self.ms, n);
            if !self.s_new.iter().all(|v| v.is_finite()) {
                return Err(NonFiniteQuantity::Variations);
            }
        }
        Ok(())
    }

    /// Makes the pending step result current (without a sensitivity `S` stays the zero it was
    /// reset to: both buffers hold zeros).
    pub fn commit(&mut self) {
        std::mem::swap(&mut self.phi, &mut self.phi_new);
        std::mem::swap(&mut self.s, &mut self.s_new);
        self.trace = self.trace_new;
    }
}

/// `out = a b` for row-major `n x n` matrices; small sizes get a version of compile-time size
/// (see [`combine`] for why).
#[inline]
fn matmul(a: &[f64], b: &[f64], out: &mut [f64], n: usize) {
    match n {
        1 => matmul_fixed::<1>(a, b, out),
        2 => matmul_fixed::<2>(a, b, out),
        3 => matmul_fixed::<3>(a, b, out),
        4 => matmul_fixed::<4>(a, b, out),
        5 => matmul_fixed::<5>(a, b, out),
        6 => matmul_fixed::<6>(a, b, out),
        _ => matmul_any(a, b, out, n),
    }
}

#[inline]
fn matmul_fixed<const N: usize>(a: &[f64], b: &[f64], out: &mut [f64]) {
    for i in 0..N {
        let mut row = [0.0; N];
        for k in 0..N {
            let aik = a[i * N + k];
            for (o, &bv) in row.iter_mut().zip(&b[k * N..(k + 1) * N]) {
                *o += aik * bv;
            }
        }
        out[i * N..(i + 1) * N].copy_from_slice(&row);
    }
}

/// No `memset`: the first term initialises each row.
fn matmul_any(a: &[f64], b: &[f64], out: &mut [f64], n: usize) {
    for i in 0..n {
        let row = &mut out[i * n..(i + 1) * n];
        let arow = &a[i * n..(i + 1) * n];
        for (k, &aik) in arow.iter().enumerate() {
            let brow = &b[k * n..(k + 1) * n];
            if k == 0 {
                for (o, &bv) in row.iter_mut().zip(brow) {
                    *o = aik * bv;
                }
            } else {
                for (o, &bv) in row.iter_mut().zip(brow) {
                    *o += aik * bv;
                }
            }
        }
    }
}
