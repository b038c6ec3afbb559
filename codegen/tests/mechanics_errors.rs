//! Every mechanics-level check of the spec contract, each with a failing spec in tests/bad and
//! the located message it must produce (file:line:column: what; what to do). That includes the
//! size budget: every way found to blow up the symbolic core has a spec here, which must fail
//! fast.

use codegen::symbolic::budget::work_admitted;
use std::collections::BTreeSet;
use std::path::Path;

fn error_of(file: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad").join(file);
    let source = std::fs::read_to_string(&path).unwrap();
    let spec = model_spec::Spec::parse(file, &source).unwrap_or_else(|d| panic!("{file} must parse: {d}"));
    match codegen::program(&spec) {
        Ok(_) => panic!("{file} must be rejected"),
        Err(d) => d.to_string(),
    }
}

/// The checks of the spec contract: (file, location, message).
const CHECKS: &[(&str, &str, &str)] = &[
    (
        "asymmetric_mass_matrix.toml",
        "asymmetric_mass_matrix.toml:8:30:",
        "not symmetric",
    ),
    (
        "kinetic_not_quadratic.toml",
        "kinetic_not_quadratic.toml:6:12:",
        "not quadratic in the velocities",
    ),
    (
        "nonlinear_constraint.toml",
        "nonlinear_constraint.toml:9:9:",
        "not affine in the velocities",
    ),
    (
        "kinematics_violate_constraint.toml",
        "kinematics_violate_constraint.toml:16:14:",
        "violate constraint `knife_edge`",
    ),
    (
        "rational_kinematics_violate_constraint.toml",
        "rational_kinematics_violate_constraint.toml:17:14:",
        "violate constraint `knife_edge`: W S is not zero in the column of `u` (it is ",
    ),
    (
        "row_constraint_violated.toml",
        "row_constraint_violated.toml:16:14:",
        "violate constraint `knife_edge`: W S is not zero in the column of `w` (it is cos(theta); it is ",
    ),
    (
        "singular_n_with_shapes.toml",
        "singular_n_with_shapes.toml:9:12:",
        "the reduced mass matrix N is singular at the parameter defaults for every shape tried (for example at s = ",
    ),
    (
        "symmetry_broken_by_potential.toml",
        "symmetry_broken_by_potential.toml:7:14:",
        "symmetry is not one",
    ),
    ("singular_n.toml", "singular_n.toml:6:12:", "singular"),
    (
        "shape_not_invertible.toml",
        "shape_not_invertible.toml:8:1:",
        "cannot be solved for the coordinates",
    ),
    (
        "shape_not_linear.toml",
        "shape_not_linear.toml:11:16:",
        "affine function of the coordinates",
    ),
    (
        "rayleigh_not_quadratic.toml",
        "rayleigh_not_quadratic.toml:8:13:",
        "Rayleigh function is not quadratic",
    ),
    (
        "kinematics_not_linear.toml",
        "kinematics_not_linear.toml:9:25:",
        "must be affine in the quasi-velocities",
    ),
    (
        "kinematics_add_a_constraint.toml",
        "kinematics_add_a_constraint.toml:13:14:",
        "the kinematics add a constraint of their own: the constraints allow 2 independent velocities, the kinematics give 1; the velocity x_dot = 0.707107, y_dot = -0.707107",
    ),
    (
        "asymmetric_mass_matrix_in_x.toml",
        "asymmetric_mass_matrix_in_x.toml:9:37:",
        "the mass matrix is not symmetric: entry (2, 1) differs from entry (1, 2) (the difference: it is ",
    ),
    (
        "constraint_squared_velocity.toml",
        "constraint_squared_velocity.toml:12:9:",
        "constraint `squared` is not affine in the velocities (c - sum q_dot dc/dq_dot - c(q_dot = 0): it is ",
    ),
    (
        "drift_violates_constraint.toml",
        "drift_violates_constraint.toml:17:14:",
        "the kinematics violate constraint `belt`: W s + b is not zero",
    ),
    (
        "potential_breaks_symmetry_after_reduction.toml",
        "potential_breaks_symmetry_after_reduction.toml:11:14:",
        "the potential still depends on group coordinate `y` after reduction (its derivative in `y`: it is",
    ),
    (
        "mass_matrix_depends_on_group.toml",
        "mass_matrix_depends_on_group.toml:14:11:",
        "the mass matrix N still depends on group coordinate `y` after reduction",
    ),
    (
        "conservative_force_depends_on_group.toml",
        "conservative_force_depends_on_group.toml:14:11:",
        "the conservative force still depends on group coordinate `y` after reduction",
    ),
    (
        "dissipative_force_depends_on_group.toml",
        "dissipative_force_depends_on_group.toml:15:11:",
        "the dissipative force still depends on group coordinate `y` after reduction",
    ),
    (
        "applied_force_depends_on_group.toml",
        "applied_force_depends_on_group.toml:15:11:",
        "the applied force still depends on group coordinate `y` after reduction",
    ),
    (
        "kinematics_product_of_velocities.toml",
        "kinematics_product_of_velocities.toml:12:25:",
        "the kinematics must be affine in the quasi-velocities",
    ),
    (
        "offset_mass_depends_on_group.toml",
        "offset_mass_depends_on_group.toml:24:11:",
        "the mass matrix N still depends on group coordinate `theta` after reduction (its derivative in `theta`: it is ",
    ),
    (
        "shape_rate_depends_on_group.toml",
        "shape_rate_depends_on_group.toml:16:11:",
        "the rate of shape `x` still depends on group coordinate `y` after reduction",
    ),
    (
        "energy_depends_on_group.toml",
        "energy_depends_on_group.toml:17:11:",
        "the energy still depends on group coordinate `x` after reduction",
    ),
    (
        "time_dependent_force_depends_on_group.toml",
        "time_dependent_force_depends_on_group.toml:17:11:",
        "the time-dependent force still depends on group coordinate `y` after reduction",
    ),
    (
        "knife_edge_without_steering.toml",
        "knife_edge_without_steering.toml:17:14:",
        "the kinematics add a constraint of their own: the constraints allow 2 independent velocities, the kinematics give 1",
    ),
    (
        "dependent_quasi_velocities.toml",
        "dependent_quasi_velocities.toml:12:14:",
        "the quasi-velocities are not independent",
    ),
    (
        "symmetry_broken_by_quadratic_stiffness.toml",
        "symmetry_broken_by_quadratic_stiffness.toml:35:14:",
        "[[symmetry]] `reflection` does not hold: the conservative force g(R xi) != R g(xi) in row `v` (the defect is ",
    ),
    (
        "symmetry_without_time_shift.toml",
        "symmetry_without_time_shift.toml:36:14:",
        "[[symmetry]] `reflection` does not hold: the forcing f(t, R xi) != R f(t, xi) in row `v` (the defect is ",
    ),
];

/// A rejected blow-up does at most this many operations' worth of work at the work limit.
const WORK_LIMIT: u64 = 10;

/// The specs that exceed the size budget: (file, location, message).
#[rustfmt::skip]
const TOO_LARGE: &[(&str, &str, &str)] = &[
    ("power_of_sum.toml", "power_of_sum.toml:9:16:", "expression too large: it would take more than 1000000 steps of term arithmetic to expand"),
    ("power_of_long_sum.toml", "power_of_long_sum.toml:14:14:", "expression too large: it would take more than"),
    ("power_of_kernel.toml", "power_of_kernel.toml:8:14:", "expression too large: it would take more than"),
    ("nested_sin.toml", "nested_sin.toml:8:14:", "expression too large: the derivatives of this potential would grow beyond the size limit of 1000000"),
    ("nested_sin_second_derivative.toml", "nested_sin_second_derivative.toml:8:14:", "expression too large: the second derivatives of this potential would"),
    ("nested_tan.toml", "nested_tan.toml:8:14:", "expression too large: the second derivatives of this potential would"),
    ("nested_sin_force.toml", "nested_sin_force.toml:10:6:", "expression too large: the derivatives of this force would"),
    ("nested_sin_kinematics.toml", "nested_sin_kinematics.toml:11:25:", "expression too large: the second derivatives of this kinematics entry would"),
    ("doubling_definitions.toml", "doubling_definitions.toml:23:8:", "expression too large: it would grow beyond the size limit of 1000000"),
    ("squaring_definitions.toml", "squaring_definitions.toml:14:7:", "expression too large: it would take more than"),
    ("deep_definitions.toml", "deep_definitions.toml:70:8:", "expression too large: it would nest functions and powers more than 64 deep"),
    ("huge_constant_power.toml", "huge_constant_power.toml:8:16:", "expression too large: it would need an exact number of more than 4096 bits"),
    ("huge_number_product.toml", "huge_number_product.toml:8:22:", "expression too large: it would need an exact number of more than 4096 bits"),
];

#[test]
fn each_bad_spec_gets_its_located_message() {
    for &(file, location, message) in CHECKS.iter().chain(TOO_LARGE) {
        let e = error_of(file);
        assert!(
            e.starts_with(location),
            "{file}: expected location {location}, got: {e}"
        );
        assert!(e.contains(message), "{file}: expected `{message}`, got: {e}");
        assert!(e.contains("; "), "{file}: the message must say what to do: {e}");
        assert!(!e.contains('\n'), "{file}: one line expected: {e}");
    }
}

/// Each blow-up is stopped quickly: before the budget, the slowest of these ran for 21 s or
/// until memory ran out. Measured in the work the budget admits (term arithmetic, the units of
/// `Budget::max_work`), not in seconds, so that a loaded machine cannot fail it: each is rejected
/// within a few operations at the work limit (one such operation takes 0.2 to 0.4 s), and the
/// whole two-link sleigh, derived for comparison, needs far less than one.
#[test]
fn each_blow_up_fails_fast() {
    let max_work = codegen::symbolic::budget::Budget::DEFAULT.max_work;
    let work_of = |f: &dyn Fn()| {
        let before = work_admitted();
        f();
        work_admitted() - before
    };
    let sleigh = work_of(&|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/two_link_sleigh.toml");
        let spec = model_spec::Spec::from_path(&path).unwrap();
        codegen::program(&spec).unwrap();
    });
    assert!(sleigh > 0 && sleigh < max_work, "the two-link sleigh: work {sleigh}");
    for &(file, _, _) in TOO_LARGE {
        let e = std::cell::RefCell::new(String::new());
        let work = work_of(&|| *e.borrow_mut() = error_of(file));
        let e = e.into_inner();
        assert!(e.contains("expression too large"), "{file}: {e}");
        assert!(
            work <= WORK_LIMIT * max_work,
            "{file}: rejected only after work {work} ({}x the limit of one operation)",
            work / max_work
        );
    }
}

/// The lists above cover the corpus: a new bad spec must come with its expected message.
#[test]
fn every_bad_spec_is_listed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad");
    let on_disk: BTreeSet<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".toml"))
        .collect();
    let listed: BTreeSet<String> = CHECKS.iter().chain(TOO_LARGE).map(|c| c.0.to_string()).collect();
    assert_eq!(listed, on_disk);
}
