//! The checked model: every section of a spec file, with expressions resolved to indices, and
//! the entry points that produce it.

use std::path::Path;

use crate::ast::{Expr, Name};
use crate::diagnostic::{Diagnostic, Source};
use crate::span::{Span, line_column};
use crate::{print, resolve, schema};

/// A declared name and where it is declared.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Named {
    /// The identifier as written (`theta`, `u`).
    pub name: String,
    /// The string value that declares it in the spec source: an entry of a list of names, or
    /// the `[model] name` value.
    pub span: Span,
}

/// A runtime parameter of `[parameters]`: a symbol in the derived equations, given its value at
/// run time (`--set`, `Model::set_params`).
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// The key in `[parameters]`.
    pub name: String,
    /// The default value; always finite (a TOML integer is converted to `f64`).
    pub value: f64,
    /// What the parameter is, from `NAME = { value = ..., doc = "..." }`; empty when the
    /// parameter is written as a bare number.
    pub doc: String,
    /// The key in the spec source.
    pub span: Span,
}

/// A `[definitions]` entry `NAME = "expr"`, substituted wherever `NAME` is used.
#[derive(Clone, Debug, PartialEq)]
pub struct Definition {
    /// The key in `[definitions]`.
    pub name: String,
    /// The definition's expression; it names only definitions earlier in
    /// [`Spec::definitions`].
    pub expr: Expr,
    /// The key in the spec source.
    pub span: Span,
}

/// The kinetic energy, in exactly one of the three accepted forms.
#[derive(Clone, Debug, PartialEq)]
pub enum Kinetic {
    /// `[energy] mass_matrix`: `T = 1/2 q_dot^T M(q) q_dot`. The matrix is n x n (n coordinates,
    /// in coordinate order, checked here); its symmetry is checked later, by the mechanics.
    MassMatrix {
        /// `rows[i][j]` is `M_ij`, an expression in the parameters, definitions and coordinates.
        rows: Vec<Vec<Expr>>,
        /// The whole array value in the spec source.
        span: Span,
    },
    /// `[energy] kinetic`: T itself, to be quadratic in the coordinate rates (checked by the
    /// mechanics).
    Expression(Expr),
    /// `[[bodies]]` tables, in file order: T is the sum of the bodies' kinetic energies.
    Bodies(Vec<Body>),
}

/// A planar rigid body: T = 1/2 mass |d position/dt|^2 + 1/2 inertia (d angle/dt)^2.
///
/// Every expression is in the parameters, definitions and coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// The body's `name`, distinct among the bodies.
    pub name: String,
    /// The mass, the factor of the translational kinetic energy.
    pub mass: Expr,
    /// The moment of inertia about the centre of mass, about the axis normal to the plane.
    pub inertia: Expr,
    /// The centre of mass in the plane, `[x, y]`.
    pub position: [Expr; 2],
    /// The body's orientation angle in the plane, whose rate is its angular velocity.
    pub angle: Expr,
    /// The `[[bodies]]` table in the spec source.
    pub span: Span,
}

/// One velocity constraint of `[[constraints]]`: a row of `W(q) q_dot + b(q, t) = 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// The constraint's `name`, distinct among the constraints.
    pub name: String,
    /// How the row is written.
    pub form: ConstraintForm,
    /// The `[[constraints]]` table in the spec source.
    pub span: Span,
}

/// The two ways to write a constraint.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintForm {
    /// `W = [...]`: the W row, one entry per coordinate, in coordinate order (the length is
    /// checked here), each in the parameters, definitions and coordinates; `b = 0`.
    Row(Vec<Expr>),
    /// `expr = "..."`: `W(q) q_dot + b(q, t)` as one expression, to be affine in the coordinate
    /// rates (checked by the mechanics); it may use `t`.
    Expression(Expr),
}

/// The generalized force on one coordinate, from `[forces]`: `COORD = "expr"`.
#[derive(Clone, Debug, PartialEq)]
pub struct Force {
    /// The index of the coordinate in [`Spec::coordinates`] on which the force acts.
    pub coordinate: usize,
    /// The force, in the parameters, definitions, coordinates, coordinate rates and `t`.
    pub expr: Expr,
    /// The key in the spec source.
    pub span: Span,
}

/// A shape variable of the reduced state, as an expression in the coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// The key in `[reduction] shape`; it may be the name of the coordinate it equals.
    pub name: String,
    /// The shape variable in the coordinates (affine, checked by the mechanics).
    pub expr: Expr,
    /// The key in the spec source.
    pub span: Span,
}

/// One entry of the reduced state `xi`, as listed in `[reduction] state`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StateEntry {
    /// The quasi-velocity at this index of [`Reduction::velocities`].
    Velocity(usize),
    /// The shape variable at this index of [`Reduction::shape`].
    Shape(usize),
}

/// The `[reduction]` section: the quasi-velocities `nu`, the kinematics `q_dot = S(q) nu +
/// s(q, t)`, the symmetry group and the shape variables, which together define the reduced
/// state `xi`.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    /// The independent quasi-velocities `nu` of `velocities`, in the declared order.
    pub velocities: Vec<Named>,
    /// One per coordinate, in coordinate order: `q_dot_i = kinematics[i]`.
    pub kinematics: Vec<Expr>,
    /// The `kinematics` inline table in the spec source.
    pub kinematics_span: Span,
    /// Coordinate indices of the symmetry group, in the order of `group`, each with the span of
    /// its entry; empty when there is no symmetry.
    pub group: Vec<(usize, Span)>,
    /// The shape variables kept in the state, in file order.
    pub shape: Vec<Shape>,
    /// The order of the reduced state: a permutation of the velocities and the shape variables,
    /// each with the span of its entry.
    pub state: Vec<(StateEntry, Span)>,
    /// The `[reduction]` table.
    pub span: Span,
}

/// An observable of `[outputs]`: `NAME = "expr"` in the coordinates, reconstructed along a
/// solution (the path of a point).
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// The key in `[outputs]`.
    pub name: String,
    /// The observable, in the parameters, definitions and coordinates.
    pub expr: Expr,
    /// The key in the spec source.
    pub span: Span,
}

/// The roles of a locomotion model's quantities (`[locomotion]`), each optional: which state
/// component is the heading rate, which group coordinate the heading, which two outputs the
/// position of a point in the plane. Summaries of orbits take the turning rate and the path
/// from these, so that no name means anything by itself.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Locomotion {
    /// A state component (a velocity or a shape variable).
    pub heading_rate: Option<Named>,
    /// A group coordinate.
    pub heading: Option<Named>,
    /// Two outputs, `(x, y)`.
    pub position: Option<[Named; 2]>,
}

/// A discrete symmetry of the reduced equations (`[[symmetry]]`): the state map `xi -> R xi`,
/// linear with constant rational coefficients, and the time shift that goes with it. The spec
/// only names it; the generator proves it (the equations commute with it, `R R = I`).
#[derive(Clone, Debug, PartialEq)]
pub struct Symmetry {
    /// The symmetry's `name`.
    pub name: String,
    /// One per state component, in state order: `(R xi)_i` as an expression in the state
    /// components (the identity for a component the map does not list), with the span of its
    /// value in the spec source (of the whole `map` for an unlisted one).
    pub map: Vec<(Expr, Span)>,
    /// Whether the map comes with a shift of half a forcing period, `t -> t + pi / Omega`
    /// (`time_shift = "half_period"`): the forcing changes sign under the map.
    pub half_period: bool,
    /// The `time_shift` value, or the table when there is none.
    pub time_shift_span: Span,
    /// The `[[symmetry]]` table in the spec source.
    pub span: Span,
}

/// A parsed, name-checked spec. Mechanics-level checks (symmetry of M, quadratic T, W S = 0,
/// ...) are not done here; later stages report them through [`Spec::diagnostic`].
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// As given by the caller; used in diagnostics.
    pub file: String,
    /// The whole spec text; every [`Span`] of the spec is a byte range into it.
    pub source: String,
    /// `[model] name`, snake_case.
    pub name: String,
    /// The `[model] name` value in the spec source.
    pub name_span: Span,
    /// `[model] description`; empty when not given.
    pub description: String,
    /// The parameter that is the frequency `Omega` of the periodic forcing (`[model]
    /// forcing_frequency`): the forcing period is `2 pi / Omega`.
    pub forcing_frequency: Option<Named>,
    /// In file order.
    pub parameters: Vec<Parameter>,
    /// In dependency order: each uses only earlier ones. Among independent definitions, file
    /// order is kept.
    pub definitions: Vec<Definition>,
    /// The generalized coordinates `q` of `[coordinates] names`, in order; at least one.
    pub coordinates: Vec<Named>,
    /// `NAME_dot` for each coordinate, in coordinate order: the text of `Name::CoordinateRate`.
    pub coordinate_rates: Vec<String>,
    /// The kinetic energy, in the form the spec gives it.
    pub kinetic: Kinetic,
    /// `[energy] potential`, `V(q)`; `None` means 0.
    pub potential: Option<Expr>,
    /// The `[[constraints]]`, in file order; empty for an unconstrained system.
    pub constraints: Vec<Constraint>,
    /// `[dissipation] rayleigh`, `R(q, q_dot)`, whose dissipative force is `-dR/dq_dot`; `None`
    /// means 0.
    pub rayleigh: Option<Expr>,
    /// Sorted by coordinate index; at most one per coordinate, a coordinate without one has
    /// no applied force.
    pub forces: Vec<Force>,
    /// The symmetry reduction and the reduced state.
    pub reduction: Reduction,
    /// In file order.
    pub outputs: Vec<Output>,
    /// The `[locomotion]` roles: which state is the heading rate, which group coordinate the
    /// heading, which outputs the position in the plane (each optional).
    pub locomotion: Locomotion,
    /// The declared discrete symmetry (`[[symmetry]]`), at most one.
    pub symmetry: Option<Symmetry>,
}

/// The largest spec file read: far above any real spec (the 64-link chain template is about
/// 70 KB), far below what would strain the memory.
pub const MAX_SPEC_BYTES: u64 = 16 << 20;

impl Spec {
    /// Parses and checks a spec. On failure, the first error found, deterministically:
    /// TOML syntax first, then the structure of the sections (in file order), then the names.
    pub fn parse(file: &str, source: &str) -> Result<Spec, Diagnostic> {
        let src = Source { file, text: source };
        let document = schema::read(&src)?;
        resolve::resolve(&src, document)
    }

    /// Reads and parses a spec file. A file that cannot be read is reported at 1:1.
    pub fn from_path(path: &Path) -> Result<Spec, Diagnostic> {
        let file = path.display().to_string();
        let fail = |message: String, help: &str| Diagnostic {
            file: file.clone(),
            line: 1,
            column: 1,
            message,
            help: Some(help.to_string()),
        };
        let mut bytes = Vec::new();
        // Bounded, so that `/dev/zero` or a multi-gigabyte file given by mistake is refused
        // instead of filling the memory.
        let read = std::fs::File::open(path)
            .and_then(|f| std::io::Read::read_to_end(&mut std::io::Read::take(f, MAX_SPEC_BYTES + 1), &mut bytes));
        if let Err(error) = read {
            return Err(fail(
                format!("cannot read the spec file: {error}"),
                "check that the path exists and is a readable file",
            ));
        }
        if bytes.len() as u64 > MAX_SPEC_BYTES {
            return Err(fail(
                format!("the spec file is larger than {} MiB", MAX_SPEC_BYTES >> 20),
                "a spec is a few kilobytes of TOML: check that this is the right file",
            ));
        }
        match String::from_utf8(bytes) {
            Ok(source) => Spec::parse(&file, &source),
            Err(_) => Err(fail(
                "cannot read the spec file: it is not valid UTF-8".to_string(),
                "save it as UTF-8 text",
            )),
        }
    }

    /// A diagnostic at `span` of this spec's file, for checks done by later stages.
    pub fn diagnostic(&self, span: Span, message: impl Into<String>, help: Option<String>) -> Diagnostic {
        Source {
            file: &self.file,
            text: &self.source,
        }
        .error(span, message, help)
    }

    /// 1-based line and character column of a byte offset into `source`.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        line_column(&self.source, offset)
    }

    /// The name as written in the spec: "theta", "theta_dot", "u", "t", ...
    /// An index out of range (a `Name` from another spec) gives "?".
    pub fn name_text(&self, name: Name) -> &str {
        let text = match name {
            Name::Parameter(i) => self.parameters.get(i).map(|p| p.name.as_str()),
            Name::Definition(i) => self.definitions.get(i).map(|d| d.name.as_str()),
            Name::Coordinate(i) => self.coordinates.get(i).map(|c| c.name.as_str()),
            Name::CoordinateRate(i) => self.coordinate_rates.get(i).map(String::as_str),
            Name::Velocity(i) => self.reduction.velocities.get(i).map(|v| v.name.as_str()),
            Name::Shape(i) => self.reduction.shape.get(i).map(|s| s.name.as_str()),
            Name::Time => Some("t"),
            Name::Pi => Some("pi"),
        };
        text.unwrap_or("?")
    }

    /// `e` as spec-language text that parses back to the same tree (see the private module `print`).
    pub fn expr_text(&self, e: &Expr) -> String {
        let mut out = String::new();
        print::write_expr(&mut out, e, &|n| self.name_text(n).to_string());
        out
    }

    /// The names of the reduced state, in state order.
    pub fn state_names(&self) -> Vec<&str> {
        self.reduction
            .state
            .iter()
            .map(|(entry, _)| match entry {
                StateEntry::Velocity(i) => self.name_text(Name::Velocity(*i)),
                StateEntry::Shape(i) => self.name_text(Name::Shape(*i)),
            })
            .collect()
    }
}
