//! Name resolution: from the raw sections to a `Spec` whose expressions refer to indices.
//!
//! In order, each step reporting the first error in the file among those it finds:
//! 1. declarations: every name is declared once across parameters, definitions, coordinates,
//!    velocities, shape variables and outputs, and none is a function name, `t`, or the
//!    `NAME_dot` of a coordinate; body and constraint names are distinct;
//! 2. references by name outside expressions: force keys and group entries are coordinates,
//!    kinematics has exactly one `COORD_dot` key per coordinate, state is a permutation of the
//!    velocities and shape variables;
//! 3. unknown names in expressions;
//! 4. cycles among definitions, and their dependency order (stable with respect to the file);
//! 5. contexts: each place may use only certain kinds of names. A definition carries every kind
//!    it uses, transitively, and is checked at each place it is used;
//! 6. the symmetry map: its keys and the names in its expressions are state components (a
//!    shape variable named like its coordinate is the shape variable here), each key once, and
//!    a half-period time shift needs a forcing frequency.

use std::collections::{BTreeMap, BTreeSet};

use crate::ast::{Expr, ExprKind, Func, Name, RawKind};
use crate::diagnostic::{Diagnostic, FirstError, Source};
use crate::schema::{Document, Item, LExpr, RawForm, RawKinetic, RawSymmetry};
use crate::span::Span;
use crate::spec::{
    Body, Constraint, ConstraintForm, Definition, Force, Kinetic, Named, Output, Reduction, Shape, Spec, StateEntry,
    Symmetry,
};
use crate::suggest::{closest, quoted_list};

type R<T> = Result<T, Diagnostic>;

/// What a name refers to, before definitions are put in dependency order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sym {
    Parameter(usize),
    /// Index in file order.
    Definition(usize),
    Coordinate(usize),
    Rate(usize),
    Velocity(usize),
    Shape(usize),
    Time,
    Pi,
}

/// Kinds of names a place may use, as bits. Parameters are allowed everywhere and are no kind;
/// a definition has the kinds of everything it uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
struct Kinds(u8);

const COORDINATES: Kinds = Kinds(1);
const RATES: Kinds = Kinds(2);
const VELOCITIES: Kinds = Kinds(4);
const TIME: Kinds = Kinds(8);
const SHAPES: Kinds = Kinds(16);

impl Kinds {
    const fn or(self, other: Kinds) -> Kinds {
        Kinds(self.0 | other.0)
    }

    fn contains(self, other: Kinds) -> bool {
        self.0 & other.0 == other.0
    }
}

/// Each kind, singular (for "velocity `u`") and plural (for "may use ..."), in the order
/// messages name them.
const KINDS: [(Kinds, &str, &str); 5] = [
    (COORDINATES, "coordinate", "coordinates"),
    (RATES, "coordinate velocity", "coordinate velocities (`x_dot`)"),
    (VELOCITIES, "velocity", "velocities"),
    (TIME, "time", "time `t`"),
    (SHAPES, "shape variable", "shape variables"),
];

const IN_Q: Kinds = COORDINATES;
const IN_Q_QDOT: Kinds = COORDINATES.or(RATES);
const IN_T_Q_QDOT: Kinds = TIME.or(COORDINATES).or(RATES);
/// Kinematics may move with time (`q_dot = S(q) nu + s(q, t)`: a belt, a turntable driven at a
/// prescribed rate), and so may the constraints they solve.
const IN_T_Q_NU: Kinds = TIME.or(COORDINATES).or(VELOCITIES);
/// Definitions may use anything an expression can name; their uses are what is checked.
const IN_DEFINITIONS: Kinds = COORDINATES.or(RATES).or(VELOCITIES).or(TIME);

fn allowed_phrase(allowed: Kinds) -> String {
    let mut parts = vec!["parameters", "definitions"];
    parts.extend(
        KINDS
            .iter()
            .filter(|(k, _, _)| allowed.contains(*k))
            .map(|(_, _, plural)| *plural),
    );
    match parts.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => parts.join(""),
    }
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

pub(crate) fn resolve(src: &Source<'_>, doc: Document) -> R<Spec> {
    check_declarations(src, &doc)?;
    let references = check_references(src, &doc)?;
    let symbols = symbols(&doc);
    let places = places(&doc);
    check_unknown_names(src, &doc, &symbols, &places)?;
    let order = definition_order(src, &doc, &symbols)?;
    check_contexts(src, &doc, &symbols, &places, &order)?;
    let symmetry = symmetry(src, &doc)?;
    let mut spec = build(src, doc, &symbols, &order, references);
    spec.symmetry = symmetry;
    Ok(spec)
}

struct Declaration<'a> {
    name: &'a str,
    span: Span,
    kind: &'static str,
}

fn check_declarations(src: &Source<'_>, doc: &Document) -> R<()> {
    let coordinates: BTreeSet<&str> = doc.coordinates.iter().map(|c| c.name.as_str()).collect();
    let mut declarations: Vec<Declaration<'_>> = Vec::new();
    for p in &doc.parameters {
        declarations.push(Declaration {
            name: &p.name,
            span: p.span,
            kind: "parameter",
        });
    }
    for d in &doc.definitions {
        declarations.push(Declaration {
            name: &d.name,
            span: d.span,
            kind: "definition",
        });
    }
    for c in &doc.coordinates {
        declarations.push(Declaration {
            name: &c.name,
            span: c.span,
            kind: "coordinate",
        });
    }
    for v in &doc.reduction.velocities {
        declarations.push(Declaration {
            name: &v.name,
            span: v.span,
            kind: "velocity",
        });
    }
    let mut errors = FirstError::default();
    for s in &doc.reduction.shape {
        if coordinates.contains(s.name.as_str()) {
            // The shape variable is the coordinate itself (`shape = { delta = "delta" }`):
            // one name for one quantity. Anything else under that name would be two.
            let identity = matches!(&s.expr.expr.kind, RawKind::Name(n) if *n == s.name);
            if !identity {
                errors.push(
                    s.span,
                    src.error(
                        s.span,
                        format!(
                            "shape variable `{}` has the name of coordinate `{}` but is not equal to it",
                            s.name, s.name
                        ),
                        Some(format!("rename the shape variable, or define it as \"{}\"", s.name)),
                    ),
                );
            }
        } else {
            declarations.push(Declaration {
                name: &s.name,
                span: s.span,
                kind: "shape variable",
            });
        }
    }
    for o in &doc.outputs {
        declarations.push(Declaration {
            name: &o.name,
            span: o.span,
            kind: "output",
        });
    }
    declarations.sort_by_key(|d| d.span.start);
    let mut seen: BTreeMap<&str, &Declaration<'_>> = BTreeMap::new();
    for d in &declarations {
        let a = article(d.kind);
        let reserved = if Func::from_name(d.name).is_some() {
            Some(format!("`{}` cannot be {a} {} name: it is a function", d.name, d.kind))
        } else if d.name == "t" {
            Some(format!("`t` cannot be {a} {} name: it is time", d.kind))
        } else if d.name == "pi" {
            Some(format!("`pi` cannot be {a} {} name: it is the number pi", d.kind))
        } else {
            d.name
                .strip_suffix("_dot")
                .filter(|base| coordinates.contains(base))
                .map(|base| {
                    format!(
                        "`{}` cannot be {a} {} name: it is the velocity of coordinate `{base}`",
                        d.name, d.kind
                    )
                })
        };
        if let Some(message) = reserved {
            errors.push(d.span, src.error(d.span, message, Some("rename it".into())));
            continue;
        }
        match seen.get(d.name) {
            Some(first) => errors.push(
                d.span,
                src.error(
                    d.span,
                    format!(
                        "`{}` is defined twice: as {} {} and as {a} {}",
                        d.name,
                        article(first.kind),
                        first.kind,
                        d.kind
                    ),
                    Some(format!(
                        "every name is defined exactly once; the first is at {}",
                        src.position(first.span)
                    )),
                ),
            ),
            None => {
                seen.insert(d.name, d);
            }
        }
    }
    let mut distinct = |names: Vec<&Named>, what: &str| {
        let mut first: BTreeMap<&str, Span> = BTreeMap::new();
        for n in names {
            if let Some(at) = first.get(n.name.as_str()) {
                errors.push(
                    n.span,
                    src.error(
                        n.span,
                        format!("two {what} are named `{}`", n.name),
                        Some(format!("rename one of them; the first is at {}", src.position(*at))),
                    ),
                );
            } else {
                first.insert(&n.name, n.span);
            }
        }
    };
    if let RawKinetic::Bodies(bodies) = &doc.kinetic {
        distinct(bodies.iter().map(|b| &b.name).collect(), "bodies");
    }
    distinct(doc.constraints.iter().map(|c| &c.name).collect(), "constraints");
    errors.finish()
}

/// Indices found by `check_references`.
struct References {
    forces: Vec<usize>,
    group: Vec<(usize, Span)>,
    /// For each coordinate, the index of its entry in `doc.reduction.kinematics`.
    kinematics: Vec<usize>,
    state: Vec<(StateEntry, Span)>,
}

fn not_found_help(name: &str, candidates: &[&str], what: &str) -> String {
    match closest(name, candidates.iter().copied()) {
        Some(c) => format!("did you mean `{c}`?"),
        None => format!("the {what} are {}", quoted_list(candidates)),
    }
}

fn check_references(src: &Source<'_>, doc: &Document) -> R<References> {
    let mut errors = FirstError::default();
    let coordinate_names: Vec<&str> = doc.coordinates.iter().map(|c| c.name.as_str()).collect();
    let coordinate = |name: &str| coordinate_names.iter().position(|c| *c == name);
    let not_coordinate = |errors: &mut FirstError, name: &str, at: Span, place: &str| {
        errors.push(
            at,
            src.error(
                at,
                format!("`{name}` in {place} is not a coordinate"),
                Some(not_found_help(name, &coordinate_names, "coordinates")),
            ),
        );
    };

    let mut forces = Vec::new();
    for f in &doc.forces {
        match coordinate(&f.name) {
            Some(i) => forces.push(i),
            None => not_coordinate(&mut errors, &f.name, f.span, "[forces]"),
        }
    }

    let mut group = Vec::new();
    for g in &doc.reduction.group {
        match coordinate(&g.name) {
            Some(i) if group.iter().any(|(j, _)| *j == i) => errors.push(
                g.span,
                src.error(
                    g.span,
                    format!("`{}` appears twice in [reduction] group", g.name),
                    Some("list each group coordinate once".into()),
                ),
            ),
            Some(i) => group.push((i, g.span)),
            None => not_coordinate(&mut errors, &g.name, g.span, "[reduction] group"),
        }
    }

    let rates: Vec<String> = coordinate_names.iter().map(|c| format!("{c}_dot")).collect();
    let rate_names: Vec<&str> = rates.iter().map(String::as_str).collect();
    let mut kinematics: Vec<Option<usize>> = vec![None; coordinate_names.len()];
    // A misspelt key explains a missing entry better than the entry's absence does.
    let mut misspelt = false;
    for (k, item) in doc.reduction.kinematics.iter().enumerate() {
        match rate_names.iter().position(|r| *r == item.name) {
            Some(i) => {
                if let Some(slot) = kinematics.get_mut(i) {
                    *slot = Some(k);
                }
            }
            None => {
                misspelt = true;
                errors.push(
                    item.span,
                    src.error(
                        item.span,
                        format!(
                            "`{}` in [reduction] kinematics is not the velocity of a coordinate",
                            item.name
                        ),
                        Some(not_found_help(&item.name, &rate_names, "keys of kinematics")),
                    ),
                );
            }
        }
    }
    let missing: Vec<&str> = rate_names
        .iter()
        .zip(&kinematics)
        .filter(|(_, k)| k.is_none())
        .map(|(r, _)| *r)
        .collect();
    if !missing.is_empty() && !misspelt {
        let at = doc.reduction.kinematics_span;
        errors.push(
            at,
            src.error(
                at,
                format!("[reduction] kinematics has no entry for {}", quoted_list(&missing)),
                Some(format!("give one entry per coordinate: {}", quoted_list(&rate_names))),
            ),
        );
    }

    let velocities: Vec<&str> = doc.reduction.velocities.iter().map(|v| v.name.as_str()).collect();
    let shapes: Vec<&str> = doc.reduction.shape.iter().map(|s| s.name.as_str()).collect();
    let expected: Vec<&str> = velocities.iter().chain(&shapes).copied().collect();
    let mut state: Vec<(StateEntry, Span)> = Vec::new();
    let mut misspelt = false;
    for entry in &doc.reduction.state {
        let name = entry.name.as_str();
        let found = match velocities.iter().position(|v| *v == name) {
            Some(i) => Some(StateEntry::Velocity(i)),
            None => shapes.iter().position(|s| *s == name).map(StateEntry::Shape),
        };
        match found {
            Some(e) if state.iter().any(|(s, _)| *s == e) => errors.push(
                entry.span,
                src.error(
                    entry.span,
                    format!("`{name}` appears twice in [reduction] state"),
                    Some("the state lists every velocity and shape variable exactly once".into()),
                ),
            ),
            Some(e) => state.push((e, entry.span)),
            None => {
                misspelt = true;
                errors.push(
                    entry.span,
                    src.error(
                        entry.span,
                        format!("`{name}` in [reduction] state is neither a velocity nor a shape variable"),
                        Some(not_found_help(name, &expected, "velocities and shape variables")),
                    ),
                );
            }
        }
    }
    let listed: Vec<&str> = doc.reduction.state.iter().map(|s| s.name.as_str()).collect();
    let missing: Vec<&str> = expected.iter().filter(|e| !listed.contains(e)).copied().collect();
    if !missing.is_empty() && !misspelt {
        let at = doc.reduction.state_span;
        errors.push(
            at,
            src.error(
                at,
                format!("[reduction] state is missing {}", quoted_list(&missing)),
                Some("the state lists every velocity and shape variable exactly once".into()),
            ),
        );
    }
    check_roles(src, doc, &mut errors);
    errors.finish()?;
    Ok(References {
        forces,
        group,
        kinematics: kinematics.into_iter().flatten().collect(),
        state,
    })
}

/// `[model] forcing_frequency` names a parameter; `[locomotion]` names a state component, a
/// group coordinate and two distinct outputs.
fn check_roles(src: &Source<'_>, doc: &Document, errors: &mut FirstError) {
    let mut expect = |named: &Named, candidates: &[&str], place: &str, what: &str, plural: &str| {
        if !candidates.contains(&named.name.as_str()) {
            let help = if candidates.is_empty() {
                format!("the spec has no {plural}: remove {place}")
            } else {
                not_found_help(&named.name, candidates, plural)
            };
            errors.push(
                named.span,
                src.error(
                    named.span,
                    format!("`{}` in {place} is not {} {what}", named.name, article(what)),
                    Some(help),
                ),
            );
        }
    };
    let parameters: Vec<&str> = doc.parameters.iter().map(|p| p.name.as_str()).collect();
    if let Some(p) = &doc.forcing_frequency {
        expect(p, &parameters, "[model] forcing_frequency", "parameter", "parameters");
    }
    let roles = &doc.locomotion;
    if let Some(rate) = &roles.heading_rate {
        let state: Vec<&str> = doc.reduction.state.iter().map(|s| s.name.as_str()).collect();
        expect(
            rate,
            &state,
            "[locomotion] heading_rate",
            "state component",
            "state components",
        );
    }
    if let Some(heading) = &roles.heading {
        let group: Vec<&str> = doc.reduction.group.iter().map(|g| g.name.as_str()).collect();
        expect(
            heading,
            &group,
            "[locomotion] heading",
            "group coordinate",
            "group coordinates",
        );
    }
    if let Some([x, y]) = &roles.position {
        let outputs: Vec<&str> = doc.outputs.iter().map(|o| o.name.as_str()).collect();
        expect(x, &outputs, "[locomotion] position", "output", "outputs");
        expect(y, &outputs, "[locomotion] position", "output", "outputs");
        if x.name == y.name {
            errors.push(
                y.span,
                src.error(
                    y.span,
                    format!("[locomotion] position names `{}` twice", y.name),
                    Some("name the output of x, then the output of y: position = [\"px\", \"py\"]".into()),
                ),
            );
        }
    }
}

fn symbols(doc: &Document) -> BTreeMap<String, Sym> {
    let mut symbols = BTreeMap::new();
    // Shapes first: a shape variable that is a coordinate (`delta = "delta"`) is the
    // coordinate when used in an expression.
    for (i, s) in doc.reduction.shape.iter().enumerate() {
        symbols.insert(s.name.clone(), Sym::Shape(i));
    }
    for (i, p) in doc.parameters.iter().enumerate() {
        symbols.insert(p.name.clone(), Sym::Parameter(i));
    }
    for (i, d) in doc.definitions.iter().enumerate() {
        symbols.insert(d.name.clone(), Sym::Definition(i));
    }
    for (i, c) in doc.coordinates.iter().enumerate() {
        symbols.insert(c.name.clone(), Sym::Coordinate(i));
        symbols.insert(format!("{}_dot", c.name), Sym::Rate(i));
    }
    for (i, v) in doc.reduction.velocities.iter().enumerate() {
        symbols.insert(v.name.clone(), Sym::Velocity(i));
    }
    symbols.insert("t".to_string(), Sym::Time);
    symbols.insert("pi".to_string(), Sym::Pi);
    symbols
}

/// Every expression of the document with the kinds its place allows, in file order.
fn places(doc: &Document) -> Vec<(&LExpr, Kinds)> {
    let mut places: Vec<(&LExpr, Kinds)> = Vec::new();
    places.extend(doc.definitions.iter().map(|d| (&d.expr, IN_DEFINITIONS)));
    match &doc.kinetic {
        RawKinetic::MassMatrix { rows, .. } => {
            places.extend(rows.iter().flatten().map(|e| (e, IN_Q)));
        }
        RawKinetic::Expression(e) => places.push((e, IN_Q_QDOT)),
        RawKinetic::Bodies(bodies) => {
            for b in bodies {
                let [x, y] = &b.position;
                places.extend([&b.mass, &b.inertia, x, y, &b.angle].map(|e| (e, IN_Q)));
            }
        }
    }
    places.extend(doc.potential.iter().map(|e| (e, IN_Q)));
    for c in &doc.constraints {
        match &c.form {
            RawForm::Row(row) => places.extend(row.iter().map(|e| (e, IN_Q))),
            RawForm::Expression(e) => places.push((e, IN_T_Q_QDOT)),
        }
    }
    places.extend(doc.rayleigh.iter().map(|e| (e, IN_Q_QDOT)));
    places.extend(doc.forces.iter().map(|f| (&f.expr, IN_T_Q_QDOT)));
    places.extend(doc.reduction.kinematics.iter().map(|k| (&k.expr, IN_T_Q_NU)));
    places.extend(doc.reduction.shape.iter().map(|s| (&s.expr, IN_Q)));
    places.extend(doc.outputs.iter().map(|o| (&o.expr, IN_Q)));
    places.sort_by_key(|(e, _)| e.expr.span.start);
    places
}

fn check_unknown_names(
    src: &Source<'_>,
    doc: &Document,
    symbols: &BTreeMap<String, Sym>,
    places: &[(&LExpr, Kinds)],
) -> R<()> {
    let mut errors = FirstError::default();
    for (place, _) in places {
        place.expr.for_each_name(&mut |name, at| {
            if symbols.contains_key(name) {
                return;
            }
            let (message, help) = if doc.outputs.iter().any(|o| o.name == name) {
                (
                    format!(
                        "output `{name}` cannot appear in {}: outputs are results, not inputs",
                        place.label
                    ),
                    "to use it in expressions, move it to [definitions]".to_string(),
                )
            } else {
                let help = match closest(name, symbols.keys().map(String::as_str)) {
                    Some(c) => format!("did you mean `{c}`?"),
                    None => "define it in [parameters], [definitions] or [coordinates]".to_string(),
                };
                (format!("unknown name `{name}` in {}", place.label), help)
            };
            errors.push(at, src.error(at, message, Some(help)));
        });
    }
    errors.finish()
}

/// The definitions used directly by each definition, by file index.
fn dependencies(doc: &Document, symbols: &BTreeMap<String, Sym>) -> Vec<BTreeSet<usize>> {
    doc.definitions
        .iter()
        .map(|d| {
            let mut uses = BTreeSet::new();
            d.expr.expr.for_each_name(&mut |name, _| {
                if let Some(Sym::Definition(j)) = symbols.get(name) {
                    uses.insert(*j);
                }
            });
            uses
        })
        .collect()
}

/// File indices of the definitions in dependency order, or the error naming a cycle.
/// Among definitions ready at the same time the earliest in the file goes first, so the
/// order is the file order wherever dependencies allow.
fn definition_order(src: &Source<'_>, doc: &Document, symbols: &BTreeMap<String, Sym>) -> R<Vec<usize>> {
    let uses = dependencies(doc, symbols);
    let n = uses.len();
    let mut used_by: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, deps) in uses.iter().enumerate() {
        for &j in deps {
            if let Some(users) = used_by.get_mut(j) {
                users.push(i);
            }
        }
    }
    let mut waiting: Vec<usize> = uses.iter().map(BTreeSet::len).collect();
    let mut ready: BTreeSet<usize> = (0..n).filter(|&i| waiting.get(i) == Some(&0)).collect();
    let mut order = Vec::with_capacity(n);
    let mut done = vec![false; n];
    while let Some(i) = ready.pop_first() {
        order.push(i);
        if let Some(flag) = done.get_mut(i) {
            *flag = true;
        }
        for &user in used_by.get(i).map_or(&[][..], Vec::as_slice) {
            if let Some(count) = waiting.get_mut(user) {
                *count = count.saturating_sub(1);
                if *count == 0 {
                    ready.insert(user);
                }
            }
        }
    }
    if order.len() == n {
        return Ok(order);
    }
    // Every definition left over waits on another left-over one, so walking from any of them
    // along left-over dependencies must come back to a definition already on the path.
    let start = (0..n).find(|&i| !done.get(i).copied().unwrap_or(true)).unwrap_or(0);
    let mut path: Vec<usize> = Vec::new();
    let mut current = start;
    let cycle = loop {
        if let Some(p) = path.iter().position(|&x| x == current) {
            break path.get(p..).map(<[usize]>::to_vec).unwrap_or_default();
        }
        path.push(current);
        let next = uses
            .get(current)
            .and_then(|deps| deps.iter().copied().find(|&d| !done.get(d).copied().unwrap_or(true)));
        match next {
            Some(d) if path.len() <= n => current = d,
            _ => break path.clone(),
        }
    };
    // Start the cycle at its earliest definition in the file, where the error is reported.
    let first = cycle.iter().enumerate().min_by_key(|&(_, &d)| d).map_or(0, |(k, _)| k);
    let mut rotated: Vec<usize> = cycle
        .iter()
        .skip(first)
        .chain(cycle.iter().take(first))
        .copied()
        .collect();
    if let Some(&head) = rotated.first() {
        rotated.push(head);
    }
    let names: Vec<&str> = rotated
        .iter()
        .filter_map(|&d| doc.definitions.get(d).map(|x| x.name.as_str()))
        .collect();
    let at = rotated
        .first()
        .and_then(|&d| doc.definitions.get(d))
        .map_or(Span::default(), |d| d.span);
    Err(src.error(
        at,
        format!("definitions form a cycle: {}", names.join(" -> ")),
        Some("each arrow means \"uses\"; a definition may not depend on itself".into()),
    ))
}

fn direct_kind(sym: Sym) -> Kinds {
    match sym {
        Sym::Parameter(_) | Sym::Definition(_) | Sym::Pi => Kinds::default(),
        Sym::Coordinate(_) => COORDINATES,
        Sym::Rate(_) => RATES,
        Sym::Velocity(_) => VELOCITIES,
        Sym::Shape(_) => SHAPES,
        Sym::Time => TIME,
    }
}

fn check_contexts(
    src: &Source<'_>,
    doc: &Document,
    symbols: &BTreeMap<String, Sym>,
    places: &[(&LExpr, Kinds)],
    order: &[usize],
) -> R<()> {
    let uses = dependencies(doc, symbols);
    let mut kinds = vec![Kinds::default(); doc.definitions.len()];
    // Dependency order: every definition's uses are complete before it is reached.
    for &i in order {
        let mut k = Kinds::default();
        if let Some(d) = doc.definitions.get(i) {
            d.expr.expr.for_each_name(&mut |name, _| {
                if let Some(&sym) = symbols.get(name) {
                    k = k.or(direct_kind(sym));
                }
            });
        }
        for &j in uses.get(i).into_iter().flatten() {
            k = k.or(kinds.get(j).copied().unwrap_or_default());
        }
        if let Some(slot) = kinds.get_mut(i) {
            *slot = k;
        }
    }
    let mut errors = FirstError::default();
    for (place, allowed) in places {
        place.expr.for_each_name(&mut |name, at| {
            let Some(&sym) = symbols.get(name) else {
                return;
            };
            let used = match sym {
                Sym::Definition(i) => kinds.get(i).copied().unwrap_or_default(),
                other => direct_kind(other),
            };
            let Some((kind, singular, _)) = KINDS
                .iter()
                .find(|(k, _, _)| used.contains(*k) && !allowed.contains(*k))
            else {
                return;
            };
            let message = match sym {
                Sym::Definition(i) => format!(
                    "definition `{name}` cannot appear in {}: it depends on {singular} `{}`",
                    place.label,
                    witness(doc, symbols, &uses, &kinds, i, *kind)
                ),
                _ => format!("{singular} `{name}` cannot appear in {}", place.label),
            };
            let help = format!("{} may use {}", place.label, allowed_phrase(*allowed));
            errors.push(at, src.error(at, message, Some(help)));
        });
    }
    errors.finish()
}

/// A name of `kind` that definition `def` uses, directly or through other definitions.
fn witness(
    doc: &Document,
    symbols: &BTreeMap<String, Sym>,
    uses: &[BTreeSet<usize>],
    kinds: &[Kinds],
    def: usize,
    kind: Kinds,
) -> String {
    let mut current = def;
    // Definitions are acyclic here, so the walk ends within as many steps as there are.
    for _ in 0..=doc.definitions.len() {
        let Some(d) = doc.definitions.get(current) else {
            break;
        };
        let mut found: Option<&str> = None;
        d.expr.expr.for_each_name(&mut |name, _| {
            if found.is_none() && symbols.get(name).is_some_and(|&s| direct_kind(s) == kind) {
                found = Some(name);
            }
        });
        if let Some(name) = found {
            return name.to_string();
        }
        let next = uses.get(current).and_then(|deps| {
            deps.iter()
                .copied()
                .find(|&j| kinds.get(j).is_some_and(|k| k.contains(kind)))
        });
        match next {
            Some(j) => current = j,
            None => break,
        }
    }
    "?".to_string()
}

fn build(
    src: &Source<'_>,
    doc: Document,
    symbols: &BTreeMap<String, Sym>,
    order: &[usize],
    references: References,
) -> Spec {
    let mut position = vec![0; doc.definitions.len()];
    for (sorted, &file_index) in order.iter().enumerate() {
        if let Some(slot) = position.get_mut(file_index) {
            *slot = sorted;
        }
    }
    let name_of = |text: &str| -> Option<Name> {
        symbols.get(text).map(|sym| match *sym {
            Sym::Parameter(i) => Name::Parameter(i),
            Sym::Definition(i) => Name::Definition(position.get(i).copied().unwrap_or(i)),
            Sym::Coordinate(i) => Name::Coordinate(i),
            Sym::Rate(i) => Name::CoordinateRate(i),
            Sym::Velocity(i) => Name::Velocity(i),
            Sym::Shape(i) => Name::Shape(i),
            Sym::Time => Name::Time,
            Sym::Pi => Name::Pi,
        })
    };
    let ex = |e: &LExpr| -> Expr { e.expr.resolve(&name_of) };

    let definitions = order
        .iter()
        .filter_map(|&i| doc.definitions.get(i))
        .map(|d: &Item| Definition {
            name: d.name.clone(),
            expr: ex(&d.expr),
            span: d.span,
        })
        .collect();
    let kinetic = match &doc.kinetic {
        RawKinetic::MassMatrix { rows, span } => Kinetic::MassMatrix {
            rows: rows.iter().map(|row| row.iter().map(ex).collect()).collect(),
            span: *span,
        },
        RawKinetic::Expression(e) => Kinetic::Expression(ex(e)),
        RawKinetic::Bodies(bodies) => Kinetic::Bodies(
            bodies
                .iter()
                .map(|b| Body {
                    name: b.name.name.clone(),
                    mass: ex(&b.mass),
                    inertia: ex(&b.inertia),
                    position: b.position.each_ref().map(ex),
                    angle: ex(&b.angle),
                    span: b.span,
                })
                .collect(),
        ),
    };
    let constraints = doc
        .constraints
        .iter()
        .map(|c| Constraint {
            name: c.name.name.clone(),
            form: match &c.form {
                RawForm::Row(row) => ConstraintForm::Row(row.iter().map(ex).collect()),
                RawForm::Expression(e) => ConstraintForm::Expression(ex(e)),
            },
            span: c.span,
        })
        .collect();
    let mut forces: Vec<Force> = doc
        .forces
        .iter()
        .zip(&references.forces)
        .map(|(f, &coordinate)| Force {
            coordinate,
            expr: ex(&f.expr),
            span: f.span,
        })
        .collect();
    forces.sort_by_key(|f| f.coordinate);
    let kinematics = references
        .kinematics
        .iter()
        .filter_map(|&k| doc.reduction.kinematics.get(k))
        .map(|item| ex(&item.expr))
        .collect();
    let shape = doc
        .reduction
        .shape
        .iter()
        .map(|s| Shape {
            name: s.name.clone(),
            expr: ex(&s.expr),
            span: s.span,
        })
        .collect();
    let outputs = doc
        .outputs
        .iter()
        .map(|o| Output {
            name: o.name.clone(),
            expr: ex(&o.expr),
            span: o.span,
        })
        .collect();
    let coordinate_rates = doc.coordinates.iter().map(|c| format!("{}_dot", c.name)).collect();
    Spec {
        file: src.file.to_string(),
        source: src.text.to_string(),
        name: doc.name.name.clone(),
        name_span: doc.name.span,
        description: doc.description.clone(),
        forcing_frequency: doc.forcing_frequency.clone(),
        parameters: doc.parameters.clone(),
        definitions,
        coordinates: doc.coordinates.clone(),
        coordinate_rates,
        kinetic,
        potential: doc.potential.as_ref().map(ex),
        constraints,
        rayleigh: doc.rayleigh.as_ref().map(ex),
        forces,
        reduction: Reduction {
            velocities: doc.reduction.velocities.clone(),
            kinematics,
            kinematics_span: doc.reduction.kinematics_span,
            group: references.group,
            shape,
            state: references.state,
            span: doc.reduction.span,
        },
        outputs,
        locomotion: doc.locomotion.clone(),
        symmetry: None,
    }
}

/// The checked `[[symmetry]]` (step 6 of the module doc), its map in state order.
fn symmetry(src: &Source<'_>, doc: &Document) -> R<Option<Symmetry>> {
    let Some(RawSymmetry {
        name,
        map,
        map_span,
        time_shift,
        span,
    }) = &doc.symmetry
    else {
        return Ok(None);
    };
    let red = &doc.reduction;
    let state: Vec<&str> = red.state.iter().map(|s| s.name.as_str()).collect();
    let state_name = |text: &str| -> Option<Name> {
        if let Some(i) = red.velocities.iter().position(|v| v.name == text) {
            return Some(Name::Velocity(i));
        }
        red.shape.iter().position(|s| s.name == text).map(Name::Shape)
    };
    let place = format!("the map of [[symmetry]] `{}`", name.name);
    let mut images: Vec<Option<(Expr, Span)>> = vec![None; state.len()];
    for item in map {
        let Some(k) = state.iter().position(|s| *s == item.name) else {
            return Err(src.error(
                item.span,
                format!("`{}` in {place} is not a state component", item.name),
                Some(not_found_help(&item.name, &state, "state components")),
            ));
        };
        if images[k].is_some() {
            return Err(src.error(
                item.span,
                format!("{place} gives `{}` twice", item.name),
                Some("give each state component's image once".into()),
            ));
        }
        let mut unknown: Option<(&str, Span)> = None;
        item.expr.expr.for_each_name(&mut |n, at| {
            if unknown.is_none() && state_name(n).is_none() {
                unknown = Some((n, at));
            }
        });
        if let Some((n, at)) = unknown {
            return Err(src.error(
                at,
                format!("`{n}` cannot appear in {place}: the map is linear in the state components, with constant coefficients"),
                Some(format!("write each image in {} and numbers, e.g. \"-{}\"", quoted_list(&state), state[0])),
            ));
        }
        images[k] = Some((item.expr.expr.resolve(&state_name), item.expr.expr.span));
    }
    let map = images
        .into_iter()
        .zip(&red.state)
        .map(|(image, s)| {
            image.unwrap_or_else(|| {
                // Step 2 checked that the state lists only velocities and shape variables.
                let kind = ExprKind::Name(state_name(&s.name).unwrap_or(Name::Time));
                (Expr { kind, span: *map_span }, *map_span)
            })
        })
        .collect();
    let (half_period, time_shift_span) = time_shift.unwrap_or((false, *span));
    if half_period && doc.forcing_frequency.is_none() {
        return Err(src.error(
            time_shift_span,
            format!(
                "[[symmetry]] `{}` shifts time by half a forcing period, but the model declares no forcing frequency",
                name.name
            ),
            Some("declare the forcing frequency's parameter in [model] forcing_frequency, or remove time_shift".into()),
        ));
    }
    Ok(Some(Symmetry {
        name: name.name.clone(),
        map,
        half_period,
        time_shift_span,
        span: *span,
    }))
}
