//! The two-link Chaplygin sleigh of docs/model.md, written by hand: the reduced state
//! `xi = (u, w1, w2, delta)`, `N(delta) xi' = g(xi) + f(t)`, with the study's scaled parameters
//! `(eps, gamma, r, alpha, c, A, Omega)` (defaults `(0.15, 1/12, 1, sqrt(10), 0.001, 1, 21)`):
//! `m1 = eps, m2 = 1 - eps, b = eps, a = 2 eps, d = 1 - eps`, `I1 = gamma m1 (16 eps^2 + r^2)`,
//! `I2 = gamma m2 (16 (1 - eps)^2 + r^2)`, `K = alpha^2`, `c_u = c_w = c_d = c`,
//! `tau = A sin(Omega t)`. `Parts::CONSERVATIVE` drops `c` (dissipation) and `A` (forcing).
//!
//! The Jacobian is analytic, `J = N^-1 (dg/dxi - (dN/d delta) xi' e_delta^T)`; the parameter
//! Jacobian is by central differences of `rhs` (this test model only).
#![allow(dead_code)]

use sleigh_generated::{Locomotion, Model, ModelInfo, Parts};

pub const EPS: usize = 0;
pub const GAMMA: usize = 1;
pub const R: usize = 2;
pub const ALPHA: usize = 3;
pub const C: usize = 4;
pub const AMP: usize = 5;
pub const OMEGA: usize = 6;

/// The physical constants derived from the parameters.
#[derive(Clone, Copy, Debug)]
pub struct Derived {
    pub m1: f64,
    pub m2: f64,
    pub b: f64,
    pub a: f64,
    pub d: f64,
    pub i1: f64,
    pub i2: f64,
    pub k: f64,
    /// Damping coefficient in effect (0 without dissipation).
    pub c: f64,
    /// Forcing amplitude in effect (0 without forcing).
    pub amp: f64,
    pub omega: f64,
}

pub struct Sleigh {
    info: ModelInfo,
    p: Vec<f64>,
    parts: Parts,
}

impl Default for Sleigh {
    fn default() -> Self {
        Sleigh::new()
    }
}

impl Sleigh {
    pub fn new() -> Self {
        let names = ["eps", "gamma", "r", "alpha", "c", "A", "Omega"];
        let defaults = vec![0.15, 1.0 / 12.0, 1.0, 10f64.sqrt(), 0.001, 1.0, 21.0];
        let info = ModelInfo {
            name: "two_link_sleigh_test".into(),
            description: "hand-written two-link Chaplygin sleigh (test model)".into(),
            state_names: ["u", "w1", "w2", "delta"].iter().map(|s| s.to_string()).collect(),
            velocity_indices: vec![0, 1, 2],
            parameter_names: names.iter().map(|s| s.to_string()).collect(),
            parameter_defaults: defaults.clone(),
            parameter_docs: names.iter().map(|s| format!("parameter {s}")).collect(),
            group_names: ["x", "y", "theta"].iter().map(|s| s.to_string()).collect(),
            output_names: vec![],
            forcing_frequency: Some("Omega".into()),
            locomotion: Locomotion {
                heading_rate: Some("w1".into()),
                heading: Some("theta".into()),
                position: None,
            },
            spec_hash: "test".into(),
            ..ModelInfo::default()
        };
        Sleigh {
            info,
            p: defaults,
            parts: Parts::ALL,
        }
    }

    pub fn conservative() -> Self {
        let mut s = Sleigh::new();
        s.set_parts(Parts::CONSERVATIVE);
        s
    }

    pub fn derived(&self) -> Derived {
        let eps = self.p[EPS];
        let (gamma, r) = (self.p[GAMMA], self.p[R]);
        let m1 = eps;
        let m2 = 1.0 - eps;
        Derived {
            m1,
            m2,
            b: eps,
            a: 2.0 * eps,
            d: 1.0 - eps,
            i1: gamma * m1 * (16.0 * eps * eps + r * r),
            i2: gamma * m2 * (16.0 * (1.0 - eps) * (1.0 - eps) + r * r),
            k: self.p[ALPHA] * self.p[ALPHA],
            c: if self.parts.dissipation { self.p[C] } else { 0.0 },
            amp: if self.parts.forcing { self.p[AMP] } else { 0.0 },
            omega: self.p[OMEGA],
        }
    }

    /// `dN/d delta` (4 x 4).
    fn mass_matrix_delta(&self, x: &[f64]) -> [f64; 16] {
        let q = self.derived();
        let (s, c) = x[3].sin_cos();
        let mut out = [0.0; 16];
        out[1] = -q.m2 * q.d * c;
        out[2] = -q.m2 * q.d * c;
        out[4] = out[1];
        out[8] = out[2];
        out[5] = -2.0 * q.m2 * q.a * q.d * s;
        out[6] = -q.m2 * q.a * q.d * s;
        out[9] = out[6];
        out
    }

    /// `dg/dxi` (4 x 4).
    fn force_jacobian(&self, x: &[f64]) -> [f64; 16] {
        let q = self.derived();
        let (u, w1, w2, de) = (x[0], x[1], x[2], x[3]);
        let (s, c) = de.sin_cos();
        let (m1, m2, a, b, d, k) = (q.m1, q.m2, q.a, q.b, q.d, q.k);
        let sum = w1 + w2;
        let coef = m1 * b + m2 * a + m2 * d * c;
        [
            -q.c,
            2.0 * (m1 * b + m2 * a) * w1 + 2.0 * m2 * d * c * sum,
            2.0 * m2 * d * c * sum,
            -m2 * d * s * sum * sum,
            //
            -coef * w1,
            2.0 * m2 * a * d * s * w2 - coef * u - q.c,
            m2 * a * d * s * (2.0 * w1 + 2.0 * w2),
            m2 * a * d * c * w2 * (2.0 * w1 + w2) + m2 * d * s * w1 * u,
            //
            -m2 * d * c * w1,
            -m2 * d * c * u - 2.0 * m2 * a * d * s * w1,
            -q.c,
            m2 * d * s * w1 * u - m2 * a * d * c * w1 * w1 - k,
            //
            0.0,
            0.0,
            1.0,
            0.0,
        ]
    }

    /// The analytic gradient of the energy (for checking finite differences).
    pub fn energy_gradient(&self, x: &[f64]) -> [f64; 4] {
        let q = self.derived();
        let (u, w1, w2, de) = (x[0], x[1], x[2], x[3]);
        let (s, c) = de.sin_cos();
        let (m1, m2, a, b, d) = (q.m1, q.m2, q.a, q.b, q.d);
        let j1 = q.i1 + m1 * b * b + m2 * a * a;
        let j2 = q.i2 + m2 * d * d;
        let sum = w1 + w2;
        [
            (m1 + m2) * u - m2 * d * s * sum,
            j1 * w1 + j2 * sum + m2 * a * d * c * (2.0 * w1 + w2) - m2 * d * s * u,
            j2 * sum + m2 * a * d * c * w1 - m2 * d * s * u,
            -m2 * a * d * s * w1 * sum - m2 * d * c * u * sum + q.k * de,
        ]
    }
}

/// Solve the 4 x 4 system `a x = b` in place by Gaussian elimination with partial pivoting
/// (NaN for a singular `a`, as the contract asks).
fn solve4(a: &[f64; 16], b: &mut [f64]) {
    let mut m = *a;
    for k in 0..4 {
        let p = (k..4).fold(k, |best, i| {
            if m[i * 4 + k].abs() > m[best * 4 + k].abs() {
                i
            } else {
                best
            }
        });
        if p != k {
            for j in 0..4 {
                m.swap(k * 4 + j, p * 4 + j);
            }
            b.swap(k, p);
        }
        let piv = m[k * 4 + k];
        for i in k + 1..4 {
            let l = m[i * 4 + k] / piv;
            for j in k..4 {
                m[i * 4 + j] -= l * m[k * 4 + j];
            }
            b[i] -= l * b[k];
        }
    }
    for i in (0..4).rev() {
        let mut s = b[i];
        for j in i + 1..4 {
            s -= m[i * 4 + j] * b[j];
        }
        b[i] = s / m[i * 4 + i];
    }
}

impl Model for Sleigh {
    fn info(&self) -> &ModelInfo {
        &self.info
    }
    fn params(&self) -> &[f64] {
        &self.p
    }
    fn set_params(&mut self, values: &[f64]) {
        self.p.copy_from_slice(values);
    }
    fn parts(&self) -> Parts {
        self.parts
    }
    fn set_parts(&mut self, parts: Parts) {
        self.parts = parts;
    }
    fn mass_matrix(&self, x: &[f64], out: &mut [f64]) {
        let q = self.derived();
        let (s, c) = x[3].sin_cos();
        let n12 = -q.m2 * q.d * s;
        let n22 = q.i1 + q.i2 + q.m1 * q.b * q.b + q.m2 * (q.a * q.a + q.d * q.d) + 2.0 * q.m2 * q.a * q.d * c;
        let n23 = q.i2 + q.m2 * q.d * q.d + q.m2 * q.a * q.d * c;
        let n33 = q.i2 + q.m2 * q.d * q.d;
        out.copy_from_slice(&[
            q.m1 + q.m2,
            n12,
            n12,
            0.0,
            n12,
            n22,
            n23,
            0.0,
            n12,
            n23,
            n33,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
        ]);
    }
    fn autonomous_force(&self, x: &[f64], out: &mut [f64]) {
        let q = self.derived();
        let (u, w1, w2, de) = (x[0], x[1], x[2], x[3]);
        let (s, c) = de.sin_cos();
        let (m1, m2, a, b, d) = (q.m1, q.m2, q.a, q.b, q.d);
        out[0] = (m1 * b + m2 * a) * w1 * w1 + m2 * d * c * (w1 + w2) * (w1 + w2) - q.c * u;
        out[1] = m2 * a * d * s * w2 * (2.0 * w1 + w2) - (m1 * b + m2 * a + m2 * d * c) * w1 * u - q.c * w1;
        out[2] = -m2 * d * c * w1 * u - m2 * a * d * s * w1 * w1 - q.k * de - q.c * w2;
        out[3] = w2;
    }
    fn forcing(&self, t: f64, _x: &[f64], out: &mut [f64]) {
        let q = self.derived();
        out.fill(0.0);
        out[2] = q.amp * (q.omega * t).sin();
    }
    fn rhs(&self, t: f64, x: &[f64], out: &mut [f64]) {
        let mut n = [0.0; 16];
        self.mass_matrix(x, &mut n);
        let mut g = [0.0; 4];
        let mut f = [0.0; 4];
        self.autonomous_force(x, &mut g);
        self.forcing(t, x, &mut f);
        for i in 0..4 {
            out[i] = g[i] + f[i];
        }
        solve4(&n, out);
    }
    fn jacobian(&self, t: f64, x: &[f64], out: &mut [f64]) {
        let mut rhs = [0.0; 4];
        self.rhs_and_jacobian(t, x, &mut rhs, out);
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        let mut n = [0.0; 16];
        self.mass_matrix(x, &mut n);
        let dg = self.force_jacobian(x);
        let dn = self.mass_matrix_delta(x);
        // Column k of J solves N J_k = dg/dxi_k - (dN/dxi_k) rhs; only delta (k = 3) enters N.
        for k in 0..4 {
            let mut col = [0.0; 4];
            for i in 0..4 {
                col[i] = dg[i * 4 + k];
                if k == 3 {
                    col[i] -= (0..4).map(|j| dn[i * 4 + j] * rhs[j]).sum::<f64>();
                }
            }
            solve4(&n, &mut col);
            for i in 0..4 {
                jac[i * 4 + k] = col[i];
            }
        }
    }
    fn param_jacobian(&self, t: f64, x: &[f64], out: &mut [f64]) {
        let np = self.p.len();
        let mut probe = Sleigh {
            info: self.info.clone(),
            p: self.p.clone(),
            parts: self.parts,
        };
        for k in 0..np {
            let h = 1e-6 * self.p[k].abs().max(1.0);
            let mut plus = [0.0; 4];
            let mut minus = [0.0; 4];
            probe.p[k] = self.p[k] + h;
            probe.rhs(t, x, &mut plus);
            probe.p[k] = self.p[k] - h;
            probe.rhs(t, x, &mut minus);
            probe.p[k] = self.p[k];
            for i in 0..4 {
                out[i * np + k] = (plus[i] - minus[i]) / (2.0 * h);
            }
        }
    }
    fn energy(&self, x: &[f64]) -> f64 {
        let q = self.derived();
        let (u, w1, w2, de) = (x[0], x[1], x[2], x[3]);
        let (s, c) = de.sin_cos();
        let (m1, m2, a, b, d) = (q.m1, q.m2, q.a, q.b, q.d);
        0.5 * (m1 + m2) * u * u
            + 0.5 * (q.i1 + m1 * b * b + m2 * a * a) * w1 * w1
            + 0.5 * (q.i2 + m2 * d * d) * (w1 + w2) * (w1 + w2)
            + m2 * a * d * c * w1 * (w1 + w2)
            - m2 * d * s * u * (w1 + w2)
            + 0.5 * q.k * de * de
    }
    fn power(&self, t: f64, x: &[f64]) -> f64 {
        let q = self.derived();
        let tau = q.amp * (q.omega * t).sin();
        -q.c * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) + tau * x[2]
    }
    fn group_rates(&self, x: &[f64], group: &[f64], out: &mut [f64]) {
        let (s, c) = group[2].sin_cos();
        out[0] = x[0] * c;
        out[1] = x[0] * s;
        out[2] = x[1];
    }
    fn outputs(&self, _x: &[f64], _group: &[f64], _out: &mut [f64]) {}
}
