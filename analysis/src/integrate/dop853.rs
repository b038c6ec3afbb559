//! One trial step of DOP853 and its error estimate.
//!
//! Given `k_0 = f(t, x)`, the eleven further stages of [`super::tableau`] give the eighth-order
//! solution `x_new = x + h sum_i b_i k_i`. The local error is estimated as in `dop853.f`: with
//! `sk_r = atol + rtol max(|x_r|, |x_new,r|)`,
//!
//! ```text
//!     err5 = sum_r (sum_i er_i k_i,r / sk_r)^2          (8th minus 5th order, over h)
//!     err3 = sum_r (sum_i (b_i - bhh_i) k_i,r / sk_r)^2  (8th minus 3rd order, over h)
//!     err  = |h| err5 / sqrt(n (err5 + 0.01 err3))
//! ```
//!
//! For small `h`, `err5 ~ h^10` and `err3 ~ h^6`, so `err ~ h^9`: the estimate behaves like the
//! local error of an eighth-order method, while the fifth-order difference alone would
//! overestimate it grossly. A step is acceptable when `err <= 1`. Only the state enters the
//! estimate; the variational equations ride along on the same steps (see
//! [`super::variational`]).
//!
//! With variations the stages are evaluated by `Model::rhs_and_jacobian`, which stores the stage
//! Jacobians `J_i = J(t + c_i h, y_i)` (and their traces) for the variational update.

use super::error::NonFiniteQuantity;
use super::options::{Stats, Tolerances};
use super::tableau::{A, B, BHH, C, ER, FSAL, STAGES, STAGES_DENSE};
use sleigh_generated::Model;

/// `b - bhh`: the weights of the eighth-minus-third-order difference.
const E3: [f64; STAGES] = {
    let mut e = [0.0; STAGES];
    let mut i = 0;
    while i < STAGES {
        e[i] = B[i] - BHH[i];
        i += 1;
    }
    e
};

/// Storage of the stages of one step for an `n`-dimensional state.
#[derive(Clone, Debug)]
pub(crate) struct Stages {
    pub n: usize,
    /// Stage derivatives, `k[i * n + r]`, `i < 16`: 12 stages, the FSAL stage, 3 dense stages.
    pub k: Vec<f64>,
    /// Stage states `y_i` of the 12 stages (`y_0 = x`), `ys[i * n + r]`.
    pub ys: Vec<f64>,
    /// Stage Jacobians `J_i` of the 12 stages and the FSAL stage, row-major, `jac[i * n * n ..]`.
    /// Filled only when Jacobians are requested.
    pub jac: Vec<f64>,
    /// Traces of the stage Jacobians.
    pub trace: [f64; STAGES + 1],
    /// With Jacobians: the parameter whose column `d f/d p` is evaluated with every stage
    /// (the sensitivity equations), into `dp[i * n ..]` for the 12 stages and the FSAL stage.
    pub param: Option<usize>,
    pub dp: Vec<f64>,
}

/// `out = x + h sum_j coeffs_j k_j`, with `k_j = k[j * n .. (j + 1) * n]`.
///
/// The sum is formed first and added to `x` last, as `dop853.f` does: adding each term to `x`
/// would round every term at the scale of `x`. Zeros of the tableau are skipped. The vector
/// lengths of mechanical models are small (states of 1 to 8 components, monodromy matrices of
/// their squares), where loops of run-time length cost more in overhead than in arithmetic, so
/// those lengths are dispatched to a version of compile-time length that keeps the sum in
/// registers.
#[inline]
pub(crate) fn combine(out: &mut [f64], x: &[f64], h: f64, coeffs: &[f64], k: &[f64], n: usize) {
    match n {
        1 => combine_fixed::<1>(out, x, h, coeffs, k),
        2 => combine_fixed::<2>(out, x, h, coeffs, k),
        3 => combine_fixed::<3>(out, x, h, coeffs, k),
        4 => combine_fixed::<4>(out, x, h, coeffs, k),
        5 => combine_fixed::<5>(out, x, h, coeffs, k),
        6 => combine_fixed::<6>(out, x, h, coeffs, k),
        7 => combine_fixed::<7>(out, x, h, coeffs, k),
        8 => combine_fixed::<8>(out, x, h, coeffs, k),
        9 => combine_fixed::<9>(out, x, h, coeffs, k),
        16 => combine_fixed::<16>(out, x, h, coeffs, k),
        25 => combine_fixed::<25>(out, x, h, coeffs, k),
        36 => combine_fixed::<36>(out, x, h, coeffs, k),
        _ => combine_any(out, x, h, coeffs, k, n),
    }
}

#[inline]
fn combine_fixed<const N: usize>(out: &mut [f64], x: &[f64], h: f64, coeffs: &[f64], k: &[f64]) {
    let mut acc = [0.0; N];
    for (j, &a) in coeffs.iter().enumerate() {
        if a == 0.0 {
            continue;
        }
        // Starting from zero, the first term is exact: the same sum as `combine_any`.
        for (s, &kv) in acc.iter_mut().zip(&k[j * N..(j + 1) * N]) {
            *s += a * kv;
        }
    }
    for ((o, &xv), &s) in out[..N].iter_mut().zip(&x[..N]).zip(&acc) {
        *o = xv + h * s;
    }
}

fn combine_any(out: &mut [f64], x: &[f64], h: f64, coeffs: &[f64], k: &[f64], n: usize) {
    let mut started = false;
    // Explicit slicing rather than `chunks_exact(n)`, whose length computation is an integer
    // division per call; no `memset`/`memcpy` calls either.
    for (j, &a) in coeffs.iter().enumerate() {
        if a == 0.0 {
            continue;
        }
        let kj = &k[j * n..(j + 1) * n];
        if started {
            for (o, &kv) in out.iter_mut().zip(kj) {
                *o += a * kv;
            }
        } else {
            for (o, &kv) in out.iter_mut().zip(kj) {
                *o = a * kv;
            }
            started = true;
        }
    }
    if started {
        for (o, &xv) in out.iter_mut().zip(x) {
            *o = xv + h * *o;
        }
    } else {
        out.copy_from_slice(x);
    }
}

#[inline]
fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Where [`eval`] writes the Jacobian `J` (row-major) and, optionally, the column `d f/d p` of
/// one parameter.
type JacobianOut<'a> = (&'a mut [f64], Option<(usize, &'a mut [f64])>);

/// Evaluates `k = f(t, y)`, and with `jac` also the Jacobian there (and with `dp = (p, out)`
/// the column `d f/d p` into `out`); returns the Jacobian's trace (0 without).
#[inline]
fn eval<M: Model + ?Sized>(
    m: &M,
    t: f64,
    y: &[f64],
    k: &mut [f64],
    jac: Option<JacobianOut<'_>>,
    stats: &mut Stats,
) -> Result<f64, NonFiniteQuantity> {
    let n = y.len();
    stats.rhs_evals += 1;
    let mut trace = 0.0;
    match jac {
        Some((jac, dp)) => {
            match dp {
                Some((p, out)) => {
                    m.rhs_jacobian_param(t, y, p, k, jac, out);
                    stats.param_derivative_evals += 1;
                    if !all_finite(out) {
                        return Err(NonFiniteQuantity::ParamJacobian);
                    }
                }
                None => m.rhs_and_jacobian(t, y, k, jac),
            }
            stats.jacobian_evals += 1;
            if !all_finite(jac) {
                return Err(NonFiniteQuantity::Jacobian);
            }
            for r in 0..n {
                trace += jac[r * n + r];
            }
        }
        None => m.rhs(t, y, k),
    }
    if all_finite(k) {
        Ok(trace)
    } else {
        Err(NonFiniteQuantity::Rhs)
    }
}

impl Stages {
    pub fn new(n: usize) -> Self {
        Stages {
            n,
            k: vec![0.0; STAGES_DENSE * n],
            ys: vec![0.0; STAGES * n],
            jac: vec![0.0; (STAGES + 1) * n * n],
            trace: [0.0; STAGES + 1],
            param: None,
            dp: vec![0.0; (STAGES + 1) * n],
        }
    }

    /// Evaluates stage `i` at `(t, y)` into `k_i` (and `J_i` when `with_jac`).
    fn eval_stage<M: Model + ?Sized>(
        &mut self,
        m: &M,
        i: usize,
        t: f64,
        y: &[f64],
        with_jac: bool,
        stats: &mut Stats,
    ) -> Result<(), NonFiniteQuantity> {
        let n = self.n;
        let nn = n * n;
        let k = &mut self.k[i * n..(i + 1) * n];
        let param = self.param;
        let jac = with_jac.then(|| {
            let dp = param.map(|p| (p, &mut self.dp[i * n..(i + 1) * n]));
            (&mut self.jac[i * nn..(i + 1) * nn], dp)
        });
        self.trace[i] = eval(m, t, y, k, jac, stats)?;
        Ok(())
    }

    /// Evaluates the first stage `k_0 = f(t, x)` (and `J_0`) at the start of an integration.
    pub fn first<M: Model + ?Sized>(
        &mut self,
        m: &M,
        t: f64,
        x: &[f64],
        with_jac: bool,
        stats: &mut Stats,
    ) -> Result<(), NonFiniteQuantity> {
        self.eval_stage(m, 0, t, x, with_jac, stats)
    }

    /// Stages 1..11 of a step of size `h` from `(t, x)` (stage 0 must hold `f(t, x)`), and the
    /// eighth-order solution into `x_new`.
    #[allow(clippy::too_many_arguments)]
    pub fn trial<M: Model + ?Sized>(
        &mut self,
        m: &M,
        t: f64,
        h: f64,
        x: &[f64],
        x_new: &mut [f64],
        with_jac: bool,
        stats: &mut Stats,
    ) -> Result<(), NonFiniteQuantity> {
        let n = self.n;
        let nn = n * n;
        self.ys[..n].copy_from_slice(x);
        for i in 1..STAGES {
            // Stages 0..i are complete; stage i is written next to them.
            let (done, rest) = self.k.split_at_mut(i * n);
            let y = &mut self.ys[i * n..(i + 1) * n];
            combine(y, x, h, &A[i][..i], done, n);
            if !all_finite(y) {
                return Err(NonFiniteQuantity::Rhs);
            }
            let param = self.param;
            let jac = with_jac.then(|| {
                let dp = param.map(|p| (p, &mut self.dp[i * n..(i + 1) * n]));
                (&mut self.jac[i * nn..(i + 1) * nn], dp)
            });
            self.trace[i] = eval(m, t + C[i] * h, y, &mut rest[..n], jac, stats)?;
        }
        combine(x_new, x, h, &B, &self.k, n);
        if all_finite(x_new) {
            Ok(())
        } else {
            Err(NonFiniteQuantity::Rhs)
        }
    }

    /// The FSAL stage `f(t_new, x_new)` (and its Jacobian), the first stage of the next step.
    pub fn fsal<M: Model + ?Sized>(
        &mut self,
        m: &M,
        t_new: f64,
        x_new: &[f64],
        with_jac: bool,
        stats: &mut Stats,
    ) -> Result<(), NonFiniteQuantity> {
        self.eval_stage(m, FSAL, t_new, x_new, with_jac, stats)
    }

    /// Makes the FSAL stage the first stage of the next step.
    pub fn shift_fsal(&mut self, with_jac: bool) {
        let n = self.n;
        self.k.copy_within(FSAL * n..(FSAL + 1) * n, 0);
        if with_jac {
            let nn = n * n;
            self.jac.copy_within(FSAL * nn..(FSAL + 1) * nn, 0);
            self.trace[0] = self.trace[FSAL];
            if self.param.is_some() {
                self.dp.copy_within(FSAL * n..(FSAL + 1) * n, 0);
            }
        }
    }

    /// The DOP853 error norm of the last trial step (see the module doc); `+inf` when the
    /// estimate itself overflows, so that the step is rejected with the largest reduction.
    pub fn error_norm(&self, x: &[f64], x_new: &[f64], h: f64, tol: &Tolerances) -> f64 {
        let n = self.n;
        if n == 0 {
            return 0.0;
        }
        let mut err5 = 0.0;
        let mut err3 = 0.0;
        for r in 0..n {
            // A zero scale (pure relative tolerance on a zero component) would divide by zero;
            // the smallest positive scale demands an exact result instead.
            let sk = (tol.atol + tol.rtol * x[r].abs().max(x_new[r].abs())).max(f64::MIN_POSITIVE);
            let mut e5 = 0.0;
            let mut e3 = 0.0;
            for i in 0..STAGES {
                let kv = self.k[i * n + r];
                e5 += ER[i] * kv;
                e3 += E3[i] * kv;
            }
            err5 += (e5 / sk) * (e5 / sk);
            err3 += (e3 / sk) * (e3 / sk);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt();
        if err.is_nan() { f64::INFINITY } else { err }
    }
}
