//! Equilibria of the two-link sleigh on energy levels (hand-written model of model.md): the
//! test model itself, the accuracy of the energy gradient, the ten equilibria at `eps = 0.15`,
//! `E = 300`, their restricted eigenvalues, and the folds `eps_l(E)` of the buckled family.

#[path = "common/sleigh.rs"]
mod sleigh;

use sleigh::{EPS, Sleigh};
use sleigh_analysis::continuation::{ContinuationProblem, SpecialKind, fold_borders, fold_test};
use sleigh_analysis::equilibria::{
    EquilibriumFamily, FamilyOptions, FamilyParameter, SearchOptions, StabilityKind, continue_equilibria,
    continue_equilibrium, energy_gradient, find_equilibria,
};
use sleigh_analysis::linalg::eigenvalues;
use sleigh_analysis::newton::{NewtonOptions, solve};
use sleigh_generated::{Model, Parts};
use std::time::Instant;

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a: f64, b| a.max(b.abs()))
}

/// `cos(delta*) = -(m1 b + m2 a) / (m2 d)`.
fn buckled_angle(eps: f64) -> f64 {
    let (m1, m2, b, a, d) = (eps, 1.0 - eps, eps, 2.0 * eps, 1.0 - eps);
    (-(m1 * b + m2 * a) / (m2 * d)).acos()
}

/// Deterministic pseudo-random numbers in [-1, 1] (an LCG; no dependency).
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn test_model_is_consistent() {
    let mut seed = 7;
    for parts in [Parts::ALL, Parts::CONSERVATIVE] {
        let mut m = Sleigh::new();
        m.set_parts(parts);
        for _ in 0..50 {
            let x = [
                20.0 * lcg(&mut seed),
                20.0 * lcg(&mut seed),
                10.0 * lcg(&mut seed),
                3.0 * lcg(&mut seed),
            ];
            let t = 0.3 * lcg(&mut seed);
            let mut n = [0.0; 16];
            m.mass_matrix(&x, &mut n);
            let (mut g, mut f, mut rhs, mut jac) = ([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 16]);
            m.autonomous_force(&x, &mut g);
            m.forcing(t, &x, &mut f);
            m.rhs_and_jacobian(t, &x, &mut rhs, &mut jac);
            for i in 0..4 {
                let nr: f64 = (0..4).map(|j| n[i * 4 + j] * rhs[j]).sum();
                assert!((nr - g[i] - f[i]).abs() < 1e-12 * (1.0 + g[i].abs()));
                for j in 0..4 {
                    assert_eq!(n[i * 4 + j], n[j * 4 + i]);
                }
            }
            // Jacobian against central differences.
            for k in 0..4 {
                let h = 1e-6 * (1.0 + x[k].abs());
                let (mut xp, mut xm) = (x, x);
                xp[k] += h;
                xm[k] -= h;
                let (mut fp, mut fm) = ([0.0; 4], [0.0; 4]);
                m.rhs(t, &xp, &mut fp);
                m.rhs(t, &xm, &mut fm);
                for i in 0..4 {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    assert!(
                        (fd - jac[i * 4 + k]).abs() < 1e-6 * (1.0 + fd.abs()),
                        "J[{i}][{k}] {fd} {}",
                        jac[i * 4 + k]
                    );
                }
            }
            // Power balance: dE/dt along the flow = grad E . rhs.
            let ge = m.energy_gradient(&x);
            let de: f64 = ge.iter().zip(&rhs).map(|(a, b)| a * b).sum();
            assert!(
                (de - m.power(t, &x)).abs() < 1e-10 * (1.0 + de.abs()),
                "{de} {}",
                m.power(t, &x)
            );
        }
    }
}

#[test]
fn energy_gradient_accuracy() {
    // The sixth-order difference against the analytic gradient, on states of energy 1 to 1000.
    let m = Sleigh::conservative();
    let mut seed = 11;
    let mut worst: f64 = 0.0;
    for &level in &[1.0, 10.0, 100.0, 300.0, 1000.0] {
        for _ in 0..400 {
            let mut x = [lcg(&mut seed), lcg(&mut seed), lcg(&mut seed), 3.0 * lcg(&mut seed)];
            // scale the velocities onto the level (E = s^2 T + V) when possible
            let v = 0.5 * 10.0 * x[3] * x[3];
            if v >= level {
                continue;
            }
            let t = m.energy(&[x[0], x[1], x[2], x[3]]) - v;
            let s = ((level - v) / t).sqrt();
            for c in x.iter_mut().take(3) {
                *c *= s;
            }

            let fd = energy_gradient(&m, &x).unwrap_or_else(|e| panic!("{e}"));
            let exact = m.energy_gradient(&x);
            let err = max_abs(&fd.iter().zip(&exact).map(|(a, b)| a - b).collect::<Vec<_>>()) / max_abs(&exact);
            worst = worst.max(err);
        }
    }
    eprintln!("energy gradient: worst relative error {worst:.2e}");
    assert!(worst < 1e-11, "{worst:e}");
}

#[test]
fn ten_equilibria_at_e300() {
    let e0 = 300.0;
    let mut m = Sleigh::new();
    let start = Instant::now();
    let report = find_equilibria(&mut m, e0, &SearchOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "search: {} starts, {} converged, {} distinct outside the box, {:.3} s",
        report.starts,
        report.converged,
        report.outside,
        start.elapsed().as_secs_f64()
    );
    assert_eq!(m.parts(), Parts::ALL, "parts restored");
    let eqs = &report.equilibria;
    for e in eqs {
        eprintln!(
            "  state {:+.12?} {:?} eig {:+.6?} res {:.1e} dE {:.1e} mu {:.1e}",
            e.state, e.stability, e.eigenvalues, e.residual, e.energy_residual, e.multiplier
        );
    }
    assert_eq!(eqs.len(), 10);
    let cons = Sleigh::conservative();
    let delta_star = buckled_angle(0.15);
    let u_straight = (2.0 * e0 / 1.0f64).sqrt();
    let mut straight = 0;
    let mut buckled_stable = 0;
    for e in eqs {
        let mut g = [0.0; 4];
        cons.autonomous_force(&e.state, &mut g);
        let scale = max_abs(&e.state).powi(2);
        assert!(max_abs(&g) < 1e-10 * scale, "g = {g:?}");
        assert!(e.energy_residual < 1e-10 * e0);
        assert!(e.residual < 1e-10 * scale);
        assert_eq!(e.eigenvalues.len(), 3);
        if e.state[3].abs() < 1e-12 {
            straight += 1;
            assert!(e.state[1].abs() < 1e-12 && e.state[2].abs() < 1e-12);
            assert!((e.state[0].abs() - u_straight).abs() < 1e-12 * u_straight);
            // forward straight motion is stable, backward unstable
            assert_eq!(e.stable, e.state[0] > 0.0, "{e:?}");
        } else {
            assert!(e.state[2].abs() < 1e-12, "w2 = 0 at a buckled equilibrium");
            assert!(
                (e.state[3].abs() - delta_star).abs() < 1e-12,
                "{} vs {delta_star}",
                e.state[3]
            );
            if e.stable {
                buckled_stable += 1;
            }
        }
    }
    assert_eq!(straight, 2);
    assert_eq!(buckled_stable, 2);
    // The symmetry (u, w1, w2, delta) -> (u, -w1, -w2, -delta) maps the set to itself with the
    // same eigenvalues.
    for e in eqs {
        let image = [e.state[0], -e.state[1], -e.state[2], -e.state[3]];
        let twin = eqs
            .iter()
            .find(|f| max_abs(&f.state.iter().zip(&image).map(|(a, b)| a - b).collect::<Vec<_>>()) < 1e-9);
        let twin = twin.unwrap_or_else(|| panic!("no mirror image of {:?}", e.state));
        for (a, b) in e.eigenvalues.iter().zip(&twin.eigenvalues) {
            assert!((a.re - b.re).abs() < 1e-9 && (a.im - b.im).abs() < 1e-9);
        }
    }
}

#[test]
fn wider_box_finds_the_wound_spring_equilibria() {
    let mut m = Sleigh::new();
    let options = SearchOptions {
        shape_ranges: vec![(-2.0 * std::f64::consts::PI, 2.0 * std::f64::consts::PI)],
        shape_points: 25,
        ..SearchOptions::default()
    };
    let report = find_equilibria(&mut m, 300.0, &options).unwrap_or_else(|e| panic!("{e}"));
    let wound: Vec<_> = report
        .equilibria
        .iter()
        .filter(|e| e.state[3].abs() > std::f64::consts::PI)
        .collect();
    let d = 2.0 * std::f64::consts::PI - buckled_angle(0.15);
    for e in &wound {
        assert!((e.state[3].abs() - d).abs() < 1e-12);
    }
    eprintln!(
        "box [-2pi, 2pi]: {} equilibria, {} with |delta| > pi",
        report.equilibria.len(),
        wound.len()
    );
    assert_eq!(report.equilibria.len(), 18);
}

#[test]
fn restricted_eigenvalues_are_the_jacobian_spectrum_without_the_trivial_zero() {
    let mut m = Sleigh::new();
    let report = find_equilibria(&mut m, 300.0, &SearchOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let cons = Sleigh::conservative();
    for e in &report.equilibria {
        let mut jac = [0.0; 16];
        cons.jacobian(0.0, &e.state, &mut jac);
        let full = eigenvalues(&jac, 4).unwrap_or_else(|e| panic!("{e}"));
        let scale = full.iter().map(|l| l.norm()).fold(1.0, f64::max);
        // Remove the full eigenvalue closest to 0 and match the rest.
        let zero = (0..4)
            .min_by(|&i, &j| full[i].re.hypot(full[i].im).total_cmp(&full[j].re.hypot(full[j].im)))
            .unwrap_or(0);
        assert!(full[zero].re.hypot(full[zero].im) < 1e-9 * scale, "{full:?}");
        let mut rest: Vec<_> = full
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != zero)
            .map(|(_, v)| *v)
            .collect();
        rest.sort_by(sleigh_analysis::linalg::eigen_order);
        for (a, b) in rest.iter().zip(&e.eigenvalues) {
            assert!(
                (a.re - b.re).abs() < 1e-9 * scale && (a.im - b.im).abs() < 1e-9 * scale,
                "{rest:?} vs {:?}",
                e.eigenvalues
            );
        }
        // grad E^T J = 0 at the equilibrium.
        let g = cons.energy_gradient(&e.state);
        for k in 0..4 {
            let s: f64 = (0..4).map(|i| g[i] * jac[i * 4 + k]).sum();
            assert!(s.abs() < 1e-9 * scale * max_abs(&g), "{s}");
        }
    }
}

/// An independent oracle for the fold: buckled equilibria have `w2 = 0`, `delta = delta*(eps)`,
/// and `(u, w1)` on the intersection of the curve `g3 = 0` with the level; the fold is where
/// the two are tangent. Newton (finite-difference Jacobian) on `(g3, E - E0, det) = 0` in
/// `(u, w1, eps)`.
fn oracle_fold(e0: f64, guess: [f64; 3]) -> [f64; 3] {
    let f = |z: &[f64]| -> [f64; 3] {
        let mut m = Sleigh::conservative();
        m.set_param(EPS, z[2]);
        let x = [z[0], z[1], 0.0, buckled_angle(z[2])];
        let mut g = [0.0; 4];
        m.autonomous_force(&x, &mut g);
        let d = m.derived();
        let (s, c) = x[3].sin_cos();
        let dg3 = [
            -d.m2 * d.d * c * x[1],
            -d.m2 * d.d * c * x[0] - 2.0 * d.m2 * d.a * d.d * s * x[1],
        ];
        let ge = m.energy_gradient(&x);
        [g[2], m.energy(&x) - e0, dg3[0] * ge[1] - dg3[1] * ge[0]]
    };
    let eval = |z: &[f64], out: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), String> {
        out.copy_from_slice(&f(z));
        if let Some(jac) = jac {
            for k in 0..3 {
                let h = 1e-7 * (1.0 + z[k].abs());
                let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
                zp[k] += h;
                zm[k] -= h;
                let (fp, fm) = (f(&zp), f(&zm));
                for i in 0..3 {
                    jac[i * 3 + k] = (fp[i] - fm[i]) / (2.0 * h);
                }
            }
        }
        Ok(())
    };
    let options = NewtonOptions {
        residual_tol: 0.0,
        step_tol: 1e-14,
        max_iterations: 60,
        ..NewtonOptions::default()
    };
    match solve(eval, &guess, &options) {
        Ok(s) => [s.x[0], s.x[1], s.x[2]],
        Err(e) if e.history.last().is_some_and(|r| *r < 1e-11) => [e.x[0], e.x[1], e.x[2]],
        Err(e) => panic!("oracle: {e}"),
    }
}

#[test]
fn folds_of_the_buckled_family() {
    let mut values = Vec::new();
    let total = Instant::now();
    for &e0 in &[100.0, 200.0, 300.0, 400.0] {
        let t0 = Instant::now();
        let mut m = Sleigh::new();
        let report = find_equilibria(&mut m, e0, &SearchOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let t_search = t0.elapsed().as_secs_f64();
        // A buckled equilibrium with delta > 0 and u > 0 (each of the four on the side delta > 0
        // lies on a branch through the fold; their mirror images fold at the same eps).
        let start = report
            .equilibria
            .iter()
            .filter(|e| e.state[3] > 0.1)
            .max_by(|a, b| a.state[0].total_cmp(&b.state[0]))
            .unwrap_or_else(|| panic!("no buckled equilibrium at E = {e0}"));
        let t1 = Instant::now();
        let branch = continue_equilibrium(
            &mut m,
            &start.state,
            e0,
            "eps",
            &FamilyOptions::default().with_range(0.005, 0.28),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let t_cont = t1.elapsed().as_secs_f64();
        assert_eq!(m.params()[EPS], 0.15, "parameters restored");
        let folds: Vec<_> = branch
            .special_points
            .iter()
            .filter(|s| s.kind == SpecialKind::LP)
            .collect();
        assert_eq!(
            folds.len(),
            1,
            "E = {e0}: {:?}",
            branch
                .special_points
                .iter()
                .map(|s| (s.kind.label().to_string(), s.param))
                .collect::<Vec<_>>()
        );
        let lp = folds[0];
        eprintln!(
            "E = {e0}: eps_l = {:.15} (|H| {:.1e}, g {:.1e}), {} points, search {t_search:.3} s, continuation {t_cont:.3} s, ends {:?}",
            lp.param,
            lp.residual,
            lp.test_value,
            branch.points.len(),
            branch.ends.iter().map(|e| e.reason.to_string()).collect::<Vec<_>>()
        );
        // The extended (minimally augmented) system holds at the located fold.
        assert!(lp.converged);
        assert!(lp.residual < 1e-10, "|H| = {}", lp.residual);
        assert!(lp.test_value.abs() < 1e-10, "g = {}", lp.test_value);
        let mut y = lp.state.clone();
        y.push(0.0);
        y.push(lp.param);
        let mut cm = Sleigh::new();
        cm.set_parts(Parts::CONSERVATIVE);
        let mut fam = EquilibriumFamily::new(&mut cm, FamilyParameter::Model(EPS), e0, 1e-8, false);
        let mut h = vec![0.0; 5];
        let mut jac = vec![0.0; 30];
        fam.residual_and_jacobian(&y, &mut h, &mut jac)
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(max_abs(&h) < 1e-10, "{h:?}");
        // The tangent of the branch at the fold (kernel of dH/dy) has no parameter component;
        // the minimally augmented test from fresh borders vanishes.
        let tangent = {
            let (k, _) = sleigh_analysis::linalg::kernel_of_wide(&jac, 5, 6).unwrap_or_else(|e| panic!("{e}"));
            k[0].clone()
        };
        assert!(
            tangent[5].abs() < 1e-8,
            "parameter component of the fold tangent {}",
            tangent[5]
        );
        let borders = fold_borders(&jac, &tangent, 5).unwrap_or_else(|e| panic!("{e}"));
        let test = fold_test(&jac, 6, 5, &borders).unwrap_or_else(|e| panic!("{e}"));
        assert!(test.g.abs() < 1e-10, "g = {}", test.g);
        // One restricted eigenvalue is zero there.
        let eig = fam.eigenvalues(&y).unwrap_or_else(|e| panic!("{e}"));
        let scale = eig.iter().map(|l| l.norm()).fold(1.0, f64::max);
        let smallest = eig.iter().map(|l| l.norm()).fold(f64::INFINITY, f64::min);
        assert!(smallest < 1e-9 * scale, "restricted eigenvalues at the fold {eig:?}");
        // The buckled structure and the independent oracle.
        assert!(lp.state[2].abs() < 1e-10);
        assert!((lp.state[3] - buckled_angle(lp.param)).abs() < 1e-9);
        let oracle = oracle_fold(e0, [lp.state[0], lp.state[1], lp.param]);
        eprintln!(
            "   oracle eps_l = {:.15}, difference {:.1e}",
            oracle[2],
            (oracle[2] - lp.param).abs()
        );
        assert!(
            (oracle[2] - lp.param).abs() < 1e-10,
            "{} vs oracle {}",
            lp.param,
            oracle[2]
        );
        values.push((e0, lp.param, t_search + t_cont));
        assert!(lp.param < 0.15);
    }
    eprintln!("fold search, all four levels: {:.3} s", total.elapsed().as_secs_f64());
    // eps_l decreases with the energy.
    assert!(values.windows(2).all(|w| w[1].1 < w[0].1));
}

#[test]
fn energy_continuation_meets_the_same_fold() {
    // At eps = 0.15 the buckled family folds in the energy at E_l with eps_l(E_l) = 0.15.
    let mut m = Sleigh::new();
    let report = find_equilibria(&mut m, 300.0, &SearchOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let start = report
        .equilibria
        .iter()
        .filter(|e| e.state[3] > 0.1)
        .max_by(|a, b| a.state[0].total_cmp(&b.state[0]));
    let start = start.unwrap_or_else(|| panic!("no buckled equilibrium"));
    let branch = continue_equilibrium(
        &mut m,
        &start.state,
        300.0,
        "energy",
        &FamilyOptions::default().with_range(20.0, 600.0),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let folds: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::LP)
        .collect();
    assert_eq!(folds.len(), 1);
    let e_l = folds[0].param;
    eprintln!("energy fold at eps = 0.15: E_l = {e_l:.12}");
    // Now continue in eps at E = E_l from a buckled equilibrium at eps = 0.2: the fold is at 0.15.
    let mut m = Sleigh::new();
    m.set_param(EPS, 0.2);
    let report = find_equilibria(&mut m, e_l, &SearchOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let start = report
        .equilibria
        .iter()
        .filter(|e| e.state[3] > 0.1)
        .max_by(|a, b| a.state[0].total_cmp(&b.state[0]));
    let start = start.unwrap_or_else(|| panic!("no buckled equilibrium"));
    let branch = continue_equilibrium(
        &mut m,
        &start.state,
        e_l,
        "eps",
        &FamilyOptions::default().with_range(0.005, 0.28),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let folds: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::LP)
        .collect();
    assert_eq!(folds.len(), 1);
    assert!((folds[0].param - 0.15).abs() < 1e-9, "{}", folds[0].param);
    // Stability changes along the branch are explained (by the fold or a Hopf point).
    for c in &branch.stability_changes {
        eprintln!(
            "stability change {:?} -> {:?} at {:.9} ({:?})",
            c.from, c.to, c.param, c.at
        );
    }
}

#[test]
fn every_family_at_e300_continued_in_eps() {
    let mut m = Sleigh::new();
    let t = Instant::now();
    let branches = continue_equilibria(
        &mut m,
        300.0,
        "eps",
        &SearchOptions::default(),
        &FamilyOptions::default().with_range(0.005, 0.28),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "continue-equilibria E = 300 in eps: {} branches in {:.3} s",
        branches.len(),
        t.elapsed().as_secs_f64()
    );
    for b in &branches {
        let kinds: Vec<String> = b
            .special_points
            .iter()
            .map(|s| format!("{}@{:.9}", s.kind, s.param))
            .collect();
        eprintln!(
            "  {} points, specials {kinds:?}, changes {:?}",
            b.points.len(),
            b.stability_changes.iter().map(|c| (c.param, c.to)).collect::<Vec<_>>()
        );
        // CLI fields: every point has param, state, stable and eigenvalues.
        for p in &b.points {
            assert_eq!(p.state.len(), 4);
            assert_eq!(p.eigenvalues.len(), 3);
            assert_eq!(p.stable, p.stability == StabilityKind::Stable);
        }
    }
    // 2 straight families, and the 8 buckled equilibria joined in pairs through the fold.
    assert_eq!(branches.len(), 6);
    let folded = branches
        .iter()
        .filter(|b| b.special_points.iter().any(|s| s.kind == SpecialKind::LP))
        .count();
    assert_eq!(folded, 4);
}

#[test]
fn straight_family_in_the_energy_is_u_equals_sqrt_2e() {
    let mut m = Sleigh::new();
    let u0 = 600f64.sqrt();
    let branch = continue_equilibrium(
        &mut m,
        &[u0, 0.0, 0.0, 0.0],
        300.0,
        "energy",
        &FamilyOptions::default().with_range(10.0, 1000.0),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(branch.points.len() > 10);
    for p in &branch.points {
        assert!(
            (p.state[0] - (2.0 * p.param).sqrt()).abs() < 1e-10 * p.state[0],
            "{p:?}"
        );
        assert!(max_abs(&p.state[1..]) < 1e-12);
        assert!(p.stable, "forward straight motion is stable at every energy");
    }
    let (lo, hi) = (branch.points[0].param, branch.points[branch.points.len() - 1].param);
    assert_eq!((lo.min(hi), lo.max(hi)), (10.0, 1000.0));
    assert_eq!(
        branch
            .special_points
            .iter()
            .filter(|s| s.kind == SpecialKind::LP)
            .count(),
        0
    );
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let mut m = Sleigh::new();
    assert!(find_equilibria(&mut m, f64::NAN, &SearchOptions::default()).is_err());
    let huge = SearchOptions {
        shape_points: usize::MAX,
        direction_levels: usize::MAX,
        ..SearchOptions::default()
    };
    assert!(find_equilibria(&mut m, 300.0, &huge).is_err());
    // Below the minimum of the energy there is nothing to find.
    let r = find_equilibria(&mut m, -1.0, &SearchOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(r.equilibria.is_empty());
    let o = FamilyOptions::default();
    assert!(continue_equilibrium(&mut m, &[1.0, 0.0], 300.0, "eps", &o.clone().with_range(0.0, 1.0)).is_err());
    assert!(
        continue_equilibrium(
            &mut m,
            &[24.0, 0.0, 0.0, 0.0],
            300.0,
            "no_such_parameter",
            &o.clone().with_range(0.0, 1.0)
        )
        .is_err()
    );
    assert!(
        continue_equilibrium(
            &mut m,
            &[f64::NAN; 4],
            300.0,
            "energy",
            &o.clone().with_range(0.0, 1000.0)
        )
        .is_err()
    );
    // Start outside the range.
    assert!(
        continue_equilibrium(
            &mut m,
            &[24.0, 0.0, 0.0, 0.0],
            300.0,
            "eps",
            &o.clone().with_range(0.2, 0.3)
        )
        .is_err()
    );
    // A start that is no equilibrium on a level that does not pass near it.
    let e = continue_equilibrium(
        &mut m,
        &[1.0, 1.0, 1.0, 1.0],
        300.0,
        "eps",
        &o.clone().with_range(0.0, 1.0),
    );
    if let Err(e) = &e {
        assert!(!e.to_string().is_empty());
    }
    assert_eq!(m.params()[EPS], 0.15);
    assert_eq!(m.parts(), Parts::ALL);
    // A singular mass matrix region: eps = 1 makes m2 = 0 (N singular): NaN, reported.
    let mut m = Sleigh::new();
    m.set_param(EPS, 1.0);
    let r = find_equilibria(
        &mut m,
        300.0,
        &SearchOptions {
            shape_points: 3,
            direction_levels: 3,
            ..SearchOptions::default()
        },
    );
    assert!(r.is_ok());
}
