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

fn spec(name: &str) -> model_spec::Spec {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("library")
        .join(format!("{name}.toml"));
    model_spec::Spec::from_path(&path).unwrap_or_else(|e| panic!("{e}"))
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
        let mut xi: Vec<f64> = ranges.state.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
        sys.admissible(&p, &mut xi);
        let group: Vec<f64> = ranges.group.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
        let t = rng.uniform(0.0, 10.0);
        let o = oracle(sys, &p, t, &xi, &group);
        assert!(
            o.constraint_residual <= 1e-13 * (1.0 + o.qd.iter().fold(0.0f64, |m, v| m.max(v.abs())))
                && o.kinematic_residual <= 1e-12 * o.rates_scale,
            "{name} case {case}: the oracle's kinematics do not satisfy its constraints ({:e}, {:e})",
            o.constraint_residual,
            o.kinematic_residual
        );
        let mut rhs = vec![0.0; xi.len()];
        model.rhs(t, &xi, &mut rhs);
        let d_rhs = rhs.iter().zip(&o.rates).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / o.rates_scale;
        let d_energy = (model.energy(&xi) - o.energy).abs() / o.energy_scale;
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
            model.energy(&xi),
            o.energy,
            o.power
        );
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

fn values(v: &[D]) -> Vec<f64> {
    v.iter().map(|x| x.v).collect()
}

// ---------------------------------------------------------------------------------------------
// 1. The planar particle in polar coordinates.

/// `shift`: the spec's shape variable is r - shift.
struct Polar {
    shift: f64,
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
    fn configuration(&self, _p: &P, shape: &[f64], group: &[f64]) -> Vec<f64> {
        vec![shape[0] + self.shift, group[0]]
    }
    fn shape(&self, q: &[D]) -> Vec<D> {
        vec![q[0] - self.shift]
    }
}

const POLAR_PARAMS: &[(&str, f64, f64)] = &[("m", 0.5, 2.0), ("k", 0.5, 3.0), ("L0", 0.5, 1.5), ("c", 0.0, 0.2)];

#[test]
fn polar_particle_oracle_is_goldsteins_equations() {
    // r'' = r phi'^2 - (k (r - L0) + c r') / m and phi'' = -2 r' phi' / r, from
    // d/dt (m r^2 phi') = 0.
    let mut rng = Rng(1);
    for _ in 0..100 {
        let p = P {
            names: ["m", "k", "L0", "c"].map(String::from).to_vec(),
            values: POLAR_PARAMS.iter().map(|&(_, lo, hi)| rng.uniform(lo, hi)).collect(),
        };
        let (v, w, r) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(0.3, 2.0));
        let o = oracle(&Polar { shift: 0.0 }, &p, 0.0, &[v, w, r], &[0.4]);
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
#[ignore = "refused by today's generator: `the reduced mass matrix N is singular at the parameter defaults` \
            (N = diag(m, m r^2) is sampled at the chart singularity r = 0; issue 12)"]
fn polar_particle_matches_lagrange() {
    compare("polar_particle", &Polar { shift: 0.0 }, &POLAR_RANGES);
}

#[test]
fn polar_particle_shifted_matches_lagrange() {
    let ranges = Ranges {
        state: &[(-2.0, 2.0), (-2.0, 2.0), (-0.7, 1.0)],
        ..POLAR_RANGES
    };
    compare("polar_particle_shifted", &Polar { shift: 1.0 }, &ranges);
}

#[test]
fn polar_particle_keeps_its_angular_momentum_and_energy() {
    // The drag acts on r' only, so m r^2 phi' is conserved even with damping.
    let model = interpret("polar_particle_shifted");
    let m = model.params()[0];
    let momentum = |x: &[f64]| m * (1.0 + x[2]).powi(2) * x[1];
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
    let model = interpret("rolling_disk");
    let mut rng = Rng(2);
    for _ in 0..100 {
        let p = sample_params(&model, &DISK_RANGES, &mut rng);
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
#[ignore = "refused by today's generator: `the kinematics violate constraint `second_axle`: W S is not zero \
            in the column of `u` (it is -sin(phi) + 1/2*d1*(d1*cos(phi) - d2)^(-1)*sin(2*phi) - \
            d2*(d1*cos(phi) - d2)^(-1)*sin(phi))`, which is identically 0 (issue 12)"]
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
        let mut s = vec![zeros(4); 5];
        s[0][0] = q[2].cos();
        s[1][0] = q[2].sin();
        s[2][1] = c(1.0);
        s[3][2] = c(1.0);
        s[4][3] = c(1.0);
        s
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
        let sleigh = [
            row(4, &[(0, c(1.0)), (2, -a * sn)]),
            row(4, &[(1, c(1.0)), (2, a * cs)]),
        ];
        add_body(&mut m, c(p["M"]), &sleigh);
        add_body(&mut m, c(p["I"]), &[row(4, &[(2, c(1.0))])]);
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
        let mut s = vec![zeros(3); 4];
        s[0][0] = q[2].cos();
        s[1][0] = q[2].sin();
        s[2][1] = c(1.0);
        s[3][2] = c(1.0);
        s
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
        vec![vec![q[2].cos(), c(0.0)], vec![q[2].sin(), c(0.0)], vec![c(0.0), c(1.0)]]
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
    let model = interpret("inclined_knife_edge");
    let mut rng = Rng(3);
    for _ in 0..100 {
        let p = sample_params(&model, &INCLINED_RANGES, &mut rng);
        let xi: Vec<f64> = INCLINED_RANGES
            .state
            .iter()
            .map(|&(lo, hi)| rng.uniform(lo, hi))
            .collect();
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
    let model = interpret("nonholonomic_particle");
    let mut rng = Rng(4);
    for _ in 0..100 {
        let p = sample_params(&model, &PARTICLE_RANGES, &mut rng);
        let xi: Vec<f64> = PARTICLE_RANGES
            .state
            .iter()
            .map(|&(lo, hi)| rng.uniform(lo, hi))
            .collect();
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
