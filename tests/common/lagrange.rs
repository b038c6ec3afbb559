//! An oracle independent of the generator: the unreduced Lagrange-d'Alembert equations with
//! multipliers,
//!
//! ```text
//! [M(q)  W(q)^T] [q_ddot]   [Q - C(q, q_dot) - dV/dq      ]
//! [W(q)  0     ] [lambda] = [-(d/dt)(W q_dot + b)|q_ddot=0]
//! ```
//!
//! for constraints `W(q) q_dot + b(q, t) = 0`, solved numerically at one state, then mapped to
//! the rates of the quasi-velocities through the kinematics `q_dot = S(q, t) nu + s(q, t)`.
//! Each system supplies `M`, `V`, `W`, `b`, `Q`, `S`, `s` written by hand; the derivatives that
//! Lagrange's equations need (`C = M_dot q_dot - dT/dq` from `M`, `dV/dq`, `W_dot`, `S_dot`) are
//! taken by forward-mode dual numbers, exact to rounding, so that no difference quotient limits
//! the comparison and no symbolic algebra is shared with the generator.

use std::ops::{Add, Div, Index, Mul, Neg, Sub};

/// A dual number `v + d eps` with `eps^2 = 0`: evaluating `f` at `q + eps dq` gives `f(q)` and
/// the directional derivative `f'(q) dq`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct D {
    pub v: f64,
    pub d: f64,
}

pub fn c(v: f64) -> D {
    D { v, d: 0.0 }
}

impl D {
    pub fn sin(self) -> D {
        D {
            v: self.v.sin(),
            d: self.d * self.v.cos(),
        }
    }
    pub fn cos(self) -> D {
        D {
            v: self.v.cos(),
            d: -self.d * self.v.sin(),
        }
    }
    pub fn sqrt(self) -> D {
        let r = self.v.sqrt();
        D {
            v: r,
            d: self.d / (2.0 * r),
        }
    }
    pub fn powi(self, n: i32) -> D {
        D {
            v: self.v.powi(n),
            d: n as f64 * self.v.powi(n - 1) * self.d,
        }
    }
}

impl Add for D {
    type Output = D;
    fn add(self, o: D) -> D {
        D {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}
impl Sub for D {
    type Output = D;
    fn sub(self, o: D) -> D {
        D {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}
impl Mul for D {
    type Output = D;
    fn mul(self, o: D) -> D {
        D {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}
impl Div for D {
    type Output = D;
    fn div(self, o: D) -> D {
        D {
            v: self.v / o.v,
            d: (self.d * o.v - self.v * o.d) / (o.v * o.v),
        }
    }
}
impl Neg for D {
    type Output = D;
    fn neg(self) -> D {
        D { v: -self.v, d: -self.d }
    }
}

/// `D op f64` and `f64 op D`, so that hand-written formulas read like the textbook's.
macro_rules! with_f64 {
    ($($tr:ident $f:ident),*) => {$(
        impl $tr<f64> for D {
            type Output = D;
            fn $f(self, o: f64) -> D {
                self.$f(c(o))
            }
        }
        impl $tr<D> for f64 {
            type Output = D;
            fn $f(self, o: D) -> D {
                c(self).$f(o)
            }
        }
    )*};
}
with_f64!(Add add, Sub sub, Mul mul, Div div);

pub fn zeros(n: usize) -> Vec<D> {
    vec![c(0.0); n]
}

/// A 3 x 3 matrix of duals, row-major.
pub type M3 = [[D; 3]; 3];

pub fn matmul3(a: &M3, b: &M3) -> M3 {
    let mut r = [[c(0.0); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).fold(c(0.0), |s, k| s + a[i][k] * b[k][j]);
        }
    }
    r
}

pub fn rot_z(a: D) -> M3 {
    let (s, co) = (a.sin(), a.cos());
    [[co, -s, c(0.0)], [s, co, c(0.0)], [c(0.0), c(0.0), c(1.0)]]
}

pub fn rot_x(a: D) -> M3 {
    let (s, co) = (a.sin(), a.cos());
    [[c(1.0), c(0.0), c(0.0)], [c(0.0), co, -s], [c(0.0), s, co]]
}

pub fn rot_y(a: D) -> M3 {
    let (s, co) = (a.sin(), a.cos());
    [[co, c(0.0), s], [c(0.0), c(1.0), c(0.0)], [-s, c(0.0), co]]
}

/// The ZXZ Euler rotation `Rz(phi) Rx(theta) Rz(psi)` (body to space), as a product of the
/// elementary rotations rather than its expanded entries.
pub fn euler_zxz(phi: D, theta: D, psi: D) -> M3 {
    matmul3(&matmul3(&rot_z(phi), &rot_x(theta)), &rot_z(psi))
}

/// Parameter values by name, in the order of the spec's [parameters].
pub struct P {
    pub names: Vec<String>,
    pub values: Vec<f64>,
}

impl Index<&str> for P {
    type Output = f64;
    fn index(&self, name: &str) -> &f64 {
        let i = self.names.iter().position(|n| n == name);
        &self.values[i.unwrap_or_else(|| panic!("no parameter `{name}`"))]
    }
}

/// Adds `mass * J^T J` to the n x n mass matrix `m`, for the rows of a velocity Jacobian `J`
/// (a point's velocity components, or angular velocity components with `mass` = the inertia
/// about that axis): how T = 1/2 m |v|^2 turns into M.
pub fn add_body(m: &mut [D], mass: D, rows: &[Vec<D>]) {
    let n = rows[0].len();
    for r in rows {
        for i in 0..n {
            for j in 0..n {
                m[i * n + j] = m[i * n + j] + mass * r[i] * r[j];
            }
        }
    }
}

/// Adds `J^T I J` for an angular-velocity Jacobian (3 rows) and a 3 x 3 inertia tensor.
pub fn add_rotation(m: &mut [D], inertia: &[[f64; 3]; 3], rows: &[Vec<D>; 3]) {
    let n = rows[0].len();
    for a in 0..3 {
        for b in 0..3 {
            for i in 0..n {
                for j in 0..n {
                    m[i * n + j] = m[i * n + j] + inertia[a][b] * rows[a][i] * rows[b][j];
                }
            }
        }
    }
}

/// A mechanical system in its unreduced coordinates, written by hand.
pub trait Unreduced {
    /// The number of coordinates q (in the spec's [coordinates] order).
    fn coordinates(&self) -> usize;
    /// M(q), n x n row-major.
    fn mass(&self, p: &P, q: &[D]) -> Vec<D>;
    fn potential(&self, _p: &P, _q: &[D]) -> D {
        c(0.0)
    }
    /// The rows of W(q).
    fn constraints(&self, _p: &P, _q: &[D]) -> Vec<Vec<D>> {
        Vec::new()
    }
    /// b(q, t) of `W q_dot + b = 0` (zero for homogeneous constraints).
    fn affine(&self, p: &P, _t: D, q: &[D]) -> Vec<D> {
        zeros(self.constraints(p, q).len())
    }
    /// The applied and dissipative generalized forces Q(t, q, q_dot).
    fn force(&self, _p: &P, _t: f64, q: &[f64], _qd: &[f64]) -> Vec<f64> {
        vec![0.0; q.len()]
    }
    /// S(q, t): n rows of one entry per quasi-velocity.
    fn kinematics(&self, p: &P, t: D, q: &[D]) -> Vec<Vec<D>>;
    /// s(q, t), the affine part of the kinematics.
    fn drift(&self, _p: &P, _t: D, q: &[D]) -> Vec<D> {
        zeros(q.len())
    }
    /// q from the shape part of the reduced state and the group coordinates.
    fn configuration(&self, p: &P, shape: &[f64], group: &[f64]) -> Vec<f64>;
    /// The shape variables as functions of q (the spec's [reduction] shape).
    fn shape(&self, _q: &[D]) -> Vec<D> {
        Vec::new()
    }
    /// Moves a random reduced state onto the admissible set (a holonomic loop closure).
    fn admissible(&self, _p: &P, _xi: &mut [f64]) {}
}

/// The oracle's answer at one state.
pub struct Oracle {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// Reduced rates: the quasi-velocities' then the shape variables'.
    pub rates: Vec<f64>,
    /// The size of the terms the rates are made of (|q_ddot|, |S_dot nu|, |rates|).
    pub rates_scale: f64,
    pub energy: f64,
    pub energy_scale: f64,
    /// dE/dt: the power of Q and of the constraint forces (nonzero only for affine constraints).
    pub power: f64,
    pub power_scale: f64,
    /// |W q_dot + b|, |S nu' - (q_ddot - S_dot nu - s_dot)|: the oracle's own consistency.
    pub constraint_residual: f64,
    pub kinematic_residual: f64,
    /// The multipliers in the spec's convention, `M q_ddot + M_dot q_dot - dT/dq + dV/dq = Q +
    /// W^T lambda`, one per constraint row.
    pub lambda: Vec<f64>,
    /// The size of the terms of the force balance that determines them (|M q_ddot|, |h|).
    pub lambda_scale: f64,
}

fn seeded(x: &[f64], dx: &[f64]) -> Vec<D> {
    x.iter().zip(dx).map(|(&v, &d)| D { v, d }).collect()
}

fn inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Evaluates the unreduced equations at the reduced state `xi` (quasi-velocities first, then the
/// shape variables), the group coordinates `group` and time `t`.
pub fn oracle(sys: &dyn Unreduced, p: &P, t: f64, xi: &[f64], group: &[f64]) -> Oracle {
    let n = sys.coordinates();
    let zero = vec![0.0; n];
    let unit = |i: usize| -> Vec<f64> { (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect() };
    let probe = sys.kinematics(p, c(t), &seeded(&vec![0.0; n], &zero));
    let m_count = probe[0].len();
    let (nu, shape) = xi.split_at(m_count);
    let q = sys.configuration(p, shape, group);
    let qv = seeded(&q, &zero);

    let s = sys.kinematics(p, c(t), &qv);
    let drift = sys.drift(p, c(t), &qv);
    let qd: Vec<f64> = (0..n)
        .map(|i| (0..m_count).map(|a| s[i][a].v * nu[a]).sum::<f64>() + drift[i].v)
        .collect();

    // Lagrange: M q_ddot + M_dot q_dot - dT/dq + dV/dq = Q (+ constraint forces).
    let along_qd = seeded(&q, &qd);
    let mass = sys.mass(p, &qv);
    let mass_dot = sys.mass(p, &along_qd);
    let force = sys.force(p, t, &q, &qd);
    let mut h = vec![0.0; n];
    for i in 0..n {
        let dm = sys.mass(p, &seeded(&q, &unit(i)));
        let dt_dq: f64 = (0..n)
            .flat_map(|j| (0..n).map(move |k| (j, k)))
            .map(|(j, k)| 0.5 * qd[j] * dm[j * n + k].d * qd[k])
            .sum();
        let dv_dq = sys.potential(p, &seeded(&q, &unit(i))).d;
        let mdot_qd: f64 = (0..n).map(|j| mass_dot[i * n + j].d * qd[j]).sum();
        h[i] = force[i] - mdot_qd + dt_dq - dv_dq;
    }

    // d/dt (W q_dot + b) = W q_ddot + (W_dot q_dot + b_dot): the second part is the derivative
    // along (q_dot, 1) with q_dot held.
    let w = sys.constraints(p, &qv);
    let k = w.len();
    let w_dot = sys.constraints(p, &along_qd);
    let b_dot = sys.affine(p, D { v: t, d: 1.0 }, &along_qd);
    let size = n + k;
    let mut a = vec![0.0; size * size];
    let mut rhs = vec![0.0; size];
    for i in 0..n {
        for j in 0..n {
            a[i * size + j] = mass[i * n + j].v;
        }
        rhs[i] = h[i];
    }
    for (r, row) in w.iter().enumerate() {
        for j in 0..n {
            a[(n + r) * size + j] = row[j].v;
            a[j * size + n + r] = row[j].v;
        }
        let wdot_qd: f64 = (0..n).map(|j| w_dot[r][j].d * qd[j]).sum();
        rhs[n + r] = -(wdot_qd + b_dot[r].d);
    }
    let solution = solve(a, size, rhs);
    let (qdd, lambda) = solution.split_at(n);
    let m_qdd: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| mass[i * n + j].v * qdd[j]).sum())
        .collect();

    // q_ddot = S nu' + (S_dot nu + s_dot): solve for nu' in the least-squares sense (S has full
    // column rank); the residual says whether the dynamics respect the kinematics.
    let time_seed = D { v: t, d: 1.0 };
    let s_dot = sys.kinematics(p, time_seed, &along_qd);
    let drift_dot = sys.drift(p, time_seed, &along_qd);
    let sdot_nu: Vec<f64> = (0..n)
        .map(|i| (0..m_count).map(|a| s_dot[i][a].d * nu[a]).sum::<f64>() + drift_dot[i].d)
        .collect();
    let target: Vec<f64> = (0..n).map(|i| qdd[i] - sdot_nu[i]).collect();
    let s_values: Vec<Vec<f64>> = s.iter().map(|row| row.iter().map(|x| x.v).collect()).collect();
    let (nu_dot, kinematic_residual) = least_squares(&s_values, &target);
    let shape_dot: Vec<f64> = sys.shape(&along_qd).iter().map(|x| x.d).collect();
    let rates: Vec<f64> = nu_dot.iter().chain(&shape_dot).copied().collect();

    let kinetic: f64 = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| 0.5 * qd[i] * mass[i * n + j].v * qd[j])
        .sum();
    let potential = sys.potential(p, &qv).v;
    let b = sys.affine(p, c(t), &qv);
    let residuals: Vec<f64> = w
        .iter()
        .zip(&b)
        .map(|(row, b)| (0..n).map(|j| row[j].v * qd[j]).sum::<f64>() + b.v)
        .collect();
    // The constraint force -W^T lambda does work -lambda . (W q_dot) = lambda . b.
    let constraint_terms: Vec<f64> = lambda.iter().zip(&b).map(|(l, b)| l * b.v).collect();
    let constraint_power: f64 = constraint_terms.iter().sum();
    // The generator writes the same work along the drift s of the kinematics, from the
    // equations of motion: s . (M q_ddot - h); the magnitudes of its products count too.
    let drift_work_terms: Vec<f64> = (0..n)
        .flat_map(|i| {
            let m_qdd: f64 = (0..n).map(|j| mass[i * n + j].v * qdd[j]).sum();
            [drift[i].v * m_qdd, drift[i].v * h[i]]
        })
        .collect();
    let applied: Vec<f64> = force.iter().zip(&qd).map(|(f, v)| f * v).collect();
    Oracle {
        rates_scale: inf(&rates).max(inf(qdd)).max(inf(&sdot_nu)),
        q,
        qdd: qdd.to_vec(),
        rates,
        energy: kinetic + potential,
        energy_scale: kinetic.abs() + potential.abs(),
        power: applied.iter().sum::<f64>() + constraint_power,
        // The magnitude of the terms, as for the other scales: the constraint forces of two
        // constraints can work against each other (the turntable ball), and a total that
        // cancels to 1e-6 of its terms is no scale for the rounding of a different formula.
        power_scale: applied
            .iter()
            .chain(&constraint_terms)
            .chain(&drift_work_terms)
            .map(|x| x.abs())
            .sum::<f64>(),
        constraint_residual: inf(&residuals),
        kinematic_residual,
        // The system above carries W^T lambda on the left, the spec's convention on the right.
        lambda: lambda.iter().map(|l| -l).collect(),
        lambda_scale: inf(&m_qdd).max(inf(&h)),
        qd,
    }
}

/// Gaussian elimination with partial pivoting, `a` row-major `n x n`.
pub fn solve(mut a: Vec<f64>, n: usize, mut b: Vec<f64>) -> Vec<f64> {
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap();
        for j in 0..n {
            a.swap(k * n + j, p * n + j);
        }
        b.swap(k, p);
        for i in (k + 1)..n {
            let l = a[i * n + k] / a[k * n + k];
            for j in k..n {
                a[i * n + j] -= l * a[k * n + j];
            }
            b[i] -= l * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = ((i + 1)..n).map(|j| a[i * n + j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i * n + i];
    }
    x
}

/// `min |A x - b|` by Householder QR (A has full column rank): x and the residual norm.
pub fn least_squares(a: &[Vec<f64>], b: &[f64]) -> (Vec<f64>, f64) {
    let (rows, cols) = (a.len(), a[0].len());
    let mut r: Vec<Vec<f64>> = a.to_vec();
    let mut y = b.to_vec();
    for k in 0..cols {
        let norm = (k..rows).map(|i| r[i][k] * r[i][k]).sum::<f64>().sqrt();
        let alpha = if r[k][k] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = (k..rows).map(|i| r[i][k]).collect();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        for j in k..cols {
            let dot: f64 = (k..rows).map(|i| v[i - k] * r[i][j]).sum();
            for i in k..rows {
                r[i][j] -= 2.0 * dot / vv * v[i - k];
            }
        }
        let dot: f64 = (k..rows).map(|i| v[i - k] * y[i]).sum();
        for i in k..rows {
            y[i] -= 2.0 * dot / vv * v[i - k];
        }
    }
    let mut x = vec![0.0; cols];
    for i in (0..cols).rev() {
        let s: f64 = ((i + 1)..cols).map(|j| r[i][j] * x[j]).sum();
        x[i] = (y[i] - s) / r[i][i];
    }
    let residual = y[cols..].iter().map(|v| v * v).sum::<f64>().sqrt();
    (x, residual)
}
