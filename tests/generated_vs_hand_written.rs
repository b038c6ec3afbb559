//! The generated equations against the equations of docs/model.md and the textbook
//! single-link sleigh, typed in by hand (tests/common/reference.rs), at random states and
//! parameters.

mod common;

use common::{assert_close, reference};
use proptest::prelude::*;
use sleigh::models::{
    chaplygin_sleigh::ChaplyginSleigh, two_link_sleigh::TwoLinkSleigh, two_link_sleigh_study::TwoLinkSleighStudy,
};
use sleigh_generated::Model;

const TOL: f64 = 1e-12;

fn two_link_params() -> impl Strategy<Value = Vec<f64>> {
    (
        0.02..0.29f64,
        0.05..0.15f64,
        0.5..1.5f64,
        1.0..5.0f64,
        0.0..0.01f64,
        0.5..1.5f64,
        15.0..30.0f64,
    )
        .prop_map(|(a, b, c, d, e, f, g)| vec![a, b, c, d, e, f, g])
}

fn two_link_state() -> impl Strategy<Value = Vec<f64>> {
    (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64, -3.2..3.2f64).prop_map(|(a, b, c, d)| vec![a, b, c, d])
}

fn check_two_link(m: &mut dyn Model, p: &[f64], x: &[f64], t: f64) {
    m.set_params(p);
    let mut n = [0.0; 16];
    m.mass_matrix(x, &mut n);
    let hand: Vec<f64> = reference::two_link::mass_matrix(p, x)
        .iter()
        .flatten()
        .copied()
        .collect();
    assert_close("N", &n, &hand, TOL);
    let mut g = [0.0; 4];
    m.autonomous_force(x, &mut g);
    assert_close("g", &g, &reference::two_link::g(p, x), TOL);
    m.forcing(t, x, &mut g);
    assert_close("f", &g, &reference::two_link::f(p, t), TOL);
    m.rhs(t, x, &mut g);
    assert_close("rhs", &g, &reference::two_link::rhs(p, t, x), TOL);
    assert_close("energy", &[m.energy(x)], &[reference::two_link::energy(p, x)], TOL);
    assert_close("power", &[m.power(t, x)], &[reference::two_link::power(p, t, x)], TOL);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn two_link_body_form_equals_model_md(p in two_link_params(), x in two_link_state(), t in 0.0..10.0f64) {
        check_two_link(&mut TwoLinkSleigh::default(), &p, &x, t);
    }

    #[test]
    fn two_link_study_form_equals_model_md(p in two_link_params(), x in two_link_state(), t in 0.0..10.0f64) {
        check_two_link(&mut TwoLinkSleighStudy::default(), &p, &x, t);
    }

    #[test]
    fn chaplygin_sleigh_equals_textbook(
        p in (0.5..2.0f64, 0.01..0.5f64, -1.0..1.0f64, 0.0..0.1f64).prop_map(|(a, b, c, d)| vec![a, b, c, d]),
        x in (-5.0..5.0f64, -5.0..5.0f64).prop_map(|(a, b)| vec![a, b]),
    ) {
        let mut m = ChaplyginSleigh::default();
        m.set_params(&p);
        let mut n = [0.0; 4];
        m.mass_matrix(&x, &mut n);
        let hand: Vec<f64> = reference::chaplygin::mass_matrix(&p, &x).iter().flatten().copied().collect();
        assert_close("N", &n, &hand, TOL);
        let mut g = [0.0; 2];
        m.autonomous_force(&x, &mut g);
        assert_close("g", &g, &reference::chaplygin::g(&p, &x), TOL);
        m.rhs(0.0, &x, &mut g);
        assert_close("rhs", &g, &reference::chaplygin::rhs(&p, &x), TOL);
        assert_close("energy", &[m.energy(&x)], &[reference::chaplygin::energy(&p, &x)], TOL);
        assert_close("power", &[m.power(0.0, &x)], &[reference::chaplygin::power(&p, &x)], TOL);
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let m = TwoLinkSleigh::default();
    for k in 0..200 {
        let delta = -3.2 + 6.4 * k as f64 / 199.0;
        let mut n = [0.0; 16];
        m.mass_matrix(&[0.3, -0.2, 0.1, delta], &mut n);
        for i in 0..4 {
            for j in 0..4 {
                assert_eq!(n[i * 4 + j], n[j * 4 + i]);
            }
        }
        // Cholesky succeeds exactly when N is positive definite.
        let mut l = [0.0f64; 16];
        for i in 0..4 {
            for j in 0..=i {
                let s: f64 = (0..j).map(|k| l[i * 4 + k] * l[j * 4 + k]).sum();
                if i == j {
                    let d = n[i * 4 + i] - s;
                    assert!(d > 0.0, "N not positive definite at delta = {delta}");
                    l[i * 4 + i] = d.sqrt();
                } else {
                    l[i * 4 + j] = (n[i * 4 + j] - s) / l[j * 4 + j];
                }
            }
        }
    }
}
