//! The library of classical systems (library/*.toml, issue 12), each interpreted from its spec
//! and compared at random states, times and parameters with an independent derivation: the
//! unreduced Lagrange-d'Alembert equations with multipliers (tests/common/lagrange.rs), with the
//! mass matrix, potential, constraints, forces and kinematics of each system typed in below from
//! the textbook's description (body Jacobians, not the spec's expressions). Where the textbook
//! prints the reduced equations, the oracle is checked against them too, so that the oracle does
//! not merely share a mistake with the spec. Where a physical fact is known (a conserved energy
//! or momentum, a known motion), the interpreted model is integrated and checked against it.
//!
//! Specs the generator refuses today (issue 12) keep their full test, ignored with the refusal.

mod common;

use codegen::Interpreted;
use common::lagrange::{D, Oracle, P, Unreduced, add_body, add_rotation, c, euler_zxz, oracle, zeros};
use common::rk4;
use sleigh_generated::Model;

const TOL: f64 = 1e-12;
const CASES: usize = 400;
/// The constraint forces against the oracle's multipliers, relative to the terms of the force
/// balance they come from (issue 15 asks for 1e-10).
const LAMBDA_TOL: f64 = 1e-10;

/// The spec in library/, or in models/ for the library systems that are also compiled (the
/// turntable ball, the shipped model with affine constraints).
fn spec_path(name: &str) -> std::path::PathBuf {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let library = root.join("library").join(format!("{name}.toml"));
    if library.exists() {
        library
    } else {
        root.join("models").join(format!("{name}.toml"))
    }
}

fn spec(name: &str) -> model_spec::Spec {
    model_spec::Spec::from_path(&spec_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn interpret(name: &str) -> Interpreted {
    codegen::interpret(&spec(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Deterministic uniform samples (the same LCG as tests/compiled_vs_interpreted.rs).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Where to sample: parameter ranges by name, one range per reduced state entry and per group
/// coordinate.
struct Ranges {
    params: &'static [(&'static str, f64, f64)],
    state: &'static [(f64, f64)],
    group: &'static [(f64, f64)],
}

impl Ranges {
    /// Parameters in the order of the ranges: what the oracle alone needs (it looks them up by
    /// name).
    fn params_from(&self, values: Vec<f64>) -> P {
        P {
            names: self.params.iter().map(|(n, _, _)| n.to_string()).collect(),
            values,
        }
    }

    fn sample_params(&self, rng: &mut Rng) -> P {
        self.params_from(self.params.iter().map(|&(_, lo, hi)| rng.uniform(lo, hi)).collect())
    }

    fn sample_state(&self, rng: &mut Rng) -> Vec<f64> {
        self.state.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect()
    }
}

fn params_of(model: &dyn Model, values: Vec<f64>) -> P {
    P {
        names: model.info().parameter_names.clone(),
        values,
    }
}

fn sample_params(model: &dyn Model, ranges: &Ranges, rng: &mut Rng) -> P {
    let values = model
        .info()
        .parameter_names
        .iter()
        .map(|name| {
            let (_, lo, hi) = ranges
                .params
                .iter()
                .find(|(n, _, _)| n == name)
                .unwrap_or_else(|| panic!("no range for parameter `{name}`"));
            rng.uniform(*lo, *hi)
        })
        .collect();
    params_of(model, values)
}

/// The largest relative differences found, each against the size of its terms.
#[derive(Default, Debug)]
struct Agreement {
    rhs: f64,
    energy: f64,
    power: f64,
    constraint_forces: f64,
}

/// A random admissible state, group and time, and the oracle there, whose own consistency is
/// checked: its kinematics satisfy its constraints, its accelerations its kinematics.
fn sample_case(
    name: &str,
    sys: &dyn Unreduced,
    ranges: &Ranges,
    p: &P,
    rng: &mut Rng,
) -> (Vec<f64>, Vec<f64>, f64, Oracle) {
    let mut xi = ranges.sample_state(rng);
    sys.admissible(p, &mut xi);
    let group: Vec<f64> = ranges.group.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
    let t = rng.uniform(0.0, 10.0);
    let o = oracle(sys, p, t, &xi, &group);
    let speed = o.qd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        o.constraint_residual <= 1e-13 * (1.0 + speed) && o.kinematic_residual <= 1e-12 * o.rates_scale,
        "{name} at {xi:?}: the oracle's kinematics do not satisfy its constraints ({:e}, {:e})",
        o.constraint_residual,
        o.kinematic_residual
    );
    assert!(
        o.rates.iter().chain([&o.energy, &o.power]).all(|v| v.is_finite()),
        "{name} at {xi:?}"
    );
    (xi, group, t, o)
}

/// The interpreted spec against the oracle at `CASES` random points: rhs, energy and power.
fn compare(name: &str, sys: &dyn Unreduced, ranges: &Ranges) -> Agreement {
    let mut model = interpret(name);
    assert_eq!(model.dim(), ranges.state.len(), "{name}: state ranges");
    assert_eq!(
        model.info().group_names.len(),
        ranges.group.len(),
        "{name}: group ranges"
    );
    let mut rng = Rng(12);
    let mut worst = Agreement::default();
    for case in 0..CASES {
        let p = sample_params(&model, ranges, &mut rng);
        model.set_params(&p.values);
        let (xi, group, t, o) = sample_case(name, sys, ranges, &p, &mut rng);
        let mut rhs = vec![0.0; xi.len()];
        model.rhs(t, &xi, &mut rhs);
        let d_rhs = rhs.iter().zip(&o.rates).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / o.rates_scale;
        let d_energy = (model.energy_at(t, &xi) - o.energy).abs() / o.energy_scale;
        let model_power = model.power(t, &xi);
        let d_power = if o.power_scale > 0.0 {
            (model_power - o.power).abs() / o.power_scale
        } else {
            model_power.abs()
        };
        assert!(
            d_rhs <= TOL && d_energy <= TOL && d_power <= TOL,
            "{name} case {case} at xi = {xi:?}, t = {t}, params = {:?}:\n  rhs {rhs:?}\n  oracle {:?}\n  \
             energy {} vs {}, power {model_power} vs {} (relative {d_rhs:e}, {d_energy:e}, {d_power:e})",
            p.values,
            o.rates,
            model.energy_at(t, &xi),
            o.energy,
            o.power
        );
        let mut lambda = vec![f64::NAN; o.lambda.len()];
        model.constraint_forces(t, &xi, &group, &mut lambda);
        assert_eq!(
            model.info().constraint_names.len(),
            o.lambda.len(),
            "{name}: one multiplier per constraint"
        );
        let d_lambda = lambda
            .iter()
            .zip(&o.lambda)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / o.lambda_scale.max(f64::MIN_POSITIVE);
        assert!(
            d_lambda <= LAMBDA_TOL,
            "{name} case {case} at xi = {xi:?}, t = {t}, params = {:?}: constraint forces {lambda:?}, \
             oracle {:?} (relative {d_lambda:e})",
            p.values,
            o.lambda
        );
        worst.constraint_forces = worst.constraint_forces.max(d_lambda);
        worst.rhs = worst.rhs.max(d_rhs);
        worst.energy = worst.energy.max(d_energy);
        worst.power = worst.power.max(d_power);
    }
    eprintln!("{name}: max relative difference {worst:?}");
    worst
}

/// The largest relative change of the energy along an RK4 trajectory of the model, over the
/// time `span`, with `steps` steps.
fn energy_drift(model: &dyn Model, x0: &[f64], span: f64, steps: usize) -> f64 {
    let e0 = model.energy(x0);
    let mut x = x0.to_vec();
    let h = span / steps as f64;
    let mut worst = 0.0f64;
    for chunk in 0..10 {
        let t0 = chunk as f64 * span / 10.0;
        rk4(|t, y, out| model.rhs(t, y, out), t0, &mut x, h, steps / 10);
        worst = worst.max((model.energy(&x) - e0).abs() / e0.abs());
    }
    worst
}

/// The energy is conserved along the flow: what drift there is is RK4's truncation error, small
/// and falling by about 2^4 when the step is halved (down to rounding).
fn assert_conserves_energy(model: &dyn Model, x0: &[f64], span: f64) {
    let coarse = energy_drift(model, x0, span, 2000);
    let fine = energy_drift(model, x0, span, 4000);
    assert!(
        coarse < 1e-8 && (fine < coarse / 10.0 || fine < 1e-13),
        "{}: energy drift {coarse:e} with 2000 steps, {fine:e} with 4000",
        model.info().name
    );
}

/// The model with some parameters replaced (e.g. forcing and damping switched off).
fn with(name: &str, changes: &[(&str, f64)]) -> Interpreted {
    let mut model = interpret(name);
    let mut values = model.params().to_vec();
    for (n, v) in changes {
        values[model.info().parameter_index(n).unwrap()] = *v;
    }
    model.set_params(&values);
    model
}

fn identity(n: usize) -> Vec<Vec<D>> {
    (0..n)
        .map(|i| (0..n).map(|j| c(if i == j { 1.0 } else { 0.0 })).collect())
        .collect()
}

/// A row of `n` zeros with the given entries.
fn row(n: usize, entries: &[(usize, D)]) -> Vec<D> {
    let mut r = zeros(n);
    for &(i, v) in entries {
        r[i] = v;
    }
    r
}

/// The kinematics of a sleigh-like body (its body velocities): x' = u cos(theta),
/// y' = u sin(theta), theta' = w for q = (x, y, theta, rest...), and each further coordinate at
/// its own rate, in an `n`-coordinate system.
fn sleigh_kinematics(n: usize, theta: D) -> Vec<Vec<D>> {
    let mut s = vec![zeros(n - 1); n];
    s[0][0] = theta.cos();
    s[1][0] = theta.sin();
    for i in 2..n {
        s[i][i - 1] = c(1.0);
    }
    s
}

/// Adds a sleigh body to an `n`-coordinate mass matrix: q = (x, y, theta, ...), its centre of
/// mass `a` ahead of (x, y) along the heading, centroidal inertia `inertia`.
fn add_sleigh(m: &mut [D], n: usize, mass: f64, inertia: f64, a: f64, theta: D) {
    let centre = [
        row(n, &[(0, c(1.0)), (2, -a * theta.sin())]),
        row(n, &[(1, c(1.0)), (2, a * theta.cos())]),
    ];
    add_body(m, c(mass), &centre);
    add_body(m, c(inertia), &[row(n, &[(2, c(1.0))])]);
}

fn values(v: &[D]) -> Vec<f64> {
    v.iter().map(|x| x.v).collect()
}

// ---------------------------------------------------------------------------------------------
// 1. The planar particle in polar coordinates.

/// `shift`: the spec's shape variable is r - shift(p).
struct Polar {
    shift: fn(&P) -> f64,
}

impl Unreduced for Polar {
    fn coordinates(&self) -> usize {
        2
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        vec![c(p["m"]), c(0.0), c(0.0), p["m"] * q[0] * q[0]]
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        0.5 * p["k"] * (q[0] - p["L0"]).powi(2)
    }
    fn force(&self, p: &P, _t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        vec![-p["c"] * qd[0], 0.0]
    }
    fn kinematics(&self, _p: &P, _t: D, _q: &[D]) -> Vec<Vec<D>> {
        identity(2)
    }
    fn configuration(&self, p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![shape[0] + (self.shift)(p), group[0]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        // Only its rate is used, which a constant shift does not change.
        vec![q[0]]
    }
}

const POLAR_PARAMS: &[(&str, f64, f64)] = &[("m", 0.5, 2.0), ("k", 0.5, 3.0), ("L0", 0.5, 1.5), ("c", 0.0, 0.2)];

#[test]
fn polar_particle_oracle_is_goldsteins_equations() {
    // r'' = r phi'^2 - (k (r - L0) + c r') / m and phi'' = -2 r' phi' / r, from
    // d/dt (m r^2 phi') = 0.
    let mut rng = Rng(1);
    for _ in 0..100 {
        let p = POLAR_RANGES.sample_params(&mut rng);
        let (v, w, r) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(0.3, 2.0));
        let o = oracle(&Polar { shift: |_| 0.0 }, &p, 0.0, &[v, w, r], &[0.4]);
        let hand = [
            r * w * w - (p["k"] * (r - p["L0"]) + p["c"] * v) / p["m"],
            -2.0 * v * w / r,
            v,
        ];
        common::assert_close("polar oracle", &o.rates, &hand, 1e-14);
    }
}

const POLAR_RANGES: Ranges = Ranges {
    params: POLAR_PARAMS,
    state: &[(-2.0, 2.0), (-2.0, 2.0), (0.3, 2.0)],
    group: &[(-3.0, 3.0)],
};

#[test]
fn polar_particle_matches_lagrange() {
    compare("polar_particle", &Polar { shift: |_| 0.0 }, &POLAR_RANGES);
}

#[test]
fn polar_particle_shifted_matches_lagrange() {
    let ranges = Ranges {
        state: &[(-2.0, 2.0), (-2.0, 2.0), (-0.7, 1.0)],
        ..POLAR_RANGES
    };
    compare("polar_particle_shifted", &Polar { shift: |p| p["L0"] }, &ranges);
}

#[test]
fn polar_particle_keeps_its_angular_momentum_and_energy() {
    // The drag acts on r' only, so m r^2 phi' is conserved even with damping.
    let model = interpret("polar_particle_shifted");
    let (m, l0_rest) = (model.params()[0], model.params()[2]);
    let momentum = |x: &[f64]| m * (l0_rest + x[2]).powi(2) * x[1];
    let mut x = vec![0.3, 0.8, 0.2];
    let l0 = momentum(&x);
    rk4(|t, y, out| model.rhs(t, y, out), 0.0, &mut x, 1e-3, 5000);
    assert!((momentum(&x) - l0).abs() < 1e-10 * l0.abs(), "{} vs {l0}", momentum(&x));
    assert_conserves_energy(&with("polar_particle_shifted", &[("c", 0.0)]), &[0.3, 0.8, 0.2], 5.0);
}

// ---------------------------------------------------------------------------------------------
// 2. The forced double pendulum.

struct DoublePendulum;

impl Unreduced for DoublePendulum {
    fn coordinates(&self) -> usize {
        2
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let (m1, m2, l1, l2) = (p["m1"], p["m2"], p["l1"], p["l2"]);
        let m12 = m2 * l1 * l2 * (q[0] - q[1]).cos();
        vec![c((m1 + m2) * l1 * l1), m12, m12, c(m2 * l2 * l2)]
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        let (m1, m2, l1, l2, g) = (p["m1"], p["m2"], p["l1"], p["l2"], p["g"]);
        -(m1 + m2) * g * l1 * q[0].cos() - m2 * g * l2 * q[1].cos()
    }
    fn force(&self, p: &P, t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        let elbow = p["c"] * (qd[1] - qd[0]);
        vec![p["A"] * (p["Omega"] * t).sin() - p["c"] * qd[0] + elbow, -elbow]
    }
    fn kinematics(&self, _p: &P, _t: D, _q: &[D]) -> Vec<Vec<D>> {
        identity(2)
    }
    fn configuration(&self, _p: &P, shape: &[f64], _group: &[f64]) -> Vec<f64> {
        shape.to_vec()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        q.to_vec()
    }
}

#[test]
fn double_pendulum_matches_lagrange() {
    let ranges = Ranges {
        params: &[
            ("m1", 0.5, 2.0),
            ("m2", 0.2, 1.5),
            ("l1", 0.5, 1.5),
            ("l2", 0.5, 1.5),
            ("g", 5.0, 10.0),
            ("c", 0.0, 0.1),
            ("A", 0.0, 2.0),
            ("Omega", 0.5, 3.0),
        ],
        state: &[(-3.0, 3.0), (-3.0, 3.0), (-3.2, 3.2), (-3.2, 3.2)],
        group: &[],
    };
    compare("double_pendulum", &DoublePendulum, &ranges);
}

#[test]
fn double_pendulum_conserves_energy_unforced() {
    let model = with("double_pendulum", &[("A", 0.0), ("c", 0.0)]);
    assert_conserves_energy(&model, &[1.0, -0.5, 2.0, -1.0], 2.0);
}

// ---------------------------------------------------------------------------------------------
// 3. The vertical rolling disk (Bloch 1.4).

struct RollingDisk;

impl Unreduced for RollingDisk {
    fn coordinates(&self) -> usize {
        4
    }
    fn mass(&self, p: &P, _q: &[D]) -> Vec<D> {
        let mut m = zeros(16);
        for (i, v) in [p["m"], p["m"], p["I"], p["J"]].into_iter().enumerate() {
            m[i * 5] = c(v);
        }
        m
    }
    fn constraints(&self, p: &P, q: &[D]) -> Vec<Vec<D>> {
        let (r, phi) = (p["R"], q[3]);
        vec![
            row(4, &[(0, c(1.0)), (2, -r * phi.cos())]),
            row(4, &[(1, c(1.0)), (2, -r * phi.sin())]),
        ]
    }
    fn force(&self, p: &P, t: f64, _q: &[f64], _qd: &[f64]) -> Vec<f64> {
        vec![0.0, 0.0, p["u1"], p["A"] * (p["Omega"] * t).cos()]
    }
    fn kinematics(&self, p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        let (r, phi) = (p["R"], q[3]);
        vec![
            vec![r * phi.cos(), c(0.0)],
            vec![r * phi.sin(), c(0.0)],
            vec![c(1.0), c(0.0)],
            vec![c(0.0), c(1.0)],
        ]
    }
    fn configuration(&self, _p: &P, _shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.to_vec()
    }
}

const DISK_RANGES: Ranges = Ranges {
    params: &[
        ("m", 0.5, 2.0),
        ("R", 0.2, 1.0),
        ("I", 0.05, 0.5),
        ("J", 0.02, 0.3),
        ("u1", -1.0, 1.0),
        ("A", 0.0, 1.0),
        ("Omega", 0.5, 3.0),
    ],
    state: &[(-3.0, 3.0), (-3.0, 3.0)],
    group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2), (-3.2, 3.2)],
};

#[test]
fn rolling_disk_oracle_is_blochs_equations() {
    // (I + m R^2) theta'' = u_theta, J phi'' = u_phi.
    let mut rng = Rng(2);
    for _ in 0..100 {
        let p = DISK_RANGES.sample_params(&mut rng);
        let t = rng.uniform(0.0, 10.0);
        let o = oracle(
            &RollingDisk,
            &p,
            t,
            &[rng.uniform(-3.0, 3.0), 0.7],
            &[0.1, 0.2, 0.3, 1.1],
        );
        let hand = [
            p["u1"] / (p["I"] + p["m"] * p["R"] * p["R"]),
            p["A"] * (p["Omega"] * t).cos() / p["J"],
        ];
        common::assert_close("disk oracle", &o.rates, &hand, 1e-14);
    }
}

#[test]
fn rolling_disk_matches_lagrange() {
    compare("rolling_disk", &RollingDisk, &DISK_RANGES);
}

#[test]
fn free_rolling_disk_contact_point_runs_on_a_circle() {
    // Without torques theta' = v and phi' = w are constant and the contact point moves on a
    // circle of radius R |v / w| about a fixed centre.
    let model = with("rolling_disk", &[("u1", 0.0), ("A", 0.0)]);
    let r = model.params()[1];
    let (v, w) = (1.3, 0.7);
    let mut y = vec![v, w, 0.0, 0.0, 0.0, 0.4]; // state, then x, y, theta, phi
    let centre = [-r * v / w * 0.4f64.sin(), r * v / w * 0.4f64.cos()];
    let flow = |t: f64, y: &[f64], out: &mut [f64]| {
        model.rhs(t, &y[..2], &mut out[..2]);
        model.group_rates(&y[..2], &y[2..], &mut out[2..]);
    };
    rk4(flow, 0.0, &mut y, 1e-3, 8000);
    assert!((y[0] - v).abs() < 1e-14 && (y[1] - w).abs() < 1e-14);
    let radius = ((y[2] - centre[0]).powi(2) + (y[3] - centre[1]).powi(2)).sqrt();
    assert!((radius - r * v / w).abs() < 1e-10, "radius {radius} vs {}", r * v / w);
    assert!((y[5] - (0.4 + 8.0 * w)).abs() < 1e-10);
}

// ---------------------------------------------------------------------------------------------
// 4 and 10. The roller racer, in the sleigh's body velocities and in the textbook's (u, phi').

/// `textbook`: quasi-velocities (u, phi') instead of (u, theta').
struct RollerRacer {
    textbook: bool,
}

impl Unreduced for RollerRacer {
    fn coordinates(&self) -> usize {
        4
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let (th, phi) = (q[2], q[3]);
        let (d1, d2) = (p["d1"], p["d2"]);
        let mut m = zeros(16);
        add_body(&mut m, c(p["m1"]), &[row(4, &[(0, c(1.0))]), row(4, &[(1, c(1.0))])]);
        add_body(&mut m, c(p["I1"]), &[row(4, &[(2, c(1.0))])]);
        // The second axle (x, y) + d1 e(theta) - d2 e(theta + phi): its velocity Jacobian.
        let (s1, c1, s2, c2) = (th.sin(), th.cos(), (th + phi).sin(), (th + phi).cos());
        let second = [
            row(4, &[(0, c(1.0)), (2, -d1 * s1 + d2 * s2), (3, d2 * s2)]),
            row(4, &[(1, c(1.0)), (2, d1 * c1 - d2 * c2), (3, -d2 * c2)]),
        ];
        add_body(&mut m, c(p["m2"]), &second);
        add_body(&mut m, c(p["I2"]), &[row(4, &[(2, c(1.0)), (3, c(1.0))])]);
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        0.5 * p["k"] * q[3] * q[3]
    }
    fn constraints(&self, p: &P, q: &[D]) -> Vec<Vec<D>> {
        // Each axle's velocity has no component across its platform.
        let (th, phi) = (q[2], q[3]);
        let (d1, d2) = (p["d1"], p["d2"]);
        let (s2, c2) = ((th + phi).sin(), (th + phi).cos());
        let second_x = row(4, &[(0, c(1.0)), (2, -d1 * th.sin() + d2 * s2), (3, d2 * s2)]);
        let second_y = row(4, &[(1, c(1.0)), (2, d1 * th.cos() - d2 * c2), (3, -d2 * c2)]);
        vec![
            row(4, &[(0, -th.sin()), (1, th.cos())]),
            (0..4).map(|j| -s2 * second_x[j] + c2 * second_y[j]).collect(),
        ]
    }
    fn force(&self, p: &P, t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        vec![0.0, 0.0, 0.0, p["A"] * (p["Omega"] * t).sin() - p["c"] * qd[3]]
    }
    fn kinematics(&self, p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        let (th, phi) = (q[2], q[3]);
        let (d1, d2) = (p["d1"], p["d2"]);
        if self.textbook {
            let den = d1 * phi.cos() - d2;
            vec![
                vec![th.cos(), c(0.0)],
                vec![th.sin(), c(0.0)],
                vec![phi.sin() / den, d2 / den],
                vec![c(0.0), c(1.0)],
            ]
        } else {
            vec![
                vec![th.cos(), c(0.0)],
                vec![th.sin(), c(0.0)],
                vec![c(0.0), c(1.0)],
                vec![-phi.sin() / d2, (d1 * phi.cos() - d2) / d2],
            ]
        }
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![group[0], group[1], group[2], shape[0]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[3]]
    }
}

const ROLLER_RACER_RANGES: Ranges = Ranges {
    params: &[
        ("m1", 0.5, 2.0),
        ("m2", 0.0, 1.0),
        ("I1", 0.05, 0.5),
        ("I2", 0.02, 0.3),
        ("d1", 0.5, 0.8),
        ("d2", 0.1, 0.35),
        ("k", 0.0, 2.0),
        ("c", 0.0, 0.1),
        ("A", 0.0, 1.0),
        ("Omega", 0.5, 4.0),
    ],
    // |phi| < 0.5 keeps d1 cos(phi) - d2 > 0 for the textbook velocities.
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-0.5, 0.5)],
    group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2)],
};

#[test]
fn roller_racer_matches_lagrange() {
    compare("roller_racer", &RollerRacer { textbook: false }, &ROLLER_RACER_RANGES);
}

#[test]
fn roller_racer_textbook_matches_lagrange() {
    compare(
        "roller_racer_textbook",
        &RollerRacer { textbook: true },
        &ROLLER_RACER_RANGES,
    );
}

#[test]
fn roller_racer_conserves_energy_unforced() {
    let model = with("roller_racer", &[("A", 0.0), ("c", 0.0), ("m2", 0.3)]);
    assert_conserves_energy(&model, &[0.5, 0.8, 0.3], 5.0);
}

// ---------------------------------------------------------------------------------------------
// 5. The three-link sleigh with the knife edge on the middle link.

struct ThreeLink;

impl Unreduced for ThreeLink {
    fn coordinates(&self) -> usize {
        5
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let (th, a1, a2) = (q[2], q[3], q[4]);
        let (l0, l1, l2) = (p["l0"], p["l1"], p["l2"]);
        let (s0, c0, s1, c1, s2, c2) = (
            th.sin(),
            th.cos(),
            (th + a1).sin(),
            (th + a1).cos(),
            (th + a2).sin(),
            (th + a2).cos(),
        );
        let mut m = zeros(25);
        add_body(&mut m, c(p["m0"]), &[row(5, &[(0, c(1.0))]), row(5, &[(1, c(1.0))])]);
        add_body(&mut m, c(p["J0"]), &[row(5, &[(2, c(1.0))])]);
        let front = [
            row(5, &[(0, c(1.0)), (2, -l0 * s0 - l1 * s1), (3, -l1 * s1)]),
            row(5, &[(1, c(1.0)), (2, l0 * c0 + l1 * c1), (3, l1 * c1)]),
        ];
        add_body(&mut m, c(p["m1"]), &front);
        add_body(&mut m, c(p["J1"]), &[row(5, &[(2, c(1.0)), (3, c(1.0))])]);
        let rear = [
            row(5, &[(0, c(1.0)), (2, l0 * s0 + l2 * s2), (4, l2 * s2)]),
            row(5, &[(1, c(1.0)), (2, -l0 * c0 - l2 * c2), (4, -l2 * c2)]),
        ];
        add_body(&mut m, c(p["m2"]), &rear);
        add_body(&mut m, c(p["J2"]), &[row(5, &[(2, c(1.0)), (4, c(1.0))])]);
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        0.5 * p["k"] * (q[3] * q[3] + q[4] * q[4])
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        vec![row(5, &[(0, -q[2].sin()), (1, q[2].cos())])]
    }
    fn force(&self, p: &P, t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        let (a, w, cc) = (p["A"], p["Omega"], p["c"]);
        vec![
            0.0,
            0.0,
            0.0,
            a * (w * t).sin() - cc * qd[3],
            a * (w * t - p["psi"]).sin() - cc * qd[4],
        ]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        sleigh_kinematics(5, q[2])
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.iter().chain(shape).copied().collect()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        q[3..].to_vec()
    }
}

#[test]
fn three_link_sleigh_matches_lagrange() {
    let ranges = Ranges {
        params: &[
            ("m0", 0.5, 2.0),
            ("m1", 0.1, 1.0),
            ("m2", 0.1, 1.0),
            ("J0", 0.02, 0.3),
            ("J1", 0.01, 0.2),
            ("J2", 0.01, 0.2),
            ("l0", 0.2, 0.8),
            ("l1", 0.2, 0.6),
            ("l2", 0.2, 0.6),
            ("k", 0.0, 2.0),
            ("c", 0.0, 0.1),
            ("A", 0.0, 1.0),
            ("Omega", 0.5, 4.0),
            ("psi", 0.0, 3.2),
        ],
        state: &[
            (-2.0, 2.0),
            (-2.0, 2.0),
            (-2.0, 2.0),
            (-2.0, 2.0),
            (-1.5, 1.5),
            (-1.5, 1.5),
        ],
        group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2)],
    };
    compare("three_link_sleigh", &ThreeLink, &ranges);
}

#[test]
fn three_link_sleigh_conserves_energy_unforced() {
    let model = with("three_link_sleigh", &[("A", 0.0), ("c", 0.0)]);
    assert_conserves_energy(&model, &[0.5, 0.3, -0.4, 0.6, 0.2, -0.3], 5.0);
}

// ---------------------------------------------------------------------------------------------
// 6. The Chaplygin sleigh with a point mass sliding on a spring across the body.

struct SlidingMass;

impl Unreduced for SlidingMass {
    fn coordinates(&self) -> usize {
        4
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let (th, s) = (q[2], q[3]);
        let (a, b) = (p["a"], p["b"]);
        let (sn, cs) = (th.sin(), th.cos());
        let mut m = zeros(16);
        add_sleigh(&mut m, 4, p["M"], p["I"], a, th);
        // The point (x, y) + b e(theta) + s n(theta).
        let point = [
            row(4, &[(0, c(1.0)), (2, -b * sn - s * cs), (3, -sn)]),
            row(4, &[(1, c(1.0)), (2, b * cs - s * sn), (3, cs)]),
        ];
        add_body(&mut m, c(p["mp"]), &point);
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        0.5 * p["k"] * q[3] * q[3]
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        vec![row(4, &[(0, -q[2].sin()), (1, q[2].cos())])]
    }
    fn force(&self, p: &P, t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        vec![0.0, 0.0, 0.0, p["A"] * (p["Omega"] * t).sin() - p["c"] * qd[3]]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        sleigh_kinematics(4, q[2])
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.iter().chain(shape).copied().collect()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[3]]
    }
}

#[test]
fn sleigh_with_sliding_mass_matches_lagrange() {
    let ranges = Ranges {
        params: &[
            ("M", 0.5, 2.0),
            ("I", 0.02, 0.3),
            ("a", -0.5, 0.5),
            ("mp", 0.05, 0.5),
            ("b", -0.8, 0.8),
            ("k", 0.5, 5.0),
            ("c", 0.0, 0.1),
            ("A", 0.0, 1.0),
            ("Omega", 0.5, 4.0),
        ],
        state: &[(-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0), (-0.5, 0.5)],
        group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2)],
    };
    compare("sleigh_sliding_mass", &SlidingMass, &ranges);
}

#[test]
fn sleigh_with_sliding_mass_conserves_energy_unforced() {
    let model = with("sleigh_sliding_mass", &[("A", 0.0), ("c", 0.0)]);
    assert_conserves_energy(&model, &[0.4, 0.6, -0.5, 0.2], 5.0);
}

// ---------------------------------------------------------------------------------------------
// 7. The snakeboard.

struct Snakeboard;

impl Unreduced for Snakeboard {
    fn coordinates(&self) -> usize {
        5
    }
    fn mass(&self, p: &P, _q: &[D]) -> Vec<D> {
        let mut m = zeros(25);
        add_body(&mut m, c(p["m"]), &[row(5, &[(0, c(1.0))]), row(5, &[(1, c(1.0))])]);
        add_body(&mut m, c(p["J"]), &[row(5, &[(2, c(1.0))])]);
        // The rotor turns at theta' + psi', the wheel pairs at theta' +- phi'.
        add_body(&mut m, c(p["J0"]), &[row(5, &[(2, c(1.0)), (3, c(1.0))])]);
        add_body(&mut m, c(p["J1"]), &[row(5, &[(2, c(1.0)), (4, c(1.0))])]);
        add_body(&mut m, c(p["J1"]), &[row(5, &[(2, c(1.0)), (4, c(-1.0))])]);
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        0.5 * p["k"] * q[4] * q[4]
    }
    fn constraints(&self, p: &P, q: &[D]) -> Vec<Vec<D>> {
        // The axle at (x, y) -+ l e(theta), heading theta +- phi, moves along its heading (the
        // printed constraints steer the axle behind the centre by +phi).
        let (th, phi, l) = (q[2], q[4], p["l"]);
        [1.0, -1.0]
            .iter()
            .map(|&side| {
                let heading = th + side * phi;
                let (vx, vy) = (
                    row(5, &[(0, c(1.0)), (2, side * l * th.sin())]),
                    row(5, &[(1, c(1.0)), (2, -side * l * th.cos())]),
                );
                (0..5).map(|j| -heading.sin() * vx[j] + heading.cos() * vy[j]).collect()
            })
            .collect()
    }
    fn force(&self, p: &P, t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        let wt = p["Omega"] * t;
        vec![0.0, 0.0, 0.0, p["A"] * wt.sin(), p["B"] * wt.cos() - p["c"] * qd[4]]
    }
    fn kinematics(&self, p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        let (th, phi, l) = (q[2], q[4], p["l"]);
        let mut s = vec![zeros(3); 5];
        s[0][0] = l * phi.cos() * th.cos();
        s[1][0] = l * phi.cos() * th.sin();
        s[2][0] = -phi.sin();
        s[3][1] = c(1.0);
        s[4][2] = c(1.0);
        s
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.iter().chain(shape).copied().collect()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[4]]
    }
}

#[test]
fn snakeboard_matches_lagrange() {
    let ranges = Ranges {
        params: &[
            ("m", 0.5, 2.0),
            ("J", 0.02, 0.3),
            ("J0", 0.02, 0.3),
            ("J1", 0.005, 0.05),
            ("l", 0.2, 0.8),
            ("k", 0.0, 2.0),
            ("c", 0.0, 0.1),
            ("A", 0.0, 1.0),
            ("B", 0.0, 1.0),
            ("Omega", 0.5, 4.0),
        ],
        state: &[(-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0), (-1.2, 1.2)],
        group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2), (-3.2, 3.2)],
    };
    compare("snakeboard", &Snakeboard, &ranges);
}

#[test]
fn snakeboard_conserves_energy_unforced() {
    let model = with("snakeboard", &[("A", 0.0), ("B", 0.0), ("c", 0.0)]);
    assert_conserves_energy(&model, &[0.5, 1.0, 0.7, 0.3], 5.0);
}

// ---------------------------------------------------------------------------------------------
// The knife edge on an inclined plane (Bloch 1.6).

struct InclinedKnifeEdge;

impl Unreduced for InclinedKnifeEdge {
    fn coordinates(&self) -> usize {
        3
    }
    fn mass(&self, p: &P, _q: &[D]) -> Vec<D> {
        let mut m = zeros(9);
        add_body(&mut m, c(p["m"]), &[row(3, &[(0, c(1.0))]), row(3, &[(1, c(1.0))])]);
        add_body(&mut m, c(p["J"]), &[row(3, &[(2, c(1.0))])]);
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        -p["m"] * p["g"] * p["alpha"].sin() * q[0]
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        vec![row(3, &[(0, q[2].sin()), (1, -q[2].cos())])]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        sleigh_kinematics(3, q[2])
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![shape[0], group[0], shape[1]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[0], q[2]]
    }
}

const INCLINED_RANGES: Ranges = Ranges {
    params: &[("m", 0.5, 2.0), ("J", 0.02, 0.5), ("g", 5.0, 10.0), ("alpha", 0.0, 1.2)],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2)],
    group: &[(-2.0, 2.0)],
};

#[test]
fn inclined_knife_edge_oracle_is_blochs_equations() {
    // m u' = m g sin(alpha) cos(theta), J w' = 0.
    let mut rng = Rng(3);
    for _ in 0..100 {
        let p = INCLINED_RANGES.sample_params(&mut rng);
        let xi = INCLINED_RANGES.sample_state(&mut rng);
        let o = oracle(&InclinedKnifeEdge, &p, 0.0, &xi, &[0.3]);
        let hand = [p["g"] * p["alpha"].sin() * xi[3].cos(), 0.0, xi[0] * xi[3].cos(), xi[1]];
        common::assert_close("inclined oracle", &o.rates, &hand, 1e-14);
    }
}

#[test]
fn inclined_knife_edge_matches_lagrange() {
    compare("inclined_knife_edge", &InclinedKnifeEdge, &INCLINED_RANGES);
}

#[test]
fn inclined_knife_edge_oscillates_across_the_slope() {
    // From rest at x = 0, theta = 0, turning at w: x(t) = g sin(alpha) / (2 w^2) sin(w t)^2.
    let model = interpret("inclined_knife_edge");
    let (g, alpha) = (model.params()[2], model.params()[3]);
    let w = 1.7;
    let mut x = vec![0.0, w, 0.0, 0.0];
    let (h, steps) = (1e-3, 3000);
    rk4(|t, y, out| model.rhs(t, y, out), 0.0, &mut x, h, steps);
    let t = h * steps as f64;
    let expected = g * alpha.sin() / (2.0 * w * w) * (w * t).sin().powi(2);
    assert!((x[2] - expected).abs() < 1e-10, "x = {} vs {expected}", x[2]);
    assert!((x[3] - w * t).abs() < 1e-12 && (x[1] - w).abs() < 1e-14);
}

// ---------------------------------------------------------------------------------------------
// The nonholonomic particle (Rosenberg, Bloch).

struct NonholonomicParticle;

impl Unreduced for NonholonomicParticle {
    fn coordinates(&self) -> usize {
        3
    }
    fn mass(&self, _p: &P, _q: &[D]) -> Vec<D> {
        identity(3).concat()
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        0.5 * p["k"] * q[1] * q[1]
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        vec![vec![-q[1], c(0.0), c(1.0)]]
    }
    fn force(&self, p: &P, _t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        vec![0.0, -p["c"] * qd[1], 0.0]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        vec![vec![c(1.0), c(0.0)], vec![c(0.0), c(1.0)], vec![q[1], c(0.0)]]
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![group[0], shape[0], group[1]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[1]]
    }
}

const PARTICLE_RANGES: Ranges = Ranges {
    params: &[("k", 0.0, 3.0), ("c", 0.0, 0.3)],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-3.0, 3.0)],
    group: &[(-2.0, 2.0), (-2.0, 2.0)],
};

#[test]
fn nonholonomic_particle_oracle_is_blochs_equations() {
    // (1 + y^2) v1' = -y v1 v2, v2' = -k y - c v2.
    let mut rng = Rng(4);
    for _ in 0..100 {
        let p = PARTICLE_RANGES.sample_params(&mut rng);
        let xi = PARTICLE_RANGES.sample_state(&mut rng);
        let o = oracle(&NonholonomicParticle, &p, 0.0, &xi, &[0.3, -0.2]);
        let (v1, v2, y) = (xi[0], xi[1], xi[2]);
        let hand = [-y * v1 * v2 / (1.0 + y * y), -p["k"] * y - p["c"] * v2, v2];
        common::assert_close("particle oracle", &o.rates, &hand, 1e-14);
    }
}

#[test]
fn nonholonomic_particle_matches_lagrange() {
    compare("nonholonomic_particle", &NonholonomicParticle, &PARTICLE_RANGES);
}

#[test]
fn nonholonomic_particle_keeps_its_momentum() {
    // (1 + y^2)^(1/2) x' is constant, whatever drives y.
    let model = interpret("nonholonomic_particle");
    let invariant = |x: &[f64]| (1.0 + x[2] * x[2]).sqrt() * x[0];
    let mut x = vec![1.2, 0.9, -0.4];
    let i0 = invariant(&x);
    rk4(|t, y, out| model.rhs(t, y, out), 0.0, &mut x, 1e-3, 5000);
    assert!((invariant(&x) - i0).abs() < 1e-10, "{} vs {i0}", invariant(&x));
}

// ---------------------------------------------------------------------------------------------
// Rigid bodies in ZXZ Euler angles (Suslov, the Chaplygin ball, the turntable ball).

/// The rows of the body angular velocity `Omega = J(q) q_dot`, for the Euler angles
/// (phi, theta, psi) at `q[at..at + 3]` among `n` coordinates.
fn body_rate_rows(n: usize, at: usize, q: &[D]) -> [Vec<D>; 3] {
    let (theta, psi) = (q[at + 1], q[at + 2]);
    let (st, ct, sp, cp) = (theta.sin(), theta.cos(), psi.sin(), psi.cos());
    [
        row(n, &[(at, st * sp), (at + 1, cp)]),
        row(n, &[(at, st * cp), (at + 1, -sp)]),
        row(n, &[(at, ct), (at + 2, c(1.0))]),
    ]
}

/// `(phi', theta', psi') = B Omega`, the inverse of [`body_rate_rows`] (singular at sin(theta) = 0).
fn euler_rates(theta: D, psi: D) -> [[D; 3]; 3] {
    let (st, ct, sp, cp) = (theta.sin(), theta.cos(), psi.sin(), psi.cos());
    [
        [sp / st, cp / st, c(0.0)],
        [cp, -sp, c(0.0)],
        [-ct * sp / st, -ct * cp / st, c(1.0)],
    ]
}

fn rotation(q: &[D], at: usize) -> [[D; 3]; 3] {
    euler_zxz(q[at], q[at + 1], q[at + 2])
}

/// The rows of the space angular velocity `omega = Rot J(q) q_dot`.
fn space_rate_rows(n: usize, at: usize, q: &[D]) -> [Vec<D>; 3] {
    let (rot, body) = (rotation(q, at), body_rate_rows(n, at, q));
    [0, 1, 2].map(|i| {
        (0..n)
            .map(|j| (0..3).fold(c(0.0), |s, k| s + rot[i][k] * body[k][j]))
            .collect()
    })
}

fn seed(q: &[f64], i: usize) -> Vec<D> {
    q.iter()
        .enumerate()
        .map(|(j, &v)| D {
            v,
            d: if i == j { 1.0 } else { 0.0 },
        })
        .collect()
}

#[test]
fn euler_angle_jacobians_agree_with_the_rotation() {
    // Omega^ = Rot^T dRot/dt, column by column of J; B J = 1; and the offset centre of mass
    // e Rot e3 of the Chaplygin ball moves with the hand-written Jacobian used below.
    let mut rng = Rng(5);
    for _ in 0..100 {
        let q: Vec<f64> = [(-3.0, 3.0), (0.2, 3.0), (-3.0, 3.0)]
            .map(|(lo, hi)| rng.uniform(lo, hi))
            .to_vec();
        let qv: Vec<D> = q.iter().map(|&v| c(v)).collect();
        let rows = body_rate_rows(3, 0, &qv);
        let rot = rotation(&qv, 0);
        let offset = ball_offset_rows(5, 0.7, &[c(0.0), c(0.0), qv[0], qv[1], qv[2]]);
        for i in 0..3 {
            let dr = rotation(&seed(&q, i), 0);
            let w = |a: usize, b: usize| (0..3).map(|k| rot[k][a].v * dr[k][b].d).sum::<f64>();
            common::assert_close(
                "Omega from Rot",
                &[w(2, 1), w(0, 2), w(1, 0)],
                &values(&[rows[0][i], rows[1][i], rows[2][i]]),
                1e-14,
            );
            let moved: Vec<f64> = (0..3).map(|k| 0.7 * dr[k][2].d).collect();
            common::assert_close(
                "centre of mass",
                &moved,
                &values(&[offset[0][i + 2], offset[1][i + 2], offset[2][i + 2]]),
                1e-14,
            );
        }
        let b = euler_rates(qv[1], qv[2]);
        for i in 0..3 {
            let product: Vec<f64> = (0..3).map(|j| (0..3).map(|k| rows[i][k].v * b[k][j].v).sum()).collect();
            let unit: Vec<f64> = (0..3).map(|j| if i == j { 1.0 } else { 0.0 }).collect();
            common::assert_close("J B", &product, &unit, 1e-13);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 8. The Suslov problem.

struct Suslov;

fn inertia_tensor(p: &P) -> [[f64; 3]; 3] {
    [
        [p["I11"], p["I12"], p["I13"]],
        [p["I12"], p["I22"], p["I23"]],
        [p["I13"], p["I23"], p["I33"]],
    ]
}

impl Unreduced for Suslov {
    fn coordinates(&self) -> usize {
        3
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(9);
        add_rotation(&mut m, &inertia_tensor(p), &body_rate_rows(3, 0, q));
        m
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        let [_, _, third] = body_rate_rows(3, 0, q);
        vec![third]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        euler_rates(q[1], q[2]).iter().map(|r| vec![r[0], r[1]]).collect()
    }
    fn configuration(&self, _p: &P, _shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.to_vec()
    }
}

const SUSLOV_RANGES: Ranges = Ranges {
    params: &[
        ("I11", 2.0, 3.0),
        ("I22", 2.0, 3.0),
        ("I33", 2.0, 3.0),
        ("I12", -0.5, 0.5),
        ("I13", -0.5, 0.5),
        ("I23", -0.5, 0.5),
    ],
    state: &[(-2.0, 2.0), (-2.0, 2.0)],
    // theta away from the chart singularity sin(theta) = 0.
    group: &[(-3.2, 3.2), (0.3, 2.8), (-3.2, 3.2)],
};

#[test]
fn suslov_oracle_is_the_euler_poincare_suslov_equations() {
    // I11 W1' + I12 W2' = -W2 (I13 W1 + I23 W2), I12 W1' + I22 W2' = W1 (I13 W1 + I23 W2).
    let mut rng = Rng(6);
    for _ in 0..100 {
        let p = SUSLOV_RANGES.sample_params(&mut rng);
        let (w1, w2) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let group = [rng.uniform(-3.0, 3.0), rng.uniform(0.3, 2.8), rng.uniform(-3.0, 3.0)];
        let o = oracle(&Suslov, &p, 0.0, &[w1, w2], &group);
        let k = p["I13"] * w1 + p["I23"] * w2;
        let hand = common::reference::solve([[p["I11"], p["I12"]], [p["I12"], p["I22"]]], [-w2 * k, w1 * k]);
        common::assert_close("Suslov oracle", &o.rates, &hand, 1e-13);
    }
}

#[test]
fn suslov_matches_lagrange() {
    compare("suslov", &Suslov, &SUSLOV_RANGES);
}

#[test]
fn suslov_steady_rotations_and_energy() {
    // Every Omega on the line I13 W1 + I23 W2 = 0 is an equilibrium (Bloch); the energy is
    // conserved along every motion.
    let model = interpret("suslov");
    let p = params_of(&model, model.params().to_vec());
    let mut rates = [0.0; 2];
    model.rhs(0.0, &[0.7 * p["I23"], -0.7 * p["I13"]], &mut rates);
    assert!(rates.iter().all(|r| r.abs() < 1e-15), "{rates:?}");
    assert_conserves_energy(&model, &[1.0, 0.5], 5.0);
}

// ---------------------------------------------------------------------------------------------
// 9. The Chaplygin ball with an offset centre of mass.

struct ChaplyginBall;

/// Rows of the velocity of e Rot(q) e3 (the offset of the centre of mass), Euler angles at 2.
fn ball_offset_rows(n: usize, e: f64, q: &[D]) -> [Vec<D>; 3] {
    let (phi, theta) = (q[2], q[3]);
    let (sf, cf, st, ct) = (phi.sin(), phi.cos(), theta.sin(), theta.cos());
    [
        row(n, &[(2, e * cf * st), (3, e * sf * ct)]),
        row(n, &[(2, e * sf * st), (3, -e * cf * ct)]),
        row(n, &[(3, -e * st)]),
    ]
}

impl Unreduced for ChaplyginBall {
    fn coordinates(&self) -> usize {
        5
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(25);
        let [ox, oy, oz] = ball_offset_rows(5, p["e"], q);
        let centre = [
            (0..5).map(|j| ox[j] + if j == 0 { 1.0 } else { 0.0 }).collect(),
            (0..5).map(|j| oy[j] + if j == 1 { 1.0 } else { 0.0 }).collect(),
            oz,
        ];
        add_body(&mut m, c(p["m"]), &centre);
        let inertia = [[p["I1"], 0.0, 0.0], [0.0, p["I2"], 0.0], [0.0, 0.0, p["I3"]]];
        add_rotation(&mut m, &inertia, &body_rate_rows(5, 2, q));
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        p["m"] * p["g"] * p["e"] * q[3].cos()
    }
    fn constraints(&self, p: &P, q: &[D]) -> Vec<Vec<D>> {
        // The contact point O - R e_z has zero velocity: (x', y') + omega x (-R e_z) = 0.
        let [wx, wy, _] = space_rate_rows(5, 2, q);
        let r = p["R"];
        vec![
            (0..5).map(|j| -r * wy[j] + if j == 0 { 1.0 } else { 0.0 }).collect(),
            (0..5).map(|j| r * wx[j] + if j == 1 { 1.0 } else { 0.0 }).collect(),
        ]
    }
    fn kinematics(&self, p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        let (rot, b, r) = (rotation(q, 2), euler_rates(q[3], q[4]), p["R"]);
        vec![
            rot[1].iter().map(|&x| r * x).collect(),
            rot[0].iter().map(|&x| -r * x).collect(),
            b[0].to_vec(),
            b[1].to_vec(),
            b[2].to_vec(),
        ]
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.iter().chain(shape).copied().collect()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        q[3..].to_vec()
    }
}

const BALL_RANGES: Ranges = Ranges {
    params: &[
        ("m", 0.5, 2.0),
        ("R", 0.5, 1.5),
        ("e", -0.4, 0.4),
        ("I1", 0.2, 0.6),
        ("I2", 0.2, 0.6),
        ("I3", 0.2, 0.6),
        ("g", 5.0, 10.0),
    ],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0), (0.3, 2.8), (-3.2, 3.2)],
    group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2)],
};

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[test]
fn chaplygin_ball_oracle_is_borisov_mamaevs_equations() {
    // K' = K x Omega + m r' x (Omega x r) + m g gamma x r with K = I Omega + m r x (Omega x r),
    // r = e e3 + R gamma, gamma' = gamma x Omega: linear in Omega',
    // (I + m (|r|^2 - r r^T)) Omega' = K x Omega + m g gamma x r - m r x (Omega x r').
    let mut rng = Rng(7);
    for _ in 0..100 {
        let p = BALL_RANGES.sample_params(&mut rng);
        let xi = BALL_RANGES.sample_state(&mut rng);
        let o = oracle(&ChaplyginBall, &p, 0.0, &xi, &[0.1, -0.3, 0.8]);
        let (m, rr, e, g) = (p["m"], p["R"], p["e"], p["g"]);
        let w = [xi[0], xi[1], xi[2]];
        let (theta, psi) = (xi[3], xi[4]);
        let gamma = [theta.sin() * psi.sin(), theta.sin() * psi.cos(), theta.cos()];
        let r = [rr * gamma[0], rr * gamma[1], e + rr * gamma[2]];
        let gamma_dot = cross(gamma, w);
        let r_dot = gamma_dot.map(|x| rr * x);
        let inertia = [p["I1"], p["I2"], p["I3"]];
        let wxr = cross(w, r);
        let rxwxr = cross(r, wxr);
        let k: [f64; 3] = [0, 1, 2].map(|i| inertia[i] * w[i] + m * rxwxr[i]);
        let (kxw, gxr, tail) = (cross(k, w), cross(gamma, r), cross(r, cross(w, r_dot)));
        let b: [f64; 3] = [0, 1, 2].map(|i| kxw[i] + m * g * gxr[i] - m * tail[i]);
        let rr2 = r.iter().map(|x| x * x).sum::<f64>();
        let a: [[f64; 3]; 3] = [0, 1, 2].map(|i| {
            [0, 1, 2]
                .map(|j| if i == j { inertia[i] } else { 0.0 } + m * (if i == j { rr2 } else { 0.0 } - r[i] * r[j]))
        });
        let w_dot = common::reference::solve(a, b);
        // gamma' = gamma x Omega in the Euler angles: theta' = Omega1 cos(psi) - Omega2 sin(psi),
        // psi' = Omega3 - cos(theta) phi'.
        let b_euler = euler_rates(c(theta), c(psi));
        let angles: Vec<f64> = [1, 2]
            .iter()
            .map(|&i| (0..3).map(|j| b_euler[i][j].v * w[j]).sum())
            .collect();
        let hand = [w_dot[0], w_dot[1], w_dot[2], angles[0], angles[1]];
        common::assert_close("Chaplygin ball oracle", &o.rates, &hand, 1e-13);
        let gamma_from_angles = [
            theta.cos() * psi.sin() * angles[0] + theta.sin() * psi.cos() * angles[1],
            theta.cos() * psi.cos() * angles[0] - theta.sin() * psi.sin() * angles[1],
            -theta.sin() * angles[0],
        ];
        common::assert_close("gamma' = gamma x Omega", &gamma_from_angles, &gamma_dot, 1e-13);
    }
}

#[test]
fn chaplygin_ball_matches_lagrange() {
    compare("chaplygin_ball", &ChaplyginBall, &BALL_RANGES);
}

/// Chaplygin's integrals of the balanced ball (e = 0): |K|^2 and (K, gamma), K = I Omega +
/// m r x (Omega x r) the angular momentum about the contact point, r = R gamma.
fn chaplygin_integrals(p: &P, xi: &[f64]) -> [f64; 2] {
    let (theta, psi) = (xi[3], xi[4]);
    let gamma = [theta.sin() * psi.sin(), theta.sin() * psi.cos(), theta.cos()];
    let r = gamma.map(|g| p["R"] * g);
    let w = [xi[0], xi[1], xi[2]];
    let rxwxr = cross(r, cross(w, r));
    let inertia = [p["I1"], p["I2"], p["I3"]];
    let k: [f64; 3] = [0, 1, 2].map(|i| inertia[i] * w[i] + p["m"] * rxwxr[i]);
    [k.iter().map(|x| x * x).sum(), (0..3).map(|i| k[i] * gamma[i]).sum()]
}

/// Integrates `flow` from `x0` and returns the largest relative change of `invariants`.
fn invariant_drift(flow: impl Fn(f64, &[f64], &mut [f64]), invariants: impl Fn(&[f64]) -> Vec<f64>, x0: &[f64]) -> f64 {
    let start = invariants(x0);
    let mut x = x0.to_vec();
    // At 1e-3 the spherical pendulum's azimuthal momentum drifts by 1.2e-10 from RK4's truncation
    // alone (7.4e-12 at 5e-4: the factor 16 of a fourth-order method).
    let h = 5e-4;
    let mut worst = 0.0f64;
    for chunk in 0..10 {
        rk4(&flow, chunk as f64 * 0.3, &mut x, h, 600);
        for (a, b) in invariants(&x).iter().zip(&start) {
            worst = worst.max((a - b).abs() / b.abs());
        }
    }
    worst
}

const BALL_START: [f64; 5] = [0.5, -0.4, 1.2, 1.0, 0.3];

#[test]
fn balanced_chaplygin_ball_oracle_keeps_chaplygins_integrals() {
    // A physical check of the oracle itself: integrate its reduced rates.
    let values = [1.0, 1.0, 0.0, 0.3, 0.4, 0.5, 9.81];
    let p = BALL_RANGES.params_from(values.to_vec());
    let flow = |t: f64, x: &[f64], out: &mut [f64]| {
        out.copy_from_slice(&oracle(&ChaplyginBall, &p, t, x, &[0.0, 0.0, 0.0]).rates)
    };
    let drift = invariant_drift(flow, |x| chaplygin_integrals(&p, x).to_vec(), &BALL_START);
    assert!(drift < 1e-9, "drift {drift:e}");
}

#[test]
fn chaplygin_ball_keeps_energy_and_chaplygins_integrals() {
    let model = interpret("chaplygin_ball");
    assert_conserves_energy(&model, &BALL_START, 3.0);
    let balanced = with("chaplygin_ball", &[("e", 0.0)]);
    let p = params_of(&balanced, balanced.params().to_vec());
    let flow = |t: f64, x: &[f64], out: &mut [f64]| balanced.rhs(t, x, out);
    let drift = invariant_drift(flow, |x| chaplygin_integrals(&p, x).to_vec(), &BALL_START);
    assert!(drift < 1e-9, "drift {drift:e}");
}

// ---------------------------------------------------------------------------------------------
// 11. The four-bar linkage.

struct FourBar;

impl FourBar {
    fn closure_rows(p: &P, q: &[D]) -> Vec<Vec<D>> {
        // d/dt of l1 e(th1) + l2 e(th2) - l3 e(th3).
        let (l1, l2, l3) = (p["l1"], p["l2"], p["l3"]);
        vec![
            vec![-l1 * q[0].sin(), -l2 * q[1].sin(), l3 * q[2].sin()],
            vec![l1 * q[0].cos(), l2 * q[1].cos(), -l3 * q[2].cos()],
        ]
    }
}

impl Unreduced for FourBar {
    fn coordinates(&self) -> usize {
        3
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let (l1, l2, l3) = (p["l1"], p["l2"], p["l3"]);
        let (s1, c1, s2, c2, s3, c3) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos(), q[2].sin(), q[2].cos());
        let mut m = zeros(9);
        add_body(
            &mut m,
            c(p["m1"]),
            &[row(3, &[(0, -l1 / 2.0 * s1)]), row(3, &[(0, l1 / 2.0 * c1)])],
        );
        let coupler = [
            row(3, &[(0, -l1 * s1), (1, -l2 / 2.0 * s2)]),
            row(3, &[(0, l1 * c1), (1, l2 / 2.0 * c2)]),
        ];
        add_body(&mut m, c(p["m2"]), &coupler);
        add_body(
            &mut m,
            c(p["m3"]),
            &[row(3, &[(2, -l3 / 2.0 * s3)]), row(3, &[(2, l3 / 2.0 * c3)])],
        );
        for (i, (mass, l)) in [(p["m1"], l1), (p["m2"], l2), (p["m3"], l3)].into_iter().enumerate() {
            m[i * 4] = m[i * 4] + mass * l * l / 12.0;
        }
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        let (l1, l2, l3) = (p["l1"], p["l2"], p["l3"]);
        p["g"]
            * (p["m1"] * l1 / 2.0 * q[0].sin()
                + p["m2"] * (l1 * q[0].sin() + l2 / 2.0 * q[1].sin())
                + p["m3"] * l3 / 2.0 * q[2].sin())
    }
    fn constraints(&self, p: &P, q: &[D]) -> Vec<Vec<D>> {
        Self::closure_rows(p, q)
    }
    fn force(&self, p: &P, t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        vec![p["A"] * (p["Omega"] * t).sin() - p["c"] * qd[0], 0.0, 0.0]
    }
    fn kinematics(&self, p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        // th1' = 1 and the closure solved for (th2', th3') by Cramer's rule.
        let w = Self::closure_rows(p, q);
        let det = w[0][1] * w[1][2] - w[0][2] * w[1][1];
        let (r0, r1) = (-w[0][0], -w[1][0]);
        vec![
            vec![c(1.0)],
            vec![(r0 * w[1][2] - w[0][2] * r1) / det],
            vec![(w[0][1] * r1 - r0 * w[1][1]) / det],
        ]
    }
    fn configuration(&self, _p: &P, shape: &[f64], _group: &[f64]) -> Vec<f64> {
        shape.to_vec()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        q.to_vec()
    }
    fn admissible(&self, p: &P, xi: &mut [f64]) {
        // Assemble the linkage for the crank angle xi[1]: the coupler-rocker joint B lies at l2
        // from the crank pin A and at l3 from the ground pivot (l0, 0) (the open branch).
        let a = [p["l1"] * xi[1].cos(), p["l1"] * xi[1].sin()];
        let d = [p["l0"] - a[0], -a[1]];
        let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let along = (p["l2"].powi(2) - p["l3"].powi(2) + dist * dist) / (2.0 * dist);
        let across = (p["l2"].powi(2) - along * along).sqrt();
        let b = [
            a[0] + (along * d[0] - across * d[1]) / dist,
            a[1] + (along * d[1] + across * d[0]) / dist,
        ];
        xi[2] = (b[1] - a[1]).atan2(b[0] - a[0]);
        xi[3] = b[1].atan2(b[0] - p["l0"]);
    }
}

const FOUR_BAR_RANGES: Ranges = Ranges {
    // Grashof crank-rocker (l1 + l2 < l0 + l3): the crank turns fully.
    params: &[
        ("l0", 1.0, 1.0),
        ("l1", 0.3, 0.45),
        ("l2", 0.9, 1.1),
        ("l3", 0.7, 0.9),
        ("m1", 0.2, 1.0),
        ("m2", 0.5, 1.5),
        ("m3", 0.5, 1.5),
        ("g", 5.0, 10.0),
        ("c", 0.0, 0.1),
        ("A", 0.0, 2.0),
        ("Omega", 0.5, 4.0),
    ],
    state: &[(-3.0, 3.0), (-3.2, 3.2), (0.0, 0.0), (0.0, 0.0)],
    group: &[],
};

#[test]
fn four_bar_oracle_keeps_the_loop_closed_and_the_energy() {
    // The oracle's reduced flow, integrated, must keep the bars assembled (the velocity
    // constraints integrate to the loop closure) and, unforced, the energy.
    let values = [1.0, 0.4, 1.0, 0.8, 0.4, 1.0, 0.8, 9.81, 0.0, 0.0, 3.0];
    let p = FOUR_BAR_RANGES.params_from(values.to_vec());
    let mut x0 = [2.0, 0.5, 0.0, 0.0];
    FourBar.admissible(&p, &mut x0);
    let flow = |t: f64, x: &[f64], out: &mut [f64]| out.copy_from_slice(&oracle(&FourBar, &p, t, x, &[]).rates);
    let energy = |x: &[f64]| oracle(&FourBar, &p, 0.0, x, &[]).energy;
    let closure = |x: &[f64]| {
        let gap = [
            p["l1"] * x[1].cos() + p["l2"] * x[2].cos() - p["l3"] * x[3].cos() - p["l0"],
            p["l1"] * x[1].sin() + p["l2"] * x[2].sin() - p["l3"] * x[3].sin(),
        ];
        gap[0].hypot(gap[1])
    };
    let drift = invariant_drift(flow, |x| vec![energy(x)], &x0);
    assert!(drift < 1e-9, "energy drift {drift:e}");
    let mut x = x0.to_vec();
    rk4(flow, 0.0, &mut x, 1e-3, 3000);
    assert!(closure(&x) < 1e-10, "loop gap {:e}", closure(&x));
}

#[test]
fn four_bar_matches_lagrange() {
    compare("four_bar", &FourBar, &FOUR_BAR_RANGES);
}

// ---------------------------------------------------------------------------------------------
// 12. The sleigh on a moving belt, and the ball on a turntable: affine, rheonomic constraints.

struct BeltSleigh;

fn belt_speed(p: &P, t: D) -> D {
    p["U0"] * (p["Omega"] * t).sin()
}

impl Unreduced for BeltSleigh {
    fn coordinates(&self) -> usize {
        3
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(9);
        add_sleigh(&mut m, 3, p["m"], p["I"], p["a"], q[2]);
        m
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        vec![row(3, &[(0, -q[2].sin()), (1, q[2].cos())])]
    }
    fn affine(&self, p: &P, t: D, q: &[D]) -> Vec<D> {
        // No sideways velocity relative to the belt: n(theta) . ((x', y') - (U, 0)) = 0.
        vec![q[2].sin() * belt_speed(p, t)]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        sleigh_kinematics(3, q[2])
    }
    fn drift(&self, p: &P, t: D, _q: &[D]) -> Vec<D> {
        vec![belt_speed(p, t), c(0.0), c(0.0)]
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![group[0], group[1], shape[0]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[2]]
    }
}

const BELT_RANGES: Ranges = Ranges {
    params: &[
        ("m", 0.5, 2.0),
        ("I", 0.02, 0.3),
        ("a", -0.8, 0.8),
        ("U0", 0.0, 1.5),
        ("Omega", 0.5, 4.0),
    ],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2)],
    group: &[(-2.0, 2.0), (-2.0, 2.0)],
};

#[test]
fn belt_sleigh_oracle_is_the_sleigh_in_the_belts_frame() {
    // In the belt's frame the inertial force -m U' e_x acts at the centre of mass:
    // u' = a w^2 - U' cos(theta), (I + m a^2) w' = -m a u w + m a U' sin(theta).
    let mut rng = Rng(8);
    for _ in 0..100 {
        let p = BELT_RANGES.sample_params(&mut rng);
        let xi = BELT_RANGES.sample_state(&mut rng);
        let t = rng.uniform(0.0, 10.0);
        let o = oracle(&BeltSleigh, &p, t, &xi, &[0.2, 0.1]);
        let (m, i, a) = (p["m"], p["I"], p["a"]);
        let (u, w, th) = (xi[0], xi[1], xi[2]);
        let accel = p["U0"] * p["Omega"] * (p["Omega"] * t).cos();
        let hand = [
            a * w * w - accel * th.cos(),
            (-m * a * u * w + m * a * accel * th.sin()) / (i + m * a * a),
            w,
        ];
        common::assert_close("belt oracle", &o.rates, &hand, 1e-13);
    }
}

#[test]
fn belt_sleigh_matches_lagrange() {
    compare("belt_sleigh", &BeltSleigh, &BELT_RANGES);
}

struct TurntableBall;

impl Unreduced for TurntableBall {
    fn coordinates(&self) -> usize {
        5
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(25);
        add_body(&mut m, c(p["m"]), &[row(5, &[(0, c(1.0))]), row(5, &[(1, c(1.0))])]);
        add_body(&mut m, c(p["I"]), &body_rate_rows(5, 2, q));
        m
    }
    fn constraints(&self, p: &P, q: &[D]) -> Vec<Vec<D>> {
        // The contact point (x, y) + omega x (-r e_z) moves with the table, Omega e_z x (x, y).
        let [wx, wy, _] = space_rate_rows(5, 2, q);
        let r = p["r"];
        vec![
            (0..5).map(|j| -r * wy[j] + if j == 0 { 1.0 } else { 0.0 }).collect(),
            (0..5).map(|j| r * wx[j] + if j == 1 { 1.0 } else { 0.0 }).collect(),
        ]
    }
    fn affine(&self, p: &P, _t: D, q: &[D]) -> Vec<D> {
        vec![p["Omega"] * q[1], -p["Omega"] * q[0]]
    }
    fn kinematics(&self, p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        // Euler rates = B Rot^T omega.
        let (rot, b, r) = (rotation(q, 2), euler_rates(q[3], q[4]), p["r"]);
        let mut s = vec![vec![c(0.0), c(r), c(0.0)], vec![c(-r), c(0.0), c(0.0)]];
        for bi in b {
            s.push(
                (0..3)
                    .map(|j| (0..3).fold(c(0.0), |acc, k| acc + bi[k] * rot[j][k]))
                    .collect(),
            );
        }
        s
    }
    fn drift(&self, p: &P, _t: D, q: &[D]) -> Vec<D> {
        vec![-p["Omega"] * q[1], p["Omega"] * q[0], c(0.0), c(0.0), c(0.0)]
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        shape.iter().chain(group).copied().collect()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        q[..2].to_vec()
    }
}

const TURNTABLE_RANGES: Ranges = Ranges {
    params: &[("m", 0.5, 2.0), ("r", 0.2, 1.0), ("I", 0.02, 0.5), ("Omega", -2.0, 2.0)],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0)],
    group: &[(-3.2, 3.2), (0.3, 2.8), (-3.2, 3.2)],
};

#[test]
fn turntable_ball_oracle_moves_the_centre_at_the_textbook_rate() {
    // x'' = -k y', y'' = k x', k = I Omega / (I + m r^2) (2/7 Omega when homogeneous), wz' = 0.
    let mut rng = Rng(9);
    for _ in 0..100 {
        let p = TURNTABLE_RANGES.sample_params(&mut rng);
        let xi = TURNTABLE_RANGES.sample_state(&mut rng);
        let group = [rng.uniform(-3.0, 3.0), rng.uniform(0.3, 2.8), rng.uniform(-3.0, 3.0)];
        let o = oracle(&TurntableBall, &p, 0.0, &xi, &group);
        let k = p["I"] * p["Omega"] / (p["I"] + p["m"] * p["r"] * p["r"]);
        common::assert_close("centre", &o.qdd[..2], &[-k * o.qd[1], k * o.qd[0]], 1e-13);
        assert!(o.rates[2].abs() < 1e-13, "wz' = {}", o.rates[2]);
    }
}

#[test]
fn turntable_ball_matches_lagrange() {
    compare("turntable_ball", &TurntableBall, &TURNTABLE_RANGES);
}

#[test]
fn homogeneous_ball_circles_at_two_sevenths_of_the_table_rate() {
    // With I = 2/5 m r^2 the centre's velocity turns at 2/7 Omega: after a quarter turn of it
    // (t = pi / 2 / (2/7 Omega)) the velocity is the start velocity turned by 90 degrees.
    let model = interpret("turntable_ball");
    let (m, r, omega) = (model.params()[0], model.params()[1], model.params()[3]);
    let model = with("turntable_ball", &[("I", 0.4 * m * r * r)]);
    let velocity = |x: &[f64]| [r * x[1] - omega * x[4], -r * x[0] + omega * x[3]];
    let mut x = vec![0.3, -0.5, 0.8, 0.4, 0.2];
    let v0 = velocity(&x);
    let span = std::f64::consts::FRAC_PI_2 / (2.0 / 7.0 * omega);
    rk4(|t, y, out| model.rhs(t, y, out), 0.0, &mut x, span / 4000.0, 4000);
    common::assert_close("velocity", &velocity(&x), &[-v0[1], v0[0]], 1e-10);
}

// ---------------------------------------------------------------------------------------------
// The falling rolling disk.

struct FallingDisk;

/// The frame F = Rz(phi) Rx(theta) of the disk without its spin (the axis is F e2).
fn disk_frame(q: &[D]) -> [[D; 3]; 3] {
    common::lagrange::matmul3(&common::lagrange::rot_z(q[2]), &common::lagrange::rot_x(q[3]))
}

impl FallingDisk {
    /// Rows of the centre's velocity, C = (x, y, 0) + r F e3.
    fn centre_rows(p: &P, q: &[D]) -> [Vec<D>; 3] {
        let (r, phi, theta) = (p["r"], q[2], q[3]);
        let (sf, cf, st, ct) = (phi.sin(), phi.cos(), theta.sin(), theta.cos());
        [
            row(5, &[(0, c(1.0)), (2, r * cf * st), (3, r * sf * ct)]),
            row(5, &[(1, c(1.0)), (2, r * sf * st), (3, -r * cf * ct)]),
            row(5, &[(3, -r * st)]),
        ]
    }

    /// Rows of the angular velocity in F: (theta', phi' sin(theta) + psi', phi' cos(theta)).
    fn spin_rows(q: &[D]) -> [Vec<D>; 3] {
        [
            row(5, &[(3, c(1.0))]),
            row(5, &[(2, q[3].sin()), (4, c(1.0))]),
            row(5, &[(2, q[3].cos())]),
        ]
    }
}

impl Unreduced for FallingDisk {
    fn coordinates(&self) -> usize {
        5
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(25);
        add_body(&mut m, c(p["m"]), &Self::centre_rows(p, q));
        let (a, b) = (p["A"], p["B"]);
        add_rotation(
            &mut m,
            &[[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, a]],
            &Self::spin_rows(q),
        );
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        p["m"] * p["g"] * p["r"] * q[3].cos()
    }
    fn constraints(&self, p: &P, q: &[D]) -> Vec<Vec<D>> {
        // The rim point at C - r F e3 is at rest: v_C - r omega x F e3 = 0 (x and y rows; the z
        // row holds identically, the height of C being r cos(theta)).
        let (f, centre, spin) = (disk_frame(q), Self::centre_rows(p, q), Self::spin_rows(q));
        let up = [f[0][2], f[1][2], f[2][2]];
        (0..2)
            .map(|i| {
                (0..5)
                    .map(|j| {
                        let w: Vec<D> = (0..3)
                            .map(|a| (0..3).fold(c(0.0), |s, k| s + f[a][k] * spin[k][j]))
                            .collect();
                        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
                        centre[i][j] - p["r"] * (w[i1] * up[i2] - w[i2] * up[i1])
                    })
                    .collect()
            })
            .collect()
    }
    fn kinematics(&self, p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        // (theta', phi', psi') free; the constraints, unit in x' and y', give the contact's rate.
        let w = self.constraints(p, q);
        let free = [3, 2, 4];
        let mut s = vec![zeros(3); 5];
        for (a, &j) in free.iter().enumerate() {
            s[0][a] = -w[0][j];
            s[1][a] = -w[1][j];
            s[j][a] = c(1.0);
        }
        s
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![group[0], group[1], group[2], shape[0], group[3]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[3]]
    }
}

#[test]
fn falling_disk_rows_agree_with_the_rotation() {
    // omega = F omega_F with omega^ = R' R^T for R = Rz(phi) Rx(theta) Ry(psi), and
    // C = (x, y, 0) + r F e3, by dual numbers.
    let p = P {
        names: vec!["r".into()],
        values: vec![0.7],
    };
    let mut rng = Rng(10);
    for _ in 0..100 {
        let q: Vec<f64> = (0..5).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let qv: Vec<D> = q.iter().map(|&v| c(v)).collect();
        let f = disk_frame(&qv);
        let (centre, spin) = (FallingDisk::centre_rows(&p, &qv), FallingDisk::spin_rows(&qv));
        for j in 0..5 {
            let qs = seed(&q, j);
            let fs = disk_frame(&qs);
            let rot = common::lagrange::matmul3(&fs, &common::lagrange::rot_y(qs[4]));
            let wm = |a: usize, b: usize| (0..3).map(|k| rot[a][k].d * rot[b][k].v).sum::<f64>();
            let omega = [wm(2, 1), wm(0, 2), wm(1, 0)];
            let from_rows: Vec<f64> = (0..3).map(|a| (0..3).map(|k| f[a][k].v * spin[k][j].v).sum()).collect();
            common::assert_close("omega", &from_rows, &omega, 1e-14);
            let c_dot = [qs[0].d + 0.7 * fs[0][2].d, qs[1].d + 0.7 * fs[1][2].d, 0.7 * fs[2][2].d];
            common::assert_close(
                "C'",
                &values(&[centre[0][j], centre[1][j], centre[2][j]]),
                &c_dot,
                1e-14,
            );
        }
    }
}

const FALLING_DISK_RANGES: Ranges = Ranges {
    params: &[
        ("m", 0.5, 2.0),
        ("r", 0.2, 1.0),
        ("A", 0.02, 0.3),
        ("B", 0.04, 0.6),
        ("g", 5.0, 10.0),
    ],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-3.0, 3.0), (-1.4, 1.4)],
    group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2), (-3.2, 3.2)],
};

#[test]
fn falling_disk_matches_lagrange() {
    compare("falling_disk", &FallingDisk, &FALLING_DISK_RANGES);
}

#[test]
fn falling_disk_rolls_upright_steadily_and_keeps_its_energy() {
    let model = interpret("falling_disk");
    let mut rates = [1.0; 4];
    model.rhs(0.0, &[0.0, 0.0, 2.5, 0.0], &mut rates);
    assert!(rates.iter().all(|r| r.abs() < 1e-15), "{rates:?}");
    assert_conserves_energy(&model, &[0.3, 1.5, 6.0, 0.2], 3.0);
}

// ---------------------------------------------------------------------------------------------
// The elastic pendulum in Cartesian coordinates.

struct ElasticPendulum;

impl Unreduced for ElasticPendulum {
    fn coordinates(&self) -> usize {
        2
    }
    fn mass(&self, p: &P, _q: &[D]) -> Vec<D> {
        vec![c(p["m"]), c(0.0), c(0.0), c(p["m"])]
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        let length = (q[0] * q[0] + q[1] * q[1]).sqrt();
        0.5 * p["k"] * (length - p["L0"]).powi(2) + p["m"] * p["g"] * q[1]
    }
    fn force(&self, p: &P, _t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        qd.iter().map(|v| -p["c"] * v).collect()
    }
    fn kinematics(&self, _p: &P, _t: D, _q: &[D]) -> Vec<Vec<D>> {
        identity(2)
    }
    fn configuration(&self, _p: &P, shape: &[f64], _group: &[f64]) -> Vec<f64> {
        shape.to_vec()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        q.to_vec()
    }
}

const ELASTIC_RANGES: Ranges = Ranges {
    params: &[
        ("m", 0.5, 2.0),
        ("k", 1.0, 30.0),
        ("L0", 0.5, 1.5),
        ("g", 5.0, 10.0),
        ("c", 0.0, 0.3),
    ],
    // Both signs of x and y: sqrt(x^2 + y^2) is |r|, never x.
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0)],
    group: &[],
};

#[test]
fn elastic_pendulum_oracle_is_the_textbook_equations() {
    let mut rng = Rng(11);
    for _ in 0..100 {
        let p = ELASTIC_RANGES.sample_params(&mut rng);
        let xi = ELASTIC_RANGES.sample_state(&mut rng);
        let o = oracle(&ElasticPendulum, &p, 0.0, &xi, &[]);
        let (vx, vy, x, y) = (xi[0], xi[1], xi[2], xi[3]);
        let pull = p["k"] * (1.0 - p["L0"] / x.hypot(y));
        let hand = [
            (-pull * x - p["c"] * vx) / p["m"],
            (-pull * y - p["m"] * p["g"] - p["c"] * vy) / p["m"],
            vx,
            vy,
        ];
        common::assert_close("elastic oracle", &o.rates, &hand, 1e-14);
    }
}

#[test]
fn elastic_pendulum_matches_lagrange() {
    compare("elastic_pendulum", &ElasticPendulum, &ELASTIC_RANGES);
}

#[test]
fn elastic_pendulum_conserves_energy_undamped() {
    assert_conserves_energy(&interpret("elastic_pendulum"), &[0.5, -0.3, -0.8, -0.9], 2.0);
}

// ---------------------------------------------------------------------------------------------
// The differential-drive robot.

struct DifferentialDrive;

impl Unreduced for DifferentialDrive {
    fn coordinates(&self) -> usize {
        5
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let (d, b, th) = (p["d"], p["b"], q[2]);
        let (s, co) = (th.sin(), th.cos());
        let mut m = zeros(25);
        let platform = [row(5, &[(0, c(1.0)), (2, -d * s)]), row(5, &[(1, c(1.0)), (2, d * co)])];
        add_body(&mut m, c(p["mc"]), &platform);
        // The wheels at (x, y) -+ b n(theta), right then left.
        for side in [1.0, -1.0] {
            let wheel = [
                row(5, &[(0, c(1.0)), (2, side * b * co)]),
                row(5, &[(1, c(1.0)), (2, side * b * s)]),
            ];
            add_body(&mut m, c(p["mw"]), &wheel);
            add_body(&mut m, c(p["Id"]), &[row(5, &[(2, c(1.0))])]);
        }
        add_body(&mut m, c(p["Ic"]), &[row(5, &[(2, c(1.0))])]);
        add_body(&mut m, c(p["Iw"]), &[row(5, &[(3, c(1.0))])]);
        add_body(&mut m, c(p["Iw"]), &[row(5, &[(4, c(1.0))])]);
        m
    }
    fn constraints(&self, p: &P, q: &[D]) -> Vec<Vec<D>> {
        // No side slip of the axle; each wheel's centre moves along the heading at r phi'.
        let (b, r, th) = (p["b"], p["r"], q[2]);
        let (s, co) = (th.sin(), th.cos());
        vec![
            row(5, &[(0, -s), (1, co)]),
            row(5, &[(0, co), (1, s), (2, c(b)), (3, c(-r))]),
            row(5, &[(0, co), (1, s), (2, c(-b)), (4, c(-r))]),
        ]
    }
    fn force(&self, p: &P, t: f64, _q: &[f64], qd: &[f64]) -> Vec<f64> {
        let periodic = p["A"] * (p["Omega"] * t).sin();
        vec![
            0.0,
            0.0,
            0.0,
            p["tau"] + periodic - p["c"] * qd[3],
            p["tau"] - periodic - p["c"] * qd[4],
        ]
    }
    fn kinematics(&self, p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        let (r, b, th) = (p["r"], p["b"], q[2]);
        let half = r / 2.0;
        vec![
            vec![half * th.cos(), half * th.cos()],
            vec![half * th.sin(), half * th.sin()],
            vec![c(r / (2.0 * b)), c(-r / (2.0 * b))],
            vec![c(1.0), c(0.0)],
            vec![c(0.0), c(1.0)],
        ]
    }
    fn configuration(&self, _p: &P, _shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.to_vec()
    }
}

#[test]
fn differential_drive_matches_lagrange() {
    let ranges = Ranges {
        params: &[
            ("mc", 1.0, 5.0),
            ("Ic", 0.05, 0.5),
            ("d", -0.2, 0.2),
            ("mw", 0.1, 0.5),
            ("Iw", 0.001, 0.01),
            ("Id", 0.0005, 0.005),
            ("r", 0.03, 0.1),
            ("b", 0.1, 0.3),
            ("c", 0.0, 0.01),
            ("tau", -0.05, 0.05),
            ("A", 0.0, 0.05),
            ("Omega", 0.5, 3.0),
        ],
        state: &[(-20.0, 20.0), (-20.0, 20.0)],
        group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2), (-3.2, 3.2), (-3.2, 3.2)],
    };
    compare("differential_drive", &DifferentialDrive, &ranges);
}

#[test]
fn differential_drive_speeds_up_straight_to_its_terminal_speed() {
    // Equal torques from rest: the robot goes straight (wR = wL) and, since the power is
    // 2 (tau - c w) w = dE/dt with E = ((mc + 2 mw) r^2 / 2 + Iw) w^2,
    // w(t) = tau / c (1 - exp(-c t / J)), J = (mc / 2 + mw) r^2 + Iw.
    let model = with("differential_drive", &[("A", 0.0)]);
    let p = params_of(&model, model.params().to_vec());
    let mut x = vec![0.0, 0.0];
    let span = 20.0;
    rk4(|t, y, out| model.rhs(t, y, out), 0.0, &mut x, span / 4000.0, 4000);
    let j = (p["mc"] / 2.0 + p["mw"]) * p["r"] * p["r"] + p["Iw"];
    let w = p["tau"] / p["c"] * (1.0 - (-p["c"] * span / j).exp());
    assert!((x[0] - x[1]).abs() < 1e-14 * w, "{x:?}");
    assert!((x[0] - w).abs() < 1e-10 * w, "{} vs {w}", x[0]);
}

// ---------------------------------------------------------------------------------------------
// The spherical pendulum and the bead on a rotating hoop: a point on a sphere.

/// Rows of the velocity of `radius (sin(theta) cos(phi), sin(theta) sin(phi), -cos(theta))`,
/// for q = (theta, phi).
fn on_sphere(radius: f64, q: &[D]) -> [Vec<D>; 3] {
    let (st, ct, sf, cf) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
    [
        vec![radius * ct * cf, -radius * st * sf],
        vec![radius * ct * sf, radius * st * cf],
        vec![radius * st, c(0.0)],
    ]
}

/// A point mass on a sphere of radius `p[radius]` under gravity: the spherical pendulum (with a
/// torque `tau` about the vertical), or, with `motor`, the bead on a hoop spun at the rate
/// `omega` (the rheonomic constraint phi' = omega, the only quasi-velocity theta').
struct OnSphere {
    radius: &'static str,
    motor: bool,
}

const SPHERICAL_PENDULUM: OnSphere = OnSphere {
    radius: "l",
    motor: false,
};
const ROTATING_HOOP: OnSphere = OnSphere {
    radius: "R",
    motor: true,
};

impl Unreduced for OnSphere {
    fn coordinates(&self) -> usize {
        2
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(4);
        add_body(&mut m, c(p["m"]), &on_sphere(p[self.radius], q));
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        -p["m"] * p["g"] * p[self.radius] * q[0].cos()
    }
    fn constraints(&self, _p: &P, _q: &[D]) -> Vec<Vec<D>> {
        if self.motor {
            vec![vec![c(0.0), c(1.0)]]
        } else {
            Vec::new()
        }
    }
    fn affine(&self, p: &P, _t: D, _q: &[D]) -> Vec<D> {
        if self.motor { vec![c(-p["omega"])] } else { Vec::new() }
    }
    fn force(&self, p: &P, _t: f64, _q: &[f64], _qd: &[f64]) -> Vec<f64> {
        vec![0.0, if self.motor { 0.0 } else { p["tau"] }]
    }
    fn kinematics(&self, _p: &P, _t: D, _q: &[D]) -> Vec<Vec<D>> {
        if self.motor {
            vec![vec![c(1.0)], vec![c(0.0)]]
        } else {
            identity(2)
        }
    }
    fn drift(&self, p: &P, _t: D, _q: &[D]) -> Vec<D> {
        vec![c(0.0), if self.motor { c(p["omega"]) } else { c(0.0) }]
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![shape[0], group[0]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[0]]
    }
}

const SPHERICAL_RANGES: Ranges = Ranges {
    params: &[("m", 0.5, 2.0), ("l", 0.5, 2.0), ("g", 5.0, 10.0), ("tau", -1.0, 1.0)],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (0.3, 2.8)],
    group: &[(-3.2, 3.2)],
};

#[test]
fn spherical_pendulum_oracle_is_the_textbook_equations() {
    let mut rng = Rng(13);
    for _ in 0..100 {
        let p = SPHERICAL_RANGES.sample_params(&mut rng);
        let xi = SPHERICAL_RANGES.sample_state(&mut rng);
        let o = oracle(&SPHERICAL_PENDULUM, &p, 0.0, &xi, &[0.5]);
        let (wt, wp, th) = (xi[0], xi[1], xi[2]);
        let ml2 = p["m"] * p["l"] * p["l"];
        let hand = [
            th.sin() * th.cos() * wp * wp - p["g"] / p["l"] * th.sin(),
            (p["tau"] / ml2 - 2.0 * th.sin() * th.cos() * wt * wp) / th.sin().powi(2),
            wt,
        ];
        common::assert_close("spherical oracle", &o.rates, &hand, 1e-14);
    }
}

#[test]
fn spherical_pendulum_matches_lagrange() {
    compare("spherical_pendulum", &SPHERICAL_PENDULUM, &SPHERICAL_RANGES);
}

#[test]
fn conical_pendulum_is_steady_and_the_azimuthal_momentum_is_kept() {
    let model = interpret("spherical_pendulum");
    let p = params_of(&model, model.params().to_vec());
    let theta: f64 = 0.6;
    let wphi = (p["g"] / (p["l"] * theta.cos())).sqrt();
    let mut rates = [1.0; 3];
    model.rhs(0.0, &[0.0, wphi, theta], &mut rates);
    assert!(rates.iter().all(|r| r.abs() < 1e-13), "{rates:?}");
    let momentum = |x: &[f64]| x[2].sin().powi(2) * x[1];
    let drift = invariant_drift(
        |t, y, out| model.rhs(t, y, out),
        |x| vec![momentum(x)],
        &[0.4, 1.5, 0.9],
    );
    assert!(drift < 1e-10, "drift {drift:e}");
}

const HOOP_RANGES: Ranges = Ranges {
    params: &[("m", 0.5, 2.0), ("R", 0.2, 1.0), ("g", 5.0, 10.0), ("omega", -8.0, 8.0)],
    state: &[(-3.0, 3.0), (-3.2, 3.2)],
    group: &[(-3.2, 3.2)],
};

#[test]
fn rotating_hoop_oracle_is_the_textbook_equation() {
    // R theta'' = sin(theta) (R omega^2 cos(theta) - g), at rest relative to the hoop at
    // cos(theta) = g / (R omega^2).
    let mut rng = Rng(14);
    for _ in 0..100 {
        let p = HOOP_RANGES.sample_params(&mut rng);
        let xi = HOOP_RANGES.sample_state(&mut rng);
        let o = oracle(&ROTATING_HOOP, &p, 0.0, &xi, &[0.5]);
        let (w, th, omega) = (xi[0], xi[1], p["omega"]);
        let hand = [th.sin() * (omega * omega * th.cos() - p["g"] / p["R"]), w];
        common::assert_close("hoop oracle", &o.rates, &hand, 1e-14);
        // The motor holds phi' = omega against d/dt (m R^2 sin^2 phi'), so it supplies the
        // power omega d/dt (m R^2 sin(theta)^2 omega).
        let motor = omega * p["m"] * p["R"].powi(2) * omega * 2.0 * th.sin() * th.cos() * w;
        assert!(
            (o.power - motor).abs() < 1e-12 * (1.0 + motor.abs()),
            "{} vs {motor}",
            o.power
        );
    }
}

#[test]
fn rotating_hoop_matches_lagrange() {
    compare("rotating_hoop", &ROTATING_HOOP, &HOOP_RANGES);
}

#[test]
fn every_library_spec_is_listed_and_compared() {
    // A spec added to library/ without a row in its README or an oracle comparison here fails.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("library");
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    let tests: String = include_str!("library.rs").split_whitespace().collect();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.unwrap().path();
            (path.extension()? == "toml").then(|| path.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    assert!(names.len() >= 12, "{names:?}");
    for name in &names {
        assert!(
            readme.contains(&format!("| {name} |")),
            "library/README.md has no row for {name}"
        );
        assert!(
            tests.contains(&format!("compare(\"{name}\"")),
            "no oracle comparison of {name}"
        );
    }
}

#[test]
fn the_oracles_of_the_refused_specs_are_consistent() {
    // So that, once the generator accepts them, a failure of their ignored comparison is the
    // generator's: the oracle's own checks at the same kind of random points.
    let refused: [(&str, &dyn Unreduced, &Ranges); 10] = [
        ("polar_particle", &Polar { shift: |_| 0.0 }, &POLAR_RANGES),
        (
            "roller_racer_textbook",
            &RollerRacer { textbook: true },
            &ROLLER_RACER_RANGES,
        ),
        ("suslov", &Suslov, &SUSLOV_RANGES),
        ("chaplygin_ball", &ChaplyginBall, &BALL_RANGES),
        ("four_bar", &FourBar, &FOUR_BAR_RANGES),
        ("belt_sleigh", &BeltSleigh, &BELT_RANGES),
        ("turntable_ball", &TurntableBall, &TURNTABLE_RANGES),
        ("spherical_pendulum", &SPHERICAL_PENDULUM, &SPHERICAL_RANGES),
        ("rotating_hoop", &ROTATING_HOOP, &HOOP_RANGES),
        ("heavy_top", &HeavyTop, &TOP_RANGES),
    ];
    let mut rng = Rng(15);
    for (name, sys, ranges) in refused {
        // The ranges must fit the spec; a spec that does not even parse today (t in a
        // constraint) is checked when it does.
        if let Ok(spec) = model_spec::Spec::from_path(&spec_path(name)) {
            assert_eq!(spec.parameters.len(), ranges.params.len(), "{name}: parameter ranges");
            assert_eq!(spec.reduction.state.len(), ranges.state.len(), "{name}: state ranges");
            assert_eq!(spec.reduction.group.len(), ranges.group.len(), "{name}: group ranges");
        }
        for _ in 0..CASES {
            let p = ranges.sample_params(&mut rng);
            sample_case(name, sys, ranges, &p, &mut rng);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The heavy symmetric top (Goldstein 5.7).

struct HeavyTop;

impl Unreduced for HeavyTop {
    fn coordinates(&self) -> usize {
        3
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(9);
        let (a, cc) = (p["A"], p["C"]);
        add_rotation(
            &mut m,
            &[[a, 0.0, 0.0], [0.0, a, 0.0], [0.0, 0.0, cc]],
            &body_rate_rows(3, 0, q),
        );
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        p["M"] * p["g"] * p["l"] * q[1].cos()
    }
    fn kinematics(&self, _p: &P, _t: D, _q: &[D]) -> Vec<Vec<D>> {
        identity(3)
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![group[0], shape[0], group[1]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[1]]
    }
}

const TOP_RANGES: Ranges = Ranges {
    params: &[
        ("A", 0.5, 2.0),
        ("C", 0.2, 1.5),
        ("M", 0.5, 2.0),
        ("l", 0.1, 0.5),
        ("g", 5.0, 10.0),
    ],
    state: &[(-3.0, 3.0), (-3.0, 3.0), (-10.0, 10.0), (0.3, 2.8)],
    group: &[(-3.2, 3.2), (-3.2, 3.2)],
};

/// A steadily precessing top at tilt `theta` and precession rate `wphi` (Goldstein 5.7):
/// M g l = phi' (C omega3 - A phi' cos(theta)).
fn steady_precession(p: &P, theta: f64, wphi: f64) -> Vec<f64> {
    let omega3 = (p["M"] * p["g"] * p["l"] / wphi + p["A"] * wphi * theta.cos()) / p["C"];
    vec![wphi, 0.0, omega3 - wphi * theta.cos(), theta]
}

/// Goldstein's momenta p_phi and p_psi of the top.
fn top_momenta(p: &P, x: &[f64]) -> Vec<f64> {
    let omega3 = x[2] + x[0] * x[3].cos();
    vec![
        p["A"] * x[0] * x[3].sin().powi(2) + p["C"] * omega3 * x[3].cos(),
        p["C"] * omega3,
    ]
}

#[test]
fn heavy_top_oracle_precesses_steadily_and_keeps_its_momenta() {
    let mut rng = Rng(16);
    for _ in 0..50 {
        let p = TOP_RANGES.sample_params(&mut rng);
        let x = steady_precession(&p, rng.uniform(0.3, 2.8), rng.uniform(0.5, 3.0));
        let o = oracle(&HeavyTop, &p, 0.0, &x, &[0.1, 0.2]);
        let scale = o.qd.iter().fold(0.0f64, |m, v| m.max(v.abs())).powi(2);
        assert!(o.rates.iter().all(|r| r.abs() < 1e-13 * scale), "{:?}", o.rates);
    }
    let p = TOP_RANGES.params_from(vec![1.0, 0.5, 1.0, 0.3, 9.81]);
    let flow =
        |t: f64, x: &[f64], out: &mut [f64]| out.copy_from_slice(&oracle(&HeavyTop, &p, t, x, &[0.0, 0.0]).rates);
    let drift = invariant_drift(flow, |x| top_momenta(&p, x), &[0.5, 0.3, 8.0, 0.7]);
    assert!(drift < 1e-10, "drift {drift:e}");
}

#[test]
fn heavy_top_matches_lagrange() {
    compare("heavy_top", &HeavyTop, &TOP_RANGES);
}

#[test]
fn heavy_top_precesses_steadily_and_keeps_its_momenta() {
    let model = interpret("heavy_top");
    let p = params_of(&model, model.params().to_vec());
    let mut rates = [1.0; 4];
    model.rhs(0.0, &steady_precession(&p, 1.0, 1.5), &mut rates);
    assert!(rates.iter().all(|r| r.abs() < 1e-12), "{rates:?}");
    let flow = |t: f64, x: &[f64], out: &mut [f64]| model.rhs(t, x, out);
    let drift = invariant_drift(flow, |x| top_momenta(&p, x), &[0.5, 0.3, 8.0, 0.7]);
    assert!(drift < 1e-10, "drift {drift:e}");
}

// ---------------------------------------------------------------------------------------------
// The Chaplygin sleigh with an internal rotor.

struct SleighRotor;

impl Unreduced for SleighRotor {
    fn coordinates(&self) -> usize {
        4
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(16);
        add_sleigh(&mut m, 4, p["m"], p["I"], p["a"], q[2]);
        add_body(&mut m, c(p["J"]), &[row(4, &[(2, c(1.0)), (3, c(1.0))])]);
        m
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        vec![row(4, &[(0, -q[2].sin()), (1, q[2].cos())])]
    }
    fn force(&self, p: &P, t: f64, q: &[f64], qd: &[f64]) -> Vec<f64> {
        // Drag -c u along the body axis and -c theta' on the spin; the motor torque on psi.
        let (s, co) = q[2].sin_cos();
        let u = co * qd[0] + s * qd[1];
        vec![
            -p["c"] * u * co,
            -p["c"] * u * s,
            -p["c"] * qd[2],
            p["A"] * (p["Omega"] * t).sin(),
        ]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        sleigh_kinematics(4, q[2])
    }
    fn configuration(&self, _p: &P, _shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.to_vec()
    }
}

const ROTOR_RANGES: Ranges = Ranges {
    params: &[
        ("m", 0.5, 2.0),
        ("I", 0.02, 0.3),
        ("J", 0.01, 0.2),
        ("a", -0.5, 0.5),
        ("c", 0.0, 0.1),
        ("A", 0.0, 1.0),
        ("Omega", 0.5, 4.0),
    ],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-5.0, 5.0)],
    group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2), (-3.2, 3.2)],
};

#[test]
fn sleigh_rotor_oracle_is_the_papers_equations() {
    // m u' = m a w^2 - c u, (I + m a^2) w' + J (w' + v') = -m a u w - c w, J (w' + v') = tau.
    let mut rng = Rng(17);
    for _ in 0..100 {
        let p = ROTOR_RANGES.sample_params(&mut rng);
        let xi = ROTOR_RANGES.sample_state(&mut rng);
        let t = rng.uniform(0.0, 10.0);
        let o = oracle(&SleighRotor, &p, t, &xi, &[0.1, 0.2, 0.3, 0.4]);
        let (m, a, cc) = (p["m"], p["a"], p["c"]);
        let (u, w) = (xi[0], xi[1]);
        let tau = p["A"] * (p["Omega"] * t).sin();
        let w_dot = (-m * a * u * w - cc * w - tau) / (p["I"] + m * a * a);
        let hand = [a * w * w - cc * u / m, w_dot, tau / p["J"] - w_dot];
        common::assert_close("rotor oracle", &o.rates, &hand, 1e-14);
    }
}

#[test]
fn sleigh_rotor_matches_lagrange() {
    compare("sleigh_rotor", &SleighRotor, &ROTOR_RANGES);
}

// ---------------------------------------------------------------------------------------------
// The shipped sleighs (models/): the classic Chaplygin sleigh and the two-link sleigh, whose
// constraint forces are checked here with everything else (issue 15).

struct Chaplygin;

impl Unreduced for Chaplygin {
    fn coordinates(&self) -> usize {
        3
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let mut m = zeros(9);
        add_sleigh(&mut m, 3, p["m"], p["I"], p["a"], q[2]);
        m
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        vec![row(3, &[(0, -q[2].sin()), (1, q[2].cos())])]
    }
    fn force(&self, p: &P, _t: f64, q: &[f64], qd: &[f64]) -> Vec<f64> {
        // R = c/2 (u^2 + theta'^2), u the speed along the heading.
        let (s, co) = q[2].sin_cos();
        let u = co * qd[0] + s * qd[1];
        vec![-p["c"] * u * co, -p["c"] * u * s, -p["c"] * qd[2]]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        sleigh_kinematics(3, q[2])
    }
    fn configuration(&self, _p: &P, _shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.to_vec()
    }
}

#[test]
fn chaplygin_sleigh_matches_lagrange() {
    let ranges = Ranges {
        params: &[("m", 0.5, 2.0), ("I", 0.02, 0.5), ("a", 0.1, 1.0), ("c", 0.0, 0.2)],
        state: &[(-2.0, 2.0), (-2.0, 2.0)],
        group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2)],
    };
    compare("chaplygin_sleigh", &Chaplygin, &ranges);
}

/// The two-link sleigh of models/two_link_sleigh.toml from its two bodies: q = (x, y, theta,
/// delta) with (x, y) the knife edge at the tail's rear end, links of half-lengths eps and
/// 1 - eps (their masses), inertias gamma m (16 l^2 + r^2).
struct TwoLink;

impl Unreduced for TwoLink {
    fn coordinates(&self) -> usize {
        4
    }
    fn mass(&self, p: &P, q: &[D]) -> Vec<D> {
        let (eps, gamma, r) = (p["eps"], p["gamma"], p["r"]);
        let (m1, m2) = (eps, 1.0 - eps);
        let (th, head) = (q[2], q[2] + q[3]);
        let mut m = zeros(16);
        add_sleigh(&mut m, 4, m1, gamma * m1 * (16.0 * eps * eps + r * r), eps, th);
        let centre = [
            row(
                4,
                &[
                    (0, c(1.0)),
                    (2, -2.0 * eps * th.sin() - m2 * head.sin()),
                    (3, -m2 * head.sin()),
                ],
            ),
            row(
                4,
                &[
                    (1, c(1.0)),
                    (2, 2.0 * eps * th.cos() + m2 * head.cos()),
                    (3, m2 * head.cos()),
                ],
            ),
        ];
        add_body(&mut m, c(m2), &centre);
        let inertia = gamma * m2 * (16.0 * m2 * m2 + r * r);
        add_body(&mut m, c(inertia), &[row(4, &[(2, c(1.0)), (3, c(1.0))])]);
        m
    }
    fn potential(&self, p: &P, q: &[D]) -> D {
        0.5 * p["alpha"] * p["alpha"] * q[3] * q[3]
    }
    fn constraints(&self, _p: &P, q: &[D]) -> Vec<Vec<D>> {
        vec![row(4, &[(0, -q[2].sin()), (1, q[2].cos())])]
    }
    fn force(&self, p: &P, t: f64, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let (s, co) = q[2].sin_cos();
        let u = co * qd[0] + s * qd[1];
        let cc = p["c"];
        vec![
            -cc * u * co,
            -cc * u * s,
            -cc * qd[2],
            p["A"] * (p["Omega"] * t).sin() - cc * qd[3],
        ]
    }
    fn kinematics(&self, _p: &P, _t: D, q: &[D]) -> Vec<Vec<D>> {
        sleigh_kinematics(4, q[2])
    }
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        group.iter().chain(shape).copied().collect()
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[3]]
    }
}

const TWO_LINK_RANGES: Ranges = Ranges {
    params: &[
        ("eps", 0.1, 0.5),
        ("gamma", 0.05, 0.15),
        ("r", 0.5, 1.5),
        ("alpha", 1.0, 5.0),
        ("c", 0.0, 0.1),
        ("A", 0.0, 2.0),
        ("Omega", 1.0, 25.0),
    ],
    state: &[(-2.0, 2.0), (-2.0, 2.0), (-2.0, 2.0), (-1.5, 1.5)],
    group: &[(-2.0, 2.0), (-2.0, 2.0), (-3.2, 3.2)],
};

#[test]
fn two_link_sleigh_matches_lagrange() {
    compare("two_link_sleigh", &TwoLink, &TWO_LINK_RANGES);
}

/// The study's form has other coordinates (the tail's centre, absolute angles) and another row
/// of W for the same constraint (`-sin x1' + cos y1' - eps theta1'` is the knife edge's lateral
/// speed again), so its equations and its multiplier are those of the body form: the oracle of
/// the body form checks it, at group values that mean other positions, which the reduced
/// quantities do not see.
#[test]
fn two_link_sleigh_study_matches_lagrange() {
    compare("two_link_sleigh_study", &TwoLink, &TWO_LINK_RANGES);
}
