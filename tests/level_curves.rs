//! Curves of Hopf points and folds of the two-link sleigh's buckled equilibria on energy levels,
//! in (eps, E): every point of the Hopf curve is a Hopf point of the one-parameter family at its
//! own level (re-located there independently, by the arclength location of the family's
//! bialternate test), the curve joins the two H points of E = 300, and the fold curve through
//! the upper fold is the closed-form eps = 1 - 1/sqrt(2), where the buckling angle
//! cos delta* = -(m1 b + m2 a)/(m2 d) reaches pi at every energy.

use sleigh::continued::Front;
use sleigh::equilibrium_curve::{CurveSettings, level_equilibrium_curve};
use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::continuation::SpecialKind;
use sleigh_analysis::equilibria::{FamilyOptions, continue_equilibrium};
use sleigh_analysis::steady::SteadyCurveSpecialKind;
use sleigh_generated::Model;

const START: [f64; 4] = [19.9, 23.4, 0.0, 1.965];

fn settings(kind: &'static str) -> CurveSettings<'static> {
    CurveSettings {
        start: &START,
        param: "eps",
        param2: "energy",
        kind,
        range: (0.005, 0.3),
        range2: (150.0, 450.0),
    }
}

#[test]
fn hopf_curve_points_are_hopf_points_of_the_family_at_their_level() {
    let mut m = TwoLinkSleigh::default();
    let (start, curve) = level_equilibrium_curve(&mut m, &settings("H"), 300.0, Front::Cli).unwrap();
    assert!((start.param - 0.2151).abs() < 1e-4, "first H at eps = {}", start.param);
    assert_eq!(curve.param_name, "eps");
    assert_eq!(curve.param2_name, "energy");
    assert_eq!(curve.tests.len(), curve.points[0].tests.len());
    // The curve joins the two H points of E = 300 (eps = 0.2151 and 0.2707): its lowest energy
    // lies below 300, between them.
    let lowest = curve
        .points
        .iter()
        .min_by(|a, b| a.param2.total_cmp(&b.param2))
        .unwrap();
    assert!(
        lowest.param2 < 295.0 && lowest.param > 0.2151 && lowest.param < 0.2707,
        "lowest point ({}, {})",
        lowest.param,
        lowest.param2
    );
    let mut at_300 = Vec::new();
    for w in curve.points.windows(2) {
        if (w[0].param2 - 300.0) * (w[1].param2 - 300.0) <= 0.0 && w[0].param2 != w[1].param2 {
            let t = (300.0 - w[0].param2) / (w[1].param2 - w[0].param2);
            at_300.push(w[0].param + t * (w[1].param - w[0].param));
        }
    }
    at_300.sort_by(f64::total_cmp);
    // The start lies on E = 300 and ends two windows.
    at_300.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    assert_eq!(at_300.len(), 2, "{at_300:?}");
    assert!(
        (at_300[0] - 0.215129).abs() < 1e-4 && (at_300[1] - 0.270683).abs() < 1e-4,
        "{at_300:?}"
    );
    // Every 40th point, re-located at its own energy by the one-parameter family.
    let n = curve.points.len();
    for p in curve.points.iter().step_by(40) {
        let pair = p.eigenvalues.iter().find(|l| l.im > 0.0).expect("a complex pair");
        assert!(pair.re.abs() < 1e-9 * pair.norm(), "pair {pair:?} off the axis");
        let mut model = m.clone();
        model.set_param(0, p.param);
        let options = FamilyOptions::default().with_range(p.param - 0.01, p.param + 0.01);
        let branch = continue_equilibrium(&mut model, &p.state, p.param2, "eps", &options).unwrap();
        let h = branch
            .special_points
            .iter()
            .filter(|s| s.kind == SpecialKind::User("H".into()))
            .min_by(|a, b| (a.param - p.param).abs().total_cmp(&(b.param - p.param).abs()))
            .unwrap_or_else(|| panic!("no H point near eps = {} at E = {}", p.param, p.param2));
        assert!(
            (h.param - p.param).abs() < 1e-8,
            "E = {}: curve eps = {}, family H at {} ({n} points)",
            p.param2,
            p.param,
            h.param
        );
        let dx = h
            .state
            .iter()
            .zip(&p.state)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(dx < 1e-6 * (1.0 + p.state[1].abs()), "state differs by {dx}");
    }
    // No restricted eigenvalue vanishes and no second pair exists on this stretch: only ends.
    assert!(
        curve
            .special_points
            .iter()
            .all(|s| s.kind == SteadyCurveSpecialKind::EP),
        "{:?}",
        curve.special_points.iter().map(|s| s.kind).collect::<Vec<_>>()
    );
}

#[test]
fn the_upper_fold_curve_is_eps_one_minus_one_over_root_two() {
    let mut m = TwoLinkSleigh::default();
    let (start, curve) = level_equilibrium_curve(&mut m, &settings("LP"), 300.0, Front::Cli).unwrap();
    let exact = 1.0 - 0.5f64.sqrt();
    assert!((start.param - exact).abs() < 1e-9, "fold at eps = {}", start.param);
    let (lo, hi) = curve
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.param2), b.max(p.param2))
        });
    assert!(lo <= 150.0 + 1e-9 && hi >= 450.0 - 1e-9, "energies {lo}..{hi}");
    for p in &curve.points {
        assert!((p.param - exact).abs() < 1e-9, "E = {}: eps = {}", p.param2, p.param);
        let smallest = p.eigenvalues.iter().map(|l| l.norm()).fold(f64::INFINITY, f64::min);
        let largest = p.eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
        assert!(smallest < 1e-8 * largest, "restricted eigenvalues {:?}", p.eigenvalues);
    }
}

#[test]
fn level_curve_settings_are_checked() {
    let mut m = TwoLinkSleigh::default();
    let mut s = settings("H");
    s.param2 = "eps";
    let e = level_equilibrium_curve(&mut m, &s, 300.0, Front::Cli).unwrap_err();
    assert!(format!("{e:?}").contains("two different parameters"), "{e:?}");
    let mut s = settings("H");
    s.range2 = (400.0, 450.0);
    let e = level_equilibrium_curve(&mut m, &s, 300.0, Front::Cli).unwrap_err();
    assert!(format!("{e:?}").contains("--range2"), "{e:?}");
}
