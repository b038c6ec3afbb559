//! Newton's method on the stroboscopic map of a nonlinear forced system (a hand-written forced
//! Duffing oscillator): quadratic convergence in the residual history, multiple shooting of a
//! strongly expanding/contracting orbit, and the spread warning.

mod common_periodic;

use common_periodic::{Duffing, Saddle, max_abs_diff, ode};
use sleigh_analysis::periodic::{OrbitOptions, find_orbit, find_orbit_multiple};
use std::f64::consts::PI;

#[test]
fn newton_converges_quadratically() {
    // Small-amplitude orbit of x'' + 0.1 x' + x + x^3 = 0.3 cos(0.5 t), from a rough guess.
    let m = ode(Duffing, &[0.1, 1.0, 1.0, 0.3, 0.5]);
    let mut options = OrbitOptions::default();
    options.newton.residual_tol = 1e-13;
    let orbit = find_orbit(&m, &[0.6, 0.3], &options).unwrap_or_else(|e| panic!("{e}"));
    let h = &orbit.residual_history;
    println!("residual history: {h:?}");
    assert!(h.len() >= 4, "{h:?}");
    // In the quadratic regime each residual is about C times the square of the previous one,
    // with the same modest C all along (here C < 10); checked on the steps above the noise floor.
    let mut checked = 0;
    for w in h.windows(2) {
        if w[0] < 0.05 && w[1] > 1e-12 {
            assert!(w[1] <= 10.0 * w[0] * w[0], "not quadratic: {h:?}");
            checked += 1;
        }
    }
    assert!(checked >= 2, "too few quadratic steps to check: {h:?}");
    // The order estimate log(r_{k+1}) / log(r_k) approaches 2.
    let k = h.iter().position(|r| *r < 1e-3).unwrap_or(0);
    if k + 1 < h.len() && h[k + 1] > 1e-14 {
        let order = h[k + 1].ln() / h[k].ln();
        assert!(order > 1.7, "order {order}: {h:?}");
    }
    assert!(orbit.residual < 1e-12);
    assert!(orbit.floquet.stable);
}

#[test]
fn strongly_expanding_orbit_by_multiple_shooting() {
    // Multipliers exp(+-a T) = exp(+-4 pi) ~ 3e5, 3e-6: spread 8e10.
    let (a, w) = (2.0, 1.0);
    let m = ode(Saddle, &[a, w]);
    let exact = [-a / (a * a + w * w), -w / (a * a + w * w)];
    let multi = find_orbit_multiple(&m, &[0.0, 0.0], 8, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(max_abs_diff(&multi.state0, &exact) < 1e-12, "{:?}", multi.state0);
    let t = 2.0 * PI / w;
    let big = (a * t).exp();
    let moduli = multi.floquet.moduli();
    assert!((moduli[0] / big - 1.0).abs() < 1e-9, "{moduli:?}");
    assert!((moduli[1] * big - 1.0).abs() < 1e-6, "{moduli:?}");
    assert!(multi.floquet.spread > 1e10);
    assert!(
        multi.floquet.warnings.iter().any(|w| w.contains("span a factor")),
        "{:?}",
        multi.floquet.warnings
    );
    assert!(!multi.floquet.stable);
    // Single shooting on the same orbit: the warning is there too.
    match find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default()) {
        Ok(single) => {
            assert!(single.floquet.warnings.iter().any(|w| w.contains("multiple shooting")));
            assert!(max_abs_diff(&single.state0, &exact) < 1e-6);
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}
