//! The pieces of a structured model (see `sleigh_generated::structured` for the mathematics of
//! their numerical assembly): each spec item as a symbolic expression, with every check of the
//! spec contract that is decided on those small pieces.
//!
//! What is symbolic here: the definitions substituted into each item, the kinematics `S` and
//! its affinity in `nu`, the constraints `W S = 0` and the degrees of freedom (the same checks
//! as the expanded form, [`super::kinematics`], [`super::freedom`]), the homogeneity of the
//! Rayleigh function, the affine shape variables and `q(g, s)` ([`super::reduction`]), and the
//! split of each applied force into its autonomous part and its terms in `t`. What is not: the
//! mass matrix, the forces of Maggi's equations and all their derivatives, which the model
//! assembles numerically from these pieces at run time. The checks that need the assembled
//! equations (the group coordinates drop out, `N` is regular) are made numerically on the
//! assembled model, by [`crate::structured`].
//!
//! The pieces cover planar rigid bodies whose poses depend on the coordinates alone (with
//! constant masses and inertias), homogeneous kinematics that do not move with time (no drift
//! `s(q)`), a potential of the coordinates and a Rayleigh function of the coordinates and their
//! rates. Any other spec is [`Refusal::Unsupported`], with the reason, and left to the expanded
//! form, which handles (or refuses, with its own diagnostic) every spec.

use super::convert::Converter;
use super::kinetic::homogeneity;
use super::symbols::SymbolTable;
use super::too_large::{Reporter, Subject};
use super::{freedom, identity::Verdict, kinematics, reduction};
use crate::symbolic::budget::{self, Budget};
use crate::symbolic::{Expr, Rational, Symbol};
use model_spec::{Diagnostic, Kinetic, Spec, StateEntry};

/// Why a spec has no structured form.
#[derive(Debug)]
pub enum Refusal {
    /// The spec breaks the contract, as the expanded form would also say.
    Spec(Diagnostic),
    /// The spec is valid (or may be) but outside what the structured form assembles: the reason.
    Unsupported(String),
}

impl From<Diagnostic> for Refusal {
    fn from(d: Diagnostic) -> Self {
        Refusal::Spec(d)
    }
}

/// The pieces of `sleigh_generated::structured::Piece`, as expressions in the symbols of
/// [`SymbolTable`].
pub struct DerivedPieces {
    /// The symbols of the expressions.
    pub symbols: SymbolTable,
    /// `q(g, s)`, one per coordinate.
    pub coordinates: Vec<Expr>,
    /// `v(q, nu)`, one per coordinate.
    pub rates: Vec<Expr>,
    /// `(x, y, phi)` of each body, flattened.
    pub poses: Vec<Expr>,
    /// `(m, I)` of each body, flattened.
    pub inertias: Vec<Expr>,
    /// `V`.
    pub potential: Expr,
    /// `R`.
    pub rayleigh: Expr,
    /// The autonomous part of each coordinate's applied force, then its terms in `t`.
    pub forces: Vec<Expr>,
    /// The outputs.
    pub outputs: Vec<Expr>,
    /// The rows of `W(q)`, flattened (constraints x coordinates).
    pub constraints: Vec<Expr>,
    /// `C` of `s = C q + s0`, shapes x coordinates.
    pub shape_rates: Vec<Vec<Rational>>,
    /// The state symbols, in state order.
    pub state: Vec<Symbol>,
    /// The state positions of the quasi-velocities.
    pub velocity_state: Vec<usize>,
    /// The state positions of the shape variables.
    pub shape_state: Vec<usize>,
    /// The coordinate index of each group coordinate.
    pub group_coordinates: Vec<usize>,
}

/// The pieces of `spec`, under the default size budget.
pub fn derive_pieces(spec: &Spec) -> Result<DerivedPieces, Refusal> {
    let Kinetic::Bodies(_) = &spec.kinetic else {
        return Err(Refusal::Unsupported(
            "the structured form assembles the mass matrix from [[bodies]], and this spec gives its kinetic energy as a matrix or an expression".into(),
        ));
    };
    let reporter = Reporter::default();
    let limits = Budget::DEFAULT;
    match budget::within(limits, || steps(spec, limits, &reporter)) {
        Ok(result) => result,
        Err(x) => Err(Refusal::Spec(reporter.take().unwrap_or_else(|| {
            super::too_large::diagnostic(
                spec,
                super::kinetic_span(spec),
                Subject::Derived("the pieces of this model"),
                x,
            )
        }))),
    }
}

fn steps(spec: &Spec, limits: Budget, reporter: &Reporter) -> Result<DerivedPieces, Refusal> {
    let symbols = SymbolTable::new(spec);
    let conv = Converter::new(spec, &symbols, reporter, limits)?;
    let sym = &symbols;
    let n = spec.coordinates.len();
    let k = spec.reduction.velocities.len();
    let kinem = kinematics::kinematics(&conv)?;
    if kinem.drift.iter().any(|d| !d.is_zero()) {
        return Err(Refusal::Unsupported(
            "affine kinematics (a drift s(q) in q_dot = S nu + s) are assembled by the expanded form only".into(),
        ));
    }
    let time = sym.time();
    if kinem.rates.iter().any(|r| r.depends_on(time)) {
        return Err(Refusal::Unsupported(
            "kinematics that move with time are assembled by the expanded form only".into(),
        ));
    }
    let rows = kinematics::check_constraints(&conv, &kinem)?;
    freedom::check(&conv, &kinem, &rows)?;

    // Which symbols each piece may read.
    let is_coordinate = |s: Symbol| (0..n).any(|i| sym.coord(i) == s);
    let is_rate = |s: Symbol| (0..n).any(|i| sym.coord_rate(i) == s);
    let is_velocity = |s: Symbol| (0..k).any(|a| sym.velocity(a) == s);
    let is_shape = |s: Symbol| (0..spec.reduction.shape.len()).any(|j| sym.shape(j) == s);
    let reads_only = |e: &Expr, allowed: &dyn Fn(Symbol) -> bool| {
        e.free_symbols().into_iter().all(|s| sym.is_param(s) || allowed(s))
    };
    let unsupported = |what: &str| Err(Refusal::Unsupported(what.to_string()));

    let Kinetic::Bodies(bodies) = &spec.kinetic else {
        return unsupported("no bodies");
    };
    let mut poses = Vec::with_capacity(3 * bodies.len());
    let mut inertias = Vec::with_capacity(2 * bodies.len());
    for body in bodies {
        for e in [&body.position[0], &body.position[1], &body.angle] {
            let pose = conv.convert(e)?;
            if !reads_only(&pose, &is_coordinate) {
                return unsupported(&format!(
                    "the pose of body `{}` depends on more than the coordinates (the structured form needs r_b(q), phi_b(q))",
                    body.name
                ));
            }
            poses.push(pose);
        }
        for e in [&body.mass, &body.inertia] {
            let value = conv.convert(e)?;
            if !reads_only(&value, &|_| false) {
                return unsupported(&format!(
                    "the mass or inertia of body `{}` is not a constant of the parameters",
                    body.name
                ));
            }
            inertias.push(value);
        }
        conv.fits(body.span, Subject::Derived("the pose of this body"))?;
    }
    let potential = match &spec.potential {
        Some(e) => conv.convert(e)?,
        None => Expr::zero(),
    };
    if !reads_only(&potential, &is_coordinate) {
        return unsupported("the potential depends on more than the coordinates");
    }
    let rayleigh = match &spec.rayleigh {
        Some(e) => {
            let r = conv.convert(e)?;
            let homogeneous = homogeneity(&conv, &r, 2);
            conv.fits(e.span, Subject::Derived("the derivatives of this Rayleigh function"))?;
            if !reads_only(&r, &|s| is_coordinate(s) || is_rate(s)) || matches!(homogeneous, Verdict::Fails(_)) {
                return unsupported("the Rayleigh function is not a quadratic form in the coordinate rates");
            }
            r
        }
        None => Expr::zero(),
    };
    let mut applied = vec![Expr::zero(); n];
    for force in &spec.forces {
        applied[force.coordinate] = applied[force.coordinate].add(&conv.convert(&force.expr)?);
    }
    let mut forces = Vec::with_capacity(2 * n);
    let mut timed = Vec::with_capacity(n);
    for q in &applied {
        if !reads_only(q, &|s| {
            is_coordinate(s) || is_rate(s) || is_velocity(s) || is_shape(s) || s == time
        }) {
            return unsupported("an applied force reads a symbol the structured form does not provide");
        }
        let t = q.filter_terms(&|term| term.depends_on(time));
        forces.push(q.sub(&t));
        timed.push(t);
    }
    forces.extend(timed);
    let mut outputs = Vec::with_capacity(spec.outputs.len());
    for o in &spec.outputs {
        let e = conv.convert(&o.expr)?;
        if !reads_only(&e, &|s| is_coordinate(s) || is_rate(s) || is_velocity(s) || is_shape(s)) {
            return unsupported(&format!("output `{}` depends on the time", o.name));
        }
        outputs.push(e);
    }
    let reduction::Coordinates {
        shape_rows: shape_rates,
        q_of,
    } = reduction::coordinates(&conv)?;
    let coordinates = (0..n)
        .map(|i| q_of.get(&sym.coord(i)).cloned().unwrap_or_else(Expr::zero))
        .collect();
    let red = &spec.reduction;
    let mut state = Vec::with_capacity(red.state.len());
    let (mut velocity_state, mut shape_state) = (vec![0; k], vec![0; red.shape.len()]);
    for (pos, (entry, _)) in red.state.iter().enumerate() {
        match entry {
            StateEntry::Velocity(a) => {
                velocity_state[*a] = pos;
                state.push(sym.velocity(*a));
            }
            StateEntry::Shape(j) => {
                shape_state[*j] = pos;
                state.push(sym.shape(*j));
            }
        }
    }
    conv.fits(red.span, Subject::Derived("the pieces of this model"))?;
    Ok(DerivedPieces {
        coordinates,
        rates: kinem.rates,
        poses,
        inertias,
        potential,
        rayleigh,
        forces,
        outputs,
        constraints: rows.into_iter().flatten().collect(),
        shape_rates,
        state,
        velocity_state,
        shape_state,
        group_coordinates: red.group.iter().map(|(i, _)| *i).collect(),
        symbols,
    })
}

/// A value and its counterpart with the group coordinates moved differ beyond rounding.
const SYMMETRY_TOLERANCE: f64 = 1e-9;
/// States tried for the symmetry.
const SYMMETRY_SAMPLES: u64 = 4;

/// The checks the expanded form makes on the reduced equations, made on the assembled model
/// `model` of `d` at the parameter defaults: the group coordinates drop out (`N`, the force
/// parts and the energy are the same at other group values than the model's zeros, to
/// rounding, at sample states and times: the analytic dependence would show at generic points)
/// and `N` is regular at one shape sample at least (the test the expanded form uses, in `mechanics::nonsingular`).
pub fn check_assembled<P: sleigh_generated::structured::Pieces>(
    spec: &Spec,
    d: &DerivedPieces,
    model: &sleigh_generated::structured::Structured<P>,
) -> Result<(), Diagnostic> {
    use sleigh_generated::Model;
    let sym = &d.symbols;
    let identities = super::identity::Identities::new(sym, spec.parameters.iter().map(|p| p.value).collect());
    let k = model.constants();
    let dim = d.state.len();
    let group_names: Vec<&str> = d
        .group_coordinates
        .iter()
        .map(|&i| spec.coordinates[i].name.as_str())
        .collect();
    for sample in 0..SYMMETRY_SAMPLES {
        let state: Vec<f64> = d.state.iter().map(|&s| identities.sample(s, sample)).collect();
        let group: Vec<f64> = d
            .group_coordinates
            .iter()
            .map(|&i| identities.sample(sym.coord(i), sample))
            .collect();
        let t = identities.sample(sym.time(), sample);
        let at_zero = model.evaluate(&k, t, &state, &vec![0.0; group.len()]);
        let moved = model.evaluate(&k, t, &state, &group);
        let compared = [
            ("the mass matrix N", &at_zero.n_vv, &moved.n_vv),
            ("the conservative force", &at_zero.conservative, &moved.conservative),
            ("the dissipative force", &at_zero.dissipative, &moved.dissipative),
            ("the applied force", &at_zero.applied, &moved.applied),
            ("the time-dependent force", &at_zero.time, &moved.time),
            ("the energy", &vec![at_zero.energy], &vec![moved.energy]),
        ];
        for (what, a, b) in compared {
            let scale = a.iter().chain(b.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
            let worst = a
                .iter()
                .zip(b.iter())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0f64, f64::max);
            if !(worst <= SYMMETRY_TOLERANCE * (1.0 + scale)) {
                let at: Vec<String> = group_names
                    .iter()
                    .zip(&group)
                    .map(|(name, v)| format!("{name} = {v:.6}"))
                    .collect();
                return Err(spec.diagnostic(
                    spec.reduction.span,
                    format!(
                        "the declared symmetry is not one: {what} changes by {worst:.3e} when the group coordinates move from 0 to {}",
                        at.join(", ")
                    ),
                    Some("remove the coordinate it depends on from [reduction] group, or make the model independent of it".into()),
                ));
            }
        }
    }
    let samples = (0..super::nonsingular::SAMPLES).map(|sample| {
        let state: Vec<f64> = d.state.iter().map(|&s| identities.sample(s, sample)).collect();
        let mut n = vec![0.0; dim * dim];
        model.mass_matrix(&state, &mut n);
        let shapes: Vec<String> = d
            .shape_state
            .iter()
            .map(|&i| format!("{} = {:.6}", sym.name(d.state[i]), state[i]))
            .collect();
        (n, shapes.join(", "))
    });
    super::nonsingular::regular_somewhere(spec, dim, samples)
}
