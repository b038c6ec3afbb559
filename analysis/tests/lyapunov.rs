//! Lyapunov spectra against independent oracles: the eigenvalues of a linear system, the
//! Floquet multipliers of a stable forced orbit, the trivial exponent of an autonomous limit
//! cycle, the Lorenz attractor's published spectrum and its constant divergence; and the
//! failures.

mod common;
mod common_periodic;

use common::{Linear, VanDerPol};
use common_periodic::{Blowup, Field, MathieuPair, ode};
use sleigh_analysis::linalg::eigenvalues;
use sleigh_analysis::lyapunov::{LyapunovError, LyapunovOptions, Spectrum, lyapunov_spectrum};
use sleigh_analysis::periodic::{OrbitOptions, find_orbit};

fn run<M: sleigh_generated::Model>(m: &M, x0: &[f64], transient: f64, interval: f64, t_end: f64) -> Spectrum {
    let options = LyapunovOptions {
        transient,
        interval,
        ..LyapunovOptions::new(t_end)
    };
    lyapunov_spectrum(m, x0, &options).unwrap_or_else(|e| panic!("{e}"))
}

/// The sum is the mean divergence along the same run (Liouville), to the integration accuracy,
/// and the running estimate ends at the result.
fn check_liouville(s: &Spectrum) {
    println!(
        "exponents {:?}, Liouville difference {:e}, flow {:?}",
        s.exponents, s.liouville_difference, s.flow
    );
    assert!(
        s.liouville_difference.abs() < 1e-8,
        "sum {} mean trace {}",
        s.sum,
        s.mean_trace
    );
    let last = s.running.last().unwrap_or_else(|| panic!("no running estimate"));
    assert_eq!((last.t, &last.exponents), (s.t, &s.exponents));
    assert!(s.exponents.windows(2).all(|w| w[0] >= w[1]), "{:?}", s.exponents);
}

#[test]
fn linear_system_exponents_are_the_real_parts_of_its_eigenvalues() {
    // Unforced (amp = 0), from the origin: the tangent flow is exp(A t) exactly.
    let mut m = Linear::general4();
    m.p[0] = 0.0;
    let mut re: Vec<f64> = eigenvalues(&m.a, 4)
        .unwrap_or_else(|e| panic!("{e}"))
        .iter()
        .map(|z| z.re)
        .collect();
    re.sort_by(|a, b| b.total_cmp(a));
    let t_end = 400.0;
    let s = run(&m, &[0.0; 4], 0.0, 1.0, t_end);
    check_liouville(&s);
    println!("real parts {re:?}");
    // exp(A t) = V exp(D t) V^-1: each volume grows as its exponential times a factor bounded
    // by the conditioning of V, so the error is O(1/t), not a tolerance of the method.
    for (l, r) in s.exponents.iter().zip(&re) {
        assert!((l - r).abs() < 2.0 / t_end, "{:?} against {re:?}", s.exponents);
    }
    // The sum is tr A to rounding: every run of tr J is a constant.
    let trace: f64 = (0..4).map(|i| m.a[i * 5]).sum();
    assert!((s.mean_trace - trace).abs() < 1e-12);
    assert!(s.flow.is_none(), "at an equilibrium there is no flow direction");
}

#[test]
fn stable_forced_orbit_exponents_are_log_multipliers_over_the_period() {
    // The x = 0 orbit of the parametrically forced pair inside the undamped tongue but stable
    // (damping wins): its x multipliers are real and distinct, so the exponents are not fixed
    // by the trace alone; the y pair sits at -c2 / 2.
    let p = [0.2, 1.0, 0.3, 1.0, 0.05, 1.7, 0.5, 2.0];
    let m = ode(MathieuPair, &p);
    let orbit = find_orbit(&m, &[0.0, 0.0, 0.1, 0.1], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(orbit.stable());
    let period = orbit.period;
    let mut expected: Vec<f64> = orbit
        .floquet
        .multipliers
        .iter()
        .map(|mu| mu.re.hypot(mu.im).ln() / period)
        .collect();
    expected.sort_by(|a, b| b.total_cmp(a));
    let real_x = orbit.floquet.multipliers.iter().filter(|mu| mu.im == 0.0).count();
    assert_eq!(
        real_x, 2,
        "the test needs the real pair: {:?}",
        orbit.floquet.multipliers
    );
    // Started off the orbit: the transient brings the trajectory onto it.
    let mut x0 = orbit.state0.clone();
    x0[0] += 0.05;
    let periods = 400.0;
    let s = run(&m, &x0, 40.0 * period, period, (40.0 + periods) * period);
    check_liouville(&s);
    // One estimate per period, however the end time rounds.
    assert_eq!(s.running.len(), periods as usize);
    println!("ln |mu| / T {expected:?}");
    for (l, e) in s.exponents.iter().zip(&expected) {
        assert!(
            (l - e).abs() < 3.0 / s.averaged_time,
            "{:?} against {expected:?}",
            s.exponents
        );
    }
    assert!(s.flow.is_none(), "the model is forced");
}

#[test]
fn autonomous_limit_cycle_has_a_zero_exponent_along_the_flow() {
    // Van der Pol, mu = 1, unforced: the trivial exponent along f, the other one the mean of
    // tr J = mu (1 - q^2) over the cycle.
    let m = VanDerPol::new(1.0, 0.0, 1.0);
    let s = run(&m, &[2.0, 0.0], 50.0, 0.5, 550.0);
    check_liouville(&s);
    let flow = s.flow.unwrap_or_else(|| panic!("no flow exponent"));
    assert_eq!(flow.index, 0, "{:?}, flow {}", s.exponents, flow.exponent);
    // Bounded trajectory: |f| returns to within a bounded factor, so O(1/t).
    assert!(flow.exponent.abs() < 2.0 / s.averaged_time);
    assert!(s.exponents[0].abs() < 2.0 / s.averaged_time, "{:?}", s.exponents);
    assert!(s.exponents[1] < -0.5, "{:?}", s.exponents);
    assert!((s.exponents[1] - s.mean_trace).abs() < 2.0 / s.averaged_time);
}

/// Lorenz's system `x' = sigma (y - x)`, `y' = x (rho - z) - y`, `z' = x y - beta z`, as a
/// plain ODE (no forcing). Parameters `(sigma, rho, beta)`.
struct Lorenz;

impl Field for Lorenz {
    fn name(&self) -> &'static str {
        "lorenz"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y", "z"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["sigma", "rho", "beta"]
    }
    fn rhs(&self, p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = p[0] * (x[1] - x[0]);
        out[1] = x[0] * (p[1] - x[2]) - x[1];
        out[2] = x[0] * x[1] - p[2] * x[2];
    }
    fn jac(&self, p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[-p[0], p[0], 0.0, p[1] - x[2], -1.0, -x[0], x[1], x[0], -p[2]]);
    }
    fn pjac(&self, _p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[x[1] - x[0], 0.0, 0.0, 0.0, x[0], 0.0, 0.0, 0.0, -x[2]]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        0.5 * x.iter().map(|v| v * v).sum::<f64>()
    }
    fn power(&self, p: &[f64], t: f64, x: &[f64]) -> f64 {
        let mut f = [0.0; 3];
        self.rhs(p, t, x, &mut f);
        x.iter().zip(&f).map(|(a, b)| a * b).sum()
    }
}

#[test]
fn lorenz_attractor_spectrum() {
    // sigma = 10, rho = 28, beta = 8/3: 0.9056, 0, -14.5723 (Sprott, *Chaos and Time-Series
    // Analysis*, Oxford 2003, and his table of Lyapunov exponents of common flows). The
    // divergence is -(sigma + 1 + beta) everywhere, so the sum is exact whatever the length.
    let m = ode(Lorenz, &[10.0, 28.0, 8.0 / 3.0]);
    let s = run(&m, &[1.0, 1.0, 20.0], 20.0, 0.5, 1020.0);
    check_liouville(&s);
    assert!(
        (s.mean_trace + 13.0 + 2.0 / 3.0).abs() < 1e-12,
        "mean trace {}",
        s.mean_trace
    );
    let flow = s.flow.unwrap_or_else(|| panic!("no flow exponent"));
    assert_eq!(flow.index, 1, "{:?}", s.exponents);
    // Chaotic: the finite-time averages fluctuate like t^-1/2; over 1000 time units the
    // published digits are reached to a few hundredths.
    let published = [0.9056, 0.0, -14.5723];
    for (l, e) in s.exponents.iter().zip(&published) {
        assert!((l - e).abs() < 0.05, "{:?} against {published:?}", s.exponents);
    }
}

#[test]
fn bad_settings_are_refused_and_a_blow_up_keeps_the_partial_spectrum() {
    let m = VanDerPol::new(1.0, 0.0, 1.0);
    let refused = |o: LyapunovOptions, x0: &[f64]| match lyapunov_spectrum(&m, x0, &o) {
        Err(LyapunovError::InvalidInput { message }) => message,
        other => panic!("{other:?}"),
    };
    let o = LyapunovOptions {
        transient: 10.0,
        ..LyapunovOptions::new(10.0)
    };
    assert!(refused(o, &[1.0, 0.0]).contains("later than the transient"));
    // (60 + 120) T - 60 T is 120 T plus a rounding error: 120 intervals, no sliver of 1e-13.
    let period = std::f64::consts::TAU;
    let o = LyapunovOptions {
        transient: 60.0 * period,
        interval: period,
        ..LyapunovOptions::new(180.0 * period)
    };
    let s = lyapunov_spectrum(&m, &[1.0, 0.0], &o).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.running.len(), 120);
    let o = LyapunovOptions {
        interval: 0.0,
        ..LyapunovOptions::new(10.0)
    };
    assert!(refused(o, &[1.0, 0.0]).contains("interval"));
    assert!(refused(LyapunovOptions::new(10.0), &[1.0]).contains("2"));
    assert!(refused(LyapunovOptions::new(10.0), &[f64::NAN, 0.0]).contains("entry 0"));

    // x' = 1 + x^2 + ...: from x = -5 about tan(t - atan 5), which blows up near
    // t = pi / 2 + atan 5 = 2.94.
    let m = ode(Blowup, &[1.0]);
    let o = LyapunovOptions {
        interval: 0.25,
        ..LyapunovOptions::new(10.0)
    };
    let e = lyapunov_spectrum(&m, &[-5.0], &o).map(|s| s.exponents);
    let Err(e) = e else { panic!("{e:?}") };
    let msg = e.to_string();
    let partial = e.partial().unwrap_or_else(|| panic!("no partial spectrum: {msg}"));
    assert!(
        matches!(
            e,
            LyapunovError::Integration {
                phase: "the averaging",
                ..
            }
        ),
        "{msg}"
    );
    assert!(partial.t >= 2.5 && partial.t < 3.0, "{msg}");
    assert_eq!(partial.running.len() as f64, partial.t / 0.25);
    assert!(msg.contains("the estimate up to t ="), "{msg}");
}
