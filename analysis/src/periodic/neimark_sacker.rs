//! The minimally augmented system of a Neimark-Sacker point (NS) of forced periodic orbits.
//!
//! At an NS point the monodromy `Phi` has a pair of multipliers `e^(+-i theta)` on the unit
//! circle. With `kappa = cos theta` both are roots of `mu^2 - 2 kappa mu + 1`, so
//!
//! ```text
//!     A(y, kappa) = Phi(y)^2 - 2 kappa Phi(y) + I
//! ```
//!
//! has a two-dimensional kernel there (the real invariant plane of the pair). Bordering it with
//! two `n x 2` matrices `B`, `C` (spanning, near the point, the left and right invariant planes)
//!
//! ```text
//!     [ A    B ] [ V ]   [ 0  ]
//!     [ C^T  0 ] [ G ] = [ I2 ]
//! ```
//!
//! gives a 2 x 2 matrix `G(y, kappa)` that vanishes exactly where `A` has rank `n - 2`
//! (Govaerts, Kuznetsov: the defining system of NS of maps; as in MatCont's `NS` of fixed
//! points of maps). Two of its entries, with `H(y) = P(x; p) - x = 0`, make a square system of
//! `n + 2` equations in `(x, p, kappa)`; Newton on it converges quadratically to the NS point,
//! whatever other multipliers are near the unit circle (a real one at `-1` does not make `A`
//! singular: `1 + 2 kappa + 1 = 0` only for `kappa = -1`, the degenerate pair).
//!
//! Which two entries: of the six pairs, the one whose gradients give the best conditioned
//! Newton matrix at the start (a generic NS point makes every pair regular; a bad choice is
//! only ill-conditioned). Derivatives: the rows of `H` are exact (`[Phi - I | dP/dp]`, the
//! variational equations); the gradients of `G` are forward differences (one variational run
//! per state component and parameter, step `1e-7 (1 + |y_k|)`, in `kappa` without any run). Their
//! error, about `1e-7` relative, only makes Newton converge linearly with a tiny rate; the root
//! is defined by `H` and `G`, which are evaluated without difference quotients. Two entries of
//! `G` can also vanish together away from an NS point; a root is therefore accepted only when
//! the monodromy there has a complex pair on the unit circle at the angle found, and the other
//! regular pairs are tried in turn when it has not.

use super::error::OrbitError;
use super::extended::{ShootingJacobian, eigenpair_nearest, monodromy};
use crate::linalg::Lu;
use crate::linalg::c64;
use crate::linalg::dense;

/// A located NS point.
#[derive(Clone, Debug, PartialEq)]
pub struct NeimarkSacker {
    /// `(x, p)`.
    pub y: Vec<f64>,
    /// `cos theta` of the critical pair `e^(+-i theta)`.
    pub kappa: f64,
    /// Newton steps on the NS system.
    pub iterations: usize,
    /// `|dp|` of the last Newton step.
    pub last_param_step: f64,
}

/// Newton iterations at most.
const MAX_ITERATIONS: usize = 20;

/// Orthonormal columns (Gram-Schmidt) of the `n x 2` matrix given as two vectors.
fn orthonormal(u: &[f64], v: &[f64]) -> Option<[Vec<f64>; 2]> {
    let norm = dense::norm;
    let nu = norm(u);
    if !(nu > 0.0 && nu.is_finite()) {
        return None;
    }
    let e1: Vec<f64> = u.iter().map(|x| x / nu).collect();
    let d: f64 = dense::dot(&e1, v);
    let w: Vec<f64> = v.iter().zip(&e1).map(|(b, a)| b - d * a).collect();
    let nw = norm(&w);
    (nw > 1e-8 * nu.max(norm(v)) && nw.is_finite()).then(|| [e1, w.iter().map(|x| x / nw).collect()])
}

/// The real invariant plane (real and imaginary parts of the eigenvector) of the eigenvalue
/// of `a` with positive imaginary part closest to the unit circle, and its `cos theta`.
fn critical_plane(a: &[f64], n: usize) -> Result<([Vec<f64>; 2], f64), OrbitError> {
    let upper = |v: c64| (v.im > 0.0).then(|| (v.norm() - 1.0).abs());
    let (mu, re, im) = eigenpair_nearest(a, n, "the Neimark-Sacker borders", upper)?
        .ok_or_else(|| OrbitError::invalid("no complex pair of multipliers: not a Neimark-Sacker point"))?;
    let plane = orthonormal(&re, &im).ok_or_else(|| OrbitError::invalid("degenerate eigenvector of a complex pair"))?;
    Ok((plane, mu.re / mu.norm()))
}

/// `G` (row-major 2 x 2) of the bordered system for `phi` and `kappa`.
fn bordered(phi: &[f64], n: usize, kappa: f64, b: &[Vec<f64>; 2], c: &[Vec<f64>; 2]) -> Result<[f64; 4], OrbitError> {
    bordered_solve(phi, n, kappa, b, c, false).map(|(g, _)| g)
}

/// The right and left kernel estimates `V`, `W` (`n x 2`, as two columns each) of the
/// bordered system.
type Kernels = ([Vec<f64>; 2], [Vec<f64>; 2]);

/// `G` and, with `vectors`, the kernel estimates: `V` from `[A B; C^T 0] [V; G] = [0; I]`,
/// `W` from the transposed system (the next borders of a curve: `C = V`, `B = W`,
/// orthonormalized).
fn bordered_solve(
    phi: &[f64],
    n: usize,
    kappa: f64,
    b: &[Vec<f64>; 2],
    c: &[Vec<f64>; 2],
    vectors: bool,
) -> Result<([f64; 4], Option<Kernels>), OrbitError> {
    let mut a = dense::matmul(phi, phi, n);
    for (ai, pi) in a.iter_mut().zip(phi) {
        *ai -= 2.0 * kappa * pi;
    }
    for i in 0..n {
        a[i * n + i] += 1.0;
    }
    let m = n + 2;
    let mut big = vec![0.0; m * m];
    for i in 0..n {
        big[i * m..i * m + n].copy_from_slice(&a[i * n..(i + 1) * n]);
        for j in 0..2 {
            big[i * m + n + j] = b[j][i];
            big[(n + j) * m + i] = c[j][i];
        }
    }
    let lin = |error| OrbitError::Linalg {
        context: "the bordered system of the Neimark-Sacker point".into(),
        error,
    };
    let lu = Lu::factor(&big, m).map_err(lin)?;
    let mut g = [0.0; 4];
    let mut v: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut w: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for j in 0..2 {
        let mut rhs = vec![0.0; m];
        rhs[n + j] = 1.0;
        lu.solve(&mut rhs).map_err(lin)?;
        g[j] = rhs[n];
        g[2 + j] = rhs[n + 1];
        if vectors {
            v[j] = rhs[..n].to_vec();
            let mut rhs = vec![0.0; m];
            rhs[n + j] = 1.0;
            lu.solve_transpose(&mut rhs).map_err(lin)?;
            w[j] = rhs[..n].to_vec();
        }
    }
    Ok((g, vectors.then_some((v, w))))
}

/// The pairs of entries of `G` that can serve as the two defining equations.
const PAIRS: [(usize, usize); 6] = [(0, 3), (1, 2), (0, 1), (0, 2), (1, 3), (2, 3)];

/// Everything the NS system needs at `(y, kappa)`, `y = (x, params)` of length `m1`: `H(y)`, the
/// shooting Jacobian `[Phi - I | dP/dparams]` (`n x m1`, the parameter columns only with
/// `gradient`), the four entries of `G` and, with `gradient`, their gradients in
/// `(y, kappa)` (`m1 + 1` rows of four) by forward differences: one variational run without
/// sensitivities per entry of `y`, none for `kappa`.
struct NsParts {
    h: Vec<f64>,
    jac: Vec<f64>,
    g: [f64; 4],
    grad: Option<Vec<[f64; 4]>>,
}

fn ns_parts<S: ShootingJacobian + ?Sized>(
    source: &mut S,
    y: &[f64],
    kappa: f64,
    b: &[Vec<f64>; 2],
    c: &[Vec<f64>; 2],
    gradient: bool,
) -> Result<NsParts, OrbitError> {
    let n = source.state_dim();
    let m1 = y.len();
    let (h, jac) = source.shooting(y, gradient)?;
    let phi = monodromy(&jac, n, m1);
    let g = bordered(&phi, n, kappa, b, c)?;
    let grad = if gradient {
        let mut grad = vec![[0.0; 4]; m1 + 1];
        for (k, row) in grad.iter_mut().enumerate().take(m1) {
            let hk = 1e-7 * (1.0 + y[k].abs());
            let mut yk = y.to_vec();
            yk[k] += hk;
            let (_, jk) = source.shooting(&yk, false)?;
            let gk = bordered(&monodromy(&jk, n, m1), n, kappa, b, c)?;
            for e in 0..4 {
                row[e] = (gk[e] - g[e]) / hk;
            }
        }
        let hk = 1e-7;
        let gk = bordered(&phi, n, kappa + hk, b, c)?;
        for e in 0..4 {
            grad[m1][e] = (gk[e] - g[e]) / hk;
        }
        Some(grad)
    } else {
        None
    };
    Ok(NsParts { h, jac, g, grad })
}

impl NsParts {
    /// The Jacobian of `[H; G_i; G_j]` in `(y, kappa)`, row-major `(n + 2) x (m1 + 1)`.
    fn system_jacobian(&self, n: usize, (i, j): (usize, usize)) -> Option<Vec<f64>> {
        let grad = self.grad.as_ref()?;
        let m1 = grad.len() - 1;
        let m = m1 + 1;
        let mut a = vec![0.0; (n + 2) * m];
        for r in 0..n {
            a[r * m..r * m + m1].copy_from_slice(&self.jac[r * m1..(r + 1) * m1]);
        }
        for (row, e) in [(n, i), (n + 1, j)] {
            for (k, gk) in grad.iter().enumerate() {
                a[row * m + k] = gk[e];
            }
        }
        Some(a)
    }

    /// The pairs of entries of `G` whose system is regular, best conditioned first, with
    /// column `skip` left out (the continuation parameter of a curve, which makes the system
    /// square).
    fn ranked_pairs(&self, n: usize, skip: Option<usize>) -> Vec<(usize, usize)> {
        let Some(m) = self.grad.as_ref().map(|g| g.len()) else {
            return Vec::new();
        };
        let keep: Vec<usize> = (0..m).filter(|&k| Some(k) != skip).collect();
        let mut ranked: Vec<((usize, usize), f64)> = PAIRS
            .iter()
            .copied()
            .filter_map(|p| {
                let full = self.system_jacobian(n, p)?;
                let full = &full;
                let square: Vec<f64> = (0..n + 2)
                    .flat_map(|r| keep.iter().map(move |&k| full[r * m + k]))
                    .collect();
                Lu::factor(&square, keep.len()).ok().map(|lu| (p, lu.rcond()))
            })
            .collect();
        ranked.sort_by(|x, y| y.1.total_cmp(&x.1));
        ranked.into_iter().map(|(p, _)| p).collect()
    }
}

/// The NS system `[H; G_i; G_j]` at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct NsSystem {
    /// `[H; G_i; G_j]` at the point.
    pub residual: Vec<f64>,
    /// Row-major `(n + 2) x len(z)`, when asked for.
    pub jacobian: Option<Vec<f64>>,
    /// All four entries of `G` (the two unsolved ones vanish too at an NS point).
    pub g: [f64; 4],
}

/// What [`NsBorders::at`] finds near an NS point.
pub struct NsStart {
    /// The bordering vectors of the NS system there.
    pub borders: NsBorders,
    /// `cos theta` of the critical pair there.
    pub kappa: f64,
    /// The other regular pairs of entries of `G`, best conditioned first.
    pub others: Vec<(usize, usize)>,
    /// The system's parts there (the same whatever the pair).
    parts: NsParts,
}

/// The bordering planes of the NS system and the two entries of `G` that define it.
#[derive(Clone, Debug, PartialEq)]
pub struct NsBorders {
    /// Near the left invariant plane of the critical pair (orthonormal columns).
    pub b: [Vec<f64>; 2],
    /// Near the right invariant plane (orthonormal columns).
    pub c: [Vec<f64>; 2],
    /// The entries of `G` (row-major 2 x 2 index) set to zero.
    pub pair: (usize, usize),
}

impl NsBorders {
    /// At `y = (x, params)` near an NS point: the invariant planes of the complex pair of `Phi`
    /// (and `Phi^T`) closest to the unit circle, that pair's `cos theta`, and the pair of
    /// entries of `G` whose system in `(y, kappa)` is best conditioned (with column `skip`
    /// left out: the continuation parameter of a curve); the other regular pairs follow, best
    /// conditioned first.
    pub fn at<S: ShootingJacobian + ?Sized>(
        source: &mut S,
        y: &[f64],
        skip: Option<usize>,
    ) -> Result<NsStart, OrbitError> {
        let n = source.state_dim();
        let (_, jac) = source.shooting(y, false)?;
        let phi = monodromy(&jac, n, y.len());
        let (c, kappa) = critical_plane(&phi, n)?;
        let (b, _) = critical_plane(&dense::transpose(&phi, n), n)?;
        let parts = ns_parts(source, y, kappa, &b, &c, true)?;
        let mut ranked = parts.ranked_pairs(n, skip);
        if ranked.is_empty() {
            return Err(OrbitError::invalid(
                "every Neimark-Sacker system is singular at the start",
            ));
        }
        let pair = ranked.remove(0);
        Ok(NsStart {
            borders: NsBorders { b, c, pair },
            kappa,
            others: ranked,
            parts,
        })
    }

    /// The system at `z = (y, kappa)` (with `jacobian`, its Jacobian).
    pub fn system<S: ShootingJacobian + ?Sized>(
        &self,
        source: &mut S,
        z: &[f64],
        jacobian: bool,
    ) -> Result<NsSystem, OrbitError> {
        let m1 = z.len() - 1;
        let parts = ns_parts(source, &z[..m1], z[m1], &self.b, &self.c, jacobian)?;
        Ok(self.system_of(source.state_dim(), &parts, jacobian))
    }

    /// The system from its parts at a point (computed with these borders).
    fn system_of(&self, n: usize, parts: &NsParts, jacobian: bool) -> NsSystem {
        let mut residual = parts.h.clone();
        residual.extend([parts.g[self.pair.0], parts.g[self.pair.1]]);
        let jacobian = if jacobian {
            parts.system_jacobian(n, self.pair)
        } else {
            None
        };
        NsSystem {
            residual,
            jacobian,
            g: parts.g,
        }
    }

    /// The borders for the steps after `z = (y, kappa)`: the kernel estimates of the bordered
    /// system there, orthonormalized (the pair is kept).
    pub fn updated<S: ShootingJacobian + ?Sized>(&self, source: &mut S, z: &[f64]) -> Result<NsBorders, OrbitError> {
        let n = source.state_dim();
        let m1 = z.len() - 1;
        let (_, jac) = source.shooting(&z[..m1], false)?;
        let (_, kernels) = bordered_solve(&monodromy(&jac, n, m1), n, z[m1], &self.b, &self.c, true)?;
        let degenerate = || OrbitError::invalid("the invariant plane of the Neimark-Sacker pair degenerated");
        let (v, w) = kernels.ok_or_else(degenerate)?;
        Ok(NsBorders {
            b: orthonormal(&w[0], &w[1]).ok_or_else(degenerate)?,
            c: orthonormal(&v[0], &v[1]).ok_or_else(degenerate)?,
            pair: self.pair,
        })
    }
}

/// Newton on `[H; G_i; G_j] = 0` in `(x, p, kappa)` from `y0 = (x, p)` near an NS point (the
/// critical pair is the complex one closest to the unit circle there). Fails when Newton does
/// not contract or lands farther than `max_move (1 + |y|)` from the start.
pub fn refine_neimark_sacker<S: ShootingJacobian + ?Sized>(
    source: &mut S,
    y0: &[f64],
    max_move: f64,
) -> Result<NeimarkSacker, OrbitError> {
    let n = source.state_dim();
    let m1 = y0.len();
    if m1 != n + 1 {
        return Err(OrbitError::invalid("the Neimark-Sacker system needs y = (x, p)"));
    }
    let NsStart {
        mut borders,
        kappa: kappa0,
        others,
        parts: at_start,
    } = NsBorders::at(source, y0, None)?;
    // Two entries of G can vanish together away from the NS point (the root is then refused by
    // `confirmed`); the other pairs, next best conditioned first, get their turn.
    let mut first_error = None;
    for pair in std::iter::once(borders.pair).chain(others) {
        borders.pair = pair;
        match newton(source, &borders, y0, kappa0, &at_start, max_move).and_then(|found| confirmed(source, found)) {
            Ok(found) => return Ok(found),
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    Err(first_error.unwrap_or_else(|| OrbitError::invalid("no Neimark-Sacker system to solve")))
}

/// Newton on the NS system with `borders` from `(y0, kappa0)` (see [`refine_neimark_sacker`]),
/// whose parts there are `at_start` (computed once for every pair tried).
fn newton<S: ShootingJacobian + ?Sized>(
    source: &mut S,
    borders: &NsBorders,
    y0: &[f64],
    kappa0: f64,
    at_start: &NsParts,
    max_move: f64,
) -> Result<NeimarkSacker, OrbitError> {
    let n = source.state_dim();
    let m1 = y0.len();
    let scale = 1.0 + y0.iter().fold(0.0, |a: f64, v| a.max(v.abs()));
    let lin = |error| OrbitError::Linalg {
        context: "Newton on the Neimark-Sacker system".into(),
        error,
    };
    let mut z: Vec<f64> = y0.iter().copied().chain(std::iter::once(kappa0)).collect();
    let mut last_step = f64::INFINITY;
    let mut last_param_step = f64::NAN;
    for it in 1..=MAX_ITERATIONS {
        let NsSystem {
            residual,
            jacobian: matrix,
            ..
        } = if it == 1 {
            borders.system_of(n, at_start, true)
        } else {
            borders.system(source, &z, true)?
        };
        let matrix = matrix.ok_or_else(|| OrbitError::invalid("internal: Neimark-Sacker gradient missing"))?;
        let lu = Lu::factor(&matrix, m1 + 1).map_err(lin)?;
        let mut rhs: Vec<f64> = residual.iter().map(|v| -v).collect();
        lu.solve(&mut rhs).map_err(lin)?;
        let step = rhs.iter().fold(0.0, |a: f64, v| a.max(v.abs()));
        if !(step.is_finite() && step <= last_step.max(1e-9 * scale)) {
            if step <= 1e-9 * scale {
                return finish(y0, z, it - 1, last_param_step, max_move * scale);
            }
            return Err(OrbitError::invalid(format!(
                "Newton on the Neimark-Sacker system does not contract (step {step:.2e} after {last_step:.2e})"
            )));
        }
        for (zi, d) in z.iter_mut().zip(&rhs) {
            *zi += d;
        }
        last_param_step = rhs[n].abs();
        if step <= 1e-12 * scale || (step <= 1e-9 * scale && step > 0.5 * last_step) {
            return finish(y0, z, it, last_param_step, max_move * scale);
        }
        last_step = step;
    }
    Err(OrbitError::invalid(format!(
        "Newton on the Neimark-Sacker system did not converge in {MAX_ITERATIONS} iterations"
    )))
}

/// Two entries of `G` can vanish away from an NS point (where the others do not); the
/// multipliers at the root decide: a complex pair on the unit circle at the angle `kappa`.
fn confirmed<S: ShootingJacobian + ?Sized>(source: &mut S, found: NeimarkSacker) -> Result<NeimarkSacker, OrbitError> {
    let n = source.state_dim();
    let (_, jac) = source.shooting(&found.y, false)?;
    let values = crate::linalg::eigenvalues(&monodromy(&jac, n, n + 1), n).map_err(|error| OrbitError::Linalg {
        context: "the multipliers at the Neimark-Sacker root".into(),
        error,
    })?;
    let on_circle = values.iter().any(|v| {
        let r = v.norm();
        v.im > 0.0 && (r - 1.0).abs() < 1e-7 && (v.re / r - found.kappa).abs() < 1e-6
    });
    if on_circle {
        Ok(found)
    } else {
        Err(OrbitError::invalid(format!(
            "the Neimark-Sacker system converged to a point without a pair of multipliers on the unit circle at \
             cos(theta) = {:.6} (two entries of the bordered matrix vanish there, not all four)",
            found.kappa
        )))
    }
}

fn finish(
    y0: &[f64],
    z: Vec<f64>,
    iterations: usize,
    last_param_step: f64,
    limit: f64,
) -> Result<NeimarkSacker, OrbitError> {
    let m1 = y0.len();
    let moved = z[..m1].iter().zip(y0).fold(0.0, |a: f64, (p, q)| a.max((p - q).abs()));
    if moved.is_nan() || moved > limit {
        return Err(OrbitError::invalid(format!(
            "the Neimark-Sacker system converged {moved:.2e} away from the located point"
        )));
    }
    let kappa = z[m1];
    if !(-1.0..=1.0).contains(&kappa) {
        return Err(OrbitError::invalid(format!(
            "the Neimark-Sacker system converged to cos(theta) = {kappa}: a pair of real multipliers with product 1, \
             not a point on the unit circle"
        )));
    }
    Ok(NeimarkSacker {
        y: z[..m1].to_vec(),
        kappa,
        iterations,
        last_param_step,
    })
}
