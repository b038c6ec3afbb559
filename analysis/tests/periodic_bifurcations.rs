//! Detection and location of flips with a lightly damped complex pair close to the unit
//! circle (a parametrically forced Duffing oscillator next to a nearly undamped linear one),
//! checked against an independent bisection of `det(Phi + I)`, and branch switching onto the
//! period-doubled branch.

mod common_periodic;

use common_periodic::{MathieuPair, ode};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::ode::Ode;
use sleigh_analysis::periodic::{
    OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind, Stroboscopic, continue_orbit, continue_period_doubled,
    find_orbit, switch_at_flip, test_values,
};
use sleigh_generated::Model;
use std::f64::consts::PI;

// c1, delta, eps, beta, c2, k2, A, Omega
const P: [f64; 8] = [0.05, 0.3, 0.5, 1.0, 1e-4, 2.0, 0.5, 2.0];

fn model() -> Ode {
    ode(MathieuPair, &P)
}

/// `det(Phi_x + I)` of the Mathieu block at `delta`, integrated directly (no shooting, no
/// continuation): the 2 x 2 block of the monodromy of `x = 0`.
fn flip_test(delta: f64) -> f64 {
    let mut m = model();
    m.set_param(1, delta);
    let t = 2.0 * PI / P[7];
    let mut integ = Integrator::for_model(&m);
    let run = integ
        .flow_with_variations(
            &m,
            0.0,
            &[0.0, 0.0, 0.0, 0.0],
            t,
            &Options::with_tol(1e-13, 1e-13),
            None,
        )
        .unwrap_or_else(|e| panic!("{e}"));
    let phi = &run.phi;
    (phi[0] + 1.0) * (phi[5] + 1.0) - phi[1] * phi[4]
}

fn bisect(mut a: f64, mut b: f64) -> f64 {
    let fa = flip_test(a);
    for _ in 0..60 {
        let mid = 0.5 * (a + b);
        if (flip_test(mid) > 0.0) == (fa > 0.0) {
            a = mid;
        } else {
            b = mid;
        }
        if (b - a).abs() < 1e-13 {
            break;
        }
    }
    0.5 * (a + b)
}

#[test]
fn flips_are_found_past_a_pair_closer_to_the_unit_circle() {
    let mut m = model();
    let start = find_orbit(&m, &[0.0, 0.0, 0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    // At the start the multiplier closest to the unit circle is the y pair (|mu| = 0.99984),
    // not one of the Mathieu pair (|mu| = 0.92) that will flip.
    let moduli = start.floquet.moduli();
    assert!((moduli[0] - (-P[4] * PI / 2.0).exp()).abs() < 1e-9, "{moduli:?}");
    assert!(moduli[2] < 0.93);
    let options = OrbitContinuationOptions::default().with_range(0.3, 1.8);
    let branch = continue_orbit(&mut m, &start.state0, "delta", &options).unwrap_or_else(|e| panic!("{e}"));
    let pd: Vec<_> = branch.special(OrbitSpecialKind::PD).collect();
    assert_eq!(pd.len(), 2, "{:?}", branch.special_points);
    assert_eq!(branch.special(OrbitSpecialKind::NS).count(), 0);
    assert_eq!(branch.special(OrbitSpecialKind::LP).count(), 0);
    for s in &pd {
        // A real multiplier at -1 ...
        let closest = s
            .multipliers
            .iter()
            .map(|m| (m.re + 1.0).hypot(m.im))
            .fold(f64::INFINITY, f64::min);
        assert!(closest < 1e-9, "{:?}", s.multipliers);
        // ... at the parameter an independent bisection of det(Phi + I) finds.
        let reference = bisect(s.param - 0.01, s.param + 0.01);
        println!("PD at delta = {:.13} (bisection {reference:.13})", s.param);
        assert!((s.param - reference).abs() < 1e-10, "{} vs {reference}", s.param);
        assert!(s.located);
    }
    // Between the flips the x = 0 orbit is unstable, outside stable.
    let (lo, hi) = (pd[0].param.min(pd[1].param), pd[0].param.max(pd[1].param));
    for p in &branch.points {
        if p.param < lo - 1e-6 || p.param > hi + 1e-6 {
            assert!(p.stable, "{p:?}");
        } else if p.param > lo + 1e-6 && p.param < hi - 1e-6 {
            assert!(!p.stable);
            assert!(test_values(&p.multipliers)[1] < 0.0);
        }
    }
}

#[test]
fn switching_at_a_flip_gives_the_doubled_orbit() {
    let mut m = model();
    let options = OrbitContinuationOptions::default().with_range(0.3, 1.8);
    let branch = continue_orbit(&mut m, &[0.0, 0.0, 0.0, 0.0], "delta", &options).unwrap_or_else(|e| panic!("{e}"));
    let pd = branch
        .special(OrbitSpecialKind::PD)
        .next()
        .cloned()
        .unwrap_or_else(|| panic!("no PD"));
    let start = switch_at_flip(&mut m, &pd.state0, pd.param, "delta", &OrbitOptions::default(), 1e-3)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(start.periods, 2);
    assert!(start.state0[0].abs() > 1e-4, "{start:?}");
    // A fixed point of P^2 and not of P.
    m.set_param(1, start.param);
    let mut twice = Stroboscopic::new(&m, &OrbitOptions::default().with_periods(2)).unwrap_or_else(|e| panic!("{e}"));
    let mut once = Stroboscopic::new(&m, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let p2 = twice.map(&m, &start.state0).unwrap_or_else(|e| panic!("{e}"));
    let p1 = once.map(&m, &start.state0).unwrap_or_else(|e| panic!("{e}"));
    let d2 = p2
        .iter()
        .zip(&start.state0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let d1 = p1
        .iter()
        .zip(&start.state0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d2 < 1e-10 && d1 > 1e-4, "{d2:e} {d1:e}");
    // P maps it to its other half: x changes sign.
    assert!((p1[0] + start.state0[0]).abs() < 1e-6 * (1.0 + start.state0[0].abs()) || p1[0] * start.state0[0] < 0.0);
    m.set_param(1, P[1]);
    let (_, doubled) = continue_period_doubled(&mut m, &branch, &pd, &options, 1e-3).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(doubled.periods, 2);
    assert!(doubled.points.len() > 3);
    assert!(doubled.points.iter().filter(|p| p.state0[0].abs() > 1e-3).count() > 2);
}

#[test]
fn neimark_sacker_points_are_located_by_their_extended_system() {
    // The linear y block y'' + c2 y' + k2 y = A cos(Omega t) has the multipliers
    // exp((-c2/2 +- i sqrt(k2 - c2^2/4)) T): a pair that crosses the unit circle at c2 = 0 exactly,
    // at the angle sqrt(k2) T, while the Mathieu pair stays at |mu| = 0.92.
    let mut m = model();
    let start = find_orbit(&m, &[0.0, 0.0, 0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let options = OrbitContinuationOptions::default().with_range(-0.01, 0.01);
    let branch = continue_orbit(&mut m, &start.state0, "c2", &options).unwrap_or_else(|e| panic!("{e}"));
    let ns: Vec<_> = branch.special(OrbitSpecialKind::NS).collect();
    assert_eq!(ns.len(), 1, "{:?}", branch.special_points);
    let s = ns[0];
    let note = s.note.as_deref().unwrap_or("");
    assert!(s.located && note.contains("Neimark-Sacker system"), "{note}");
    assert!(s.param.abs() < 1e-10, "NS at c2 = {:e}", s.param);
    let t = 2.0 * PI / P[7];
    let expected = (P[5].sqrt() * t).cos();
    let pair = s
        .multipliers
        .iter()
        .filter(|m| m.im > 0.0)
        .min_by(|a, b| {
            (a.re.hypot(a.im) - 1.0)
                .abs()
                .total_cmp(&(b.re.hypot(b.im) - 1.0).abs())
        })
        .unwrap();
    let modulus = pair.re.hypot(pair.im);
    assert!((modulus - 1.0).abs() < 1e-9, "{pair:?}");
    assert!(
        (pair.re / modulus - expected).abs() < 1e-9,
        "cos theta {} vs {expected}",
        pair.re / modulus
    );
    assert!(s.polish_shift.is_some_and(|d| d < 1e-9), "{s:?}");
}
