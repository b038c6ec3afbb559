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
    pub name: String,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub name: String,
    /// The default value; always finite.
    pub value: f64,
    pub doc: String,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Definition {
    pub name: String,
    pub expr: Expr,
    pub span: Span,
}

/// The kinetic energy, in exactly one of the three accepted forms.
#[derive(Clone, Debug, PartialEq)]
pub enum Kinetic {
    /// n x n, in coordinate order; symmetry is checked later, by the mechanics.
    MassMatrix {
        rows: Vec<Vec<Expr>>,
        span: Span,
    },
    /// T itself, to be quadratic in the coordinate rates.
    Expression(Expr),
    Bodies(Vec<Body>),
}

/// A planar rigid body: T = 1/2 mass |d position/dt|^2 + 1/2 inertia (d angle/dt)^2.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    pub mass: Expr,
    pub inertia: Expr,
    pub position: [Expr; 2],
    pub angle: Expr,
    pub span: Span,
}

/// One row of W(q) q_dot = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    pub name: String,
    pub form: ConstraintForm,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintForm {
    /// The W row, one entry per coordinate, in coordinate order.
    Row(Vec<Expr>),
    /// An expression to be linear in the coordinate rates.
    Expression(Expr),
}

/// The generalized force on one coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Force {
    pub coordinate: usize,
    pub expr: Expr,
    pub span: Span,
}

/// A shape variable of the reduced state, as an expression in the coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub name: String,
    pub expr: Expr,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StateEntry {
    Velocity(usize),
    Shape(usize),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    pub velocities: Vec<Named>,
    /// One per coordinate, in coordinate order: `q_dot_i = kinematics[i]`.
    pub kinematics: Vec<Expr>,
    pub kinematics_span: Span,
    /// Coordinate indices of the symmetry group.
    pub group: Vec<(usize, Span)>,
    pub shape: Vec<Shape>,
    /// A permutation of the velocities and the shape variables.
    pub state: Vec<(StateEntry, Span)>,
    /// The `[reduction]` table.
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub name: String,
    pub expr: Expr,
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

/// A parsed, name-checked spec. Mechanics-level checks (symmetry of M, quadratic T, W S = 0,
/// ...) are not done here; later stages report them through [`Spec::diagnostic`].
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// As given by the caller; used in diagnostics.
    pub file: String,
    pub source: String,
    pub name: String,
    pub name_span: Span,
    pub description: String,
    /// The parameter that is the frequency `Omega` of the periodic forcing (`[model]
    /// forcing_frequency`): the forcing period is `2 pi / Omega`.
    pub forcing_frequency: Option<Named>,
    /// In file order.
    pub parameters: Vec<Parameter>,
    /// In dependency order: each uses only earlier ones. Among independent definitions, file
    /// order is kept.
    pub definitions: Vec<Definition>,
    pub coordinates: Vec<Named>,
    /// `NAME_dot` for each coordinate, in coordinate order: the text of `Name::CoordinateRate`.
    pub coordinate_rates: Vec<String>,
    pub kinetic: Kinetic,
    pub potential: Option<Expr>,
    pub constraints: Vec<Constraint>,
    pub rayleigh: Option<Expr>,
    /// Sorted by coordinate index.
    pub forces: Vec<Force>,
    pub reduction: Reduction,
    /// In file order.
    pub outputs: Vec<Output>,
    pub locomotion: Locomotion,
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
