//! Structured models: small generated pieces, assembled numerically at run time.
//!
//! The expanded form writes every entry of `N`, `g` and their derivatives as one polynomial in
//! the state, which grows about as `B^4.6` for a chain of `B` bodies. A structured model instead
//! generates only what each spec item is, as straight-line code over any [`Scalar`]
//! ([`Piece`]: the coordinates from the reduced state, the kinematics rates
//! `q_dot = v(q, nu)`, each body's pose `(x_b, y_b, phi_b)(q)` and inertia `(m_b, I_b)`, the
//! potential `V(q)`, the Rayleigh function `R(q, q_dot)`, the applied forces `Q(q, q_dot, t)`
//! and the outputs), whose total size is linear in the size of the spec after its definitions
//! are substituted (quadratic in `B` for a chain, whose body positions are sums over the links
//! before them). Every derivative is then taken numerically by forward mode ([`Dual`]) on
//! those pieces, and Maggi's equations are assembled from them at `q(g = 0, s)` (the group
//! coordinates drop out of the reduced equations, which the generator checks):
//!
//! ```text
//!     S_ia   = d v_i / d nu_a                         (a dual in nu_a)
//!     a_i    = (d v_i / d q) v + d v_i / d t          (the drift of q_ddot = S nu' + a)
//!     JS_b   = d pose_b / d q  S                      (a dual in q along each column of S)
//!     u_b    = d pose_b / dt,   c_b = d^2 pose_b / dt^2 at nu' = 0
//!                                                     (a hyper-dual along (v, v, a))
//!     N      = sum_b JS_b^T W_b JS_b,                 W_b = diag(m_b, m_b, I_b)
//!     g_con  = -sum_b JS_b^T W_b c_b - S^T dV/dq      (velocity rows)
//!     g_dis  = -S^T dR/dq_dot,   g_app + f = S^T Q    at q_dot = v
//!     s'     = C v                                    (shape rows, s = C q + s0)
//!     E      = 1/2 sum_b u_b^T W_b u_b + V
//! ```
//!
//! The energy alone needs only `u_b` (a dual in `t` along `q_dot = v`), and its gradient and
//! Hessian in the reduced state are one and two more dual layers over that evaluation, seeded
//! on state components: `dim` evaluations for the gradient, `dim (dim + 1) / 2` for the Hessian
//! (each entry `d^2 E / d xi_i d xi_j` the `e1 e2` coefficient with `e1` on `xi_i`, `e2` on
//! `xi_j`; the lower triangle mirrors the upper one).
//!
//! For planar rigid bodies `T = 1/2 sum_b r_b_dot^T W_b r_b_dot`, and
//! `d/dt dT/dq_dot - dT/dq = sum_b J_b^T W_b r_b_ddot` (the Lagrange form of Newton-Euler,
//! Goldstein, *Classical Mechanics*, 3rd ed., sec. 1.4), which with `q_ddot = S nu' + a` is
//! `M S nu' + sum_b J_b^T W_b c_b`: the projection on `S` gives `N` and `g_con` above, the same
//! equations as the expanded form's `S^T M S` and `-S^T [M a + M_dot q_dot - dT/dq + dV/dq]`.
//! The derivatives of the right-hand side `r = N^-1 (g + f)` come from the residual of the
//! equations of motion at fixed accelerations, `Phi(z; nu') = g + f - N nu'`, whose
//! conservative part is `g_con - N nu' = -sum_b JS_b^T W_b (JS_b nu' + c_b) - S^T dV/dq`: the
//! same sum with each body's acceleration `JS_b nu' + c_b` (the hyper-dual along
//! `(v, v, a + S nu')`) in place of `c_b`. Since `Phi(z; r(z)) = 0`,
//! `dr/dz = N^-1 dPhi/dz` at `nu' = r`, one dual layer over that evaluation per state
//! component or parameter (seeded through the parameter-only constants), with neither `N` nor
//! its derivative formed (the "inverse dynamics" route to forward-dynamics derivatives,
//! Carpentier and Mansard, *Analytical derivatives of rigid body dynamics algorithms*, RSS 2018).
//!
//! The columns of `S` and `JS` are the tangents of [`Lanes`] evaluations, a few columns per
//! evaluation of a piece, so that every value and every sine and cosine of a piece is computed
//! once per group of columns; `N` sums only the structural nonzeros of each row of `JS` (a
//! chain body's pose depends only on the joints before it). Along a velocity component of the
//! state `q = q(g, s)` does not move, nor with it `S(q)`, `JS` and `S^T dV/dq`: the Jacobian's
//! columns of the velocities reuse their values from one evaluation, and only the Rayleigh
//! projection, the drift, the bodies' accelerations and the forces carry the tangent (about
//! half of the state components of a chain). The work arrays are still allocated on every
//! call. BENCHMARKS.md ("Structured models") has what this costs.

use crate::assemble::{self, ForceParts};
use crate::linalg::lu_solve_mapped;
use crate::scalar::{Dual, Lanes, Scalar};
use crate::{Model, ModelInfo, Parts};

/// One generated piece of a structured model. Every piece reads the inputs
/// `z = [q (n), q_dot (n), nu (k), shapes (s)]` (the layout of [`Layout::inputs`]), the time and
/// the parameter-only constants, and writes [`Layout::len`] outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Piece {
    /// `q(g, s)`: the coordinates from the group coordinates (read from their `q` slots) and
    /// the shapes.
    Coordinates,
    /// `v(q, nu)`, the kinematics `q_dot = S(q) nu`.
    Rates,
    /// `(x_b, y_b, phi_b)` of every body, in spec order.
    Poses,
    /// `(m_b, I_b)` of every body.
    Inertias,
    /// `V(q)` (one value; 0 without a potential).
    Potential,
    /// `R(q, q_dot)` (one value).
    Rayleigh,
    /// `Q(q, q_dot, t)` per coordinate: the autonomous part (n), then the terms with `t` (n).
    Forces,
    /// The spec's `[outputs]`.
    Outputs,
    /// `W(q)`, the rows of the constraints (constraints x n, row-major).
    Constraints,
}

/// The sizes and index maps of a structured model.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Layout {
    /// `n`, the number of coordinates `q`.
    pub coordinates: usize,
    /// `k`, the number of quasi-velocities.
    pub velocities: usize,
    /// The number of shape variables.
    pub shapes: usize,
    /// The number of rigid bodies.
    pub bodies: usize,
    /// The number of outputs.
    pub outputs: usize,
    /// The number of constraints, the rows of `W`.
    pub constraints: usize,
    /// The number of parameter-only constants.
    pub constants: usize,
    /// The state position of each quasi-velocity.
    pub velocity_state: Vec<usize>,
    /// The state position of each shape variable.
    pub shape_state: Vec<usize>,
    /// The coordinate index of each group coordinate.
    pub group_coordinates: Vec<usize>,
    /// `C` (shapes x n, row-major) of `s = C q + s0`: the shape rows `s' = C v`.
    pub shape_rates: Vec<f64>,
}

impl Layout {
    /// The length of the input vector `z` of every piece.
    pub fn inputs(&self) -> usize {
        2 * self.coordinates + self.velocities + self.shapes
    }

    /// The dimension of the reduced state.
    pub fn dim(&self) -> usize {
        self.velocities + self.shapes
    }

    /// The number of outputs of `piece`.
    pub fn len(&self, piece: Piece) -> usize {
        match piece {
            Piece::Coordinates | Piece::Rates => self.coordinates,
            Piece::Poses => 3 * self.bodies,
            Piece::Inertias => 2 * self.bodies,
            Piece::Potential | Piece::Rayleigh => 1,
            Piece::Forces => 2 * self.coordinates,
            Piece::Outputs => self.outputs,
            Piece::Constraints => self.constraints * self.coordinates,
        }
    }
}

/// The generated pieces of a structured model (compiled, or interpreted from their tapes).
pub trait Pieces: Send + Sync {
    /// The parameter-only constants `k` from the parameters `p`.
    fn constants<S: Scalar>(&self, p: &[S], k: &mut [S]);
    /// Evaluates `piece` into `out` (zeroed by the caller, [`Layout::len`] long).
    fn piece<S: Scalar>(&self, piece: Piece, k: &[S], t: S, z: &[S], out: &mut [S]);
}

/// Pieces that know their model: what a compiled structured model's `Default` needs.
pub trait Described: Pieces + Default {
    /// The model's description and layout.
    fn describe() -> (ModelInfo, Layout);
}

/// `N_vv`, the force parts and the energy of a structured model at one point.
#[derive(Clone, Debug)]
pub struct Evaluation<T> {
    /// The velocity block of `N` (k x k, row-major).
    pub n_vv: Vec<T>,
    /// `g_con` (dim, state order; the shape rates on the shape rows).
    pub conservative: Vec<T>,
    /// `g_dis` (dim).
    pub dissipative: Vec<T>,
    /// `g_app` (dim).
    pub applied: Vec<T>,
    /// `f(t, xi)` (dim).
    pub time: Vec<T>,
    /// `T + V`.
    pub energy: T,
}

impl Evaluation<f64> {
    fn parts(&self) -> ForceParts<'_> {
        ForceParts {
            conservative: &self.conservative,
            dissipative: &self.dissipative,
            applied: &self.applied,
            time: &self.time,
        }
    }
}

/// A structured model: its pieces, parameters and included parts.
#[derive(Clone, Debug)]
pub struct Structured<P> {
    pieces: P,
    info: ModelInfo,
    layout: Layout,
    params: Vec<f64>,
    k: Vec<f64>,
    parts: Parts,
}

impl<P: Described> Default for Structured<P> {
    fn default() -> Self {
        let (info, layout) = P::describe();
        Structured::new(P::default(), info, layout)
    }
}

fn run<T: Scalar, P: Pieces>(pieces: &P, layout: &Layout, piece: Piece, k: &[T], t: T, z: &[T]) -> Vec<T> {
    let mut out = vec![T::default(); layout.len(piece)];
    pieces.piece(piece, k, t, z, &mut out);
    out
}

/// How many columns of `S` one evaluation of a piece carries as tangents: for values, and for
/// the dual residual behind the derivatives. The second is narrower because the generated
/// pieces are compiled once per scalar type, and a `Lanes<Dual<f64>, W>` piece has
/// `2 (W + 1)` times the code of an `f64` one; the lanes' arithmetic is the same either way,
/// only the values and sines are recomputed once per group of columns.
const VALUE_LANES: usize = 12;
const DERIVATIVE_LANES: usize = 4;

fn run_into<T: Scalar, P: Pieces>(pieces: &P, piece: Piece, k: &[T], t: T, z: &[T], out: &mut [T]) {
    out.fill(T::default());
    pieces.piece(piece, k, t, z, out);
}

fn lanes<T: Scalar, const W: usize>(v: &[T]) -> Vec<Lanes<T, W>> {
    v.iter().map(|&x| Lanes::constant(x)).collect()
}

fn clear_tangents<T: Scalar, const W: usize>(v: &mut [Lanes<T, W>]) {
    for x in v {
        x.d = [T::default(); W];
    }
}

fn lift<T: Scalar>(v: &[T]) -> Vec<Dual<T>> {
    v.iter().map(|&x| Dual::new(x, T::default())).collect()
}

/// `W_b` on pose row `r` (x, y, phi of body `r / 3`): the mass on the positions, the moment of
/// inertia on the angle.
fn weight<T: Copy>(inertias: &[T], r: usize) -> T {
    let b = r / 3;
    if r % 3 == 2 {
        inertias[2 * b + 1]
    } else {
        inertias[2 * b]
    }
}

/// `E = 1/2 sum_r W_r u_r^2 + V` from the pose rates `u` (one per pose row).
fn total_energy<T: Scalar>(inertias: &[T], u: impl Fn(usize) -> T, rows: usize, potential: T) -> T {
    let mut kinetic = T::default();
    for r in 0..rows {
        let u = u(r);
        kinetic = kinetic + weight(inertias, r) * u * u;
    }
    T::from_f64(0.5) * kinetic + potential
}

/// The inputs `z` as duals with a unit tangent on slot `slot`.
fn unit<T: Scalar>(z: &[T], slot: usize) -> Vec<Dual<T>> {
    let mut zd = lift(z);
    zd[slot].eps = T::from_f64(1.0);
    zd
}

/// What an evaluation needs of `q` alone: `S` (n x k), `JS` (3B x k) and `S^T dV/dq` (k).
struct Columns<T> {
    s: Vec<T>,
    js: Vec<T>,
    dv_s: Vec<T>,
}

impl Columns<f64> {
    /// The same values as constants of the scalar `T` (zero tangents).
    fn lift<T: Scalar>(&self) -> Columns<T> {
        let c = |v: &[f64]| v.iter().map(|&x| T::from_f64(x)).collect();
        Columns {
            s: c(&self.s),
            js: c(&self.js),
            dv_s: c(&self.dv_s),
        }
    }
}

/// The bodies' motion at one point, as the multipliers need it besides `JS`: per row of the
/// bodies' poses the acceleration at `nu' = 0`, `c`, and the weight (the mass, or the inertia
/// on an angle row).
struct Motion<T> {
    accelerations: Vec<T>,
    weights: Vec<T>,
}

impl<P: Pieces> Structured<P> {
    /// The model of `pieces` at its parameter defaults, with every force part included.
    pub fn new(pieces: P, info: ModelInfo, layout: Layout) -> Self {
        let params = info.parameter_defaults.clone();
        let mut m = Structured {
            pieces,
            info,
            k: vec![0.0; layout.constants],
            layout,
            params,
            parts: Parts::ALL,
        };
        m.k = m.constants_of(&m.params);
        m
    }

    /// The layout of the model's pieces.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The parameter-only constants of the current parameters: the `k` of [`Structured::evaluate`].
    pub fn constants(&self) -> Vec<f64> {
        self.k.clone()
    }

    fn constants_of<T: Scalar>(&self, p: &[T]) -> Vec<T> {
        let mut k = vec![T::default(); self.layout.constants];
        self.pieces.constants(p, &mut k);
        k
    }

    /// The piece inputs `z` at `(t, state, group)`, with `q` and `q_dot = v` filled in.
    fn inputs<T: Scalar>(&self, k: &[T], t: T, state: &[T], group: &[T]) -> Vec<T> {
        let l = &self.layout;
        let n = l.coordinates;
        let mut z = vec![T::default(); l.inputs()];
        for (&i, &g) in l.group_coordinates.iter().zip(group) {
            z[i] = g;
        }
        for (a, &s) in l.velocity_state.iter().enumerate() {
            z[2 * n + a] = state[s];
        }
        for (j, &s) in l.shape_state.iter().enumerate() {
            z[2 * n + l.velocities + j] = state[s];
        }
        let q = run(&self.pieces, l, Piece::Coordinates, k, t, &z);
        z[..n].copy_from_slice(&q);
        let v = run(&self.pieces, l, Piece::Rates, k, t, &z);
        z[n..2 * n].copy_from_slice(&v);
        z
    }

    /// `N_vv`, the force parts and the energy at `(t, state)` with the group coordinates at
    /// `group` (the reduced equations do not depend on them; the generator checks this with
    /// other values than the zeros the model uses).
    pub fn evaluate<T: Scalar>(&self, k: &[T], t: T, state: &[T], group: &[T]) -> Evaluation<T> {
        self.evaluate_at::<T, VALUE_LANES>(k, t, state, group, None, None)
    }

    /// `S`, `JS` and `S^T dV/dq` at the piece inputs `z`, `W` columns of `S` per evaluation of
    /// each piece (vector forward mode): the parts of an evaluation that depend on `q` alone.
    fn columns<T: Scalar, const W: usize>(&self, k: &[T], t: T, z: &[T]) -> Columns<T> {
        let l = &self.layout;
        let (n, kv, rows) = (l.coordinates, l.velocities, 3 * l.bodies);
        let pieces = &self.pieces;
        let one = T::from_f64(1.0);
        let (kl, tl) = (lanes::<T, W>(k), Lanes::constant(t));
        let mut zl = lanes::<T, W>(z);
        let mut s = vec![T::default(); n * kv];
        let mut js = vec![T::default(); rows * kv];
        let mut dv_s = vec![T::default(); kv];
        let mut rates = vec![Lanes::default(); n];
        let mut poses = vec![Lanes::default(); rows];
        let mut scalar = [Lanes::default()];
        for c0 in (0..kv).step_by(W) {
            let w = W.min(kv - c0);
            clear_tangents(&mut zl);
            for j in 0..w {
                zl[2 * n + c0 + j].d[j] = one;
            }
            run_into(pieces, Piece::Rates, &kl, tl, &zl, &mut rates);
            for (i, r) in rates.iter().enumerate() {
                s[i * kv + c0..i * kv + c0 + w].copy_from_slice(&r.d[..w]);
            }
            clear_tangents(&mut zl);
            for i in 0..n {
                zl[i].d[..w].copy_from_slice(&s[i * kv + c0..i * kv + c0 + w]);
            }
            run_into(pieces, Piece::Poses, &kl, tl, &zl, &mut poses);
            for (r, p) in poses.iter().enumerate() {
                js[r * kv + c0..r * kv + c0 + w].copy_from_slice(&p.d[..w]);
            }
            run_into(pieces, Piece::Potential, &kl, tl, &zl, &mut scalar);
            dv_s[c0..c0 + w].copy_from_slice(&scalar[0].d[..w]);
        }
        Columns { s, js, dv_s }
    }

    /// `S^T dR/dq_dot` at the piece inputs `z`, `W` columns of `s` (n x k) per evaluation.
    fn rayleigh_columns<T: Scalar, const W: usize>(&self, k: &[T], t: T, z: &[T], s: &[T]) -> Vec<T> {
        let l = &self.layout;
        let (n, kv) = (l.coordinates, l.velocities);
        let (kl, tl) = (lanes::<T, W>(k), Lanes::constant(t));
        let mut zl = lanes::<T, W>(z);
        let mut dr_s = vec![T::default(); kv];
        let mut scalar = [Lanes::default()];
        for c0 in (0..kv).step_by(W) {
            let w = W.min(kv - c0);
            for i in 0..n {
                zl[n + i].d[..w].copy_from_slice(&s[i * kv + c0..i * kv + c0 + w]);
                zl[n + i].d[w..].fill(T::default());
            }
            run_into(&self.pieces, Piece::Rayleigh, &kl, tl, &zl, &mut scalar);
            dr_s[c0..c0 + w].copy_from_slice(&scalar[0].d[..w]);
        }
        dr_s
    }

    /// The bodies' poses as hyper-duals along `q(t) = q + v t + (a + S nu') t^2 / 2` at the
    /// piece inputs `z`, `a = dv/dq v + dv/dt` the drift: the `re.eps` of row `r` is the pose
    /// rate `u_r`, its `eps.eps` the acceleration `(JS nu' + c)_r`.
    fn pose_motion<T: Scalar>(&self, k: &[T], t: T, z: &[T], s: &[T], nu_dot: &[T]) -> Vec<Dual<Dual<T>>> {
        let l = &self.layout;
        let (n, kv) = (l.coordinates, l.velocities);
        let kd = lift(k);
        let one = T::from_f64(1.0);
        let mut zd = lift(z);
        for i in 0..n {
            zd[i].eps = z[n + i];
        }
        let drift = run(&self.pieces, l, Piece::Rates, &kd, Dual::new(t, one), &zd);
        let zh: Vec<Dual<Dual<T>>> = (0..z.len())
            .map(|i| {
                if i < n {
                    let row = &s[i * kv..(i + 1) * kv];
                    let q_ddot = row.iter().zip(nu_dot).fold(drift[i].eps, |sum, (&x, &y)| sum + x * y);
                    Dual::new(Dual::new(z[i], z[n + i]), Dual::new(z[n + i], q_ddot))
                } else {
                    Dual::new(Dual::new(z[i], T::default()), Dual::default())
                }
            })
            .collect();
        let th = Dual::new(Dual::new(t, one), Dual::new(one, T::default()));
        run(&self.pieces, l, Piece::Poses, &lift(&kd), th, &zh)
    }

    /// [`Structured::evaluate`], or along the accelerations `nu' = along` (velocity order): the
    /// conservative part is then `g_con - N_vv nu'`, from the bodies' accelerations
    /// `JS_b nu' + c_b` in place of `c_b`, the residual of the equations of motion at `nu'`,
    /// and `N_vv` is left empty; `columns`, when given, are those of the point. The
    /// derivatives of the right-hand side are that residual's tangents at `nu' = r`:
    /// `dr/dz = N^-1 d(g + f - N nu')/dz`, with no derivative of `N` formed.
    fn evaluate_at<T: Scalar, const W: usize>(
        &self,
        k: &[T],
        t: T,
        state: &[T],
        group: &[T],
        along: Option<&[T]>,
        columns: Option<&Columns<T>>,
    ) -> Evaluation<T> {
        let l = &self.layout;
        let (n, kv, dim) = (l.coordinates, l.velocities, l.dim());
        let rest = vec![T::default(); if along.is_none() { kv } else { 0 }];
        let (nu_dot, with_n) = (along.unwrap_or(&rest), along.is_none());
        let rows = 3 * l.bodies;
        let pieces = &self.pieces;
        let z = self.inputs(k, t, state, group);
        let computed;
        let Columns { s, js, dv_s } = match columns {
            Some(c) => c,
            None => {
                computed = self.columns::<T, W>(k, t, &z);
                &computed
            }
        };
        let dr_s = self.rayleigh_columns::<T, W>(k, t, &z, s);
        let poses = self.pose_motion(k, t, &z, s, nu_dot);
        let inertias = run(pieces, l, Piece::Inertias, k, t, &z);
        let weight = |r: usize| weight(&inertias, r);
        // N = sum_r W_r JS_r^T JS_r over the span of nonzero entries of each row of JS (a
        // body's pose depends on the joints before it only: a chain's JS is triangular), the
        // upper triangle as contiguous row updates.
        let mut n_vv = vec![T::default(); if with_n { kv * kv } else { 0 }];
        for r in (0..rows).filter(|_| with_n) {
            let row = &js[r * kv..(r + 1) * kv];
            let Some(lo) = row.iter().position(|x| !x.is_zero()) else {
                continue;
            };
            let hi = kv - row.iter().rev().position(|x| !x.is_zero()).unwrap_or(0);
            let w = weight(r);
            for a in lo..hi {
                let wa = w * row[a];
                let target = &mut n_vv[a * kv + a..a * kv + hi];
                for (x, &y) in target.iter_mut().zip(&row[a..hi]) {
                    *x = *x + wa * y;
                }
            }
        }
        for a in (0..kv).filter(|_| with_n) {
            for b in 0..a {
                n_vv[a * kv + b] = n_vv[b * kv + a];
            }
        }
        let forces = run(pieces, l, Piece::Forces, k, t, &z);
        let zero = vec![T::default(); dim];
        let (mut conservative, mut dissipative, mut applied, mut time) =
            (zero.clone(), zero.clone(), zero.clone(), zero);
        // sum_r JS_r W_r acc_r, row by row of JS (contiguous), each column summed in row order.
        let mut bias = vec![T::default(); kv];
        for r in 0..rows {
            let acc = weight(r) * poses[r].eps.eps;
            for (b, &x) in bias.iter_mut().zip(&js[r * kv..(r + 1) * kv]) {
                *b = *b + x * acc;
            }
        }
        for (a, &at) in l.velocity_state.iter().enumerate() {
            conservative[at] = -bias[a] - dv_s[a];
            dissipative[at] = -dr_s[a];
            let (mut app, mut timed) = (T::default(), T::default());
            for i in 0..n {
                app = app + s[i * kv + a] * forces[i];
                timed = timed + s[i * kv + a] * forces[n + i];
            }
            applied[at] = app;
            time[at] = timed;
        }
        for (j, &at) in l.shape_state.iter().enumerate() {
            let mut rate = T::default();
            for i in 0..n {
                let c = l.shape_rates[j * n + i];
                if c != 0.0 {
                    rate = rate + T::from_f64(c) * z[n + i];
                }
            }
            conservative[at] = rate;
        }
        let potential = run(pieces, l, Piece::Potential, k, t, &z)[0];
        Evaluation {
            n_vv,
            conservative,
            dissipative,
            applied,
            time,
            energy: total_energy(&inertias, |r| poses[r].re.eps, rows, potential),
        }
    }

    /// The energy alone at `(t, state)` (group coordinates at zero): the `energy` of
    /// [`Structured::evaluate`], by the same operations, without the forces.
    fn energy_of<T: Scalar>(&self, k: &[T], t: T, state: &[T]) -> T {
        let l = &self.layout;
        let n = l.coordinates;
        let group = vec![T::default(); l.group_coordinates.len()];
        let z = self.inputs(k, t, state, &group);
        let zd: Vec<Dual<T>> = (0..z.len())
            .map(|i| Dual::new(z[i], if i < n { z[n + i] } else { T::default() }))
            .collect();
        let poses = run(
            &self.pieces,
            l,
            Piece::Poses,
            &lift(k),
            Dual::new(t, T::from_f64(1.0)),
            &zd,
        );
        let inertias = run(&self.pieces, l, Piece::Inertias, k, t, &z);
        let potential = run(&self.pieces, l, Piece::Potential, k, t, &z)[0];
        total_energy(&inertias, |r| poses[r].eps, 3 * l.bodies, potential)
    }

    fn at(&self, t: f64, state: &[f64]) -> Evaluation<f64> {
        let group = vec![0.0; self.layout.group_coordinates.len()];
        self.evaluate(&self.k, t, &state[..self.layout.dim()], &group)
    }

    /// The right-hand side into `out`, leaving the factored `N_vv` and its pivots.
    fn solve(&self, t: f64, state: &[f64], out: &mut [f64]) -> (Vec<f64>, Vec<usize>) {
        self.solve_evaluation(&self.at(t, state), out)
    }

    /// The right-hand side of the evaluation `e` into `out`, leaving the factored `N_vv` and
    /// its pivots.
    fn solve_evaluation(&self, e: &Evaluation<f64>, out: &mut [f64]) -> (Vec<f64>, Vec<usize>) {
        let mut piv = vec![0; self.layout.velocities];
        let mut lu = e.n_vv.clone();
        let dim = self.layout.dim();
        assemble::rhs(
            &self.layout.velocity_state,
            self.parts,
            &mut lu,
            &mut piv,
            e.parts(),
            &mut out[..dim],
        );
        (lu, piv)
    }

    /// `N^-1 d(g + f - N nu')/dz` from the tangents of a dual residual evaluation at
    /// `nu' = r` ([`Structured::evaluate_at`]), into `out` (dim, with `stride` between entries).
    fn column(&self, d: &Evaluation<Dual<f64>>, lu: &[f64], piv: &[usize], out: &mut [f64], stride: usize) {
        let (dim, kv) = (self.layout.dim(), self.layout.velocities);
        let vel = &self.layout.velocity_state;
        let eps = |v: &[Dual<f64>]| v.iter().map(|x| x.eps).collect::<Vec<f64>>();
        let (c, di, a, f) = (eps(&d.conservative), eps(&d.dissipative), eps(&d.applied), eps(&d.time));
        let parts = ForceParts {
            conservative: &c,
            dissipative: &di,
            applied: &a,
            time: &f,
        };
        let (mut w, mut ft) = (vec![0.0; dim], vec![0.0; dim]);
        assemble::autonomous(self.parts, parts, &mut w);
        assemble::forcing(self.parts, parts, &mut ft);
        for (x, y) in w.iter_mut().zip(&ft) {
            *x += y;
        }
        lu_solve_mapped(lu, kv, piv, &mut w, 1, |a| vel[a]);
        for (i, v) in w.into_iter().enumerate() {
            out[i * stride] = v;
        }
    }

    /// The residual at `nu' = r` over duals at `(k, state)`.
    fn residual(
        &self,
        k: &[Dual<f64>],
        t: f64,
        state: &[Dual<f64>],
        r: &[f64],
        columns: Option<&Columns<Dual<f64>>>,
    ) -> Evaluation<Dual<f64>> {
        let group = vec![Dual::default(); self.layout.group_coordinates.len()];
        let nu_dot: Vec<Dual<f64>> = self
            .layout
            .velocity_state
            .iter()
            .map(|&i| Dual::new(r[i], 0.0))
            .collect();
        self.evaluate_at::<_, DERIVATIVE_LANES>(k, Dual::new(t, 0.0), state, &group, Some(&nu_dot), columns)
    }

    /// The dual residual at `nu' = r` with the tangent seeded on state component `j`, with
    /// `columns` when given (the velocity components: `q = q(g, s)` and with it `S(q)`, `JS`
    /// and `S^T dV/dq` do not move along them).
    fn state_tangent(
        &self,
        t: f64,
        state: &[f64],
        r: &[f64],
        j: usize,
        columns: Option<&Columns<Dual<f64>>>,
    ) -> Evaluation<Dual<f64>> {
        let mut x = lift(&state[..self.layout.dim()]);
        x[j].eps = 1.0;
        self.residual(&lift(&self.k), t, &x, r, columns)
    }

    /// The dual residual at `nu' = r` with the tangent seeded on parameter `j`.
    fn param_tangent(&self, t: f64, state: &[f64], r: &[f64], j: usize) -> Evaluation<Dual<f64>> {
        let mut p = lift(&self.params);
        p[j].eps = 1.0;
        let k = self.constants_of(&p);
        self.residual(&k, t, &lift(&state[..self.layout.dim()]), r, None)
    }

    fn state_columns(&self, t: f64, state: &[f64], lu: &[f64], piv: &[usize], r: &[f64], jac: &mut [f64]) {
        let l = &self.layout;
        let dim = l.dim();
        let group = vec![0.0; l.group_coordinates.len()];
        let z = self.inputs(&self.k, t, &state[..dim], &group);
        let fixed = self.columns::<f64, VALUE_LANES>(&self.k, t, &z).lift::<Dual<f64>>();
        for j in 0..dim {
            let columns = l.velocity_state.contains(&j).then_some(&fixed);
            let d = self.state_tangent(t, state, r, j, columns);
            self.column(&d, lu, piv, &mut jac[j..], dim);
        }
    }

    /// The bodies' motion at the piece inputs `z` (see the module docs): `JS` by the vector
    /// forward mode of the right-hand side, `c` the accelerations at `nu' = 0`.
    fn motion<T: Scalar>(&self, k: &[T], t: T, z: &[T], columns: &Columns<T>) -> Motion<T> {
        let l = &self.layout;
        let rest = vec![T::default(); l.velocities];
        let poses = self.pose_motion(k, t, z, &columns.s, &rest);
        let inertias = run(&self.pieces, l, Piece::Inertias, k, t, z);
        Motion {
            accelerations: poses.iter().map(|p| p.eps.eps).collect(),
            weights: (0..3 * l.bodies).map(|r| weight(&inertias, r)).collect(),
        }
    }

    /// The multipliers at `(t, state)`: `lambda = (W W^T)^-1 W r`, `r` the left side of the
    /// unreduced Lagrange-d'Alembert equations `M q_ddot + M_dot q_dot - dT/dq + dV/dq +
    /// dR/dq_dot - Q = W^T lambda` at the accelerations of the right-hand side (see
    /// `codegen::mechanics::multipliers` for why this is lambda). With the bodies,
    /// `M q_ddot + M_dot q_dot - dT/dq = sum_b J_b^T W_b (JS_b nu' + c_b)` (the module docs);
    /// each column of `J_b`, `dV/dq` and `dR/dq_dot` is a dual in one coordinate.
    fn multipliers(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        let (n, kv, m, rows) = (l.coordinates, l.velocities, l.constraints, 3 * l.bodies);
        if m == 0 {
            return;
        }
        let (k, pieces) = (&self.k, &self.pieces);
        let (state, group) = (&state[..l.dim()], &group[..l.group_coordinates.len()]);
        let z = self.inputs(k, t, state, group);
        let columns = self.columns::<f64, VALUE_LANES>(k, t, &z);
        let motion = self.motion(k, t, &z, &columns);
        let (kd, td) = (lift(k), Dual::new(t, 0.0));
        // Per coordinate: the coefficients of nu' (n x k) and the rest of r, by part.
        let mut inertial = vec![0.0; n * kv];
        let (mut conservative, mut dissipative) = (vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            let zq = unit(&z, i);
            let poses = run(pieces, l, Piece::Poses, &kd, td, &zq);
            for r in 0..rows {
                let jw = poses[r].eps * motion.weights[r];
                conservative[i] += jw * motion.accelerations[r];
                for a in 0..kv {
                    inertial[i * kv + a] += jw * columns.js[r * kv + a];
                }
            }
            conservative[i] += run(pieces, l, Piece::Potential, &kd, td, &zq)[0].eps;
            dissipative[i] = run(pieces, l, Piece::Rayleigh, &kd, td, &unit(&z, n + i))[0].eps;
        }
        let forces = run(pieces, l, Piece::Forces, k, t, &z);
        let w = run(pieces, l, Piece::Constraints, k, t, &z);
        // W v, scaled by `sign`, for v with `cols` columns (n x cols, row-major).
        let times_w = |v: &[f64], cols: usize, sign: f64| -> Vec<f64> {
            (0..m * cols)
                .map(|jc| {
                    let (j, c) = (jc / cols, jc % cols);
                    sign * (0..n).map(|i| w[j * n + i] * v[i * cols + c]).sum::<f64>()
                })
                .collect()
        };
        let w_t: Vec<f64> = (0..n * m).map(|ij| w[(ij % m) * n + ij / m]).collect();
        let mut metric = times_w(&w_t, m, 1.0);
        let rates = times_w(&inertial, kv, 1.0);
        let (c, d) = (times_w(&conservative, 1, 1.0), times_w(&dissipative, 1, 1.0));
        let (a, f) = (times_w(&forces[..n], 1, -1.0), times_w(&forces[n..], 1, -1.0));
        let parts = ForceParts {
            conservative: &c,
            dissipative: &d,
            applied: &a,
            time: &f,
        };
        // The right-hand side from the same columns (at `group`: the reduced equations do not
        // depend on it).
        let e = self.evaluate_at::<f64, VALUE_LANES>(k, t, state, group, None, Some(&columns));
        let mut rhs = vec![0.0; l.dim()];
        self.solve_evaluation(&e, &mut rhs);
        let mut piv = vec![0; m];
        assemble::constraint_forces(
            &l.velocity_state,
            self.parts,
            &mut metric,
            &mut piv,
            &rates,
            parts,
            &rhs,
            &mut out[..m],
        );
    }

    fn pieces_at(&self, state: &[f64], group: &[f64], piece: Piece) -> Vec<f64> {
        let z = self.inputs(&self.k, 0.0, &state[..self.layout.dim()], group);
        run(&self.pieces, &self.layout, piece, &self.k, 0.0, &z)
    }
}

impl<P: Pieces> Model for Structured<P> {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn params(&self) -> &[f64] {
        &self.params
    }

    fn set_params(&mut self, values: &[f64]) {
        self.params = values.to_vec();
        self.k = self.constants_of(&self.params);
    }

    fn parts(&self) -> Parts {
        self.parts
    }

    fn set_parts(&mut self, parts: Parts) {
        self.parts = parts;
    }

    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        let e = self.at(0.0, state);
        let (dim, kv) = (self.layout.dim(), self.layout.velocities);
        out[..dim * dim].fill(0.0);
        for (a, &i) in self.layout.velocity_state.iter().enumerate() {
            for (b, &j) in self.layout.velocity_state.iter().enumerate() {
                out[i * dim + j] = e.n_vv[a * kv + b];
            }
        }
        for &i in &self.layout.shape_state {
            out[i * dim + i] = 1.0;
        }
    }

    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        let e = self.at(0.0, state);
        assemble::autonomous(self.parts, e.parts(), &mut out[..self.layout.dim()]);
    }

    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let e = self.at(t, state);
        assemble::forcing(self.parts, e.parts(), &mut out[..self.layout.dim()]);
    }

    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.solve(t, state, out);
    }

    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let mut r = vec![0.0; self.layout.dim()];
        self.rhs_and_jacobian(t, state, &mut r, out);
    }

    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        let (lu, piv) = self.solve(t, state, rhs);
        self.state_columns(t, state, &lu, &piv, rhs, jac);
    }

    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let mut r = vec![0.0; self.layout.dim()];
        let (lu, piv) = self.solve(t, state, &mut r);
        let np = self.params.len();
        for j in 0..np {
            let d = self.param_tangent(t, state, &r, j);
            self.column(&d, &lu, &piv, &mut out[j..], np);
        }
    }

    fn param_derivative(&self, t: f64, state: &[f64], rhs: &[f64], index: usize, out: &mut [f64]) {
        let dim = self.layout.dim();
        if index >= self.params.len() {
            out[..dim].fill(f64::NAN);
            return;
        }
        let mut scratch = vec![0.0; dim];
        let (lu, piv) = self.solve(t, state, &mut scratch);
        let d = self.param_tangent(t, state, rhs, index);
        self.column(&d, &lu, &piv, out, 1);
    }

    fn rhs_jacobian_param(
        &self,
        t: f64,
        state: &[f64],
        index: usize,
        rhs: &mut [f64],
        jac: &mut [f64],
        dfdp: &mut [f64],
    ) {
        let (lu, piv) = self.solve(t, state, rhs);
        self.state_columns(t, state, &lu, &piv, rhs, jac);
        if index >= self.params.len() {
            dfdp[..self.layout.dim()].fill(f64::NAN);
            return;
        }
        let d = self.param_tangent(t, state, rhs, index);
        self.column(&d, &lu, &piv, dfdp, 1);
    }

    fn energy(&self, state: &[f64]) -> f64 {
        self.energy_of(&self.k, 0.0, &state[..self.layout.dim()])
    }

    fn energy_gradient(&self, state: &[f64], out: &mut [f64]) {
        let dim = self.layout.dim();
        let k = lift(&self.k);
        for (j, o) in out[..dim].iter_mut().enumerate() {
            let mut x = lift(&state[..dim]);
            x[j].eps = 1.0;
            *o = self.energy_of(&k, Dual::new(0.0, 0.0), &x).eps;
        }
    }

    fn energy_hessian(&self, state: &[f64], out: &mut [f64]) {
        let dim = self.layout.dim();
        let k = lift(&lift(&self.k));
        let zero = Dual::default();
        for i in 0..dim {
            for j in i..dim {
                let mut x = lift(&lift(&state[..dim]));
                x[i].re.eps = 1.0;
                x[j].eps.re = 1.0;
                let h = self.energy_of(&k, zero, &x).eps.eps;
                out[i * dim + j] = h;
                out[j * dim + i] = h;
            }
        }
    }

    fn power(&self, t: f64, state: &[f64]) -> f64 {
        let e = self.at(t, state);
        let along = |part: &[f64]| {
            self.layout
                .velocity_state
                .iter()
                .fold(0.0, |p, &i| p + state[i] * part[i])
        };
        assemble::power(self.parts, along(&e.dissipative), along(&e.applied), along(&e.time))
    }

    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        let z = self.inputs(&self.k, 0.0, &state[..l.dim()], group);
        for (o, &i) in out.iter_mut().zip(&l.group_coordinates) {
            *o = z[l.coordinates + i];
        }
    }

    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        let values = self.pieces_at(state, group, Piece::Outputs);
        out[..values.len()].copy_from_slice(&values);
    }

    fn constraint_forces(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.multipliers(t, state, group, out)
    }
}
