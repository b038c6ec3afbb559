//! Equilibria of the generated two-link sleigh on energy levels (docs/model.md, item 1):
//! every fixed point satisfies g = 0 on its level, the buckled angle has its closed form, and the
//! folds of the buckled families satisfy the fold conditions and are met from both sides.

use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::equilibria::energy_gradient;
use sleigh_analysis::equilibria::restricted_eigenvalues;
use sleigh_analysis::equilibria::{FamilyOptions, continue_equilibrium};
use sleigh_analysis::equilibria::{SearchOptions, find_equilibria};
use sleigh_generated::{Model, Parts};

fn delta_star(eps: f64) -> f64 {
    let (m1, m2, b, a, d) = (eps, 1.0 - eps, eps, 2.0 * eps, 1.0 - eps);
    (-(m1 * b + m2 * a) / (m2 * d)).acos()
}

#[test]
fn ten_equilibria_at_e_300_with_the_closed_form_buckling_angle() {
    let mut m = TwoLinkSleigh::default();
    let report = find_equilibria(&mut m, 300.0, &SearchOptions::default()).unwrap();
    assert_eq!(report.equilibria.len(), 10);
    m.set_parts(Parts::CONSERVATIVE);
    let mut g = [0.0; 4];
    let (mut straight, mut buckled, mut stable_buckled) = (0, 0, 0);
    for e in &report.equilibria {
        m.autonomous_force(&e.state, &mut g);
        assert!(g.iter().all(|v| v.abs() < 1e-10), "g = {g:?} at {:?}", e.state);
        assert!((m.energy(&e.state) - 300.0).abs() < 1e-10 * 300.0);
        assert_eq!(e.eigenvalues.len(), 3, "the trivial zero is removed");
        if e.state[3] == 0.0 && e.state[1] == 0.0 {
            straight += 1;
            assert!((e.state[0].abs() - 600f64.sqrt()).abs() < 1e-12);
            assert_eq!(e.stable, e.state[0] > 0.0, "forward straight motion is the stable one");
        } else {
            buckled += 1;
            assert!(e.state[2].abs() < 1e-12, "w2 = 0 on a buckled equilibrium");
            assert!(
                (e.state[3].abs() - delta_star(0.15)).abs() < 1e-12,
                "delta = {}",
                e.state[3]
            );
            stable_buckled += e.stable as usize;
        }
    }
    assert_eq!((straight, buckled, stable_buckled), (2, 8, 2));
}

#[test]
fn folds_of_the_buckled_families_in_eps() {
    let mut m = TwoLinkSleigh::default();
    let mut previous = f64::INFINITY;
    for energy in [100.0, 200.0, 300.0, 400.0] {
        let report = find_equilibria(&mut m, energy, &SearchOptions::default()).unwrap();
        let stable = report.equilibria.iter().find(|e| e.stable && e.state[3] > 0.0).unwrap();
        let branch = continue_equilibrium(
            &mut m,
            &stable.state,
            energy,
            "eps",
            &FamilyOptions::default().with_range(0.005, 0.28),
        )
        .unwrap();
        let folds: Vec<_> = branch
            .special_points
            .iter()
            .filter(|s| s.kind.label() == "LP")
            .collect();
        assert_eq!(folds.len(), 1, "one fold on the buckled family at E = {energy}");
        let fold = folds[0];
        assert!(
            fold.converged && fold.residual < 1e-10,
            "fold residual {}",
            fold.residual
        );
        // At the fold a restricted eigenvalue vanishes: two equilibria of the level collide.
        let mut at = m.clone();
        at.set_param(0, fold.param);
        at.set_parts(Parts::CONSERVATIVE);
        let mut r = [0.0; 4];
        let mut j = [0.0; 16];
        at.rhs_and_jacobian(0.0, &fold.state, &mut r, &mut j);
        assert!(r.iter().all(|v| v.abs() < 1e-9), "rhs at the fold: {r:?}");
        let grad = energy_gradient(&at, &fold.state).unwrap();
        let ev = restricted_eigenvalues(&j, &grad).unwrap();
        let smallest = ev.iter().map(|l| l.norm()).fold(f64::INFINITY, f64::min);
        let largest = ev.iter().map(|l| l.norm()).fold(0.0, f64::max);
        assert!(smallest < 1e-7 * largest, "restricted eigenvalues at the fold: {ev:?}");
        assert!(fold.param < previous, "eps_l(E) decreases with E");
        previous = fold.param;
        // The fold is the lower end of existence: the family is folded back there.
        assert!(branch.points.iter().all(|p| p.param >= fold.param - 1e-10));
    }
}
