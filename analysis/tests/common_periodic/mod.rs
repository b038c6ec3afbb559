//! Hand-written forced test models for the periodic-orbit tests, every trait method analytic,
//! built from a small vector-field description ([`Field`]) through the public adapter [`Ode`].
#![allow(dead_code)]

use sleigh_analysis::linalg::c64;
use sleigh_analysis::ode::Ode;
use std::sync::Arc;

/// A vector field `x' = F(t, x; p)` with its derivatives, written out by hand.
pub trait Field: Send + Sync {
    fn name(&self) -> &'static str;
    fn states(&self) -> &'static [&'static str];
    fn params(&self) -> &'static [&'static str];
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]);
    fn jac(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]);
    /// `dF/dp`, `dim x nparams` row-major.
    fn pjac(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]);
    fn energy(&self, p: &[f64], x: &[f64]) -> f64;
    fn power(&self, p: &[f64], t: f64, x: &[f64]) -> f64;
}

/// A [`Field`] as the public adapter [`Ode`], every derivative analytic. The test fields that
/// are forced call their forcing frequency Omega.
pub fn ode<F: Field + 'static>(field: F, values: &[f64]) -> Ode {
    assert_eq!(values.len(), field.params().len());
    let parameters: Vec<(&str, f64)> = field.params().iter().copied().zip(values.iter().copied()).collect();
    let (name, states, forced) = (field.name(), field.states(), field.params().contains(&"Omega"));
    let field = Arc::new(field);
    let (f1, f2, f3, f4) = (field.clone(), field.clone(), field.clone(), field.clone());
    let ode = Ode::new(name, states, &parameters, move |t, x, p, out| field.rhs(p, t, x, out))
        .expect("the test fields have unique names")
        .with_jacobian(move |t, x, p, out| f1.jac(p, t, x, out))
        .with_parameter_jacobian(move |t, x, p, out| f2.pjac(p, t, x, out))
        .with_energy(move |x, p| f3.energy(p, x))
        .with_power(move |t, x, p| f4.power(p, t, x));
    if forced {
        ode.with_forcing_frequency("Omega").expect("Omega is a parameter")
    } else {
        ode
    }
}

/// `x'' + c x' + k x = A cos(Omega t)`, state `(x, v)`, parameters `(c, k, A, Omega)`.
pub struct Oscillator;

impl Field for Oscillator {
    fn name(&self) -> &'static str {
        "oscillator"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "v"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["c", "k", "A", "Omega"]
    }
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -p[0] * x[1] - p[1] * x[0] + p[2] * (p[3] * t).cos();
    }
    fn jac(&self, p: &[f64], _t: f64, _x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[0.0, 1.0, -p[1], -p[0]]);
    }
    fn pjac(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        out[..4].fill(0.0);
        out[4] = -x[1];
        out[5] = -x[0];
        out[6] = (p[3] * t).cos();
        out[7] = -p[2] * t * (p[3] * t).sin();
    }
    fn energy(&self, p: &[f64], x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + 0.5 * p[1] * x[0] * x[0]
    }
    fn power(&self, p: &[f64], t: f64, x: &[f64]) -> f64 {
        -p[0] * x[1] * x[1] + p[2] * (p[3] * t).cos() * x[1]
    }
}

impl Oscillator {
    /// The periodic orbit `x = a cos(Omega t) + b sin(Omega t)` at `t = 0`: `(a, b Omega)` with
    /// `a = A (k - Omega^2) / D`, `b = A c Omega / D`, `D = (k - Omega^2)^2 + (c Omega)^2`.
    pub fn orbit(p: &[f64]) -> [f64; 2] {
        let (c, k, amp, w) = (p[0], p[1], p[2], p[3]);
        let d = (k - w * w).powi(2) + (c * w).powi(2);
        [amp * (k - w * w) / d, amp * c * w / d * w]
    }

    /// Amplitude `A / sqrt(D)` and phase `atan2(c Omega, k - Omega^2)`.
    pub fn amplitude_phase(p: &[f64]) -> (f64, f64) {
        let (c, k, amp, w) = (p[0], p[1], p[2], p[3]);
        let d = (k - w * w).powi(2) + (c * w).powi(2);
        (amp / d.sqrt(), (c * w).atan2(k - w * w))
    }

    /// `exp(A T)` for `A = [[0, 1], [-k, -c]]` (underdamped, `k > c^2/4`):
    /// `e^(-c T/2) [cos(w T) I + sin(w T)/w (A + c/2 I)]`, `w = sqrt(k - c^2/4)`.
    pub fn monodromy(p: &[f64], t: f64) -> [f64; 4] {
        let (c, k) = (p[0], p[1]);
        let w = (k - c * c / 4.0).sqrt();
        let e = (-c * t / 2.0).exp();
        let (co, s) = ((w * t).cos(), (w * t).sin() / w);
        [
            e * (co + s * c / 2.0),
            e * s,
            e * (-k * s),
            e * (co + s * (-c + c / 2.0)),
        ]
    }

    /// The multipliers `exp(lambda T)`, `lambda = -c/2 +- i w`.
    pub fn multipliers(p: &[f64], t: f64) -> [c64; 2] {
        let (c, k) = (p[0], p[1]);
        let w = (k - c * c / 4.0).sqrt();
        let e = (-c * t / 2.0).exp();
        [
            c64::new(e * (w * t).cos(), e * (w * t).sin()),
            c64::new(e * (w * t).cos(), -e * (w * t).sin()),
        ]
    }
}

/// `x'' + c x' + k x + beta x^3 = A cos(Omega t)`, state `(x, v)`, parameters
/// `(c, k, beta, A, Omega)`.
pub struct Duffing;

impl Field for Duffing {
    fn name(&self) -> &'static str {
        "duffing_hand"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "v"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["c", "k", "beta", "A", "Omega"]
    }
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -p[0] * x[1] - p[1] * x[0] - p[2] * x[0].powi(3) + p[3] * (p[4] * t).cos();
    }
    fn jac(&self, p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[0.0, 1.0, -p[1] - 3.0 * p[2] * x[0] * x[0], -p[0]]);
    }
    fn pjac(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        out[..5].fill(0.0);
        out[5] = -x[1];
        out[6] = -x[0];
        out[7] = -x[0].powi(3);
        out[8] = (p[4] * t).cos();
        out[9] = -p[3] * t * (p[4] * t).sin();
    }
    fn energy(&self, p: &[f64], x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + 0.5 * p[1] * x[0] * x[0] + 0.25 * p[2] * x[0].powi(4)
    }
    fn power(&self, p: &[f64], t: f64, x: &[f64]) -> f64 {
        -p[0] * x[1] * x[1] + p[3] * (p[4] * t).cos() * x[1]
    }
}

/// A parametrically forced Duffing oscillator (Mathieu with a cubic term) next to a lightly
/// damped, directly forced linear one:
/// `x'' + c1 x' + (delta + eps cos(Omega t)) x + beta x^3 = 0`,
/// `y'' + c2 y' + k2 y = A cos(Omega t)`; state `(x, vx, y, vy)`, parameters
/// `(c1, delta, eps, beta, c2, k2, A, Omega)`. The `x = 0` orbit flips (a real multiplier
/// through -1) at the edges of the first instability tongue near `delta = Omega^2 / 4`, while
/// the `y` pair sits at `|mu| = exp(-c2 T / 2)`, much closer to the unit circle.
pub struct MathieuPair;

impl Field for MathieuPair {
    fn name(&self) -> &'static str {
        "mathieu_pair"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "vx", "y", "vy"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["c1", "delta", "eps", "beta", "c2", "k2", "A", "Omega"]
    }
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        let co = (p[7] * t).cos();
        out[0] = x[1];
        out[1] = -p[0] * x[1] - (p[1] + p[2] * co) * x[0] - p[3] * x[0].powi(3);
        out[2] = x[3];
        out[3] = -p[4] * x[3] - p[5] * x[2] + p[6] * co;
    }
    fn jac(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        let co = (p[7] * t).cos();
        out.fill(0.0);
        out[1] = 1.0;
        out[4] = -(p[1] + p[2] * co) - 3.0 * p[3] * x[0] * x[0];
        out[5] = -p[0];
        out[11] = 1.0;
        out[14] = -p[5];
        out[15] = -p[4];
    }
    fn pjac(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        let (co, si) = ((p[7] * t).cos(), (p[7] * t).sin());
        out.fill(0.0);
        let np = 8;
        out[np] = -x[1];
        out[np + 1] = -x[0];
        out[np + 2] = -co * x[0];
        out[np + 3] = -x[0].powi(3);
        out[np + 7] = p[2] * t * si * x[0];
        out[3 * np + 4] = -x[3];
        out[3 * np + 5] = -x[2];
        out[3 * np + 6] = co;
        out[3 * np + 7] = -p[6] * t * si;
    }
    fn energy(&self, p: &[f64], x: &[f64]) -> f64 {
        0.5 * x[1] * x[1]
            + 0.5 * p[1] * x[0] * x[0]
            + 0.25 * p[3] * x[0].powi(4)
            + 0.5 * x[3] * x[3]
            + 0.5 * p[5] * x[2] * x[2]
    }
    fn power(&self, p: &[f64], t: f64, x: &[f64]) -> f64 {
        let co = (p[7] * t).cos();
        -p[0] * x[1] * x[1] - p[2] * co * x[0] * x[1] - p[4] * x[3] * x[3] + p[6] * co * x[3]
    }
}

/// `x' = a x + cos(Omega t)`, `y' = -a y + sin(Omega t)`: multipliers `exp(+-a T)`, periodic
/// orbit `x(0) = -a/(a^2 + Omega^2)`, `y(0) = -Omega/(a^2 + Omega^2)`. Parameters `(a, Omega)`.
pub struct Saddle;

impl Field for Saddle {
    fn name(&self) -> &'static str {
        "saddle"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["a", "Omega"]
    }
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = p[0] * x[0] + (p[1] * t).cos();
        out[1] = -p[0] * x[1] + (p[1] * t).sin();
    }
    fn jac(&self, p: &[f64], _t: f64, _x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[p[0], 0.0, 0.0, -p[0]]);
    }
    fn pjac(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = x[0];
        out[1] = -t * (p[1] * t).sin();
        out[2] = -x[1];
        out[3] = t * (p[1] * t).cos();
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        0.5 * (x[0] * x[0] + x[1] * x[1])
    }
    fn power(&self, p: &[f64], t: f64, x: &[f64]) -> f64 {
        let mut f = [0.0; 2];
        self.rhs(p, t, x, &mut f);
        x[0] * f[0] + x[1] * f[1]
    }
}

/// `x' = -x + A cos(Omega t)` defined only for `|x| < 1` (NaN outside): the orbit's amplitude
/// `A / sqrt(1 + Omega^2)` leaves the domain at `A = sqrt(1 + Omega^2)`. Parameters `(A, Omega)`.
pub struct Bounded;

impl Field for Bounded {
    fn name(&self) -> &'static str {
        "bounded"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["A", "Omega"]
    }
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = if x[0].abs() < 1.0 {
            -x[0] + p[0] * (p[1] * t).cos()
        } else {
            f64::NAN
        };
    }
    fn jac(&self, _p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = if x[0].abs() < 1.0 { -1.0 } else { f64::NAN };
    }
    fn pjac(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        let ok = x[0].abs() < 1.0;
        out[0] = if ok { (p[1] * t).cos() } else { f64::NAN };
        out[1] = if ok { -p[0] * t * (p[1] * t).sin() } else { f64::NAN };
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        0.5 * x[0] * x[0]
    }
    fn power(&self, p: &[f64], t: f64, x: &[f64]) -> f64 {
        x[0] * (-x[0] + p[0] * (p[1] * t).cos())
    }
}

/// `x' = 1 + x^2 + 0.1 cos(Omega t)`: every solution blows up within a time of about `pi`.
/// Parameter `(Omega)`.
pub struct Blowup;

impl Field for Blowup {
    fn name(&self) -> &'static str {
        "blowup"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["Omega"]
    }
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = 1.0 + x[0] * x[0] + 0.1 * (p[0] * t).cos();
    }
    fn jac(&self, _p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = 2.0 * x[0];
    }
    fn pjac(&self, p: &[f64], t: f64, _x: &[f64], out: &mut [f64]) {
        out[0] = -0.1 * t * (p[0] * t).sin();
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        0.5 * x[0] * x[0]
    }
    fn power(&self, p: &[f64], t: f64, x: &[f64]) -> f64 {
        x[0] * (1.0 + x[0] * x[0] + 0.1 * (p[0] * t).cos())
    }
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The Neimark-Sacker normal form of a flow, `r' = mu r + a r^3 + b r^5`, `phi' = omega`, in
/// the curved coordinates `u1 = xi1 + alpha xi2^2`, `u2 = xi2` (which give it quadratic terms);
/// autonomous, so the stroboscopic map over `2 pi / Omega` has the fixed point `u = 0` with the
/// multipliers `exp((mu +- i omega) T)`. Its first Lyapunov coefficient is proportional to `a`
/// whatever `alpha`: NS at `mu = 0`, Chenciner at `mu = a = 0`.
pub struct NormalFormNs;

impl NormalFormNs {
    /// `xi`, `F(xi)`, `dF/dxi` (row-major) and `drho`-free pieces at `u`.
    fn parts(p: &[f64], u: &[f64]) -> ([f64; 2], [f64; 2], [f64; 4]) {
        let (mu, omega, a, b, alpha) = (p[0], p[1], p[2], p[3], p[4]);
        let xi = [u[0] - alpha * u[1] * u[1], u[1]];
        let rho = xi[0] * xi[0] + xi[1] * xi[1];
        let g = a * rho + b * rho * rho;
        let dg = a + 2.0 * b * rho;
        let f = [
            mu * xi[0] - omega * xi[1] + g * xi[0],
            omega * xi[0] + mu * xi[1] + g * xi[1],
        ];
        let df = [
            mu + g + 2.0 * dg * xi[0] * xi[0],
            -omega + 2.0 * dg * xi[0] * xi[1],
            omega + 2.0 * dg * xi[1] * xi[0],
            mu + g + 2.0 * dg * xi[1] * xi[1],
        ];
        (xi, f, df)
    }
}

impl Field for NormalFormNs {
    fn name(&self) -> &'static str {
        "ns_normal_form"
    }
    fn states(&self) -> &'static [&'static str] {
        &["u1", "u2"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["mu", "omega", "a", "b", "alpha", "Omega"]
    }
    fn rhs(&self, p: &[f64], _t: f64, u: &[f64], out: &mut [f64]) {
        let (_, f, _) = Self::parts(p, u);
        out[0] = f[0] + 2.0 * p[4] * u[1] * f[1];
        out[1] = f[1];
    }
    fn jac(&self, p: &[f64], _t: f64, u: &[f64], out: &mut [f64]) {
        let alpha = p[4];
        let (_, f, df) = Self::parts(p, u);
        // dF/du = dF/dxi [[1, -2 alpha u2], [0, 1]].
        let du = |r: usize| [df[2 * r], -2.0 * alpha * u[1] * df[2 * r] + df[2 * r + 1]];
        let (f1, f2) = (du(0), du(1));
        out[0] = f1[0] + 2.0 * alpha * u[1] * f2[0];
        out[1] = f1[1] + 2.0 * alpha * u[1] * f2[1] + 2.0 * alpha * f[1];
        out[2] = f2[0];
        out[3] = f2[1];
    }
    fn pjac(&self, p: &[f64], _t: f64, u: &[f64], out: &mut [f64]) {
        let alpha = p[4];
        let (xi, f, df) = Self::parts(p, u);
        let rho = xi[0] * xi[0] + xi[1] * xi[1];
        // dF/dp for mu, omega, a, b at fixed xi; alpha moves xi1 by -u2^2; Omega not at all.
        let at_fixed_xi = [
            [xi[0], xi[1]],
            [-xi[1], xi[0]],
            [rho * xi[0], rho * xi[1]],
            [rho * rho * xi[0], rho * rho * xi[1]],
        ];
        out.fill(0.0);
        for (k, d) in at_fixed_xi.iter().enumerate() {
            out[k] = d[0] + 2.0 * alpha * u[1] * d[1];
            out[6 + k] = d[1];
        }
        let dxi1 = -u[1] * u[1];
        let (d1, d2) = (df[0] * dxi1, df[2] * dxi1);
        out[4] = d1 + 2.0 * u[1] * f[1] + 2.0 * alpha * u[1] * d2;
        out[10] = d2;
    }
    fn energy(&self, _p: &[f64], u: &[f64]) -> f64 {
        0.5 * (u[0] * u[0] + u[1] * u[1])
    }
    fn power(&self, p: &[f64], t: f64, u: &[f64]) -> f64 {
        let mut f = [0.0; 2];
        self.rhs(p, t, u, &mut f);
        u[0] * f[0] + u[1] * f[1]
    }
}
