//! Hand-written test models with analytic answers, implementing the full runtime contract, and
//! small dense linear-algebra helpers for the oracles.
#![allow(dead_code)]

use sleigh_generated::{Model, ModelInfo, Parts};

pub fn info(name: &str, states: &[&str], params: &[(&str, f64)], outputs: &[&str]) -> ModelInfo {
    ModelInfo {
        name: name.into(),
        description: format!("test model {name}"),
        state_names: states.iter().map(|s| s.to_string()).collect(),
        velocity_indices: vec![],
        parameter_names: params.iter().map(|p| p.0.to_string()).collect(),
        parameter_defaults: params.iter().map(|p| p.1).collect(),
        parameter_docs: params.iter().map(|p| format!("parameter {}", p.0)).collect(),
        group_names: vec![],
        output_names: outputs.iter().map(|s| s.to_string()).collect(),
        // The test models that are forced call their forcing frequency Omega.
        forcing_frequency: params.iter().any(|p| p.0 == "Omega").then(|| "Omega".into()),
        spec_hash: "test".into(),
        ..ModelInfo::default()
    }
}

/// Row-major `n x n` product.
pub fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            for j in 0..n {
                c[i * n + j] += a[i * n + k] * b[k * n + j];
            }
        }
    }
    c
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

pub fn max_abs(a: &[f64]) -> f64 {
    a.iter().map(|x| x.abs()).fold(0.0, f64::max)
}

/// `exp(a)` by scaling and squaring with a degree-20 Taylor polynomial: scale so that the
/// max-row-sum norm is below 1/2, where the truncated series is accurate to rounding, then
/// square back.
pub fn expm(a: &[f64], n: usize) -> Vec<f64> {
    let norm = (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.5 {
        scale *= 0.5;
        squarings += 1;
    }
    let a: Vec<f64> = a.iter().map(|v| v * scale).collect();
    let mut result = vec![0.0; n * n];
    let mut term = vec![0.0; n * n];
    for i in 0..n {
        result[i * n + i] = 1.0;
        term[i * n + i] = 1.0;
    }
    for k in 1..=20 {
        term = matmul(&term, &a, n).iter().map(|v| v / k as f64).collect();
        for (r, t) in result.iter_mut().zip(&term) {
            *r += t;
        }
    }
    for _ in 0..squarings {
        result = matmul(&result, &result, n);
    }
    result
}

/// Determinant by Gaussian elimination with partial pivoting.
pub fn det(a: &[f64], n: usize) -> f64 {
    let mut m = a.to_vec();
    let mut det = 1.0;
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i * n + k].abs().total_cmp(&m[j * n + k].abs()))
            .unwrap_or(k);
        if m[p * n + k] == 0.0 {
            return 0.0;
        }
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            det = -det;
        }
        det *= m[k * n + k];
        for i in k + 1..n {
            let l = m[i * n + k] / m[k * n + k];
            for j in k..n {
                m[i * n + j] -= l * m[k * n + j];
            }
        }
    }
    det
}

/// `x' = A x + amp * b sin(omega t)`, `N = I`; energy `|x|^2 / 2`. Parameters `[amp, omega]`.
pub struct Linear {
    pub info: ModelInfo,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub p: Vec<f64>,
    pub parts: Parts,
}

impl Linear {
    pub fn new(a: Vec<f64>, b: Vec<f64>, amp: f64, omega: f64) -> Self {
        let n = b.len();
        assert_eq!(a.len(), n * n);
        let names: Vec<String> = (0..n).map(|i| format!("x{i}")).collect();
        let states: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
        Linear {
            info: info("linear", &states, &[("amp", amp), ("omega", omega)], &[]),
            a,
            b,
            p: vec![amp, omega],
            parts: Parts::ALL,
        }
    }

    /// A general (non-normal, non-symmetric) 4x4 matrix with eigenvalues of both signs of real
    /// part and a complex pair.
    pub fn general4() -> Self {
        let a = vec![
            -0.3, 1.2, 0.4, -0.1, //
            -1.1, -0.2, 0.3, 0.5, //
            0.2, -0.4, 0.1, 0.9, //
            0.0, 0.3, -0.8, -0.5,
        ];
        Linear::new(a, vec![1.0, -0.5, 0.25, 2.0], 0.7, 1.3)
    }

    fn n(&self) -> usize {
        self.b.len()
    }
}

impl Model for Linear {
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
    fn mass_matrix(&self, _: &[f64], out: &mut [f64]) {
        let n = self.n();
        for (e, o) in out.iter_mut().enumerate() {
            *o = if e % (n + 1) == 0 { 1.0 } else { 0.0 };
        }
    }
    fn autonomous_force(&self, x: &[f64], out: &mut [f64]) {
        let n = self.n();
        for (i, o) in out.iter_mut().enumerate() {
            *o = (0..n).map(|j| self.a[i * n + j] * x[j]).sum();
        }
    }
    fn forcing(&self, t: f64, _: &[f64], out: &mut [f64]) {
        let s = if self.parts.forcing {
            self.p[0] * (self.p[1] * t).sin()
        } else {
            0.0
        };
        for (o, b) in out.iter_mut().zip(&self.b) {
            *o = b * s;
        }
    }
    fn rhs(&self, t: f64, x: &[f64], out: &mut [f64]) {
        // N = I: the force itself, without allocation.
        let n = self.n();
        let s = if self.parts.forcing {
            self.p[0] * (self.p[1] * t).sin()
        } else {
            0.0
        };
        for (i, o) in out.iter_mut().enumerate() {
            *o = (0..n).map(|j| self.a[i * n + j] * x[j]).sum::<f64>() + self.b[i] * s;
        }
    }
    fn jacobian(&self, _: f64, _: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&self.a);
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        self.jacobian(t, x, jac);
    }
    fn param_jacobian(&self, t: f64, _: &[f64], out: &mut [f64]) {
        let (amp, omega) = (self.p[0], self.p[1]);
        let on = if self.parts.forcing { 1.0 } else { 0.0 };
        for (i, b) in self.b.iter().enumerate() {
            out[2 * i] = on * b * (omega * t).sin();
            out[2 * i + 1] = on * b * amp * t * (omega * t).cos();
        }
    }
    fn energy(&self, x: &[f64]) -> f64 {
        0.5 * x.iter().map(|v| v * v).sum::<f64>()
    }
    fn power(&self, t: f64, x: &[f64]) -> f64 {
        let mut f = vec![0.0; self.n()];
        self.rhs(t, x, &mut f);
        x.iter().zip(&f).map(|(a, b)| a * b).sum()
    }
    fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
}

/// Mass on a spring: state `[q, v]`, `N = diag(1, m)`, `g = (v, -k q)`. Parameters `[m, k]`.
pub struct Oscillator {
    pub info: ModelInfo,
    pub p: Vec<f64>,
    pub parts: Parts,
}

impl Oscillator {
    pub fn new(m: f64, k: f64) -> Self {
        Oscillator {
            info: info("oscillator", &["q", "v"], &[("m", m), ("k", k)], &[]),
            p: vec![m, k],
            parts: Parts::ALL,
        }
    }
}

impl Model for Oscillator {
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
    fn mass_matrix(&self, _: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.0, 0.0, self.p[0]]);
    }
    fn autonomous_force(&self, x: &[f64], out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -self.p[1] * x[0];
    }
    fn forcing(&self, _: f64, _: &[f64], out: &mut [f64]) {
        out.fill(0.0);
    }
    fn rhs(&self, _: f64, x: &[f64], out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -self.p[1] * x[0] / self.p[0];
    }
    fn jacobian(&self, _: f64, _: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[0.0, 1.0, -self.p[1] / self.p[0], 0.0]);
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        self.jacobian(t, x, jac);
    }
    fn param_jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        let (m, k) = (self.p[0], self.p[1]);
        out.copy_from_slice(&[0.0, 0.0, k * x[0] / (m * m), -x[0] / m]);
    }
    fn energy(&self, x: &[f64]) -> f64 {
        0.5 * self.p[0] * x[1] * x[1] + 0.5 * self.p[1] * x[0] * x[0]
    }
    fn power(&self, _: f64, _: &[f64]) -> f64 {
        0.0
    }
    fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
}

/// Pendulum `q'' = -w2 sin q`: state `[q, v]`, parameter `[w2]`.
pub struct Pendulum {
    pub info: ModelInfo,
    pub p: Vec<f64>,
    pub parts: Parts,
}

impl Pendulum {
    pub fn new(w2: f64) -> Self {
        Pendulum {
            info: info("pendulum", &["q", "v"], &[("w2", w2)], &[]),
            p: vec![w2],
            parts: Parts::ALL,
        }
    }
}

impl Model for Pendulum {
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
    fn mass_matrix(&self, _: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    }
    fn autonomous_force(&self, x: &[f64], out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -self.p[0] * x[0].sin();
    }
    fn forcing(&self, _: f64, _: &[f64], out: &mut [f64]) {
        out.fill(0.0);
    }
    fn rhs(&self, _: f64, x: &[f64], out: &mut [f64]) {
        self.autonomous_force(x, out);
    }
    fn jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[0.0, 1.0, -self.p[0] * x[0].cos(), 0.0]);
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        self.jacobian(t, x, jac);
    }
    fn param_jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[0.0, -x[0].sin()]);
    }
    fn energy(&self, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + self.p[0] * (1.0 - x[0].cos())
    }
    fn power(&self, _: f64, _: &[f64]) -> f64 {
        0.0
    }
    fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
}

/// Forced Van der Pol oscillator `q'' = mu (1 - q^2) q' - q + a cos(w t)`: state `[q, v]`,
/// parameters `[mu, a, w]`; the `mu` term is the dissipation, the `a` term the forcing.
pub struct VanDerPol {
    pub info: ModelInfo,
    pub p: Vec<f64>,
    pub parts: Parts,
}

impl VanDerPol {
    pub fn new(mu: f64, a: f64, w: f64) -> Self {
        VanDerPol {
            info: info("van_der_pol", &["q", "v"], &[("mu", mu), ("a", a), ("w", w)], &[]),
            p: vec![mu, a, w],
            parts: Parts::ALL,
        }
    }
    fn mu(&self) -> f64 {
        if self.parts.dissipation { self.p[0] } else { 0.0 }
    }
    fn a(&self) -> f64 {
        if self.parts.forcing { self.p[1] } else { 0.0 }
    }
}

impl Model for VanDerPol {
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
    fn mass_matrix(&self, _: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    }
    fn autonomous_force(&self, x: &[f64], out: &mut [f64]) {
        out[0] = x[1];
        out[1] = self.mu() * (1.0 - x[0] * x[0]) * x[1] - x[0];
    }
    fn forcing(&self, t: f64, _: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
        out[1] = self.a() * (self.p[2] * t).cos();
    }
    fn rhs(&self, t: f64, x: &[f64], out: &mut [f64]) {
        self.autonomous_force(x, out);
        out[1] += self.a() * (self.p[2] * t).cos();
    }
    fn jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        let mu = self.mu();
        out.copy_from_slice(&[0.0, 1.0, -2.0 * mu * x[0] * x[1] - 1.0, mu * (1.0 - x[0] * x[0])]);
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        self.jacobian(t, x, jac);
    }
    fn param_jacobian(&self, t: f64, x: &[f64], out: &mut [f64]) {
        let d = if self.parts.dissipation { 1.0 } else { 0.0 };
        let f = if self.parts.forcing { 1.0 } else { 0.0 };
        let w = self.p[2];
        out.copy_from_slice(&[
            0.0,
            0.0,
            0.0,
            d * (1.0 - x[0] * x[0]) * x[1],
            f * (w * t).cos(),
            -f * self.p[1] * t * (w * t).sin(),
        ]);
    }
    fn energy(&self, x: &[f64]) -> f64 {
        0.5 * (x[0] * x[0] + x[1] * x[1])
    }
    fn power(&self, t: f64, x: &[f64]) -> f64 {
        x[1] * (self.mu() * (1.0 - x[0] * x[0]) * x[1] + self.a() * (self.p[2] * t).cos())
    }
    fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
}

/// Kepler problem `q'' = -mu q / |q|^3`: state `[q1, q2, p1, p2]`, parameter `[mu]`; output:
/// the angular momentum.
pub struct Kepler {
    pub info: ModelInfo,
    pub p: Vec<f64>,
    pub parts: Parts,
}

impl Kepler {
    pub fn new(mu: f64) -> Self {
        Kepler {
            info: info(
                "kepler",
                &["q1", "q2", "p1", "p2"],
                &[("mu", mu)],
                &["angular_momentum"],
            ),
            p: vec![mu],
            parts: Parts::ALL,
        }
    }

    /// Pericentre of the orbit of semi-major axis 1 and eccentricity `e` (period `2 pi` for
    /// `mu = 1`).
    pub fn pericentre(e: f64) -> [f64; 4] {
        [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()]
    }
}

impl Model for Kepler {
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
    fn mass_matrix(&self, _: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for i in 0..4 {
            out[i * 4 + i] = 1.0;
        }
    }
    fn autonomous_force(&self, x: &[f64], out: &mut [f64]) {
        self.rhs(0.0, x, out);
    }
    fn forcing(&self, _: f64, _: &[f64], out: &mut [f64]) {
        out.fill(0.0);
    }
    fn rhs(&self, _: f64, x: &[f64], out: &mut [f64]) {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let c = -self.p[0] / (r2 * r2.sqrt());
        out[0] = x[2];
        out[1] = x[3];
        out[2] = c * x[0];
        out[3] = c * x[1];
    }
    fn jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        let (q1, q2) = (x[0], x[1]);
        let r2 = q1 * q1 + q2 * q2;
        let r3 = r2 * r2.sqrt();
        let r5 = r3 * r2;
        let mu = self.p[0];
        out.fill(0.0);
        out[2] = 1.0;
        out[7] = 1.0;
        out[8] = -mu / r3 + 3.0 * mu * q1 * q1 / r5;
        out[9] = 3.0 * mu * q1 * q2 / r5;
        out[12] = 3.0 * mu * q1 * q2 / r5;
        out[13] = -mu / r3 + 3.0 * mu * q2 * q2 / r5;
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        self.jacobian(t, x, jac);
    }
    fn param_jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let r3 = r2 * r2.sqrt();
        out.copy_from_slice(&[0.0, 0.0, -x[0] / r3, -x[1] / r3]);
    }
    // One parameter: its column is the whole matrix, without the default's temporary (the
    // allocation test runs sensitivities of this model).
    fn param_derivative(&self, t: f64, x: &[f64], _: &[f64], _: usize, out: &mut [f64]) {
        self.param_jacobian(t, x, &mut out[..4]);
    }
    fn energy(&self, x: &[f64]) -> f64 {
        0.5 * (x[2] * x[2] + x[3] * x[3]) - self.p[0] / (x[0] * x[0] + x[1] * x[1]).sqrt()
    }
    fn power(&self, _: f64, _: &[f64]) -> f64 {
        0.0
    }
    fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn outputs(&self, x: &[f64], _: &[f64], out: &mut [f64]) {
        out[0] = x[0] * x[3] - x[1] * x[2];
    }
}

/// `x' = c x^2` (blows up at `t = t0 + 1 / (c x0)`): state `[x]`, parameter `[c]`.
pub struct Riccati {
    pub info: ModelInfo,
    pub p: Vec<f64>,
    pub parts: Parts,
}

impl Riccati {
    pub fn new(c: f64) -> Self {
        Riccati {
            info: info("riccati", &["x"], &[("c", c)], &[]),
            p: vec![c],
            parts: Parts::ALL,
        }
    }
}

impl Model for Riccati {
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
    fn mass_matrix(&self, _: &[f64], out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn autonomous_force(&self, x: &[f64], out: &mut [f64]) {
        out[0] = self.p[0] * x[0] * x[0];
    }
    fn forcing(&self, _: f64, _: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
    }
    fn rhs(&self, _: f64, x: &[f64], out: &mut [f64]) {
        out[0] = self.p[0] * x[0] * x[0];
    }
    fn jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        out[0] = 2.0 * self.p[0] * x[0];
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        self.jacobian(t, x, jac);
    }
    fn param_jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        out[0] = x[0] * x[0];
    }
    fn energy(&self, x: &[f64]) -> f64 {
        0.5 * x[0] * x[0]
    }
    fn power(&self, _: f64, x: &[f64]) -> f64 {
        self.p[0] * x[0] * x[0] * x[0]
    }
    fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
}

/// `x' = cos(w t)` (pure forcing, `x = sin(w t) / w` from 0): state `[x]`, parameter `[w]`.
pub struct Quadrature {
    pub info: ModelInfo,
    pub p: Vec<f64>,
    pub parts: Parts,
}

impl Quadrature {
    pub fn new(w: f64) -> Self {
        Quadrature {
            info: info("quadrature", &["x"], &[("w", w)], &[]),
            p: vec![w],
            parts: Parts::ALL,
        }
    }
}

impl Model for Quadrature {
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
    fn mass_matrix(&self, _: &[f64], out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn autonomous_force(&self, _: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
    }
    fn forcing(&self, t: f64, _: &[f64], out: &mut [f64]) {
        out[0] = if self.parts.forcing { (self.p[0] * t).cos() } else { 0.0 };
    }
    fn rhs(&self, t: f64, x: &[f64], out: &mut [f64]) {
        self.forcing(t, x, out);
    }
    fn jacobian(&self, _: f64, _: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        self.jacobian(t, x, jac);
    }
    fn param_jacobian(&self, t: f64, _: &[f64], out: &mut [f64]) {
        out[0] = if self.parts.forcing {
            -t * (self.p[0] * t).sin()
        } else {
            0.0
        };
    }
    fn energy(&self, x: &[f64]) -> f64 {
        0.5 * x[0] * x[0]
    }
    fn power(&self, t: f64, x: &[f64]) -> f64 {
        let mut f = [0.0];
        self.forcing(t, x, &mut f);
        x[0] * f[0]
    }
    fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
}

/// A model whose right-hand side is NaN for `x > limit` (as a singular mass matrix makes it):
/// `x' = 1`. State `[x]`, parameter `[limit]`.
pub struct Cliff {
    pub info: ModelInfo,
    pub p: Vec<f64>,
    pub parts: Parts,
}

impl Cliff {
    pub fn new(limit: f64) -> Self {
        Cliff {
            info: info("cliff", &["x"], &[("limit", limit)], &[]),
            p: vec![limit],
            parts: Parts::ALL,
        }
    }
}

impl Model for Cliff {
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
        out[0] = if x[0] > self.p[0] { 0.0 } else { 1.0 };
    }
    fn autonomous_force(&self, _: &[f64], out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn forcing(&self, _: f64, _: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
    }
    fn rhs(&self, _: f64, x: &[f64], out: &mut [f64]) {
        // N^-1 g with N = 0 past the limit: 1 / 0 * ... made NaN as the contract says.
        out[0] = if x[0] > self.p[0] { f64::NAN } else { 1.0 };
    }
    fn jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        out[0] = if x[0] > self.p[0] { f64::NAN } else { 0.0 };
    }
    fn rhs_and_jacobian(&self, t: f64, x: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, x, rhs);
        self.jacobian(t, x, jac);
    }
    fn param_jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
        out[0] = if x[0] > self.p[0] { f64::NAN } else { 0.0 };
    }
    fn energy(&self, x: &[f64]) -> f64 {
        x[0]
    }
    fn power(&self, _: f64, _: &[f64]) -> f64 {
        1.0
    }
    fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
}
