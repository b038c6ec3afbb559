//! Name resolution rules: dependency order of definitions, which kinds of names each place
//! accepts (through definitions too), how string positions map into the file, and that no
//! mangled spec can make the parser panic.

use model_spec::{ExprKind, Name, Spec};
use proptest::prelude::*;

/// A small valid spec with `extra` spliced in after the parameters and `potential` as the
/// potential.
fn spec(extra: &str, potential: &str) -> Result<Spec, model_spec::Diagnostic> {
    let source = format!(
        r#"[model]
name = "m"

[parameters]
k = 2
{extra}
[coordinates]
names = ["x", "y"]

[energy]
kinetic = "(x_dot^2 + y_dot^2)/2"
potential = {potential}

[reduction]
velocities = ["u", "v"]
kinematics = {{ x_dot = "u", y_dot = "v" }}
state = ["u", "v"]
"#
    );
    Spec::parse("m.toml", &source)
}

#[test]
fn definitions_come_in_dependency_order_and_otherwise_in_file_order() {
    let spec = spec(
        "[definitions]\na = \"b*2\"\nz = \"1\"\nb = \"0.5*k\"\nc = \"a + b\"\n",
        "\"c*x^2\"",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = spec.definitions.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, ["z", "b", "a", "c"]);
    // Every definition uses only earlier ones.
    for (i, d) in spec.definitions.iter().enumerate() {
        d.expr.for_each_name(&mut |n, _| {
            if let Name::Definition(j) = n {
                assert!(j < i, "{} uses a later definition", d.name);
            }
        });
    }
    let ExprKind::Binary(_, left, _) = &spec.definitions[2].expr.kind else {
        panic!("a = b*2 is a product");
    };
    assert_eq!(left.kind, ExprKind::Name(Name::Definition(1)));
    assert_eq!(spec.name_text(Name::Definition(1)), "b");
}

#[test]
fn integer_parameters_are_numbers() {
    let spec = spec("", "\"k*x^2\"").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(spec.parameters[0].value, 2.0);
    assert_eq!(spec.parameters[0].doc, "");
}

#[test]
fn definitions_carry_their_kinds_to_each_use() {
    // A definition in the velocities is fine in the kinematics...
    let source = r#"[model]
name = "m"
[definitions]
speed = "2*u"
stiff = "x^2"
[coordinates]
names = ["x"]
[energy]
kinetic = "x_dot^2/2"
potential = "stiff"
[forces]
x = "stiff*sin(t)"
[reduction]
velocities = ["u"]
kinematics = { x_dot = "speed" }
state = ["u"]
"#;
    let spec = Spec::parse("m.toml", source).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(spec.definitions.len(), 2);
    // ...but not in the potential, even two definitions away.
    let bad = source.replace("stiff = \"x^2\"", "stiff = \"x^2 + twice\"\ntwice = \"2*speed\"");
    let err = Spec::parse("m.toml", &bad).unwrap_err();
    assert_eq!((err.line, err.column), (11, 14));
    assert_eq!(
        err.message,
        "definition `stiff` cannot appear in [energy] potential: it depends on velocity `u`"
    );
    assert_eq!(
        err.help.as_deref(),
        Some("[energy] potential may use parameters, definitions and coordinates")
    );
    // A definition in time is fine in a force and nowhere else.
    let timed = source.replace("stiff = \"x^2\"", "stiff = \"x^2*t\"");
    let err = Spec::parse("m.toml", &timed).unwrap_err();
    assert!(err.message.contains("depends on time `t`"), "{err}");
    assert_eq!((err.line, err.column), (10, 14));
}

#[test]
fn shape_variables_are_not_expression_names() {
    let source = r#"[model]
name = "m"
[coordinates]
names = ["x", "y"]
[energy]
kinetic = "(x_dot^2 + y_dot^2)/2"
[reduction]
velocities = ["u"]
kinematics = { x_dot = "u", y_dot = "0" }
shape = { s = "x - y" }
state = ["u", "s"]
[outputs]
p = "s"
"#;
    let err = Spec::parse("m.toml", source).unwrap_err();
    assert_eq!(err.message, "shape variable `s` cannot appear in [outputs] p");
    assert_eq!((err.line, err.column), (13, 6));
    let fixed = source.replace("p = \"s\"", "p = \"x - y\"");
    let spec = Spec::parse("m.toml", &fixed).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(spec.state_names(), ["u", "s"]);
}

#[test]
fn positions_inside_strings() {
    // Literal strings map like basic ones.
    let err = spec("", "'k*x^2 + zz'").unwrap_err();
    assert_eq!((err.line, err.column), (12, 22));
    // Multi-line strings drop the newline after the opening quotes.
    let err = spec("", "\"\"\"\nk*x^2 + zz\"\"\"").unwrap_err();
    assert_eq!((err.line, err.column), (13, 9));
    // With an escape, positions inside the string cannot be trusted: the whole value is used.
    let err = spec("", "\"k*x^2 \\u002B zz\"").unwrap_err();
    assert_eq!((err.line, err.column), (12, 14));
    assert_eq!(err.message, "unknown name `zz` in [energy] potential");
    // Wide characters before the error count as one column each.
    let err = spec("# θθθ\n", "\"k*x^2 + zz\"").unwrap_err();
    assert_eq!((err.line, err.column), (13, 22));
}

#[test]
fn unknown_names_get_suggestions_or_a_pointer_to_the_sections() {
    let err = spec("", "\"k*xx\"").unwrap_err();
    assert_eq!(err.help.as_deref(), Some("did you mean `x`?"));
    let err = spec("", "\"k*omega\"").unwrap_err();
    assert_eq!(err.message, "unknown name `omega` in [energy] potential");
    assert_eq!(
        err.help.as_deref(),
        Some("define it in [parameters], [definitions] or [coordinates]")
    );
}

#[test]
fn body_and_constraint_names_are_distinct() {
    let bodies = r#"[model]
name = "m"
[coordinates]
names = ["x"]
[[bodies]]
name = "b"
mass = "1"
inertia = "0"
position = ["x", "0"]
angle = "0"
[[bodies]]
name = "b"
mass = "1"
inertia = "0"
position = ["2*x", "0"]
angle = "0"
[reduction]
velocities = ["u"]
kinematics = { x_dot = "u" }
state = ["u"]
"#;
    let err = Spec::parse("m.toml", bodies).unwrap_err();
    assert_eq!(err.message, "two bodies are named `b`");
    assert_eq!((err.line, err.column), (12, 9));
}

#[test]
fn unreadable_files_are_reported_at_the_start() {
    let err = Spec::from_path(std::path::Path::new("/nonexistent/spec.toml")).unwrap_err();
    assert_eq!((err.line, err.column), (1, 1));
    assert_eq!(err.file, "/nonexistent/spec.toml");
    assert!(err.message.starts_with("cannot read the spec file"));
    let dir = std::env::temp_dir().join(format!("model-spec-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let binary = dir.join("binary.toml");
    std::fs::write(&binary, [0xff, 0xfe, 0x00]).expect("a temporary file");
    let err = Spec::from_path(&binary).unwrap_err();
    assert!(err.message.contains("not valid UTF-8"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_empty_file_asks_for_a_model() {
    let err = Spec::parse("e.toml", "").unwrap_err();
    assert_eq!(
        err.to_string(),
        "e.toml:1:1: the spec has no [model] section; start the file with [model] and name = \"my_model\""
    );
}

const SLEIGH: &str = include_str!("../../models/two_link_sleigh.toml");

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// Deleting, duplicating or replacing a piece of a valid spec gives a spec or a diagnostic,
    /// never a panic, and the diagnostic points inside the file.
    #[test]
    fn mangled_specs_never_panic(
        start in 0..SLEIGH.len(),
        len in 0usize..40,
        action in 0u8..3,
        insert in "[-+*/^()\\[\\]{}=\",._a-z0-9 \\n]{0,8}",
    ) {
        let mut cut = start.min(SLEIGH.len());
        while !SLEIGH.is_char_boundary(cut) {
            cut -= 1;
        }
        let mut end = (cut + len).min(SLEIGH.len());
        while !SLEIGH.is_char_boundary(end) {
            end -= 1;
        }
        let piece = &SLEIGH[cut..end];
        let middle = match action {
            0 => String::new(),
            1 => format!("{piece}{piece}"),
            _ => insert,
        };
        let source = format!("{}{middle}{}", &SLEIGH[..cut], &SLEIGH[end..]);
        if let Err(d) = Spec::parse("s.toml", &source) {
            let lines = source.lines().count().max(1);
            prop_assert!(d.line >= 1 && d.line <= lines + 1, "{d}");
            prop_assert!(d.column >= 1);
            prop_assert!(d.help.is_some(), "{d}");
        }
    }
}

/// Names the generated Rust cannot use are refused where they are written: parameters (and any
/// other name) that Rust will not take even as raw identifiers, and model names whose type
/// would clash with what the generated code imports.
#[test]
fn names_the_generated_code_cannot_use_are_refused_at_their_position() {
    for name in ["self", "Self", "crate", "super", "_"] {
        let e = spec(&format!("{name} = 1\n"), "\"k*x^2\"").expect_err(name);
        assert_eq!((e.line, e.column), (6, 1), "{name}: {e}");
        assert!(e.message.contains("cannot be a parameter name"), "{name}: {e}");
        let coordinate = format!(
            "[model]\nname = \"m\"\n[coordinates]\nnames = [\"{name}\"]\n[energy]\nkinetic = \"1\"\npotential = \"0\"\n"
        );
        let e = Spec::parse("m.toml", &coordinate).expect_err(name);
        assert_eq!(e.line, 4, "{name}: {e}");
        assert!(e.message.contains("cannot be a coordinate name"), "{name}: {e}");
    }
    for model in ["model", "model_info", "parts", "force_parts", "default", "self"] {
        let source = format!("[model]\nname = \"{model}\"\n");
        let e = Spec::parse("m.toml", &source).expect_err(model);
        assert_eq!((e.line, e.column), (2, 9), "{model}: {e}");
        assert!(e.message.contains("cannot be used"), "{model}: {e}");
    }
    // Keywords are fine: they become raw identifiers.
    for name in ["type", "fn", "match", "r", "Model"] {
        spec(&format!("{name} = 1\n"), &format!("\"{name}*x^2\"")).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}
