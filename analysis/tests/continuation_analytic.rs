//! The continuation engine on problems with analytic answers: folds of `x^3 - x - lambda`, of
//! `x^2 + lambda`, the whole circle `x^2 + lambda^2 = 1`, the pitchfork `x (lambda - x^2)`, a
//! user test function, and the end reasons (range end, step underflow, maximum points).

use sleigh_analysis::continuation::{
    Branch, ContinuationOptions, ContinuationProblem, Direction, EndReason, ProblemError, SpecialKind, continue_branch,
    fold_borders, fold_test,
};

/// `H(x, lambda) = f(x) - lambda` or any scalar equation given by closures.
struct Scalar<F: FnMut(f64, f64) -> (f64, f64, f64)> {
    f: F,
    evaluations: usize,
}

impl<F: FnMut(f64, f64) -> (f64, f64, f64)> ContinuationProblem for Scalar<F> {
    fn dim(&self) -> usize {
        2
    }
    fn param_index(&self) -> usize {
        1
    }
    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], j: &mut [f64]) -> Result<(), ProblemError> {
        self.evaluations += 1;
        let (v, dx, dl) = (self.f)(y[0], y[1]);
        h[0] = v;
        j[0] = dx;
        j[1] = dl;
        Ok(())
    }
}

fn cubic() -> Scalar<impl FnMut(f64, f64) -> (f64, f64, f64)> {
    Scalar {
        f: |x, l| (x * x * x - x - l, 3.0 * x * x - 1.0, -1.0),
        evaluations: 0,
    }
}

fn run<P: ContinuationProblem>(p: &mut P, y0: &[f64], o: &ContinuationOptions) -> Branch {
    continue_branch(p, y0, o).unwrap_or_else(|e| panic!("{e}"))
}

fn folds(b: &Branch) -> Vec<(f64, f64)> {
    b.special(&SpecialKind::LP).map(|s| (s.y[0], s.param)).collect()
}

#[test]
fn the_observer_is_told_every_accepted_point_and_special_point() {
    use sleigh_analysis::continuation::{Observer, RunEvent};
    use std::sync::Arc;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let (points, specials) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
    let (p2, s2) = (points.clone(), specials.clone());
    let mut options = ContinuationOptions::default().with_range(-2.0, 2.0);
    options.observer = Observer::new(move |event| {
        let count = if event == RunEvent::Point { &p2 } else { &s2 };
        count.fetch_add(1, Ordering::Relaxed);
    });
    let branch = run(&mut cubic(), &[0.0, 0.0], &options);
    // Every point but the start, which no step accepted; every special point but the ends.
    assert_eq!(points.load(Ordering::Relaxed), branch.points.len() - 1);
    let located = branch
        .special_points
        .iter()
        .filter(|s| s.kind != SpecialKind::EP)
        .count();
    assert_eq!((specials.load(Ordering::Relaxed), located), (2, 2));
    // The observer changes nothing of the run.
    let plain = run(
        &mut cubic(),
        &[0.0, 0.0],
        &ContinuationOptions::default().with_range(-2.0, 2.0),
    );
    assert_eq!(folds(&plain), folds(&branch));
    assert_eq!(plain.points.len(), branch.points.len());
}

#[test]
fn cubic_has_two_folds_located_to_1e12() {
    let mut p = cubic();
    let branch = run(
        &mut p,
        &[0.0, 0.0],
        &ContinuationOptions::default().with_range(-2.0, 2.0),
    );
    let lp = 2.0 / (3.0 * 3f64.sqrt());
    let xf = 1.0 / 3f64.sqrt();
    let f = folds(&branch);
    eprintln!("folds {f:?}");
    assert_eq!(f.len(), 2);
    // From x = 0 forward (lambda increasing: x decreasing) the fold at x = -1/sqrt(3),
    // lambda = +2/(3 sqrt 3); backward the other.
    for (x, l) in &f {
        let want = if *x < 0.0 { (-xf, lp) } else { (xf, -lp) };
        assert!((l - want.1).abs() < 1e-12, "fold parameter {l} vs {}", want.1);
        assert!((x - want.0).abs() < 1e-7, "fold state {x} vs {}", want.0);
    }
    for s in branch.special(&SpecialKind::LP) {
        assert!(s.converged);
        assert!(s.residual < 1e-13, "{}", s.residual);
        assert!(s.test_value.abs() < 1e-12, "{}", s.test_value);
        assert!(s.tangent[1].abs() < 1e-6, "fold tangent {:?}", s.tangent);
    }
    // Both sides end on the range with a point exactly on the bound.
    assert_eq!(branch.ends.len(), 2);
    for end in &branch.ends {
        assert!(matches!(end.reason, EndReason::RangeEnd { .. }), "{:?}", end.reason);
    }
    let first = &branch.points[0];
    let last = &branch.points[branch.points.len() - 1];
    assert!((first.param.abs() - 2.0).abs() < 1e-15 && (last.param.abs() - 2.0).abs() < 1e-15);
    assert!(first.residual < 1e-12 && last.residual < 1e-12);
    // Parameter strictly inside the range elsewhere, EP at both ends.
    assert_eq!(branch.special(&SpecialKind::EP).count(), 2);
    assert!(branch.points.iter().all(|p| p.param.abs() <= 2.0));
    // Arclength increases monotonically along the output.
    assert!(branch.points.windows(2).all(|w| w[1].arclength > w[0].arclength));
}

#[test]
fn fold_without_refinement_is_still_accurate_in_the_parameter() {
    let mut p = cubic();
    let mut o = ContinuationOptions::default().with_range(-2.0, 2.0);
    o.refine_folds = false;
    let branch = run(&mut p, &[0.0, 0.0], &o);
    let lp = 2.0 / (3.0 * 3f64.sqrt());
    for (_, l) in folds(&branch) {
        assert!((l.abs() - lp).abs() < 1e-13, "{l}");
    }
}

#[test]
fn quadratic_fold_met_from_both_sides() {
    // x^2 + lambda = 0: a single fold at (0, 0). Start on each side of it; each run crosses it.
    let lam = -1.0;
    let mut located = vec![];
    for x0 in [1.0, -1.0] {
        for direction in [Direction::Forward, Direction::Backward] {
            let mut p = Scalar {
                f: |x, l| (x * x + l, 2.0 * x, 1.0),
                evaluations: 0,
            };
            let o = ContinuationOptions::default()
                .with_range(-2.0, 2.0)
                .with_direction(direction);
            let branch = run(&mut p, &[x0, lam], &o);
            let f = folds(&branch);
            // Forward = lambda increasing from -1: reaches the fold; backward goes to -2.
            if direction == Direction::Forward {
                assert_eq!(f.len(), 1, "x0 {x0}: {f:?}");
                located.push(f[0]);
            } else {
                assert!(f.is_empty());
            }
        }
    }
    for (x, l) in &located {
        assert!(l.abs() < 1e-15 && x.abs() < 1e-7, "({x}, {l})");
    }
    // Both directions from a start at the fold itself.
    let mut p = Scalar {
        f: |x, l| (x * x + l, 2.0 * x, 1.0),
        evaluations: 0,
    };
    let branch = run(
        &mut p,
        &[0.0, 0.0],
        &ContinuationOptions::default().with_range(-1.0, 1.0),
    );
    assert_eq!(branch.ends.len(), 2);
    let xs: Vec<f64> = [branch.points[0].y[0], branch.points[branch.points.len() - 1].y[0]].to_vec();
    assert!((xs[0] * xs[1] + 1.0).abs() < 1e-12, "ends at x = +-1: {xs:?}");
}

#[test]
fn circle_followed_all_the_way_around() {
    let mut p = Scalar {
        f: |x, l| (x * x + l * l - 1.0, 2.0 * x, 2.0 * l),
        evaluations: 0,
    };
    let branch = run(&mut p, &[1.0, 0.0], &ContinuationOptions::default());
    assert_eq!(branch.ends.len(), 1, "a closed loop needs no backward run");
    assert_eq!(branch.ends[0].reason, EndReason::ClosedLoop);
    let f = folds(&branch);
    assert_eq!(f.len(), 2, "{f:?}");
    let mut params: Vec<f64> = f.iter().map(|v| v.1).collect();
    params.sort_by(f64::total_cmp);
    assert!(
        (params[0] + 1.0).abs() < 1e-14 && (params[1] - 1.0).abs() < 1e-14,
        "{params:?}"
    );
    // The total arclength is the circumference, to the chord error of the last step.
    let s = branch.points[branch.points.len() - 1].arclength;
    assert!(
        s > 2.0 * std::f64::consts::PI - 0.2 && s < 2.0 * std::f64::consts::PI + 0.2,
        "{s}"
    );
    // Every point on the circle.
    for pt in &branch.points {
        assert!((pt.y[0].hypot(pt.y[1]) - 1.0).abs() < 1e-12, "{pt:?}");
    }
    // No spurious branch points on a regular curve.
    assert_eq!(branch.special(&SpecialKind::BP).count(), 0);
}

#[test]
fn pitchfork_branch_point_at_zero() {
    // x (lambda - x^2) = 0 along the trivial branch x = 0 from lambda = -1.
    let mut p = Scalar {
        f: |x, l| (x * (l - x * x), l - 3.0 * x * x, x),
        evaluations: 0,
    };
    let branch = run(
        &mut p,
        &[0.0, -1.0],
        &ContinuationOptions::default().with_range(-1.0, 1.0),
    );
    let bps: Vec<_> = branch.special(&SpecialKind::BP).collect();
    assert_eq!(bps.len(), 1);
    assert!(bps[0].param.abs() < 1e-10, "{}", bps[0].param);
    assert!(bps[0].y[0].abs() < 1e-12);
    assert_eq!(branch.special(&SpecialKind::LP).count(), 0);
    // A perturbed trivial branch (x (lambda - x^2) + 1e-3 lambda-independent imperfection is not
    // a branch point); the plain one in two unknowns: x^2 - lambda^2 = 0 (two crossing lines).
    let mut p = Scalar {
        f: |x, l| (x * x - l * l, 2.0 * x, -2.0 * l),
        evaluations: 0,
    };
    let branch = run(
        &mut p,
        &[-0.5, -0.5],
        &ContinuationOptions::default().with_range(-1.0, 1.0),
    );
    let bps: Vec<_> = branch.special(&SpecialKind::BP).collect();
    assert_eq!(bps.len(), 1, "{:?}", branch.special_points);
    assert!(bps[0].param.abs() < 1e-10 && bps[0].y[0].abs() < 1e-10);
}

/// A two-equation problem with a user test function: the circle in the plane z = lambda / 2,
/// `x^2 + lambda^2 = 1, z - lambda / 2 = 0`, test "UZ" = x - 0.5.
struct Circle3;

impl ContinuationProblem for Circle3 {
    fn dim(&self) -> usize {
        3
    }
    fn param_index(&self) -> usize {
        2
    }
    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], j: &mut [f64]) -> Result<(), ProblemError> {
        let (x, z, l) = (y[0], y[1], y[2]);
        h[0] = x * x + l * l - 1.0;
        h[1] = z - 0.5 * l;
        j.copy_from_slice(&[2.0 * x, 0.0, 2.0 * l, 0.0, 1.0, -0.5]);
        Ok(())
    }
    fn test_function_names(&self) -> Vec<String> {
        vec!["UZ".into()]
    }
    fn test_functions(&mut self, y: &[f64], _t: &[f64]) -> Result<Vec<f64>, ProblemError> {
        Ok(vec![y[0] - 0.5])
    }
}

#[test]
fn user_test_function_and_fold_test_function() {
    let branch = run(&mut Circle3, &[1.0, 0.0, 0.0], &ContinuationOptions::default());
    let uz: Vec<_> = branch.special(&SpecialKind::User("UZ".into())).collect();
    assert_eq!(uz.len(), 2);
    for s in &uz {
        assert!((s.y[0] - 0.5).abs() < 1e-12);
        assert!((s.param.abs() - 0.75f64.sqrt()).abs() < 1e-12);
    }
    let lps: Vec<_> = branch.special(&SpecialKind::LP).collect();
    assert_eq!(lps.len(), 2);
    for s in &lps {
        assert!((s.param.abs() - 1.0).abs() < 1e-14);
        // The minimally augmented test at the located fold.
        let mut h = [0.0; 2];
        let mut j = [0.0; 6];
        Circle3
            .residual_and_jacobian(&s.y, &mut h, &mut j)
            .unwrap_or_else(|e| panic!("{e}"));
        let borders = fold_borders(&j, &s.tangent, 2).unwrap_or_else(|e| panic!("{e}"));
        let t = fold_test(&j, 3, 2, &borders).unwrap_or_else(|e| panic!("{e}"));
        assert!(t.g.abs() < 1e-14, "{}", t.g);
    }
}

#[test]
fn end_reasons_are_reported() {
    // Max points.
    let mut p = cubic();
    let b = run(
        &mut p,
        &[0.0, 0.0],
        &ContinuationOptions::default()
            .with_max_points(5)
            .with_direction(Direction::Forward),
    );
    assert_eq!(b.ends[0].reason, EndReason::MaxPoints { points: 5 });
    assert_eq!(b.points.len(), 6);
    // Step underflow: H fails (a problem error) beyond lambda = 0.5 on x = lambda.
    struct Wall;
    impl ContinuationProblem for Wall {
        fn dim(&self) -> usize {
            2
        }
        fn param_index(&self) -> usize {
            1
        }
        fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], j: &mut [f64]) -> Result<(), ProblemError> {
            if y[1] > 0.5 {
                return Err(ProblemError::new("outside the domain"));
            }
            h[0] = y[0] - y[1];
            j[0] = 1.0;
            j[1] = -1.0;
            Ok(())
        }
    }
    let b = run(
        &mut Wall,
        &[0.0, 0.0],
        &ContinuationOptions::default().with_direction(Direction::Forward),
    );
    match &b.ends[0].reason {
        EndReason::StepUnderflow { last_failure, .. } => assert!(last_failure.contains("outside the domain")),
        other => panic!("{other:?}"),
    }
    let last = &b.points[b.points.len() - 1];
    assert!(last.param <= 0.5 && last.param > 0.5 - 1e-6, "{}", last.param);
    let ep: Vec<_> = b.special(&SpecialKind::EP).collect();
    assert!(
        ep.iter()
            .any(|e| e.note.as_deref().is_some_and(|n| n.contains("step size underflow")))
    );
    // Invalid input is an error, not a panic.
    assert!(continue_branch(&mut Wall, &[0.0], &ContinuationOptions::default()).is_err());
    assert!(continue_branch(&mut Wall, &[f64::NAN, 0.0], &ContinuationOptions::default()).is_err());
    assert!(
        continue_branch(
            &mut Wall,
            &[0.0, 3.0],
            &ContinuationOptions::default().with_range(-1.0, 1.0)
        )
        .is_err()
    );
    assert!(
        continue_branch(
            &mut Wall,
            &[0.0, 0.0],
            &ContinuationOptions::default().with_steps(1.0, 2.0, 0.5)
        )
        .is_err()
    );
}

#[test]
fn curvature_predictor_misses_the_circle_by_third_order() {
    use sleigh_analysis::continuation::predictor::{curvature, predict};
    // On the unit circle, the Euler predictor from angle 0 misses by sqrt(1 + ds^2) - 1 ~
    // ds^2 / 2; with the curvature from the tangent one step `h` back the miss is
    // O(ds^2 h + ds^3): halving both steps divides it by about 8.
    let on_circle = |a: f64| [a.cos(), a.sin()];
    let tangent = |a: f64| [-a.sin(), a.cos()];
    let miss = |y: &[f64]| (y[0].hypot(y[1]) - 1.0).abs();
    let mut previous: Option<(f64, f64)> = None;
    for ds in [0.2, 0.1, 0.05, 0.025] {
        let h = ds;
        let kappa = curvature(&tangent(-h), &tangent(0.0), h).expect("a curvature estimate");
        let bent = miss(&predict(&on_circle(0.0), &tangent(0.0), Some(&kappa), ds));
        let euler = miss(&predict(&on_circle(0.0), &tangent(0.0), None, ds));
        assert!((euler - (1.0 + ds * ds).sqrt() + 1.0).abs() < 1e-15);
        assert!(bent < 0.1 * euler, "ds {ds}: {bent:e} vs Euler {euler:e}");
        if let Some((b0, e0)) = previous {
            let (order_bent, order_euler) = ((b0 / bent).log2(), (e0 / euler).log2());
            assert!(order_bent > 2.8, "ds {ds}: bent predictor order {order_bent}");
            assert!((order_euler - 2.0).abs() < 0.05, "ds {ds}: Euler order {order_euler}");
        }
        previous = Some((bent, euler));
    }
    assert!(curvature(&[1.0, 0.0], &[0.0, 1.0], 0.0).is_none());
}
