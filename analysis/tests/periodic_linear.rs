//! Analytic oracles for stroboscopic shooting and Floquet multipliers: the forced, damped
//! linear oscillator `x'' + c x' + k x = A cos(Omega t)`, whose periodic orbit, monodromy
//! `exp(A T)` and multipliers `exp(lambda T)` are known in closed form.

mod common_periodic;

use common_periodic::{Oscillator, max_abs_diff, ode};
use proptest::prelude::*;
use sleigh_analysis::linalg::c64;
use sleigh_analysis::ode::Ode;
use sleigh_analysis::periodic::{
    OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind, Stroboscopic, checked_liouville_defect, continue_orbit,
    find_orbit, find_orbit_multiple, floquet,
};
use sleigh_generated::Model;
use std::f64::consts::PI;
use std::sync::Arc;

const P: [f64; 4] = [0.3, 1.0, 0.7, 1.3];

fn oscillator(p: &[f64]) -> Ode {
    ode(Oscillator, p)
}

fn sorted(mut m: Vec<c64>) -> Vec<c64> {
    m.sort_by(|a, b| b.im.total_cmp(&a.im));
    m
}

#[test]
fn orbit_amplitude_phase_and_monodromy_are_exact() {
    let m = oscillator(&P);
    let orbit = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let exact = Oscillator::orbit(&P);
    assert!(
        max_abs_diff(&orbit.state0, &exact) < 1e-11,
        "{:?} vs {exact:?}",
        orbit.state0
    );
    // Amplitude and phase of x(t) = X cos(Omega t - phi): x(0) = X cos phi, v(0) = X Omega sin phi.
    let (amp, phase) = Oscillator::amplitude_phase(&P);
    let x = orbit.state0[0];
    let v = orbit.state0[1];
    assert!((x.hypot(v / P[3]) - amp).abs() < 1e-11);
    assert!(((v / P[3]).atan2(x) - phase).abs() < 1e-11);
    let t = 2.0 * PI / P[3];
    assert!((orbit.period - t).abs() < 1e-15);
    let phi = Oscillator::monodromy(&P, t);
    assert!(
        max_abs_diff(&orbit.monodromy, &phi) < 1e-11,
        "{:?} vs {phi:?}",
        orbit.monodromy
    );
    let got = sorted(orbit.floquet.multipliers.clone());
    let want = sorted(Oscillator::multipliers(&P, t).to_vec());
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g.re - w.re).abs() < 1e-11 && (g.im - w.im).abs() < 1e-11,
            "{got:?} vs {want:?}"
        );
    }
    assert!(orbit.floquet.stable);
    assert!(
        orbit.floquet.liouville_defect < 1e-11,
        "{}",
        orbit.floquet.liouville_defect
    );
    assert!(orbit.floquet.warnings.is_empty());
    // The map is affine: Newton lands in one step, and the history shows it.
    assert_eq!(orbit.newton_iterations, 1);
    assert!(
        orbit.residual_history[0] > 0.1 && orbit.residual < 1e-12,
        "{:?}",
        orbit.residual_history
    );
}

#[test]
fn results_do_not_depend_on_the_tolerance_once_tight() {
    let m = oscillator(&P);
    let a =
        find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default().with_tol(1e-12, 1e-12)).unwrap_or_else(|e| panic!("{e}"));
    let b =
        find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default().with_tol(5e-13, 5e-13)).unwrap_or_else(|e| panic!("{e}"));
    assert!(max_abs_diff(&a.state0, &b.state0) < 1e-9);
    for (x, y) in a.floquet.multipliers.iter().zip(&b.floquet.multipliers) {
        assert!((x.re - y.re).abs() < 1e-9 && (x.im - y.im).abs() < 1e-9);
    }
    // And on a fixed mesh fine enough: the same orbit.
    let mut fixed = OrbitOptions::default();
    fixed.integration = sleigh_analysis::integrate::Options::fixed(400);
    let c = find_orbit(&m, &[0.0, 0.0], &fixed).unwrap_or_else(|e| panic!("{e}"));
    assert!(max_abs_diff(&a.state0, &c.state0) < 1e-9);
}

#[test]
fn subharmonic_map_has_squared_multipliers() {
    let m = oscillator(&P);
    let one = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let two = find_orbit(&m, &[0.1, 0.0], &OrbitOptions::default().with_periods(2)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(two.periods, 2);
    assert!((two.period - 2.0 * one.period).abs() < 1e-14);
    assert!(max_abs_diff(&one.state0, &two.state0) < 1e-11);
    let sq: Vec<c64> = one.floquet.multipliers.iter().map(|m| m * m).collect();
    for (g, w) in sorted(two.floquet.multipliers.clone()).iter().zip(sorted(sq).iter()) {
        assert!((g.re - w.re).abs() < 1e-11 && (g.im - w.im).abs() < 1e-11);
    }
}

#[test]
fn multiple_shooting_agrees_with_single_shooting() {
    let m = oscillator(&P);
    let single = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    for segments in [1, 2, 5] {
        let multi =
            find_orbit_multiple(&m, &[0.0, 0.0], segments, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(multi.segments, segments);
        assert!(max_abs_diff(&single.state0, &multi.state0) < 1e-11);
        assert!(max_abs_diff(&single.monodromy, &multi.monodromy) < 1e-11);
        assert!(multi.floquet.liouville_defect < 1e-11);
    }
}

#[test]
fn frequency_derivative_of_the_map_is_exact() {
    // dx*/dOmega = -(Phi - I)^-1 dP/dOmega must match the derivative of the closed-form orbit
    // (central difference of the formula, error ~1e-10).
    let mut m = oscillator(&P);
    let opts = OrbitOptions::default().with_tol(1e-13, 1e-13);
    let mut strobe = Stroboscopic::new(&m, &opts).unwrap_or_else(|e| panic!("{e}"));
    let x = Oscillator::orbit(&P);
    let e = strobe
        .map_with_variations(&m, &x, Some(3))
        .unwrap_or_else(|e| panic!("{e}"));
    let dp = e.dp.clone().unwrap_or_default();
    let g = [
        e.monodromy[0] - 1.0,
        e.monodromy[1],
        e.monodromy[2],
        e.monodromy[3] - 1.0,
    ];
    let det = g[0] * g[3] - g[1] * g[2];
    let dx = [
        -(g[3] * dp[0] - g[1] * dp[1]) / det,
        -(-g[2] * dp[0] + g[0] * dp[1]) / det,
    ];
    let h = 1e-5;
    let mut pp = P;
    pp[3] += h;
    let plus = Oscillator::orbit(&pp);
    pp[3] -= 2.0 * h;
    let minus = Oscillator::orbit(&pp);
    let want = [(plus[0] - minus[0]) / (2.0 * h), (plus[1] - minus[1]) / (2.0 * h)];
    assert!(max_abs_diff(&dx, &want) < 1e-8, "{dx:?} vs {want:?}");
    // And the same for a parameter that does not move the period (A): dx*/dA = x*/A.
    let e = strobe
        .map_with_variations(&m, &x, Some(2))
        .unwrap_or_else(|e| panic!("{e}"));
    let dp = e.dp.unwrap_or_default();
    let dx = [
        -(g[3] * dp[0] - g[1] * dp[1]) / det,
        -(-g[2] * dp[0] + g[0] * dp[1]) / det,
    ];
    assert!(max_abs_diff(&dx, &[x[0] / P[2], x[1] / P[2]]) < 1e-10);
    m.set_param(3, 2.0);
    assert!((strobe.return_time(&m).unwrap_or(0.0) - PI).abs() < 1e-15);
}

#[test]
fn neimark_sacker_at_zero_damping() {
    // |mu|^2 = exp(-c T) crosses 1 at c = 0 exactly; the pair is complex there (sqrt(k)/Omega
    // is not a multiple of 1/2), so the continuation in c reports an NS point at c = 0 and
    // nothing else.
    let mut m = oscillator(&[0.05, 1.0, 0.7, 1.3]);
    let options = OrbitContinuationOptions::default().with_range(-0.05, 0.05);
    let branch = continue_orbit(&mut m, &[0.0, 0.0], "c", &options).unwrap_or_else(|e| panic!("{e}"));
    let ns: Vec<_> = branch.special(OrbitSpecialKind::NS).collect();
    assert_eq!(ns.len(), 1, "{:?}", branch.special_points);
    assert!(ns[0].param.abs() < 1e-10, "NS at c = {:e}", ns[0].param);
    let moduli: Vec<f64> = ns[0].multipliers.iter().map(|m| m.re.hypot(m.im)).collect();
    assert!(moduli.iter().all(|r| (r - 1.0).abs() < 1e-9), "{moduli:?}");
    assert_eq!(branch.special(OrbitSpecialKind::LP).count(), 0);
    assert_eq!(branch.special(OrbitSpecialKind::PD).count(), 0);
    // Both ends at the range bounds, stability flips across the NS point.
    assert_eq!(branch.special(OrbitSpecialKind::EP).count(), 2);
    for p in &branch.points {
        if p.param > 1e-6 {
            assert!(p.stable);
        } else if p.param < -1e-6 {
            assert!(!p.stable);
        }
        assert!(max_abs_diff(&p.state0, &Oscillator::orbit(&[p.param, 1.0, 0.7, 1.3])) < 1e-9);
    }
    assert_eq!(m.params()[0], 0.05, "parameters restored");
}

#[test]
fn an_unforced_equilibrium_still_gets_an_accurate_monodromy() {
    // With A = 0 the orbit is x = 0: the state never moves and its error control alone would
    // step over the period in a few steps (monodromy error 0.27 here). The step cap from the
    // linearization's eigenvalues keeps the variational equations resolved.
    let p = [0.05, 3.46, 0.0, 0.3];
    let m = oscillator(&p);
    let options = OrbitOptions::default();
    let mut strobe = Stroboscopic::new(&m, &options).unwrap_or_else(|e| panic!("{e}"));
    let e = strobe
        .map_with_variations(&m, &[0.0, 0.0], None)
        .unwrap_or_else(|e| panic!("{e}"));
    let t = 2.0 * PI / p[3];
    let err = max_abs_diff(&e.monodromy, &Oscillator::monodromy(&p, t));
    assert!(err < 1e-10, "{err:e} after {} refinements", e.refinements);
    assert!(e.liouville_defect < 1e-11);
    assert_eq!(e.refinements, 0);
}

#[test]
fn a_forcing_far_below_resonance_gets_an_accurate_monodromy() {
    // The orbit oscillates at Omega = 1.3, the monodromy's columns at the natural frequency
    // 1.93: without the step cap the state's steps left a relative error 2.5e-8 in Phi.
    let p = [0.05, 3.743042960880989, 0.1, 1.2977242361954135];
    let m = oscillator(&p);
    let orbit = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let t = 2.0 * PI / p[3];
    let err = max_abs_diff(&orbit.monodromy, &Oscillator::monodromy(&p, t));
    assert!(err < 1e-10, "{err:e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn random_oscillators_match_the_closed_form(
        c in 0.05f64..1.0, k in 0.5f64..4.0, amp in 0.0f64..2.0, negative in proptest::bool::ANY, w in 0.3f64..3.0,
    ) {
        let p = [c, k, if negative { -amp } else { amp }, w];
        let m = oscillator(&p);
        let orbit = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default()).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let exact = Oscillator::orbit(&p);
        let scale = 1.0 + exact[0].abs().max(exact[1].abs());
        prop_assert!(max_abs_diff(&orbit.state0, &exact) < 1e-10 * scale);
        let t = 2.0 * PI / w;
        let err = max_abs_diff(&orbit.monodromy, &Oscillator::monodromy(&p, t));
        prop_assert!(err < 1e-10, "monodromy error {err:e}");
        // The defect compares det(Phi) with exp(int tr J) = exp(-c t); its error is that of the
        // integrated trace, which grows with |int tr J| = c t (up to 21 here: det(Phi) ~ 1e-9).
        let bound = 1e-10 * (1.0 + c * t);
        prop_assert!(orbit.floquet.liouville_defect < bound, "{:e} > {bound:e}", orbit.floquet.liouville_defect);
    }
}

#[test]
fn the_liouville_limit_is_relative_for_expanding_and_absolute_for_contracting_orbits() {
    // diag(0.5, 1e-7): det = 5e-8; a relative defect of 1e-6 is an error of 5e-14 in det Phi,
    // i.e. in the small multiplier: accurate enough, no warning.
    let contracting = [0.5, 0.0, 0.0, 1e-7];
    let trace = (5e-8f64).ln();
    let fl = floquet(&contracting, 2, 1e-6, trace, 1e8, 1e-8).unwrap_or_else(|e| panic!("{e}"));
    assert!((fl.liouville_defect_absolute - 5e-14).abs() < 1e-20);
    assert!((checked_liouville_defect(1e-6, trace) - fl.liouville_defect_absolute).abs() < 1e-20);
    assert!(fl.warnings.is_empty(), "{:?}", fl.warnings);
    // diag(2, 3): the same relative defect is an error of 6e-6 in det Phi: warned, relatively.
    let expanding = [2.0, 0.0, 0.0, 3.0];
    let trace = 6f64.ln();
    assert_eq!(checked_liouville_defect(1e-6, trace), 1e-6);
    let fl = floquet(&expanding, 2, 1e-6, trace, 1e8, 1e-8).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(fl.warnings.len(), 1, "{:?}", fl.warnings);
    assert!(fl.warnings[0].contains("Liouville"));
    // Without a trace integral the check is the strict relative one.
    assert_eq!(checked_liouville_defect(1e-6, f64::NAN), 1e-6);
}

#[test]
fn branch_points_are_never_integrated_more_tightly_than_special_points() {
    let default = OrbitContinuationOptions::default();
    let special = default.orbit.integration.tol;
    assert!(
        default.point_tolerances().rtol > special.rtol,
        "looser on the branch by default"
    );
    let loose = default.clone().with_orbit(OrbitOptions::default().with_tol(1e-8, 1e-9));
    assert_eq!(
        (loose.point_tolerances().rtol, loose.point_tolerances().atol),
        (1e-8, 1e-9)
    );
    let same = default.with_branch_tolerances(None);
    assert_eq!(same.point_tolerances(), special);
}

/// `x' = A x + b cos(Omega t)` in 64 dimensions, `A = H B H` with `H` a Householder reflection
/// and `B` block upper triangular: 32 diagonal blocks `[[a_k, w_k], [-w_k, a_k]]` (eigenvalues
/// `a_k +- i w_k`) and a coupling above them, so that `A` is not normal. Its monodromy is
/// `exp(A T)`, with multipliers `exp((a_k +- i w_k) T)` and `det = exp(tr A T)`: the oracle for
/// Floquet multipliers beyond the small-matrix fast path (faer's eigen-solver) and for the
/// Liouville diagnostic of a 64-dimensional variational run.
#[test]
fn multipliers_of_a_64_dimensional_monodromy_are_exact() {
    const N: usize = 64;
    let block = |k: usize| (-0.05 - 0.4 * (k as f64 / 31.0), 0.5 + 0.08 * k as f64);
    let mut b = vec![0.0; N * N];
    for k in 0..N / 2 {
        let (a, w) = block(k);
        let i = 2 * k;
        b[i * N + i] = a;
        b[i * N + i + 1] = w;
        b[(i + 1) * N + i] = -w;
        b[(i + 1) * N + i + 1] = a;
        if i + 2 < N {
            b[i * N + i + 2] = 0.3;
            b[(i + 1) * N + i + 3] = -0.2;
        }
    }
    let u: Vec<f64> = (0..N).map(|i| (0.37 * i as f64 + 0.2).sin()).collect();
    let uu: f64 = u.iter().map(|x| x * x).sum();
    let h = |i: usize, j: usize| f64::from(u8::from(i == j)) - 2.0 * u[i] * u[j] / uu;
    let hb: Vec<f64> = (0..N * N)
        .map(|ij| (0..N).map(|l| h(ij / N, l) * b[l * N + ij % N]).sum())
        .collect();
    let a: Vec<f64> = (0..N * N)
        .map(|ij| (0..N).map(|l| hb[ij / N * N + l] * h(l, ij % N)).sum())
        .collect();
    let forcing: Vec<f64> = (0..N).map(|i| (1.3 * i as f64).cos()).collect();
    let names: Vec<String> = (0..N).map(|i| format!("x{i}")).collect();
    let states: Vec<&str> = names.iter().map(String::as_str).collect();
    let (a1, a2) = (Arc::new(a), Arc::new(forcing));
    let a3 = a1.clone();
    let m = Ode::new("linear64", &states, &[("Omega", 2.0 * PI)], move |t, x, p, out| {
        for (i, o) in out.iter_mut().enumerate() {
            let row = &a1[i * N..(i + 1) * N];
            *o = row.iter().zip(x).map(|(r, x)| r * x).sum::<f64>() + a2[i] * (p[0] * t).cos();
        }
    })
    .unwrap()
    .with_jacobian(move |_, _, _, out| out.copy_from_slice(&a3))
    .with_forcing_frequency("Omega")
    .unwrap();
    let orbit = find_orbit(&m, &[0.0; N], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let period = 1.0;
    assert!((orbit.period - period).abs() < 1e-15);
    let mut want: Vec<c64> = (0..N / 2)
        .flat_map(|k| {
            let (a, w) = block(k);
            let r = (a * period).exp();
            [
                c64::new(r * (w * period).cos(), r * (w * period).sin()),
                c64::new(r * (w * period).cos(), -r * (w * period).sin()),
            ]
        })
        .collect();
    let got = &orbit.floquet.multipliers;
    assert_eq!(got.len(), N);
    // Greedy matching: every exact multiplier has a computed one within 1e-9.
    for g in got {
        let (j, d) = want
            .iter()
            .enumerate()
            .map(|(j, w)| (j, (g - w).norm()))
            .fold((0, f64::INFINITY), |m, c| if c.1 < m.1 { c } else { m });
        assert!(d < 1e-9, "multiplier {g:?} is {d:.1e} from the nearest exact one");
        want.swap_remove(j);
    }
    // Liouville: prod |mu| = exp(tr A T), and the run's own check agrees.
    let trace: f64 = (0..N / 2).map(|k| 2.0 * block(k).0 * period).sum();
    let log_det: f64 = got.iter().map(|m| m.norm().ln()).sum();
    assert!((log_det - trace).abs() < 1e-9, "{log_det} vs {trace}");
    assert!(
        orbit.floquet.liouville_defect < 1e-10,
        "{}",
        orbit.floquet.liouville_defect
    );
    assert!(
        orbit.floquet.stable && orbit.floquet.warnings.is_empty(),
        "{:?}",
        orbit.floquet.warnings
    );
}
