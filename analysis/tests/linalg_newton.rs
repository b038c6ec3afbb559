//! Dense linear algebra wrappers and Newton's method: algebraic identities on random inputs
//! (proptest) and the failure reports.

use proptest::prelude::*;
use sleigh_analysis::linalg::francis::eigenvalues_small;
use sleigh_analysis::linalg::{Lu, c64, eigen, eigenvalues, kernel_of_wide, null_space_of_row};
use sleigh_analysis::newton::{NewtonFailure, NewtonOptions, illinois, solve};

fn matrix(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.0..1.0f64, n * n)
}

/// Determinant by cofactor-free elimination, for reference.
fn det(a: &[f64], n: usize) -> f64 {
    let mut m = a.to_vec();
    let mut d = 1.0;
    for k in 0..n {
        let p = (k..n).fold(k, |b, i| if m[i * n + k].abs() > m[b * n + k].abs() { i } else { b });
        if m[p * n + k] == 0.0 {
            return 0.0;
        }
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            d = -d;
        }
        d *= m[k * n + k];
        for i in k + 1..n {
            let l = m[i * n + k] / m[k * n + k];
            for j in k..n {
                m[i * n + j] -= l * m[k * n + j];
            }
        }
    }
    d
}

/// Largest distance from an eigenvalue of `a` to the nearest unmatched one of `b` (equal
/// lengths), matching greedily.
fn spectrum_distance(a: &[c64], b: &[c64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut used = vec![false; b.len()];
    let mut worst: f64 = 0.0;
    for x in a {
        let (j, d) = b
            .iter()
            .enumerate()
            .filter(|(j, _)| !used[*j])
            .map(|(j, y)| (j, (x - y).norm()))
            .fold((usize::MAX, f64::INFINITY), |m, c| if c.1 < m.1 { c } else { m });
        used[j] = true;
        worst = worst.max(d);
    }
    worst
}

fn small(a: &[f64], n: usize) -> Vec<c64> {
    eigenvalues_small(a, n).unwrap_or_else(|| panic!("no convergence for {a:?}"))
}

proptest! {
    #[test]
    fn francis_eigenvalues_agree_with_faer(n in 1usize..13, seed in matrix(12), scale in -6i32..7) {
        // Random matrices of every handled size and of norms 1e-6 to 1e6, against faer's
        // eigen decomposition (a different implementation of the Schur form).
        let s = 10f64.powi(scale);
        let a: Vec<f64> = seed[..n * n].iter().map(|v| v * s).collect();
        let ours = small(&a, n);
        let faer = eigen(&a, n).unwrap_or_else(|e| panic!("{e}")).values;
        let norm = a.iter().map(|v| v.abs()).fold(0.0, f64::max) * n as f64;
        prop_assert!(spectrum_distance(&ours, &faer) <= 1e-9 * norm, "{ours:?} vs {faer:?}");
        // Conjugate pairs are exact pairs; sum and product are the trace and determinant.
        for x in &ours {
            prop_assert!(x.im == 0.0 || ours.iter().any(|y| y.re == x.re && y.im == -x.im), "{ours:?}");
        }
        let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
        let sum: f64 = ours.iter().map(|x| x.re).sum();
        prop_assert!((sum - trace).abs() <= 1e-12 * norm, "{sum} vs trace {trace}");
        let (mut pr, mut pi) = (1.0, 0.0);
        for x in &ours {
            (pr, pi) = (pr * x.re - pi * x.im, pr * x.im + pi * x.re);
        }
        let d = det(&a, n);
        prop_assert!((pr - d).abs() <= 1e-10 * norm.powi(n as i32) && pi.abs() <= 1e-10 * norm.powi(n as i32), "{pr} vs det {d}");
    }
}

#[test]
fn francis_eigenvalues_of_structured_matrices() {
    // Already triangular (every subdiagonal zero), the zero matrix, a rotation generator.
    let tri = [3.0, 1.0, 4.0, 0.0, -2.0, 5.0, 0.0, 0.0, 7.0];
    let mut values = small(&tri, 3);
    values.sort_by(|a, b| a.re.total_cmp(&b.re));
    assert_eq!(
        values,
        vec![c64::new(-2.0, 0.0), c64::new(3.0, 0.0), c64::new(7.0, 0.0)]
    );
    assert!(small(&[0.0; 16], 4).iter().all(|v| *v == c64::ZERO));
    let rot = [0.0, -2.0, 2.0, 0.0];
    assert_eq!(small(&rot, 2), vec![c64::new(0.0, 2.0), c64::new(0.0, -2.0)]);
    // The companion matrix of (x - 1)(x - 2)(x - 3)(x + 4)(x^2 + 1), whose roots are known.
    let roots =
        [(1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (-4.0, 0.0), (0.0, 1.0), (0.0, -1.0)].map(|(re, im)| c64::new(re, im));
    // Coefficients of prod (x - r) from the roots, highest first.
    let mut coeffs = vec![c64::ONE];
    for r in roots {
        let mut next = vec![c64::ZERO; coeffs.len() + 1];
        for (i, &c) in coeffs.iter().enumerate() {
            next[i] += c;
            next[i + 1] -= c * r;
        }
        coeffs = next;
    }
    let n = 6;
    let mut companion = vec![0.0; n * n];
    for j in 0..n {
        companion[j] = -coeffs[j + 1].re;
    }
    for i in 1..n {
        companion[i * n + i - 1] = 1.0;
    }
    let got = small(&companion, n);
    assert!(spectrum_distance(&got, &roots) < 1e-12, "{got:?}");
    // A defective eigenvalue (Jordan block of size 4 at 2): the computed ones lie within
    // eps^(1/4) of it, and their sum is the trace.
    let mut jordan = [0.0; 16];
    for i in 0..4 {
        jordan[i * 4 + i] = 2.0;
        if i < 3 {
            jordan[i * 4 + i + 1] = 1.0;
        }
    }
    let got = small(&jordan, 4);
    assert!(got.iter().all(|v| (v.re - 2.0).hypot(v.im) < 1e-3), "{got:?}");
    assert!((got.iter().map(|v| v.re).sum::<f64>() - 8.0).abs() < 1e-12);
    // Multipliers of a strongly contracting orbit (1, 0.3, 1e-4, 5e-8) in a rotated basis: the
    // small ones come out to an absolute accuracy of eps times the largest.
    let q = {
        // An orthogonal matrix: the reflector I - 2 w w^T / |w|^2.
        let w = [1.0, -2.0, 0.5, 3.0];
        let ww: f64 = w.iter().map(|x| x * x).sum();
        let mut q = [0.0; 16];
        for i in 0..4 {
            for j in 0..4 {
                q[i * 4 + j] = f64::from(u8::from(i == j)) - 2.0 * w[i] * w[j] / ww;
            }
        }
        q
    };
    let d = [1.0, 0.3, 1e-4, 5e-8];
    let mut m = [0.0; 16];
    for i in 0..4 {
        for j in 0..4 {
            m[i * 4 + j] = (0..4).map(|k| q[i * 4 + k] * d[k] * q[j * 4 + k]).sum();
        }
    }
    let got = small(&m, 4);
    let want: Vec<c64> = d.iter().map(|&x| c64::from(x)).collect();
    assert!(spectrum_distance(&got, &want) < 1e-15, "{got:?}");
    assert!(
        eigenvalues_small(&[0.0; 169], 13).is_none(),
        "beyond the size it handles"
    );
}

proptest! {
    #[test]
    fn lu_solves_and_knows_its_determinant(n in 1usize..9, seed in matrix(8), b in prop::collection::vec(-1.0..1.0f64, 8)) {
        // Diagonally shifted to keep the matrix regular.
        let mut a: Vec<f64> = seed[..n * n].to_vec();
        for i in 0..n {
            a[i * n + i] += 3.0;
        }
        let lu = Lu::factor(&a, n).unwrap_or_else(|e| panic!("{e}"));
        let mut x = b[..n].to_vec();
        lu.solve(&mut x).unwrap_or_else(|e| panic!("{e}"));
        for i in 0..n {
            let r: f64 = (0..n).map(|j| a[i * n + j] * x[j]).sum::<f64>() - b[i];
            prop_assert!(r.abs() < 1e-12);
        }
        let mut y = b[..n].to_vec();
        lu.solve_transpose(&mut y).unwrap_or_else(|e| panic!("{e}"));
        for i in 0..n {
            let r: f64 = (0..n).map(|j| a[j * n + i] * y[j]).sum::<f64>() - b[i];
            prop_assert!(r.abs() < 1e-12);
        }
        let d = det(&a, n);
        prop_assert_eq!(lu.det_sign(), d.signum());
        prop_assert!((lu.log_abs_det() - d.abs().ln()).abs() < 1e-10);
        prop_assert!(lu.rcond() > 0.0 && lu.rcond() <= 1.0 + 1e-12);
    }

    #[test]
    fn eigenvalues_sum_to_trace_and_multiply_to_determinant(n in 1usize..9, seed in matrix(8)) {
        let a: Vec<f64> = seed[..n * n].to_vec();
        let ev = eigenvalues(&a, n).unwrap_or_else(|e| panic!("{e}"));
        prop_assert_eq!(ev.len(), n);
        let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
        let sum_re: f64 = ev.iter().map(|v| v.re).sum();
        let sum_im: f64 = ev.iter().map(|v| v.im).sum();
        prop_assert!((sum_re - trace).abs() < 1e-10 && sum_im.abs() < 1e-10);
        let (mut pr, mut pi) = (1.0, 0.0);
        for l in &ev {
            let r = pr * l.re - pi * l.im;
            pi = pr * l.im + pi * l.re;
            pr = r;
        }
        prop_assert!((pr - det(&a, n)).abs() < 1e-9 && pi.abs() < 1e-9);
        // Sorted: decreasing real part, then decreasing imaginary part.
        for w in ev.windows(2) {
            prop_assert!(w[0].re > w[1].re || (w[0].re == w[1].re && w[0].im >= w[1].im));
        }
        // Eigenvectors satisfy A v = lambda v.
        let d = eigen(&a, n).unwrap_or_else(|e| panic!("{e}"));
        for (l, v) in d.values.iter().zip(&d.vectors) {
            for i in 0..n {
                let re: f64 = (0..n).map(|j| a[i * n + j] * v[j].re).sum::<f64>() - (l.re * v[i].re - l.im * v[i].im);
                let im: f64 = (0..n).map(|j| a[i * n + j] * v[j].im).sum::<f64>() - (l.re * v[i].im + l.im * v[i].re);
                prop_assert!(re.abs() < 1e-9 && im.abs() < 1e-9);
            }
        }
    }

    #[test]
    fn householder_complement_is_orthonormal(v in prop::collection::vec(-10.0..10.0f64, 1..12)) {
        prop_assume!(v.iter().any(|x| x.abs() > 1e-3));
        let n = v.len();
        let rc = null_space_of_row(&v).unwrap_or_else(|e| panic!("{e}"));
        let k = n - 1;
        let vn = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for a in 0..k {
            let dv: f64 = (0..n).map(|i| rc.basis[i * k + a] * v[i]).sum();
            prop_assert!(dv.abs() < 1e-13 * vn);
            for b in 0..k {
                let d: f64 = (0..n).map(|i| rc.basis[i * k + a] * rc.basis[i * k + b]).sum();
                let delta = if a == b { 1.0 } else { 0.0 };
                prop_assert!((d - delta).abs() < 1e-14);
            }
        }
        let nd: f64 = rc.normal.iter().zip(&v).map(|(a, b)| a * b).sum();
        prop_assert!((nd - vn).abs() < 1e-13 * vn);
    }

    #[test]
    fn kernel_of_wide_matrices(m in 1usize..8, seed in prop::collection::vec(-1.0..1.0f64, 72)) {
        let a = &seed[..m * (m + 1)];
        let (k, _) = kernel_of_wide(a, m, m + 1).unwrap_or_else(|e| panic!("{e}"));
        for r in 0..m {
            let d: f64 = (0..=m).map(|j| a[r * (m + 1) + j] * k[0][j]).sum();
            prop_assert!(d.abs() < 1e-13);
        }
    }
}

#[test]
fn condition_estimate_of_hilbert_matrices() {
    // cond_1 of the Hilbert matrix of order 6 is 2.907e7 (Higham, Accuracy and Stability, 2002).
    let n = 6;
    let a: Vec<f64> = (0..n * n).map(|k| 1.0 / ((k / n + k % n + 1) as f64)).collect();
    let lu = Lu::factor(&a, n).unwrap_or_else(|e| panic!("{e}"));
    let cond = 1.0 / lu.rcond();
    assert!(cond > 2.9e7 / 3.0 && cond < 2.91e7 * 1.01, "{cond:e}");
    assert!(!lu.is_singular());
    // A rank-one matrix is refused.
    let r: Vec<f64> = (0..16).map(|k| ((k / 4 + 1) * (k % 4 + 1)) as f64).collect();
    let lu = Lu::factor(&r, 4).unwrap_or_else(|e| panic!("{e}"));
    assert!(lu.is_singular());
    let mut b = [1.0; 4];
    assert!(lu.solve(&mut b).is_err_and(|e| e.to_string().contains("singular")));
}

#[test]
fn newton_reports_history_and_failures() {
    // x^2 - 2: quadratic convergence from 1.
    let f = |x: &[f64], f: &mut [f64], j: Option<&mut [f64]>| -> Result<(), String> {
        f[0] = x[0] * x[0] - 2.0;
        if let Some(j) = j {
            j[0] = 2.0 * x[0];
        }
        Ok(())
    };
    let s = solve(f, &[1.0], &NewtonOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(s.residual_norm <= 1e-10 && (s.x[0] - 2f64.sqrt()).abs() < 1e-10);
    // With no residual tolerance the step criterion ends it, at rounding level.
    let s = solve(f, &[1.0], &NewtonOptions::default().with_residual_tol(0.0)).unwrap_or_else(|e| panic!("{e}"));
    assert!((s.x[0] - 2f64.sqrt()).abs() <= 2.0 * f64::EPSILON, "{}", s.x[0]);
    assert_eq!(s.history.len(), s.iterations + 1);
    // The ratio |F_k+1| / |F_k|^2 stays bounded (quadratic convergence).
    for w in s.history.windows(2) {
        if w[1] > 1e-14 {
            assert!(w[1] / (w[0] * w[0]) < 1.0, "{:?}", s.history);
        }
    }

    // Iteration limit: the failure keeps the last iterate and the history.
    let e = solve(f, &[100.0], &NewtonOptions::default().with_max_iterations(3)).err();
    let e = e.unwrap_or_else(|| panic!("expected a failure"));
    assert!(matches!(e.failure, NewtonFailure::MaxIterations { iterations: 3, .. }));
    assert_eq!(e.history.len(), 4);
    assert!(e.x[0] < 100.0 && e.x[0] > 1.0);
    assert!(e.to_string().contains("no convergence in 3 iterations"));

    // No decrease: x^2 + 1 from x = 0.5 reaches the minimum of |F| at 0, which is no root.
    let g = |x: &[f64], f: &mut [f64], j: Option<&mut [f64]>| -> Result<(), String> {
        f[0] = x[0] * x[0] + 1.0;
        if let Some(j) = j {
            j[0] = 2.0 * x[0];
        }
        Ok(())
    };
    let e = solve(g, &[0.5], &NewtonOptions::default())
        .err()
        .unwrap_or_else(|| panic!("expected a failure"));
    assert!(
        matches!(
            e.failure,
            NewtonFailure::NoDecrease { .. } | NewtonFailure::SingularJacobian { .. }
        ),
        "{:?}",
        e.failure
    );
    assert!(!e.to_string().is_empty());

    // An evaluation error and invalid input.
    let h = |x: &[f64], f: &mut [f64], _j: Option<&mut [f64]>| -> Result<(), String> {
        if x[0] < 0.0 {
            return Err("negative argument".into());
        }
        f[0] = x[0].sqrt() - 3.0;
        Ok(())
    };
    let e = solve(h, &[-1.0], &NewtonOptions::default())
        .err()
        .unwrap_or_else(|| panic!("expected a failure"));
    assert!(matches!(e.failure, NewtonFailure::Evaluation { iteration: 0, .. }));
    assert!(e.to_string().contains("negative argument"));
    assert!(solve(h, &[], &NewtonOptions::default()).is_err());
    assert!(solve(h, &[f64::NAN], &NewtonOptions::default()).is_err());

    // The bracketing root finder.
    let r = illinois(
        |s| Ok::<_, String>((s.cos() - s, ())),
        0.0,
        1.0,
        1.0,
        1f64.cos() - 1.0,
        1e-15,
        100,
    );
    assert!(r.converged && (r.s - 0.739_085_133_215_160_6).abs() < 1e-15);
}
