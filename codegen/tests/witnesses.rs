//! The generator's refusals are all true: every refused spec in tests/bad, except those refused
//! for the size of their derivation, is run through an independent numerical check.
//!
//! A refusal of an identity check prints a point and the value there of the quantity that should
//! have vanished (`it is V at name = x, ...`). Here that quantity is recomputed from the spec's
//! expression trees by the evaluator of `common`, which shares nothing with the symbolic core:
//! the derivatives are complex steps and finite differences, not symbolic ones, and the reduced
//! quantities (the potential, `N`, the conservative, dissipative, applied and time-dependent
//! forces of Maggi's equations, the energy, the rates of the shapes) are rebuilt numerically in
//! the group and shape coordinates. It must be nonzero at the printed point and agree with the
//! printed value to the digits the rounding of the point and of the value allow. Names the
//! witness leaves out are ones the symbolic core found the quantity not to depend on: they get
//! two different fillings, and the value must not change between them. An expression printed
//! beside the witness (`W S ... (it is cos(2*theta); ...)`) is read back and must have the same
//! value.
//!
//! The refusals without a witness point (dependent quasi-velocities, a singular `N`, shape
//! variables that are not affine or do not determine the coordinates) are checked at points of
//! this test's choosing; the degrees-of-freedom refusal prints a direction, checked to satisfy
//! every constraint and to be orthogonal to the columns of `S`.
//!
//! That the checks can fail is tested too: messages altered by hand, and specs corrected by hand
//! under their original refusal, are not borne out.

mod common;

use common::{C, Point, Slot, c, coordinates_of_shapes, eval, kinetic, rank, rate, richardson, s_column};
use model_spec::{ConstraintForm, Diagnostic, Expr, Kinetic, Name, Spec, StateEntry};
use std::path::Path;

/// Decimals of a printed coordinate (`{:.6}`): each is off by up to half a unit of the last.
const POINT_ROUNDING: f64 = 5e-7;
/// Relative agreement asked of a recomputed value: the printed one has seven significant digits
/// (`{:.6e}`, off by up to 5e-7 relative), with a factor two for the finite differences.
const VALUE_AGREEMENT: f64 = 1e-6;

fn bad_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad")
}

fn refusal(file: &str) -> (Spec, Diagnostic) {
    let source = std::fs::read_to_string(bad_dir().join(file)).unwrap();
    let spec = Spec::parse(file, &source).unwrap_or_else(|d| panic!("{file} must parse: {d}"));
    match codegen::program(&spec) {
        Ok(_) => panic!("{file} must be refused"),
        Err(d) => (spec, d),
    }
}

/// A printed witness: the value and the point.
#[derive(Clone, Debug)]
struct Witness {
    value: f64,
    point: Vec<(String, f64)>,
}

/// The witness of a message: the first `it is NUMBER` (an `it is` followed by an expression, as
/// in "W S is not zero (it is cos(2*theta); it is ...)", is skipped), then its point if any.
fn witness(message: &str) -> Option<Witness> {
    for (at, _) in message.match_indices("it is ") {
        let rest = &message[at + "it is ".len()..];
        let end = rest.find([' ', ')', ';']).unwrap_or(rest.len());
        let Ok(value) = rest[..end].parse::<f64>() else {
            continue;
        };
        let point = match rest[end..].strip_prefix(" at ") {
            Some(list) => pairs(&list[..list.find([')', ';']).unwrap_or(list.len())]),
            None => Vec::new(),
        };
        return Some(Witness { value, point });
    }
    None
}

/// `name = value, name = value, ...` as printed in a message.
fn pairs(list: &str) -> Vec<(String, f64)> {
    list.split(", ")
        .map(|item| {
            assert_ne!(item, "...", "a point cut short cannot be checked: {list}");
            let (name, v) = item.split_once(" = ").unwrap_or_else(|| panic!("`{item}` in {list}"));
            let v = v.parse().unwrap_or_else(|_| panic!("`{v}` in {list}"));
            (name.to_string(), v)
        })
        .collect()
}

/// The text between the first backticks after `after`.
fn quoted<'a>(message: &'a str, after: &str) -> &'a str {
    let rest = &message[message.find(after).unwrap_or_else(|| panic!("`{after}` in {message}")) + after.len()..];
    let start = rest.find('`').unwrap() + 1;
    let len = rest[start..].find('`').unwrap();
    &rest[start..start + len]
}

/// The point of a witness, with the names it leaves out filled in one of two ways: parameters at
/// their defaults or scaled from them, everything else at values spread over a few units.
fn point(spec: &Spec, named: &[(String, f64)], filling: usize) -> Point {
    let fill = |i: usize| c([0.37 + 0.61 * i as f64, -0.83 + 0.29 * i as f64][filling]);
    let r = &spec.reduction;
    let n = spec.coordinates.len();
    let mut p = Point {
        params: spec
            .parameters
            .iter()
            .map(|q| c(q.value * [1.0, 1.3][filling]))
            .collect(),
        q: (0..n).map(fill).collect(),
        qdot: (0..n).map(|i| fill(i + n)).collect(),
        nu: (0..r.velocities.len()).map(|i| fill(i + 2 * n)).collect(),
        shape: (0..r.shape.len()).map(|i| fill(i + 3 * n)).collect(),
        t: fill(4 * n),
    };
    for (name, v) in named {
        let slots = common::slots_named(spec, name);
        assert!(
            !slots.is_empty(),
            "the witness names `{name}`, which the spec does not declare"
        );
        for s in slots {
            *p.get_mut(s) = c(*v);
        }
    }
    p
}

/// Checks that `quantity` (of a point) is what the witness says: nonzero, equal to the printed
/// value within the rounding of the point and of the value, and independent of the names the
/// witness leaves out.
fn agrees(spec: &Spec, w: &Witness, quantity: &dyn Fn(&Point) -> f64) -> Result<(), String> {
    let at = |named: &[(String, f64)], filling| quantity(&point(spec, named, filling));
    let value = at(&w.point, 0);
    let other = at(&w.point, 1);
    // How far the rounding of the printed point can move the value: the gradient in the named
    // variables, by central differences, times the rounding of each.
    let moved: f64 = (0..w.point.len())
        .map(|k| {
            let h = 1e-5 * w.point[k].1.abs().max(1.0);
            let shifted = |d: f64| {
                let mut named = w.point.clone();
                named[k].1 += d;
                at(&named, 0)
            };
            ((shifted(h) - shifted(-h)) / (2.0 * h)).abs() * POINT_ROUNDING
        })
        .sum();
    let tolerance = 2.0 * moved + VALUE_AGREEMENT * w.value.abs();
    if !value.is_finite() || value.abs() <= tolerance {
        return Err(format!("the quantity is {value:e} at the witness, not clearly nonzero"));
    }
    if (value - w.value).abs() > tolerance {
        return Err(format!(
            "the quantity is {value:.9e} at the witness, printed {:e} (tolerance {tolerance:.1e})",
            w.value
        ));
    }
    if (other - value).abs() > tolerance {
        return Err(format!(
            "the quantity depends on names the witness leaves out: {value:.9e} and {other:.9e} under two fillings"
        ));
    }
    Ok(())
}

/// `sum_i x_i d f/dx_i - degree f`, the defect of Euler's identity, in the coordinate rates.
fn euler_defect(spec: &Spec, p: &Point, degree: f64, f: &dyn Fn(&Point) -> C) -> f64 {
    let n = spec.coordinates.len();
    let sum: f64 = (0..n)
        .map(|i| p.qdot[i].re * common::complex_step(p, Slot::Qdot(i), f))
        .sum();
    sum - degree * f(p).re
}

/// The constraint named `name`: its row `W` and offset `b` at `p`, `W_j = dc/dq_dot_j` by the
/// complex step at `q_dot = 0`.
fn constraint_row(spec: &Spec, name: &str, p: &Point) -> (Vec<f64>, f64) {
    let n = spec.coordinates.len();
    let constraint = spec.constraints.iter().find(|k| k.name == name).unwrap();
    let at_rest = Point {
        qdot: vec![c(0.0); n],
        ..p.clone()
    };
    match &constraint.form {
        ConstraintForm::Row(entries) => (entries.iter().map(|e| eval(spec, e, p).re).collect(), 0.0),
        ConstraintForm::Expression(e) => {
            let row = (0..n)
                .map(|j| common::complex_step(&at_rest, Slot::Qdot(j), |x| eval(spec, e, x)))
                .collect();
            (row, eval(spec, e, &at_rest).re)
        }
    }
}

/// The reduced quantities of one kind, in the generator's order, as functions of the group
/// coordinates (entries of `q`), the shapes and the velocities of `p`.
fn reduced(spec: &Spec, what: &str, p: &Point) -> Vec<C> {
    let p = coordinates_of_shapes(spec, p);
    let k = spec.reduction.velocities.len();
    let potential = |p: &Point| spec.potential.as_ref().map_or(c(0.0), |v| eval(spec, v, p));
    let n = spec.coordinates.len();
    let rates = |p: &Point| -> Vec<C> { (0..n).map(|i| rate(spec, i, p)).collect() };
    // S^T x, negated for the forces that Maggi's equations move to the right-hand side.
    let project = |x: &[C], negate: bool| -> Vec<C> {
        (0..k)
            .map(|a| {
                let column = s_column(spec, a, &p);
                let sum = column.iter().zip(x).fold(c(0.0), |acc, (s, x)| acc + *s * *x);
                if negate { -sum } else { sum }
            })
            .collect()
    };
    match what {
        "the potential" => vec![potential(&p)],
        "the energy" => vec![kinetic(spec, &p, &rates(&p)) + potential(&p)],
        "the mass matrix N" => {
            // N = S^T M S by polarization of T(v) = v^T M v / 2 along the columns of S.
            let cols: Vec<Vec<C>> = (0..k).map(|a| s_column(spec, a, &p)).collect();
            let t = |v: &[C]| kinetic(spec, &p, v);
            let sum = |a: &[C], b: &[C]| -> Vec<C> { a.iter().zip(b).map(|(x, y)| *x + *y).collect() };
            let mut out = Vec::new();
            for a in 0..k {
                for b in 0..k {
                    out.push(t(&sum(&cols[a], &cols[b])) - t(&cols[a]) - t(&cols[b]));
                }
            }
            out
        }
        "the conservative force" => {
            // -S^T [d/dt dT/dq_dot - dT/dq + dV/dq] at q_dot = v(q) = S nu + s, with d/dt the
            // derivative along v at fixed nu: that is M a + M_dot q_dot of Maggi's equations.
            let v = rates(&p);
            let shifted = |i: usize, h: f64| p.with(Slot::Q(i), p.q[i] + c(h));
            let bias: Vec<C> = (0..n)
                .map(|i| {
                    // dT/dq_dot_i by an exact difference, T being quadratic in q_dot.
                    let momentum = |x: &Point, qdot: &[C]| {
                        let step = |d: f64| {
                            let mut w = qdot.to_vec();
                            w[i] = w[i] + c(d);
                            kinetic(spec, x, &w)
                        };
                        (step(1.0) - step(-1.0)).scale(0.5)
                    };
                    let along = richardson(|h| {
                        let x = Point {
                            q: p.q.iter().zip(&v).map(|(q, v)| *q + v.scale(h)).collect(),
                            ..p.clone()
                        };
                        momentum(&x, &rates(&x))
                    });
                    let t_q = richardson(|h| kinetic(spec, &shifted(i, h), &v));
                    let v_q = richardson(|h| potential(&shifted(i, h)));
                    along - t_q + v_q
                })
                .collect();
            project(&bias, true)
        }
        "the dissipative force" => {
            let v = rates(&p);
            let r = spec.rayleigh.as_ref().unwrap();
            let force: Vec<C> = (0..n)
                .map(|i| {
                    // dR/dq_dot_i by an exact difference, R being quadratic in q_dot.
                    let step = |d: f64| {
                        let mut w = v.clone();
                        w[i] = w[i] + c(d);
                        eval(spec, r, &Point { qdot: w, ..p.clone() })
                    };
                    (step(1.0) - step(-1.0)).scale(0.5)
                })
                .collect();
            project(&force, true)
        }
        "the applied force" | "the time-dependent force" => {
            // The generator sets apart the terms with explicit t. Here a force expression is
            // taken whole: one that mentions t is taken to have t in every term (a product such
            // as A cos(Omega t) x, as in the specs here).
            let timed = what == "the time-dependent force";
            let at = Point {
                qdot: rates(&p),
                ..p.clone()
            };
            let mut force = vec![c(0.0); n];
            for f in &spec.forces {
                let mut uses_time = false;
                f.expr.for_each_name(&mut |name, _| uses_time |= name == Name::Time);
                if uses_time == timed {
                    force[f.coordinate] = force[f.coordinate] + eval(spec, &f.expr, &at);
                }
            }
            project(&force, false)
        }
        shape if shape.starts_with("the rate of shape `") => {
            // s' = C q_dot at the kinematics, C read off the affine shape definitions.
            let name = quoted(shape, "the rate of shape");
            let row = spec.reduction.group.len() + spec.reduction.shape.iter().position(|s| s.name == name).unwrap();
            let (system, _) = common::shape_system(spec, &p);
            let v = rates(&p);
            vec![system[row].iter().zip(&v).fold(c(0.0), |acc, (c, v)| acc + v.scale(*c))]
        }
        other => panic!("no independent computation of {other} after reduction"),
    }
}

/// A refused symmetry of a force part, `g(R xi) - R g(xi)` (or, for the forcing,
/// `f(t, R xi) - R f(t + tau, xi)`) in the row the message names, from the numerical reduced
/// forces of [`reduced`] at the point and at its image, `R` applied by evaluating the map's
/// expressions. Rows of quasi-velocities whose image involves velocities only (the specs here).
fn symmetry_defect(spec: &Spec, m: &str, w: &Witness) -> Result<(), String> {
    let symmetry = spec
        .symmetry
        .as_ref()
        .ok_or("a symmetry refusal without [[symmetry]]")?;
    let what = if m.contains("the forcing f(t, R xi)") {
        "the time-dependent force"
    } else {
        ["the conservative force", "the dissipative force", "the applied force"]
            .into_iter()
            .find(|part| m.contains(&format!("does not hold: {part} g(R xi)")))
            .ok_or("a symmetry refusal of N, not checked numerically here")?
    };
    let row = quoted(m, "in row");
    let names = spec.state_names();
    let i = names
        .iter()
        .position(|s| *s == row)
        .ok_or("the row is not a state component")?;
    let velocity = |k: usize| match spec.reduction.state[k].0 {
        StateEntry::Velocity(a) => Some(a),
        StateEntry::Shape(_) => None,
    };
    let a = velocity(i).ok_or("the row is a shape row")?;
    let images = |p: &Point| -> Point {
        let mut q = p.clone();
        for (k, (e, _)) in symmetry.map.iter().enumerate() {
            let v = eval(spec, e, p);
            match spec.reduction.state[k].0 {
                StateEntry::Velocity(b) => q.nu[b] = v,
                StateEntry::Shape(b) => q.shape[b] = v,
            }
        }
        q
    };
    // R's row i as numbers: the image of the row's component at the unit states.
    let coefficient = |k: usize| -> f64 {
        let mut unit = point(spec, &[], 0);
        unit.nu
            .iter_mut()
            .chain(unit.shape.iter_mut())
            .for_each(|v| *v = c(0.0));
        match spec.reduction.state[k].0 {
            StateEntry::Velocity(b) => unit.nu[b] = c(1.0),
            StateEntry::Shape(b) => unit.shape[b] = c(1.0),
        }
        eval(spec, &symmetry.map[i].0, &unit).re
    };
    if (0..names.len()).any(|k| velocity(k).is_none() && coefficient(k) != 0.0) {
        return Err("the row's image involves a shape variable, not checked numerically here".into());
    }
    let shift = if symmetry.half_period {
        let omega = spec
            .forcing_frequency
            .as_ref()
            .ok_or("a half-period shift without a forcing frequency")?;
        Some(spec.parameters.iter().position(|p| p.name == omega.name).unwrap())
    } else {
        None
    };
    agrees(spec, w, &|p| {
        let mapped = reduced(spec, what, &images(p))[a].re;
        let later = match (what, shift) {
            ("the time-dependent force", Some(o)) => Point {
                t: p.t + c(std::f64::consts::PI / p.params[o].re),
                ..p.clone()
            },
            _ => p.clone(),
        };
        let g = reduced(spec, what, &later);
        let applied: f64 = (0..names.len())
            .map(|k| velocity(k).map_or(0.0, |b| coefficient(k) * g[b].re))
            .sum();
        mapped - applied
    })
}

/// The expression a message prints for the quantity before its witness, as in
/// "(it is cos(2*theta); it is 8.18e-1 at ...)"; not "a sum of N terms".
fn printed_text(message: &str) -> Option<&str> {
    let start = message.find("(it is ")? + "(it is ".len();
    let len = message[start..].find("; it is ")?;
    Some(&message[start..start + len]).filter(|t| !t.starts_with("a sum of "))
}

/// The printed expression resolved in `spec`: `Some(Err)` when it is printed but not readable.
fn shown_value(spec: &Spec, message: &str) -> Option<Result<Expr, String>> {
    let text = printed_text(message)?;
    Some(common::printed_expression(spec, text).ok_or_else(|| format!("cannot read the printed `{text}`")))
}

/// Checks one refusal against the numbers; `Err` says why it is not believed.
fn check(spec: &Spec, d: &Diagnostic) -> Result<(), String> {
    let m = d.message.as_str();
    let n = spec.coordinates.len();
    let k = spec.reduction.velocities.len();
    let need = || witness(m).ok_or_else(|| format!("no witness in: {m}"));
    if m.starts_with("the mass matrix is not symmetric") {
        // "entry (J, I) differs from entry (I, J)", 1-based; the value is M_IJ - M_JI.
        let rest = &m[m.find("entry (").unwrap() + 7..];
        let (j, rest) = rest.split_once(", ").unwrap();
        let i = &rest[..rest.find(')').unwrap()];
        let (i, j): (usize, usize) = (i.parse::<usize>().unwrap() - 1, j.parse::<usize>().unwrap() - 1);
        let Kinetic::MassMatrix { rows, .. } = &spec.kinetic else {
            return Err("a symmetry refusal without a mass matrix".into());
        };
        agrees(spec, &need()?, &|p| {
            (eval(spec, &rows[i][j], p) - eval(spec, &rows[j][i], p)).re
        })
    } else if m.starts_with("the kinetic energy is not quadratic") {
        let t = |p: &Point| kinetic(spec, p, &p.qdot);
        agrees(spec, &need()?, &|p| euler_defect(spec, p, 2.0, &t))
    } else if m.starts_with("the Rayleigh function is not quadratic") {
        let r = spec.rayleigh.as_ref().unwrap();
        agrees(spec, &need()?, &|p| euler_defect(spec, p, 2.0, &|x| eval(spec, r, x)))
    } else if m.starts_with("constraint `") && m.contains("is not affine in the velocities") {
        let name = quoted(m, "constraint");
        let constraint = spec.constraints.iter().find(|k| k.name == name).unwrap();
        let ConstraintForm::Expression(e) = &constraint.form else {
            return Err("a row of W refused as not affine".into());
        };
        // c - sum q_dot dc/dq_dot - c(q_dot = 0): Euler's defect of degree 1 less the offset.
        agrees(spec, &need()?, &|p| {
            let at_rest = Point {
                qdot: vec![c(0.0); n],
                ..p.clone()
            };
            -euler_defect(spec, p, 1.0, &|x| eval(spec, e, x)) - eval(spec, e, &at_rest).re
        })
    } else if m.starts_with("the kinematics must be affine in the quasi-velocities") {
        // The entry is the one the message is located at.
        let i = (0..n)
            .find(|&i| spec.line_column(spec.reduction.kinematics[i].span.start) == (d.line, d.column))
            .ok_or("the message is not located at a kinematics entry")?;
        agrees(spec, &need()?, &|p| {
            let f = |x: &Point| rate(spec, i, x);
            let at_rest = Point {
                nu: vec![c(0.0); k],
                ..p.clone()
            };
            let linear: f64 = (0..k)
                .map(|a| p.nu[a].re * common::complex_step(p, Slot::Nu(a), f))
                .sum();
            f(p).re - linear - f(&at_rest).re
        })
    } else if let Some(shown) = shown_value(spec, m).transpose()? {
        // The expression printed before the witness ("it is cos(2*theta); it is ...") is a
        // claim too: it must have the witness's value at the witness's point.
        let w = need()?;
        agrees(spec, &w, &|p| eval(spec, &shown, p).re)?;
        check(
            spec,
            &Diagnostic {
                message: m.replacen(&format!("(it is {}; ", printed_text(m).unwrap()), "(", 1),
                ..d.clone()
            },
        )
    } else if m.contains("W S is not zero in the column of `") {
        let name = quoted(m, "violate constraint");
        let nu = quoted(m, "in the column of");
        let a = spec.reduction.velocities.iter().position(|v| v.name == nu).unwrap();
        agrees(spec, &need()?, &|p| {
            let (w, _) = constraint_row(spec, name, p);
            (0..n)
                .map(|j| w[j] * common::complex_step(p, Slot::Nu(a), |x| rate(spec, j, x)))
                .sum()
        })
    } else if m.contains("W s + b is not zero") {
        let name = quoted(m, "violate constraint");
        agrees(spec, &need()?, &|p| {
            let (w, b) = constraint_row(spec, name, p);
            let at_rest = Point {
                nu: vec![c(0.0); k],
                ..p.clone()
            };
            (0..n).map(|j| w[j] * rate(spec, j, &at_rest).re).sum::<f64>() + b
        })
    } else if m.starts_with("the declared symmetry is not one: ") {
        let what = &m["the declared symmetry is not one: ".len()..m.find(" still depends on").unwrap()];
        let group = quoted(m, "group coordinate");
        let g = spec.coordinates.iter().position(|q| q.name == group).unwrap();
        let w = need()?;
        // The generator takes the first entry, in its order, whose derivative does not vanish.
        let derivatives = |p: &Point| -> Vec<f64> {
            let entries = reduced(spec, what, p).len();
            (0..entries)
                .map(|e| common::complex_step(p, Slot::Q(g), |x| reduced(spec, what, x)[e]))
                .collect()
        };
        let at = point(spec, &w.point, 0);
        let first = derivatives(&at)
            .iter()
            .position(|v| v.abs() > VALUE_AGREEMENT * w.value.abs())
            .ok_or_else(|| format!("{what} does not depend on `{group}` at the witness"))?;
        agrees(spec, &w, &|p| derivatives(p)[first])
    } else if m.starts_with("[[symmetry]] `") && m.contains(" does not hold: ") {
        symmetry_defect(spec, m, &need()?)
    } else if m.starts_with("the kinematics add a constraint of their own") {
        freedom(spec, m)
    } else if m.starts_with("the quasi-velocities are not independent") {
        // "the kinematics give R independent velocities": the rank of S, at points of our own.
        let given: usize = m["the quasi-velocities are not independent: the kinematics give ".len()..]
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        for filling in 0..2 {
            let p = point(spec, &[], filling);
            let cols: Vec<Vec<f64>> = (0..k)
                .map(|a| s_column(spec, a, &p).iter().map(|x| x.re).collect())
                .collect();
            if rank(&cols) != given || given >= k {
                return Err(format!("S has rank {} of {k}, the message says {given}", rank(&cols)));
            }
        }
        Ok(())
    } else if m.starts_with("the reduced mass matrix N is singular") {
        // Singular at every shape: at the example printed, if any, and at shapes of our own,
        // parameters at their defaults.
        let example = m
            .find("(for example at ")
            .map(|at| pairs(&m[at + 16..at + m[at..].find(')').unwrap()]));
        let tried = [
            (example.clone().unwrap_or_default(), 0),
            (Vec::new(), 0),
            (Vec::new(), 1),
        ];
        for (named, filling) in tried {
            let mut p = point(spec, &named, filling);
            p.params = spec.parameters.iter().map(|q| c(q.value)).collect();
            let entries = reduced(spec, "the mass matrix N", &p);
            let rows: Vec<Vec<f64>> = (0..k)
                .map(|a| (0..k).map(|b| entries[a * k + b].re).collect())
                .collect();
            if rank(&rows) == k {
                return Err(format!(
                    "N is regular at the shapes {:?}: {rows:?}",
                    p.shape.iter().map(|s| s.re).collect::<Vec<_>>()
                ));
            }
        }
        Ok(())
    } else if m.contains("cannot be solved for the coordinates") {
        // [E_group; C] q = [g; s - s0] is singular.
        let (rows, _) = common::shape_system(spec, &point(spec, &[], 0));
        if rank(&rows) < n {
            Ok(())
        } else {
            Err(format!("the shapes and the group determine q: {rows:?}"))
        }
    } else if m.contains("must be an affine function of the coordinates with numeric coefficients") {
        // Not affine somewhere, or its coefficients move with the parameters.
        let name = quoted(m, "shape variable");
        let shape = spec.reduction.shape.iter().find(|s| s.name == name).unwrap();
        let at = |p: &Point| eval(spec, &shape.expr, p).re;
        let defects: Vec<f64> = (0..2)
            .map(|filling| {
                let p = point(spec, &[], filling);
                let zero = Point {
                    q: vec![c(0.0); n],
                    ..p.clone()
                };
                let linear: f64 = (0..n)
                    .map(|j| p.q[j].re * (at(&zero.with(Slot::Q(j), c(1.0))) - at(&zero)))
                    .sum();
                at(&p) - at(&zero) - linear
            })
            .collect();
        let p = point(spec, &[], 0);
        let q = Point {
            params: point(spec, &[], 1).params,
            ..p.clone()
        };
        if defects.iter().any(|d| d.abs() > 1e-9) || (at(&p) - at(&q)).abs() > 1e-9 {
            Ok(())
        } else {
            Err(format!(
                "`{name}` is affine in q with numeric coefficients at the points tried"
            ))
        }
    } else {
        Err(format!("no numerical check for this refusal: {m}"))
    }
}

/// The direction printed by the degrees-of-freedom refusal: a unit velocity that every constraint
/// allows and that no quasi-velocity gives, at the printed coordinates (parameters at their
/// defaults, where the generator evaluates them).
fn freedom(spec: &Spec, m: &str) -> Result<(), String> {
    let n = spec.coordinates.len();
    let k = spec.reduction.velocities.len();
    let counts = &m[m.find("the constraints allow ").unwrap() + "the constraints allow ".len()..];
    let mut words = counts.split(' ');
    let allowed: usize = words.next().unwrap().parse().unwrap();
    let given: usize = counts[counts.find("the kinematics give ").unwrap() + 20..]
        .split(';')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let direction_text = &m[m.find("the velocity ").unwrap() + 13..m.find(" (at ").unwrap()];
    let at_text = &m[m.find(" (at ").unwrap() + 5..m.find(") satisfies").unwrap()];
    // Components left out are zero.
    let mut d = vec![0.0; n];
    for (name, v) in pairs(direction_text) {
        let j = spec
            .coordinate_rates
            .iter()
            .position(|r| *r == name)
            .ok_or(name.clone())?;
        d[j] = v;
    }
    let mut p = point(spec, &pairs(at_text), 0);
    p.params = spec.parameters.iter().map(|q| c(q.value)).collect();
    // Each component is rounded to 6 decimals, so a product with a unit vector may be off by
    // sqrt(n) * 5e-7 of the other's length; the rounded coordinates move W and S by about as much
    // again.
    let slack = 4.0 * (n as f64).sqrt() * POINT_ROUNDING;
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let dot = |v: &[f64]| v.iter().zip(&d).map(|(x, y)| x * y).sum::<f64>();
    if (norm(&d) - 1.0).abs() > slack {
        return Err(format!("the direction {d:?} is not a unit vector"));
    }
    let mut rows = Vec::new();
    for constraint in &spec.constraints {
        let (w, _) = constraint_row(spec, &constraint.name, &p);
        if dot(&w).abs() > slack * norm(&w) {
            return Err(format!(
                "constraint `{}` forbids {d:?}: W d = {:e}",
                constraint.name,
                dot(&w)
            ));
        }
        rows.push(w);
    }
    let mut cols = Vec::new();
    for a in 0..k {
        let s: Vec<f64> = s_column(spec, a, &p).iter().map(|x| x.re).collect();
        if dot(&s).abs() > slack * norm(&s) {
            return Err(format!(
                "{d:?} is not orthogonal to the column of S of `{}`",
                spec.reduction.velocities[a].name
            ));
        }
        cols.push(s);
    }
    if n - rank(&rows) != allowed || rank(&cols) != given || given >= allowed {
        return Err(format!(
            "W has rank {} and S rank {}, the message says {allowed} allowed and {given} given",
            rank(&rows),
            rank(&cols)
        ));
    }
    Ok(())
}

/// Refusals that claim nothing about the model, only about the size of its derivation.
fn beyond_budget(message: &str) -> bool {
    message.starts_with("expression too large")
}

fn bad_specs() -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(bad_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f.ends_with(".toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_refusal_is_true() {
    let mut checked = Vec::new();
    let mut failures = Vec::new();
    for file in bad_specs() {
        let (spec, d) = refusal(&file);
        if beyond_budget(&d.message) {
            continue;
        }
        match check(&spec, &d) {
            Ok(()) => checked.push(file),
            Err(why) => failures.push(format!("{file}: {why}\n    refused with: {d}")),
        }
    }
    assert!(failures.is_empty(), "refusals not borne out:\n{}", failures.join("\n"));
    // Every identity check of the generator is exercised by at least one spec here.
    assert!(
        checked.len() >= 29,
        "only {} refusals checked: {checked:?}",
        checked.len()
    );
}

/// The check can fail: a witness with its value or its point altered by hand is refused.
#[test]
fn altered_witnesses_are_caught() {
    let mut altered = 0;
    for file in bad_specs() {
        let (spec, d) = refusal(&file);
        let Some(w) = witness(&d.message).filter(|_| !beyond_budget(&d.message)) else {
            continue;
        };
        let printed = format!("it is {:.6e}", w.value);
        assert!(
            d.message.contains(&printed),
            "{file}: the value is not printed as parsed"
        );
        // The value off in its fifth significant digit (the rounding of the point allows a few units
        // of the seventh, or of the sixth where the quantity is steep).
        let wrong_value = d
            .message
            .replacen(&printed, &format!("it is {:.6e}", w.value * 1.0001), 1);
        // The first coordinate of the point moved by 0.01.
        let mut variants = vec![wrong_value];
        if let Some((name, v)) = w.point.first() {
            let at = format!("{name} = {v:.6}");
            variants.push(d.message.replacen(&at, &format!("{name} = {:.6}", v + 0.01), 1));
        }
        // The printed expression, doubled.
        if let Some(text) = printed_text(&d.message) {
            variants.push(d.message.replacen(text, &format!("2*({text})"), 1));
        }
        for message in variants {
            assert_ne!(message, d.message, "{file}: nothing altered");
            let tampered = Diagnostic {
                message: message.clone(),
                ..d.clone()
            };
            assert!(
                check(&spec, &tampered).is_err(),
                "{file}: the altered witness passed: {message}"
            );
            altered += 1;
        }
    }
    assert!(altered >= 20, "only {altered} alterations tried");
}

/// The direction of the degrees-of-freedom refusal, altered, is refused.
#[test]
fn an_altered_missing_direction_is_caught() {
    for file in ["kinematics_add_a_constraint.toml", "knife_edge_without_steering.toml"] {
        let (spec, d) = refusal(file);
        assert!(check(&spec, &d).is_ok(), "{file}: {d}");
        let at = d.message.find("the velocity ").unwrap() + "the velocity ".len();
        let rest = &d.message[at..];
        let first = &rest[..rest.find(", ").unwrap()];
        let (name, v) = first.split_once(" = ").unwrap();
        let v: f64 = v.parse().unwrap();
        let message = d.message.replacen(first, &format!("{name} = {:.6}", v + 0.01), 1);
        let tampered = Diagnostic { message, ..d.clone() };
        assert!(check(&spec, &tampered).is_err(), "{file}: altered direction passed");
    }
}

#[test]
fn witnesses_are_parsed() {
    let w = witness("W S is not zero (it is cos(2*theta); it is 8.183443e-1 at theta = 2.835457, k = -1.5)").unwrap();
    assert_eq!(w.value, 0.8183443);
    assert_eq!(w.point, vec![("theta".to_string(), 2.835457), ("k".to_string(), -1.5)]);
    let w = witness("the difference: it is -1.000000e0); make").unwrap();
    assert_eq!((w.value, w.point.len()), (-1.0, 0));
    assert!(witness("no number here: it is cos(x)").is_none());
}

/// The check can fail on the model side too: each refusal, held against its spec corrected by
/// hand, is not borne out.
#[test]
fn refusals_of_corrected_specs_are_caught() {
    #[rustfmt::skip]
    let corrections = [
        ("kinematics_violate_constraint.toml", "x_dot = \"u*sin(theta)\", y_dot = \"u*cos(theta)\"", "x_dot = \"u*cos(theta)\", y_dot = \"u*sin(theta)\""),
        ("drift_violates_constraint.toml", "x_dot = \"c*sin(y)\"", "x_dot = \"c*cos(y)\""),
        ("symmetry_broken_by_potential.toml", "potential = \"x^2/2\"", "potential = \"1/2\""),
        ("mass_matrix_depends_on_group.toml", "(m + x^2)*y_dot^2", "(m + (x - y)^2)*y_dot^2"),
        ("kinetic_not_quadratic.toml", "x_dot^2/2 + x_dot^3", "x_dot^2/2 + x_dot^2"),
        ("knife_edge_without_steering.toml", "-sin(theta)*x_dot + cos(theta)*y_dot", "cos(theta)*x_dot + sin(theta)*y_dot"),
        ("singular_n.toml", "(x_dot + y_dot)^2/2", "(x_dot^2 + y_dot^2)/2"),
        ("dependent_quasi_velocities.toml", "a + 2*b", "0*a + 0*b"),
        ("singular_n_with_shapes.toml", "(x_dot + y_dot)^2", "(x_dot^2 + y_dot^2)"),
        ("row_constraint_violated.toml", "y_dot = \"u*sin(theta) + w\"", "y_dot = \"u*sin(theta)\""),
        ("kinematics_product_of_velocities.toml", "a*v*w*cos(x)", "a*w*cos(x)"),
        ("offset_mass_depends_on_group.toml", "[\"x + l*cos(theta)\", \"y + l*sin(theta)\"]", "[\"x + l\", \"y\"]"),
        ("shape_rate_depends_on_group.toml", "\"-sin(y)*x_dot + cos(y)*z_dot\"\n[reduction]\nvelocities = [\"v\", \"w\"]\nkinematics = { x_dot = \"v*cos(y)\", z_dot = \"v*sin(y)\"", "\"z_dot\"\n[reduction]\nvelocities = [\"v\", \"w\"]\nkinematics = { x_dot = \"v\", z_dot = \"0\""),
        ("energy_depends_on_group.toml", "\"x_dot - c*x\"\n[reduction]\nvelocities = [\"v\"]\nkinematics = { x_dot = \"c*x\"", "\"x_dot - c*y\"\n[reduction]\nvelocities = [\"v\"]\nkinematics = { x_dot = \"c*y\""),
        ("time_dependent_force_depends_on_group.toml", "A*cos(Omega*t)*x", "A*cos(Omega*t)*(x - y)"),
        ("applied_force_depends_on_group.toml", "-k*x*cos(x)", "-k*(x - y)*cos(x - y)"),
        ("shape_not_invertible.toml", "s = \"2*a\"", "s = \"2*b\""),
        ("shape_not_linear.toml", "s = \"sin(b)\"", "s = \"b\""),
    ];
    for (file, from, to) in corrections {
        let (_, d) = refusal(file);
        let source = std::fs::read_to_string(bad_dir().join(file)).unwrap();
        assert!(source.contains(from), "{file}: `{from}` not found");
        let corrected = source.replacen(from, to, 1);
        let spec = Spec::parse(file, &corrected).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(
            check(&spec, &d).is_err(),
            "{file}: the refusal passed against the corrected spec: {d}"
        );
    }
}

/// A regular N whose entries differ by fourteen orders of magnitude (a heavy body and a light
/// one, in SI units): the generator calls it singular, because its pivots are measured against the
/// largest entry of the whole matrix, not against their own row and column.
#[test]
fn a_badly_scaled_regular_n_is_not_refused() {
    let source = r#"
[model]
name = "heavy_and_light"
[parameters]
M = 1e7
m = 1e-7
[coordinates]
names = ["x", "y"]
[energy]
kinetic = "(M*x_dot^2 + m*y_dot^2)/2"
[reduction]
velocities = ["vx", "vy"]
kinematics = { x_dot = "vx", y_dot = "vy" }
group = ["x", "y"]
state = ["vx", "vy"]
"#;
    let spec = Spec::parse("heavy_and_light.toml", source).unwrap();
    if let Err(d) = codegen::program(&spec) {
        check(&spec, &d).unwrap_or_else(|why| panic!("a false refusal: {d}\n  {why}"));
    }
}
