//! Every mechanics-level check of the spec contract, each with a failing spec in tests/bad and
//! the located message it must produce (file:line:column: what; what to do).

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

#[test]
fn each_bad_spec_gets_its_located_message() {
    let cases = [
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
            "not linear in the velocities",
        ),
        (
            "kinematics_violate_constraint.toml",
            "kinematics_violate_constraint.toml:16:14:",
            "violate constraint `knife_edge`",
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
            "linear in the quasi-velocities",
        ),
    ];
    for (file, location, message) in cases {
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
