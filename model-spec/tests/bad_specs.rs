//! The corpus of bad specs in tests/bad: each must fail with the expected message at the
//! expected line and column, and every file there must be listed here.

use std::collections::BTreeSet;
use std::path::PathBuf;

use model_spec::Spec;

struct Case {
    file: &'static str,
    line: usize,
    column: usize,
    message: &'static str,
    help: Option<&'static str>,
}

const fn case(
    file: &'static str,
    line: usize,
    column: usize,
    message: &'static str,
    help: Option<&'static str>,
) -> Case {
    Case {
        file,
        line,
        column,
        message,
        help,
    }
}

#[rustfmt::skip]
const CASES: &[Case] = &[
    case("bad_kinematics_key", 16, 29, "`yy_dot` in [reduction] kinematics is not the velocity of a coordinate", Some("did you mean `y_dot`?")),
    case("bad_model_name", 2, 9, "model name `TwoLink` is not snake_case", None),
    case("bodies_not_array", 18, 1, "`bodies` must be an array of tables", None),
    case("body_position_length", 22, 12, "position must be two expressions, found 1", None),
    case("broken_toml", 12, 21, "invalid TOML", None),
    case("symmetry_half_period_unforced", 38, 15, "[[symmetry]] `reflection` shifts time by half a forcing period, but the model declares no forcing frequency", None),
    case("symmetry_map_unknown_state", 38, 19, "`y` in the map of [[symmetry]] `reflection` is not a state component", Some("the state components are `v` and `x`")),
    case("symmetry_map_uses_parameter", 38, 25, "`b` cannot appear in the map of [[symmetry]] `reflection`: the map is linear in the state components, with constant coefficients", None),
    case("symmetry_twice", 42, 9, "a second [[symmetry]], `other`: a model declares at most one", None),
    case("symmetry_unknown_time_shift", 39, 15, "unknown time_shift \"half-period\" in [[symmetry]] `reflection`", Some("did you mean \"half_period\"?")),
    case("constraint_two_forms", 22, 1, "has both `W` and `expr`", None),
    case("cyclic_definitions", 8, 1, "definitions form a cycle: a -> b -> c -> a", None),
    case("definition_velocity_in_potential", 16, 16, "definition `e` cannot appear in [energy] potential: it depends on velocity `u`", None),
    case("duplicate_name", 11, 11, "`x` is defined twice: as a definition and as a coordinate", Some("the first is at line 8, column 1")),
    case("duplicate_toml_key", 13, 1, "duplicate key: `potential`", None),
    case("empty_expression", 12, 14, "empty expression in [energy] potential", None),
    case("escaped_string", 12, 14, "expected an expression after `+`, found `*`", None),
    case("expression_not_string", 12, 13, "[energy] potential must be a string holding an expression, found an integer", None),
    case("force_not_coordinate", 20, 1, "`xx` in [forces] is not a coordinate", None),
    case("forcing_not_parameter", 3, 22, "`omega` in [model] forcing_frequency is not a parameter", Some("did you mean `Omega`?")),
    case("function_name", 6, 1, "`sin` cannot be a parameter name: it is a function", None),
    case("function_without_parens", 12, 16, "function `sin` needs an argument in parentheses", None),
    case("group_not_coordinate", 17, 16, "`z` in [reduction] group is not a coordinate", None),
    case("heading_not_group", 34, 12, "`phi` in [locomotion] heading is not a group coordinate", None),
    case("heading_rate_not_state", 33, 17, "`w1` in [locomotion] heading_rate is not a state component", Some("did you mean `w`?")),
    case("key_outside_section", 1, 1, "`title` is outside any section", None),
    case("mass_matrix_not_square", 11, 28, "mass_matrix must be square, 2 x 2: row 2 has 1 entry", None),
    case("mass_matrix_rows", 11, 15, "mass_matrix must be square, 2 x 2: it has 1 row", None),
    case("missing_kinematics", 16, 14, "[reduction] kinematics has no entry for `y_dot`", None),
    case("missing_model_name", 1, 1, "[model] has no `name`", None),
    case("missing_reduction", 1, 1, "the spec has no [reduction] section", None),
    case("no_kinetic_form", 10, 1, "no kinetic energy is given", None),
    case("number_suffix", 12, 17, "unexpected `_f64` right after the number `2.0`", None),
    case("number_too_long", 13, 24, "the number `6.0221407602...` has 1601 digits", Some("limited to 1000 digits")),
    case("output_used", 21, 7, "output `px` cannot appear in [outputs] py", None),
    case("parameter_inf", 5, 15, "parameter `k` is infinite", None),
    case("parameter_nan", 5, 5, "parameter `k` is NaN", None),
    case("parameter_string", 5, 6, "parameter `k` must be a number, found a string", None),
    case("position_not_output", 35, 20, "`pz` in [locomotion] position is not an output", Some("did you mean `px`?")),
    case("position_one_output", 35, 12, "[locomotion] position must name two outputs", None),
    case("position_twice", 35, 20, "[locomotion] position names `px` twice", None),
    case("powi_not_integer", 12, 23, "`.powi()` takes an integer exponent", None),
    case("rate_in_kinematics", 16, 38, "coordinate velocity `x_dot` cannot appear in [reduction] kinematics y_dot", None),
    case("rate_in_potential", 12, 16, "coordinate velocity `x_dot` cannot appear in [energy] potential", None),
    case("rate_name", 6, 1, "`x_dot` cannot be a parameter name: it is the velocity of coordinate `x`", None),
    case("self_definition", 8, 1, "definitions form a cycle: a -> a", None),
    case("shape_not_identity", 17, 11, "shape variable `x` has the name of coordinate `x` but is not equal to it", None),
    case("star_star", 12, 17, "`**` is not an operator", None),
    case("state_duplicate", 17, 21, "`u` appears twice in [reduction] state", None),
    case("state_extra", 17, 21, "`w` in [reduction] state is neither a velocity nor a shape variable", None),
    case("state_missing", 17, 9, "[reduction] state is missing `v`", None),
    case("stray_operator", 12, 20, "expected an expression after `+`, found `*` in [energy] potential", None),
    case("time_in_rayleigh", 15, 13, "time `t` cannot appear in [dissipation] rayleigh", None),
    case("time_name", 8, 16, "`t` cannot be a coordinate name: it is time", None),
    case("trailing_garbage", 12, 20, "unexpected `y` after a complete expression", None),
    case("two_kinetic_forms", 12, 1, "two kinetic energy forms: `kinetic` and `mass_matrix`", None),
    case("unbalanced_close", 12, 19, "unmatched `)`", None),
    case("unbalanced_open", 12, 16, "unclosed `(`", None),
    case("unknown_function", 12, 16, "unknown function `sine` in [energy] potential", Some("did you mean `sin`?")),
    case("unknown_key", 12, 1, "unknown key `potentail` in [energy]", Some("did you mean `potential`?")),
    case("unknown_key_no_suggestion", 3, 1, "unknown key `author` in [model]", Some("the keys of [model] are `name`, `description` and `forcing_frequency`")),
    case("unknown_method", 12, 18, "unknown method `.cosh()`", None),
    case("unknown_name", 12, 16, "unknown name `xx` in [energy] potential", Some("did you mean `x`?")),
    case("unknown_section", 10, 2, "unknown section [energie]", Some("did you mean [energy]?")),
    case("velocity_in_potential", 12, 16, "velocity `u` cannot appear in [energy] potential", None),
    case("w_wrong_length", 21, 7, "W of constraint `c` has 3 entries but there are 2 coordinates", None),
    case("wrong_arity", 12, 21, "`sin` takes exactly one argument, found 2 arguments", None),
];

fn bad_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests").join("bad")
}

#[test]
fn every_bad_spec_fails_where_expected() {
    let mut failures = Vec::new();
    for case in CASES {
        let path = bad_dir().join(format!("{}.toml", case.file));
        let diagnostic = match Spec::from_path(&path) {
            Ok(_) => {
                failures.push(format!("{}: parsed without error", case.file));
                continue;
            }
            Err(d) => d,
        };
        let shown = diagnostic.to_string();
        if (diagnostic.line, diagnostic.column) != (case.line, case.column) {
            failures.push(format!(
                "{}: expected {}:{}, got {shown}",
                case.file, case.line, case.column
            ));
        }
        if !diagnostic.message.contains(case.message) {
            failures.push(format!(
                "{}: expected message `{}`, got {shown}",
                case.file, case.message
            ));
        }
        // Every error says what to do.
        let Some(help) = &diagnostic.help else {
            failures.push(format!("{}: no help in {shown}", case.file));
            continue;
        };
        if let Some(expected) = case.help
            && !help.contains(expected)
        {
            failures.push(format!("{}: expected help `{expected}`, got {shown}", case.file));
        }
        if diagnostic.file != path.display().to_string() {
            failures.push(format!("{}: wrong file name in {shown}", case.file));
        }
        // Display is one line: file:line:column: message; help.
        let prefix = format!("{}:{}:{}: ", diagnostic.file, diagnostic.line, diagnostic.column);
        if !shown.starts_with(&prefix) || shown.contains('\n') {
            failures.push(format!("{}: badly formatted: {shown}", case.file));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_file_in_the_corpus_is_listed() {
    let listed: BTreeSet<String> = CASES.iter().map(|c| c.file.to_string()).collect();
    let mut on_disk = BTreeSet::new();
    for entry in std::fs::read_dir(bad_dir()).expect("tests/bad is part of the crate") {
        let path = entry.expect("readable directory entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let stem = path.file_stem().expect("a .toml file has a stem");
            on_disk.insert(stem.to_string_lossy().into_owned());
        }
    }
    assert_eq!(listed, on_disk);
    assert!(CASES.len() >= 20);
}

#[test]
fn errors_are_deterministic() {
    for case in CASES {
        let path = bad_dir().join(format!("{}.toml", case.file));
        let source = std::fs::read_to_string(&path).expect("corpus file");
        let first = Spec::parse(case.file, &source).unwrap_err();
        let second = Spec::parse(case.file, &source).unwrap_err();
        assert_eq!(first, second);
    }
}
