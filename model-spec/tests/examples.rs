//! The shipped example specs parse, and their structure is what the files say: counts, order,
//! resolved names, exact numbers, and spans that lead back to the text.

use std::path::PathBuf;

use model_spec::{BigRational, BinOp, ConstraintForm, Expr, ExprKind, Func, Kinetic, Name, Spec, StateEntry};

fn model(file: &str) -> Spec {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("models")
        .join(file);
    Spec::from_path(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

/// Shorthand trees for comparing resolved expressions without spans.
#[derive(Debug, PartialEq)]
enum T {
    N(BigRational),
    V(Name),
    Neg(Box<T>),
    B(BinOp, Box<T>, Box<T>),
    F(Func, Box<T>),
}

fn t(e: &Expr) -> T {
    match &e.kind {
        ExprKind::Number(r) => T::N(r.clone()),
        ExprKind::Name(n) => T::V(*n),
        ExprKind::Neg(a) => T::Neg(Box::new(t(a))),
        ExprKind::Binary(op, a, b) => T::B(*op, Box::new(t(a)), Box::new(t(b))),
        ExprKind::Call(f, a) => T::F(*f, Box::new(t(a))),
    }
}

fn b(op: BinOp, a: T, c: T) -> T {
    T::B(op, Box::new(a), Box::new(c))
}

fn f(func: Func, a: T) -> T {
    T::F(func, Box::new(a))
}

fn int(n: i64) -> T {
    T::N(q(n, 1))
}

use BinOp::{Add, Div, Mul, Pow, Sub};
use Name::{Coordinate as C, CoordinateRate as R, Definition as D, Parameter as P, Velocity as V};

/// The text of the file at a span.
fn text(spec: &Spec, e: &Expr) -> String {
    spec.source[e.span.start..e.span.end].to_string()
}

#[test]
fn two_link_sleigh_body_form() {
    let spec = model("two_link_sleigh.toml");
    assert_eq!(spec.name, "two_link_sleigh");
    assert!(spec.description.starts_with("Two links"));

    let names: Vec<&str> = spec.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["eps", "gamma", "r", "alpha", "c", "A", "Omega"]);
    assert_eq!(spec.parameters[0].value, 0.15);
    assert_eq!(spec.parameters[0].doc, "tail share of the body");
    assert_eq!(spec.parameters[6].value, 21.0);

    let names: Vec<&str> = spec.definitions.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, ["m1", "m2", "I1", "I2"]);
    assert_eq!(t(&spec.definitions[0].expr), T::V(P(0)));
    assert_eq!(t(&spec.definitions[1].expr), b(Sub, int(1), T::V(P(0))));
    // I1 = gamma*m1*(16*eps^2 + r^2)
    assert_eq!(
        t(&spec.definitions[2].expr),
        b(
            Mul,
            b(Mul, T::V(P(1)), T::V(D(0))),
            b(
                Add,
                b(Mul, int(16), b(Pow, T::V(P(0)), int(2))),
                b(Pow, T::V(P(2)), int(2))
            )
        )
    );

    let names: Vec<&str> = spec.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["x", "y", "theta", "delta"]);
    assert_eq!(spec.coordinate_rates, ["x_dot", "y_dot", "theta_dot", "delta_dot"]);

    let Kinetic::Bodies(bodies) = &spec.kinetic else {
        panic!("expected bodies, found {:?}", spec.kinetic);
    };
    assert_eq!(bodies.len(), 2);
    let (tail, head) = (&bodies[0], &bodies[1]);
    assert_eq!((tail.name.as_str(), head.name.as_str()), ("tail", "head"));
    assert_eq!(t(&tail.mass), T::V(D(0)));
    assert_eq!(t(&head.inertia), T::V(D(3)));
    assert_eq!(
        t(&tail.position[0]),
        b(Add, T::V(C(0)), b(Mul, T::V(P(0)), f(Func::Cos, T::V(C(2)))))
    );
    assert_eq!(t(&head.angle), b(Add, T::V(C(2)), T::V(C(3))));
    assert_eq!(
        text(&spec, &head.position[1]),
        "y + 2*eps*sin(theta) + (1 - eps)*sin(theta + delta)"
    );

    let potential = spec.potential.as_ref().expect("a potential");
    assert_eq!(
        t(potential),
        b(
            Div,
            b(Mul, b(Pow, T::V(P(3)), int(2)), b(Pow, T::V(C(3)), int(2))),
            int(2)
        )
    );
    assert_eq!(spec.expr_text(potential), "alpha^2*delta^2/2");
    assert_eq!(text(&spec, potential), "alpha^2*delta^2/2");

    assert_eq!(spec.constraints.len(), 1);
    assert_eq!(spec.constraints[0].name, "knife_edge");
    let ConstraintForm::Expression(knife) = &spec.constraints[0].form else {
        panic!("expected an expression constraint");
    };
    assert_eq!(
        t(knife),
        b(
            Add,
            b(Mul, T::Neg(Box::new(f(Func::Sin, T::V(C(2))))), T::V(R(0))),
            b(Mul, f(Func::Cos, T::V(C(2))), T::V(R(1)))
        )
    );

    let rayleigh = spec.rayleigh.as_ref().expect("a Rayleigh function");
    let mut rates = Vec::new();
    rayleigh.for_each_name(&mut |n, _| {
        if let R(i) = n {
            rates.push(i);
        }
    });
    assert_eq!(rates, [0, 1, 2, 3]);

    assert_eq!(spec.forces.len(), 1);
    assert_eq!(spec.forces[0].coordinate, 3);
    assert_eq!(
        t(&spec.forces[0].expr),
        b(Mul, T::V(P(5)), f(Func::Sin, b(Mul, T::V(P(6)), T::V(Name::Time))))
    );

    let red = &spec.reduction;
    let names: Vec<&str> = red.velocities.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["u", "w1", "w2"]);
    assert_eq!(red.kinematics.len(), 4);
    assert_eq!(t(&red.kinematics[0]), b(Mul, T::V(V(0)), f(Func::Cos, T::V(C(2)))));
    assert_eq!(t(&red.kinematics[1]), b(Mul, T::V(V(0)), f(Func::Sin, T::V(C(2)))));
    assert_eq!(t(&red.kinematics[2]), T::V(V(1)));
    assert_eq!(t(&red.kinematics[3]), T::V(V(2)));
    let group: Vec<usize> = red.group.iter().map(|(i, _)| *i).collect();
    assert_eq!(group, [0, 1, 2]);
    assert_eq!(red.shape.len(), 1);
    assert_eq!(red.shape[0].name, "delta");
    // The shape variable `delta` is the coordinate `delta` itself.
    assert_eq!(t(&red.shape[0].expr), T::V(C(3)));
    let state: Vec<StateEntry> = red.state.iter().map(|(e, _)| *e).collect();
    assert_eq!(
        state,
        [
            StateEntry::Velocity(0),
            StateEntry::Velocity(1),
            StateEntry::Velocity(2),
            StateEntry::Shape(0)
        ]
    );
    assert_eq!(spec.state_names(), ["u", "w1", "w2", "delta"]);
    assert!(spec.source[red.span.start..].starts_with("[reduction]"));
    assert!(spec.source[red.kinematics_span.start..].starts_with("{ x_dot"));

    assert_eq!(spec.name_text(C(2)), "theta");
    assert_eq!(spec.name_text(R(3)), "delta_dot");
    assert_eq!(spec.name_text(V(0)), "u");
    assert_eq!(spec.name_text(D(2)), "I1");
    assert_eq!(spec.name_text(Name::Shape(0)), "delta");
    assert_eq!(spec.name_text(Name::Time), "t");
    assert_eq!(spec.name_text(P(99)), "?");
}

#[test]
fn two_link_sleigh_study_form() {
    let spec = model("two_link_sleigh_study.toml");
    assert_eq!(spec.name, "two_link_sleigh_study");
    let names: Vec<&str> = spec.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["x1", "y1", "theta1", "theta2"]);
    let Kinetic::MassMatrix { rows, span } = &spec.kinetic else {
        panic!("expected a mass matrix, found {:?}", spec.kinetic);
    };
    assert!(spec.source[span.start..].starts_with('['));
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|row| row.len() == 4));
    assert_eq!(t(&rows[0][1]), int(0));
    assert_eq!(text(&spec, &rows[2][3]), "m2*eps*d*cos(theta2 - theta1)");
    assert_eq!(
        t(&rows[0][2]),
        b(
            Mul,
            b(Mul, T::Neg(Box::new(T::V(D(1)))), T::V(P(0))),
            f(Func::Sin, T::V(C(2)))
        )
    );

    let ConstraintForm::Row(w) = &spec.constraints[0].form else {
        panic!("expected a W row");
    };
    assert_eq!(w.len(), 4);
    assert_eq!(t(&w[2]), T::Neg(Box::new(T::V(P(0)))));
    assert_eq!(t(&w[3]), int(0));

    // Sorted by coordinate: theta1 then theta2.
    let forced: Vec<usize> = spec.forces.iter().map(|f| f.coordinate).collect();
    assert_eq!(forced, [2, 3]);

    let red = &spec.reduction;
    assert_eq!(t(&red.kinematics[3]), b(Add, T::V(V(1)), T::V(V(2))));
    assert_eq!(red.shape[0].name, "delta");
    assert_eq!(t(&red.shape[0].expr), b(Sub, T::V(C(3)), T::V(C(2))));
    assert_eq!(spec.state_names(), ["u", "w1", "w2", "delta"]);
    let outputs: Vec<&str> = spec.outputs.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(outputs, ["px", "py"]);
}

#[test]
fn the_other_models_parse() {
    let sleigh = model("chaplygin_sleigh.toml");
    assert_eq!(sleigh.state_names(), ["u", "w"]);
    assert!(sleigh.forces.is_empty());
    let duffing = model("duffing.toml");
    assert!(matches!(duffing.kinetic, Kinetic::Expression(_)));
    assert!(duffing.reduction.group.is_empty());
    assert_eq!(duffing.state_names(), ["v", "x"]);
}

/// The example of spec-format.md, verbatim.
const SPEC_FORMAT_EXAMPLE: &str = r#"[model]
name = "two_link_sleigh"
description = "Two links, torsional spring, knife edge at the tail end (scaled: mass 1)"

[parameters]
eps   = { value = 0.15, doc = "tail share of the body" }
gamma = { value = 0.08333333333333333, doc = "inertia coefficient" }
r     = { value = 1.0, doc = "width term of the link inertias" }
alpha = { value = 3.1622776601683795, doc = "scaled stiffness, alpha^2 = K/(m l^2)" }
c     = { value = 0.001, doc = "viscous damping" }
A     = { value = 1.0, doc = "joint torque amplitude" }
Omega = { value = 21.0, doc = "forcing frequency" }

[definitions]
m1 = "eps"
m2 = "1 - eps"
I1 = "gamma*m1*(16*eps^2 + r^2)"
I2 = "gamma*m2*(16*(1 - eps)^2 + r^2)"

[coordinates]
names = ["x", "y", "theta", "delta"]

[[bodies]]
name = "tail"
mass = "m1"
inertia = "I1"
position = ["x + eps*cos(theta)", "y + eps*sin(theta)"]
angle = "theta"

[[bodies]]
name = "head"
mass = "m2"
inertia = "I2"
position = ["x + 2*eps*cos(theta) + (1 - eps)*cos(theta + delta)",
            "y + 2*eps*sin(theta) + (1 - eps)*sin(theta + delta)"]
angle = "theta + delta"

[energy]
potential = "alpha^2*delta^2/2"

[[constraints]]
name = "knife_edge"
expr = "-sin(theta)*x_dot + cos(theta)*y_dot"

[dissipation]
rayleigh = "c/2*((cos(theta)*x_dot + sin(theta)*y_dot)^2 + theta_dot^2 + delta_dot^2)"

[forces]
delta = "A*sin(Omega*t)"

[reduction]
velocities = ["u", "w1", "w2"]
kinematics = { x_dot = "u*cos(theta)", y_dot = "u*sin(theta)", theta_dot = "w1", delta_dot = "w2" }
group = ["x", "y", "theta"]
shape = { delta = "delta" }
state = ["u", "w1", "w2", "delta"]
"#;

#[test]
fn the_spec_format_example_matches_the_model_file() {
    let example = Spec::parse("spec-format.md", SPEC_FORMAT_EXAMPLE).unwrap_or_else(|e| panic!("{e}"));
    let shipped = model("two_link_sleigh.toml");
    let trees = |s: &Spec| -> Vec<T> {
        let mut all: Vec<T> = s.definitions.iter().map(|d| t(&d.expr)).collect();
        all.extend(s.reduction.kinematics.iter().map(t));
        all.extend(s.potential.iter().map(t));
        all.extend(s.rayleigh.iter().map(t));
        all.extend(s.forces.iter().map(|f| t(&f.expr)));
        all
    };
    assert_eq!(trees(&example), trees(&shipped));
    assert_eq!(example.parameters.len(), shipped.parameters.len());
    assert_eq!(example.state_names(), shipped.state_names());
    assert!(example.outputs.is_empty());
}

#[test]
fn exact_numbers_and_positions_in_a_spec() {
    let source = r#"[model]
name = "m"

[coordinates]
names = ["x"]

[energy]
kinetic = "x_dot^2/2"
potential = "0.15*x^2 + 1e-3*x^4"

[reduction]
velocities = ["v"]
kinematics = { x_dot = "v" }
state = ["v"]
"#;
    let spec = Spec::parse("m.toml", source).unwrap_or_else(|e| panic!("{e}"));
    let potential = spec.potential.as_ref().expect("a potential");
    let ExprKind::Binary(Add, left, right) = &potential.kind else {
        panic!("not a sum");
    };
    let ExprKind::Binary(Mul, coefficient, _) = &left.kind else {
        panic!("not a product");
    };
    assert_eq!(coefficient.kind, ExprKind::Number(q(3, 20)));
    assert_eq!(spec.line_column(coefficient.span.start), (9, 14));
    let ExprKind::Binary(Mul, small, quartic) = &right.kind else {
        panic!("not a product");
    };
    assert_eq!(small.kind, ExprKind::Number(q(1, 1000)));
    assert_eq!(spec.line_column(quartic.span.start), (9, 30));
    let d = spec.diagnostic(quartic.span, "not what the mechanics wants", Some("fix it".into()));
    assert_eq!(d.to_string(), "m.toml:9:30: not what the mechanics wants; fix it");
}
