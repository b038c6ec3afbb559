//! Reads the TOML text into the raw sections of a spec.
//!
//! Checks here are structural: every section and key is known (unknown ones are errors, with a
//! "did you mean"), every value has the right type, numbers are finite, expressions parse, and
//! the sizes that depend only on the number of coordinates fit (mass matrix n x n, W rows of
//! length n). Names are not looked up here; `resolve` does that.
//!
//! Sections and keys are visited in file order and the first error stops the reading, so the
//! error reported is the first one in the file.

use toml_span::value::{Key, Table, Value};

use crate::ast::RawExpr;
use crate::diagnostic::{Diagnostic, Source};
use crate::lexer::is_identifier;
use crate::parser::parse_expression;
use crate::span::Span;
use crate::spec::{Locomotion, Named, Parameter};
use crate::suggest::{closest, quoted_list};

type R<T> = Result<T, Diagnostic>;

/// A parsed expression with the place it came from, as a phrase for messages
/// ("[energy] potential").
#[derive(Clone, Debug)]
pub(crate) struct LExpr {
    pub expr: RawExpr,
    pub label: String,
}

/// `NAME = "expr"` in a table: the key and its expression.
#[derive(Clone, Debug)]
pub(crate) struct Item {
    pub name: String,
    pub span: Span,
    pub expr: LExpr,
}

#[derive(Clone, Debug)]
pub(crate) enum RawKinetic {
    MassMatrix { rows: Vec<Vec<LExpr>>, span: Span },
    Expression(LExpr),
    Bodies(Vec<RawBody>),
}

#[derive(Clone, Debug)]
pub(crate) struct RawBody {
    pub name: Named,
    pub mass: LExpr,
    pub inertia: LExpr,
    pub position: [LExpr; 2],
    pub angle: LExpr,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub(crate) enum RawForm {
    Row(Vec<LExpr>),
    Expression(LExpr),
}

#[derive(Clone, Debug)]
pub(crate) struct RawConstraint {
    pub name: Named,
    pub form: RawForm,
    pub span: Span,
}

/// A `[[symmetry]]` table, names unchecked.
#[derive(Clone, Debug)]
pub(crate) struct RawSymmetry {
    pub name: Named,
    /// `STATE = "expr"` entries of `map`, keys as written, in file order.
    pub map: Vec<Item>,
    pub map_span: Span,
    /// `time_shift = "half_period"` (true) or `"none"` (false), with its value's span.
    pub time_shift: Option<(bool, Span)>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub(crate) struct RawReduction {
    pub velocities: Vec<Named>,
    /// Keys as written (`x_dot`), in file order.
    pub kinematics: Vec<Item>,
    pub kinematics_span: Span,
    pub group: Vec<Named>,
    pub shape: Vec<Item>,
    pub state: Vec<Named>,
    pub state_span: Span,
    pub span: Span,
}

/// All sections of a spec, structurally valid, names unchecked.
#[derive(Clone, Debug)]
pub(crate) struct Document {
    pub name: Named,
    pub description: String,
    pub forcing_frequency: Option<Named>,
    pub parameters: Vec<Parameter>,
    pub definitions: Vec<Item>,
    pub coordinates: Vec<Named>,
    pub kinetic: RawKinetic,
    pub potential: Option<LExpr>,
    pub constraints: Vec<RawConstraint>,
    pub rayleigh: Option<LExpr>,
    /// Keys as written; resolve checks that they are coordinates.
    pub forces: Vec<Item>,
    pub reduction: RawReduction,
    pub outputs: Vec<Item>,
    /// Names unchecked; resolve checks them.
    pub locomotion: Locomotion,
    pub symmetry: Option<RawSymmetry>,
}

/// The `[model]` section: the name, the description and the forcing frequency's parameter.
struct ModelSection {
    name: Named,
    description: String,
    forcing_frequency: Option<Named>,
}

const SECTIONS: [&str; 13] = [
    "model",
    "parameters",
    "definitions",
    "coordinates",
    "energy",
    "bodies",
    "constraints",
    "dissipation",
    "forces",
    "reduction",
    "outputs",
    "locomotion",
    "symmetry",
];

fn header(section: &str) -> String {
    match section {
        "bodies" | "constraints" | "symmetry" => format!("[[{section}]]"),
        _ => format!("[{section}]"),
    }
}

/// Parses `src` as TOML and reads every section.
pub(crate) fn read(src: &Source<'_>) -> R<Document> {
    let root = toml_span::parse(src.text).map_err(|e| toml_error(src, &e))?;
    let reader = Reader { src };
    let Some(table) = root.as_table() else {
        // toml_span::parse always returns a table at the root; this is only a fallback.
        return Err(src.error(Span::default(), "the spec is not a TOML document", None));
    };
    let mut sections = Sections::default();
    for (key, value) in ordered(table) {
        let at = span(key.span);
        match key.name.as_ref() {
            "model" => sections.model = Some(reader.model(value)?),
            "parameters" => sections.parameters = reader.parameters(value)?,
            "definitions" => {
                sections.definitions = reader.items(value, "[definitions]", Some("definition"))?;
            }
            "coordinates" => sections.coordinates = Some(reader.coordinates(value)?),
            "energy" => sections.energy = Some(reader.energy(value)?),
            "bodies" => sections.bodies = Some((at, reader.bodies(value)?)),
            "constraints" => sections.constraints = reader.constraints(value)?,
            "dissipation" => sections.rayleigh = reader.dissipation(value)?,
            "forces" => sections.forces = reader.items(value, "[forces]", None)?,
            "reduction" => sections.reduction = Some(reader.reduction(value)?),
            "outputs" => sections.outputs = reader.items(value, "[outputs]", Some("output"))?,
            "locomotion" => sections.locomotion = reader.locomotion(value)?,
            "symmetry" => sections.symmetry = reader.symmetry(value)?,
            other => return Err(reader.unknown_section(key, other, value)),
        }
    }
    assemble(src, sections)
}

#[derive(Default)]
struct Sections {
    model: Option<ModelSection>,
    parameters: Vec<Parameter>,
    definitions: Vec<Item>,
    coordinates: Option<Vec<Named>>,
    energy: Option<Energy>,
    bodies: Option<(Span, Vec<RawBody>)>,
    constraints: Vec<RawConstraint>,
    rayleigh: Option<LExpr>,
    forces: Vec<Item>,
    reduction: Option<RawReduction>,
    outputs: Vec<Item>,
    locomotion: Locomotion,
    symmetry: Option<RawSymmetry>,
}

struct Energy {
    mass_matrix: Option<(Span, MassMatrix)>,
    kinetic: Option<(Span, LExpr)>,
    potential: Option<LExpr>,
    span: Span,
}

struct MassMatrix {
    rows: Vec<(Vec<LExpr>, Span)>,
    span: Span,
}

/// The checks that need more than one section: required sections, the one kinetic form, and
/// sizes against the number of coordinates.
fn assemble(src: &Source<'_>, s: Sections) -> R<Document> {
    let start = Span::default();
    let Some(ModelSection {
        name,
        description,
        forcing_frequency,
    }) = s.model
    else {
        return Err(src.error(
            start,
            "the spec has no [model] section",
            Some("start the file with [model] and name = \"my_model\"".into()),
        ));
    };
    let Some(coordinates) = s.coordinates else {
        return Err(src.error(
            start,
            "the spec has no [coordinates] section",
            Some("add [coordinates] with names = [\"x\", ...], the generalized coordinates".into()),
        ));
    };
    let n = coordinates.len();
    let (energy_span, mass_matrix, kinetic, potential) = match s.energy {
        Some(e) => (Some(e.span), e.mass_matrix, e.kinetic, e.potential),
        None => (None, None, None, None),
    };
    let mut forms: Vec<(Span, &str)> = Vec::new();
    if let Some((at, _)) = &mass_matrix {
        forms.push((*at, "mass_matrix"));
    }
    if let Some((at, _)) = &kinetic {
        forms.push((*at, "kinetic"));
    }
    if let Some((at, _)) = &s.bodies {
        forms.push((*at, "[[bodies]]"));
    }
    forms.sort();
    if let [(_, first), (second_at, second), ..] = forms.as_slice() {
        return Err(src.error(
            *second_at,
            format!("two kinetic energy forms: `{first}` and `{second}`"),
            Some("keep exactly one of mass_matrix, kinetic and [[bodies]]".into()),
        ));
    }
    let kinetic = if let Some((_, m)) = mass_matrix {
        check_square(src, &m, n)?;
        RawKinetic::MassMatrix {
            rows: m.rows.into_iter().map(|(row, _)| row).collect(),
            span: m.span,
        }
    } else if let Some((_, t)) = kinetic {
        RawKinetic::Expression(t)
    } else if let Some((at, bodies)) = s.bodies {
        if bodies.is_empty() {
            return Err(src.error(
                at,
                "`bodies` is an empty list",
                Some("describe each body in its own [[bodies]] table".into()),
            ));
        }
        RawKinetic::Bodies(bodies)
    } else {
        return Err(src.error(
            energy_span.unwrap_or(start),
            "no kinetic energy is given",
            Some(
                "give exactly one of mass_matrix = [[...]] or kinetic = \"...\" in [energy], \
                 or [[bodies]] tables"
                    .into(),
            ),
        ));
    };
    for c in &s.constraints {
        if let RawForm::Row(row) = &c.form
            && row.len() != n
        {
            let at = row.first().map_or(c.span, |e| e.expr.span);
            return Err(src.error(
                at,
                format!(
                    "W of constraint `{}` has {} but there {}",
                    c.name.name,
                    count(row.len(), "entry", "entries"),
                    if n == 1 {
                        "is 1 coordinate".to_string()
                    } else {
                        format!("are {n} coordinates")
                    }
                ),
                Some("give one entry per coordinate, in [coordinates] order".into()),
            ));
        }
    }
    let Some(reduction) = s.reduction else {
        return Err(src.error(
            start,
            "the spec has no [reduction] section",
            Some("add [reduction] with velocities, kinematics and state".into()),
        ));
    };
    Ok(Document {
        name,
        description,
        forcing_frequency,
        parameters: s.parameters,
        definitions: s.definitions,
        coordinates,
        kinetic,
        potential,
        constraints: s.constraints,
        rayleigh: s.rayleigh,
        forces: s.forces,
        reduction,
        outputs: s.outputs,
        locomotion: s.locomotion,
        symmetry: s.symmetry,
    })
}

fn check_square(src: &Source<'_>, m: &MassMatrix, n: usize) -> R<()> {
    let help = Some(format!(
        "the mass matrix has one row and one column per coordinate, in [coordinates] order \
         ({n} x {n})"
    ));
    if m.rows.len() != n {
        return Err(src.error(
            m.span,
            format!(
                "mass_matrix must be square, {n} x {n}: it has {}",
                count(m.rows.len(), "row", "rows")
            ),
            help,
        ));
    }
    for (i, (row, row_span)) in m.rows.iter().enumerate() {
        if row.len() != n {
            return Err(src.error(
                *row_span,
                format!(
                    "mass_matrix must be square, {n} x {n}: row {} has {}",
                    i + 1,
                    count(row.len(), "entry", "entries")
                ),
                help,
            ));
        }
    }
    Ok(())
}

fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

fn toml_error(src: &Source<'_>, e: &toml_span::Error) -> Diagnostic {
    use toml_span::ErrorKind as K;
    let help = match &e.kind {
        K::DuplicateKey { .. } => Some("each key may appear only once in a table"),
        K::DuplicateTable { .. } => Some("each [table] header may appear only once: merge them"),
        K::UnquotedString => Some("expressions and names are strings: put them in quotes"),
        K::UnterminatedString => Some("close the string with a matching quote on the same line"),
        K::InvalidNumber => Some("numbers are written like 1, 0.5 or 1e-3"),
        K::RedefineAsArray => Some("use either [name] or [[name]] headers, not both"),
        K::InvalidCharInString('\n') => {
            Some("a string ends on the line it starts: close its quote, or use \"\"\"...\"\"\"")
        }
        _ => None,
    };
    let help = help.unwrap_or("fix the TOML syntax here; a spec must be a valid TOML file");
    src.error(span(e.span), format!("invalid TOML: {e}"), Some(help.to_string()))
}

fn span(s: toml_span::Span) -> Span {
    Span::new(s.start, s.end)
}

fn ordered<'v, 'de>(table: &'v Table<'de>) -> Vec<(&'v Key<'de>, &'v Value<'de>)> {
    let mut entries: Vec<_> = table.iter().collect();
    entries.sort_by_key(|(key, _)| key.span.start);
    entries
}

fn kind_of(v: &Value<'_>) -> &'static str {
    if v.as_str().is_some() {
        "a string"
    } else if v.as_integer().is_some() {
        "an integer"
    } else if v.as_float().is_some() {
        "a float"
    } else if v.as_bool().is_some() {
        "a boolean"
    } else if v.as_array().is_some() {
        "an array"
    } else {
        "a table"
    }
}

/// Names Rust does not accept as identifiers even in raw form (`r#self` is an error): the
/// generated code names parameters as fields, and keywords become raw identifiers, but not these.
const UNUSABLE_NAMES: [&str; 5] = ["self", "Self", "crate", "super", "_"];

/// Model names whose CamelCase type (`two_link_sleigh` -> `TwoLinkSleigh`) is a name the
/// generated code imports or uses (sleigh_generated's Model, ModelInfo, Parts and ForceParts,
/// the Default trait, Self). Snake case is checked too, so this list is every such name.
const RESERVED_MODEL_NAMES: [&str; 6] = ["model", "model_info", "parts", "force_parts", "default", "self"];

fn is_snake_case(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_lowercase())
        && s.chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && !s.contains("__")
        && !s.ends_with('_')
}

/// Where the expression text sits in the file: positions inside the string map to the file
/// only when the raw text is the string value (no escapes); otherwise every position is the
/// whole value.
fn string_map(source: &str, value_span: Span, value: &str) -> impl Fn(Span) -> Span + use<> {
    let raw = source.get(value_span.start..value_span.end).unwrap_or("");
    let offset = if raw == value {
        Some(value_span.start)
    } else if raw.strip_prefix('\n') == Some(value) {
        // A multi-line string drops the newline right after its opening quotes.
        Some(value_span.start + 1)
    } else if raw.strip_prefix("\r\n") == Some(value) {
        Some(value_span.start + 2)
    } else if raw.len() >= 2 && raw.get(1..raw.len() - 1) == Some(value) {
        // A span that includes the quotes.
        Some(value_span.start + 1)
    } else {
        None
    };
    move |s: Span| match offset {
        Some(base) => s.shifted(base),
        None => value_span,
    }
}

struct Reader<'a> {
    src: &'a Source<'a>,
}

impl Reader<'_> {
    fn error(&self, at: Span, message: impl Into<String>, help: impl Into<String>) -> Diagnostic {
        self.src.error(at, message, Some(help.into()))
    }

    fn unknown_section(&self, key: &Key<'_>, name: &str, value: &Value<'_>) -> Diagnostic {
        let suggestion = closest(name, SECTIONS);
        let is_section = value.as_table().is_some() || value.as_array().is_some();
        let (message, help) = if is_section {
            let help = match suggestion {
                Some(s) => format!("did you mean {}?", header(s)),
                None => format!("the sections are {}", SECTIONS.map(header).join(", ")),
            };
            let written = if value.as_array().is_some() {
                format!("[[{name}]]")
            } else {
                format!("[{name}]")
            };
            (format!("unknown section {written}"), help)
        } else {
            let help = match suggestion {
                Some(s) => format!("did you mean the section {}?", header(s)),
                None => "every key belongs to a section: put it after a header such as \
                         [model]"
                    .to_string(),
            };
            (format!("`{name}` is outside any section"), help)
        };
        self.error(span(key.span), message, help)
    }

    fn unknown_key(&self, key: &Key<'_>, place: &str, allowed: &[&str]) -> Diagnostic {
        let help = match closest(&key.name, allowed.iter().copied()) {
            Some(s) => format!("did you mean `{s}`?"),
            None => format!("the keys of {place} are {}", quoted_list(allowed)),
        };
        self.error(span(key.span), format!("unknown key `{}` in {place}", key.name), help)
    }

    fn missing(&self, table: &Value<'_>, place: &str, key: &str, help: &str) -> Diagnostic {
        self.error(
            Span::new(table.span.start, table.span.start),
            format!("{place} has no `{key}`"),
            help,
        )
    }

    fn table<'v, 'de>(&self, v: &'v Value<'de>, what: &str) -> R<&'v Table<'de>> {
        v.as_table().ok_or_else(|| {
            self.error(
                span(v.span),
                format!("{what} must be a table, found {}", kind_of(v)),
                format!("write {what} as a header with its keys on the lines below"),
            )
        })
    }

    fn string<'v>(&self, v: &'v Value<'_>, what: &str) -> R<&'v str> {
        v.as_str().ok_or_else(|| {
            self.error(
                span(v.span),
                format!("{what} must be a string, found {}", kind_of(v)),
                "put it in quotes",
            )
        })
    }

    fn array<'v, 'de>(&self, v: &'v Value<'de>, what: &str, example: &str) -> R<&'v [Value<'de>]> {
        v.as_array().map(Vec::as_slice).ok_or_else(|| {
            self.error(
                span(v.span),
                format!("{what} must be an array, found {}", kind_of(v)),
                format!("write it as {example}"),
            )
        })
    }

    fn identifier(&self, name: &str, at: Span, kind: &str) -> R<()> {
        if UNUSABLE_NAMES.contains(&name) {
            return Err(self.error(
                at,
                format!("`{name}` cannot be a {kind} name: Rust reserves it, so the generated code could not use it"),
                "rename it",
            ));
        }
        if is_identifier(name) {
            return Ok(());
        }
        Err(self.error(
            at,
            format!("`{name}` is not a valid {kind} name"),
            "names are letters, digits and `_`, starting with a letter or `_`",
        ))
    }

    /// An array of strings; `kind` set means each must be a valid name of that kind.
    fn names(&self, v: &Value<'_>, what: &str, kind: Option<&str>) -> R<Vec<Named>> {
        let items = self.array(v, what, "[\"a\", \"b\"]")?;
        let mut names = Vec::with_capacity(items.len());
        for item in items {
            let Some(text) = item.as_str() else {
                return Err(self.error(
                    span(item.span),
                    format!("{what} must list names as strings, found {}", kind_of(item)),
                    "put each name in quotes",
                ));
            };
            let at = span(item.span);
            if let Some(kind) = kind {
                self.identifier(text, at, kind)?;
            }
            names.push(Named {
                name: text.to_string(),
                span: at,
            });
        }
        Ok(names)
    }

    fn expr(&self, v: &Value<'_>, label: &str) -> R<LExpr> {
        let at = span(v.span);
        let Some(text) = v.as_str() else {
            let help = if v.as_integer().is_some() || v.as_float().is_some() {
                let written = self.src.text.get(at.start..at.end).unwrap_or("0");
                format!("expressions are strings: write \"{written}\"")
            } else {
                "expressions are strings, e.g. \"2*x\"".to_string()
            };
            return Err(self.error(
                at,
                format!("{label} must be a string holding an expression, found {}", kind_of(v)),
                help,
            ));
        };
        let map = string_map(self.src.text, at, text);
        match parse_expression(text) {
            Ok(mut expr) => {
                expr.map_spans(&map);
                Ok(LExpr {
                    expr,
                    label: label.to_string(),
                })
            }
            Err(e) => Err(self.error(map(e.span), format!("{} in {label}", e.message), e.help)),
        }
    }

    fn model(&self, v: &Value<'_>) -> R<ModelSection> {
        const KEYS: [&str; 3] = ["name", "description", "forcing_frequency"];
        let table = self.table(v, "[model]")?;
        let mut name = None;
        let mut description = String::new();
        let mut forcing_frequency = None;
        for (key, value) in ordered(table) {
            match key.name.as_ref() {
                "name" => {
                    let text = self.string(value, "[model] name")?;
                    let at = span(value.span);
                    if RESERVED_MODEL_NAMES.contains(&text) {
                        return Err(self.error(
                            at,
                            format!("model name `{text}` cannot be used: the generated code's types would clash"),
                            "the model's type is its name in CamelCase, and Model, ModelInfo, Parts, ForceParts, \
                             Default and Self are taken; choose another name, e.g. `my_model`",
                        ));
                    }
                    if !is_snake_case(text) {
                        return Err(self.error(
                            at,
                            format!("model name `{text}` is not snake_case"),
                            "use lowercase letters and digits, words joined by single `_`, \
                             starting with a letter, e.g. `two_link_sleigh`",
                        ));
                    }
                    name = Some(Named {
                        name: text.to_string(),
                        span: at,
                    });
                }
                "description" => {
                    description = self.string(value, "[model] description")?.to_string();
                }
                "forcing_frequency" => {
                    forcing_frequency = Some(self.name(value, "[model] forcing_frequency")?);
                }
                _ => return Err(self.unknown_key(key, "[model]", &KEYS)),
            }
        }
        let name = name.ok_or_else(|| self.missing(v, "[model]", "name", "add name = \"my_model\" (snake_case)"))?;
        Ok(ModelSection {
            name,
            description,
            forcing_frequency,
        })
    }

    /// One name given as a string, where it is written.
    fn name(&self, v: &Value<'_>, what: &str) -> R<Named> {
        Ok(Named {
            name: self.string(v, what)?.to_string(),
            span: span(v.span),
        })
    }

    fn locomotion(&self, v: &Value<'_>) -> R<Locomotion> {
        const KEYS: [&str; 3] = ["heading_rate", "heading", "position"];
        let table = self.table(v, "[locomotion]")?;
        let mut roles = Locomotion::default();
        for (key, value) in ordered(table) {
            match key.name.as_ref() {
                "heading_rate" => roles.heading_rate = Some(self.name(value, "[locomotion] heading_rate")?),
                "heading" => roles.heading = Some(self.name(value, "[locomotion] heading")?),
                "position" => {
                    let names = self.names(value, "[locomotion] position", None)?;
                    let Ok(pair) = <[Named; 2]>::try_from(names) else {
                        return Err(self.error(
                            span(value.span),
                            "[locomotion] position must name two outputs",
                            "write position = [\"px\", \"py\"]: the outputs that are the x and y of a point in the plane",
                        ));
                    };
                    roles.position = Some(pair);
                }
                _ => return Err(self.unknown_key(key, "[locomotion]", &KEYS)),
            }
        }
        Ok(roles)
    }

    fn parameters(&self, v: &Value<'_>) -> R<Vec<Parameter>> {
        let table = self.table(v, "[parameters]")?;
        let mut parameters = Vec::new();
        for (key, value) in ordered(table) {
            let name = key.name.as_ref();
            let at = span(key.span);
            self.identifier(name, at, "parameter")?;
            let place = format!("parameter `{name}`");
            let (number, doc) = match value.as_table() {
                Some(fields) => {
                    let mut number = None;
                    let mut doc = String::new();
                    for (field, field_value) in ordered(fields) {
                        match field.name.as_ref() {
                            "value" => number = Some(self.number(field_value, name)?),
                            "doc" => {
                                doc = self.string(field_value, &format!("the doc of {place}"))?.to_string();
                            }
                            _ => return Err(self.unknown_key(field, &place, &["value", "doc"])),
                        }
                    }
                    let number = number.ok_or_else(|| {
                        self.missing(
                            value,
                            &place,
                            "value",
                            &format!("write {name} = {{ value = 1.0, doc = \"...\" }}"),
                        )
                    })?;
                    (number, doc)
                }
                None => (self.number(value, name)?, String::new()),
            };
            parameters.push(Parameter {
                name: name.to_string(),
                value: number,
                doc,
                span: at,
            });
        }
        Ok(parameters)
    }

    fn number(&self, v: &Value<'_>, name: &str) -> R<f64> {
        let at = span(v.span);
        if let Some(i) = v.as_integer() {
            return Ok(i as f64);
        }
        match v.as_float() {
            Some(x) if x.is_finite() => Ok(x),
            Some(x) => {
                let what = if x.is_nan() { "NaN" } else { "infinite" };
                Err(self.error(at, format!("parameter `{name}` is {what}"), "give a finite number"))
            }
            None => Err(self.error(
                at,
                format!("parameter `{name}` must be a number, found {}", kind_of(v)),
                format!("write {name} = 0.5 or {name} = {{ value = 0.5, doc = \"...\" }}"),
            )),
        }
    }

    /// `NAME = "expr"` entries; `kind` set means each key must be a valid name of that kind.
    fn items(&self, v: &Value<'_>, section: &str, kind: Option<&str>) -> R<Vec<Item>> {
        let table = self.table(v, section)?;
        let mut items = Vec::new();
        for (key, value) in ordered(table) {
            let name = key.name.as_ref();
            let at = span(key.span);
            if let Some(kind) = kind {
                self.identifier(name, at, kind)?;
            }
            let expr = self.expr(value, &format!("{section} {name}"))?;
            items.push(Item {
                name: name.to_string(),
                span: at,
                expr,
            });
        }
        Ok(items)
    }

    fn coordinates(&self, v: &Value<'_>) -> R<Vec<Named>> {
        let table = self.table(v, "[coordinates]")?;
        let mut names = None;
        for (key, value) in ordered(table) {
            match key.name.as_ref() {
                "names" => {
                    let list = self.names(value, "[coordinates] names", Some("coordinate"))?;
                    if list.is_empty() {
                        return Err(self.error(
                            span(value.span),
                            "[coordinates] names is empty",
                            "list the generalized coordinates, e.g. names = [\"x\", \"theta\"]",
                        ));
                    }
                    names = Some(list);
                }
                _ => return Err(self.unknown_key(key, "[coordinates]", &["names"])),
            }
        }
        names.ok_or_else(|| {
            self.missing(
                v,
                "[coordinates]",
                "names",
                "add names = [\"x\", ...], the generalized coordinates in order",
            )
        })
    }

    fn energy(&self, v: &Value<'_>) -> R<Energy> {
        let table = self.table(v, "[energy]")?;
        let mut energy = Energy {
            mass_matrix: None,
            kinetic: None,
            potential: None,
            span: Span::new(v.span.start, v.span.start),
        };
        for (key, value) in ordered(table) {
            let at = span(key.span);
            match key.name.as_ref() {
                "mass_matrix" => energy.mass_matrix = Some((at, self.mass_matrix(value)?)),
                "kinetic" => energy.kinetic = Some((at, self.expr(value, "[energy] kinetic")?)),
                "potential" => energy.potential = Some(self.expr(value, "[energy] potential")?),
                _ => {
                    return Err(self.unknown_key(key, "[energy]", &["mass_matrix", "kinetic", "potential"]));
                }
            }
        }
        Ok(energy)
    }

    fn mass_matrix(&self, v: &Value<'_>) -> R<MassMatrix> {
        let example = "[[\"m\", \"0\"], [\"0\", \"m\"]]";
        let rows = self.array(v, "[energy] mass_matrix", example)?;
        let mut matrix = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let entries = self.array(row, &format!("row {} of [energy] mass_matrix", i + 1), example)?;
            let mut exprs = Vec::with_capacity(entries.len());
            for (j, entry) in entries.iter().enumerate() {
                let label = format!("[energy] mass_matrix row {}, column {}", i + 1, j + 1);
                exprs.push(self.expr(entry, &label)?);
            }
            matrix.push((exprs, span(row.span)));
        }
        Ok(MassMatrix {
            rows: matrix,
            span: span(v.span),
        })
    }

    /// The elements of an array of tables (`[[bodies]]`), each with its label.
    fn table_array<'v, 'de>(
        &self,
        v: &'v Value<'de>,
        section: &str,
        singular: &str,
    ) -> R<Vec<(&'v Value<'de>, &'v Table<'de>, Named, String)>> {
        let help = format!("write each {singular} in its own [[{section}]] table");
        let Some(items) = v.as_array() else {
            return Err(self.error(
                span(v.span),
                format!("`{section}` must be an array of tables, found {}", kind_of(v)),
                help,
            ));
        };
        let mut out = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let Some(table) = item.as_table() else {
                return Err(self.error(
                    span(item.span),
                    format!("each of `{section}` must be a table, found {}", kind_of(item)),
                    help,
                ));
            };
            // The name labels every message about this element, wherever it sits in the table.
            let name = match table.get("name") {
                Some(value) => {
                    let text = self.string(value, &format!("the name of a {singular}"))?;
                    let at = span(value.span);
                    self.identifier(text, at, singular)?;
                    Named {
                        name: text.to_string(),
                        span: at,
                    }
                }
                None => {
                    return Err(self.missing(
                        item,
                        &format!("{singular} number {}", i + 1),
                        "name",
                        &format!("give each {singular} a name = \"...\""),
                    ));
                }
            };
            let label = format!("[[{section}]] `{}`", name.name);
            out.push((item, table, name, label));
        }
        Ok(out)
    }

    fn bodies(&self, v: &Value<'_>) -> R<Vec<RawBody>> {
        const KEYS: [&str; 5] = ["name", "mass", "inertia", "position", "angle"];
        let mut bodies = Vec::new();
        for (item, table, name, label) in self.table_array(v, "bodies", "body")? {
            let (mut mass, mut inertia, mut position, mut angle) = (None, None, None, None);
            for (key, value) in ordered(table) {
                match key.name.as_ref() {
                    "name" => {}
                    "mass" => mass = Some(self.expr(value, &format!("{label} mass"))?),
                    "inertia" => inertia = Some(self.expr(value, &format!("{label} inertia"))?),
                    "angle" => angle = Some(self.expr(value, &format!("{label} angle"))?),
                    "position" => {
                        let example = "[\"x expr\", \"y expr\"]";
                        let parts = self.array(value, &format!("{label} position"), example)?;
                        let [x, y] = parts else {
                            return Err(self.error(
                                span(value.span),
                                format!("{label} position must be two expressions, found {}", parts.len()),
                                format!("write position = {example}"),
                            ));
                        };
                        position = Some([
                            self.expr(x, &format!("{label} position x"))?,
                            self.expr(y, &format!("{label} position y"))?,
                        ]);
                    }
                    _ => return Err(self.unknown_key(key, &label, &KEYS)),
                }
            }
            let need = |field: Option<LExpr>, key: &str| {
                field.ok_or_else(|| {
                    self.missing(
                        item,
                        &format!("body `{}`", name.name),
                        key,
                        "each [[bodies]] table needs name, mass, inertia, position and angle",
                    )
                })
            };
            let mass = need(mass, "mass")?;
            let inertia = need(inertia, "inertia")?;
            let position = position.ok_or_else(|| {
                self.missing(
                    item,
                    &format!("body `{}`", name.name),
                    "position",
                    "each [[bodies]] table needs name, mass, inertia, position and angle",
                )
            })?;
            let angle = need(angle, "angle")?;
            bodies.push(RawBody {
                name,
                mass,
                inertia,
                position,
                angle,
                span: span(item.span),
            });
        }
        Ok(bodies)
    }

    fn constraints(&self, v: &Value<'_>) -> R<Vec<RawConstraint>> {
        let mut constraints = Vec::new();
        let one_form = "give exactly one of W = [...] (its row of W, in coordinate order) or \
                        expr = \"...\" (linear in the velocities)";
        for (item, table, name, label) in self.table_array(v, "constraints", "constraint")? {
            let mut form: Option<RawForm> = None;
            for (key, value) in ordered(table) {
                let next = match key.name.as_ref() {
                    "name" => continue,
                    "W" => {
                        let entries = self.array(value, &format!("{label} W"), "[\"-sin(theta)\", \"cos(theta)\"]")?;
                        let mut row = Vec::with_capacity(entries.len());
                        for (j, entry) in entries.iter().enumerate() {
                            row.push(self.expr(entry, &format!("{label} W entry {}", j + 1))?);
                        }
                        RawForm::Row(row)
                    }
                    "expr" => RawForm::Expression(self.expr(value, &format!("{label} expr"))?),
                    _ => return Err(self.unknown_key(key, &label, &["name", "W", "expr"])),
                };
                if form.is_some() {
                    return Err(self.error(
                        span(key.span),
                        format!("constraint `{}` has both `W` and `expr`", name.name),
                        one_form,
                    ));
                }
                form = Some(next);
            }
            let Some(form) = form else {
                return Err(self.error(
                    Span::new(item.span.start, item.span.start),
                    format!("constraint `{}` has neither `W` nor `expr`", name.name),
                    one_form,
                ));
            };
            constraints.push(RawConstraint {
                name,
                form,
                span: span(item.span),
            });
        }
        Ok(constraints)
    }

    fn dissipation(&self, v: &Value<'_>) -> R<Option<LExpr>> {
        let table = self.table(v, "[dissipation]")?;
        let mut rayleigh = None;
        for (key, value) in ordered(table) {
            match key.name.as_ref() {
                "rayleigh" => rayleigh = Some(self.expr(value, "[dissipation] rayleigh")?),
                _ => return Err(self.unknown_key(key, "[dissipation]", &["rayleigh"])),
            }
        }
        Ok(rayleigh)
    }

    fn symmetry(&self, v: &Value<'_>) -> R<Option<RawSymmetry>> {
        const KEYS: [&str; 3] = ["name", "map", "time_shift"];
        const SHIFTS: [&str; 2] = ["none", "half_period"];
        let mut found: Option<RawSymmetry> = None;
        for (item, table, name, label) in self.table_array(v, "symmetry", "symmetry")? {
            if let Some(first) = &found {
                return Err(self.error(
                    name.span,
                    format!("a second [[symmetry]], `{}`: a model declares at most one", name.name),
                    format!("keep `{}` or this one", first.name.name),
                ));
            }
            let mut map = None;
            let mut time_shift = None;
            for (key, value) in ordered(table) {
                match key.name.as_ref() {
                    "name" => {}
                    "map" => {
                        let items = self.items(value, &format!("{label} map"), None)?;
                        map = Some((items, span(value.span)));
                    }
                    "time_shift" => {
                        let text = self.string(value, &format!("{label} time_shift"))?;
                        let at = span(value.span);
                        let Some(k) = SHIFTS.iter().position(|s| *s == text) else {
                            let help = match closest(text, SHIFTS) {
                                Some(s) => format!("did you mean \"{s}\"?"),
                                None => format!("time_shift is one of {}", quoted_list(&SHIFTS)),
                            };
                            return Err(self.error(at, format!("unknown time_shift \"{text}\" in {label}"), help));
                        };
                        time_shift = Some((k == 1, at));
                    }
                    _ => return Err(self.unknown_key(key, &label, &KEYS)),
                }
            }
            let (map, map_span) = map.ok_or_else(|| {
                self.missing(
                    item,
                    &label,
                    "map",
                    "give the image of each state component that changes, e.g. map = { w = \"-w\", delta = \"-delta\" }",
                )
            })?;
            found = Some(RawSymmetry {
                name,
                map,
                map_span,
                time_shift,
                span: span(item.span),
            });
        }
        Ok(found)
    }

    fn reduction(&self, v: &Value<'_>) -> R<RawReduction> {
        const KEYS: [&str; 5] = ["velocities", "kinematics", "group", "shape", "state"];
        let table = self.table(v, "[reduction]")?;
        let (mut velocities, mut kinematics, mut state) = (None, None, None);
        let mut group = Vec::new();
        let mut shape = Vec::new();
        for (key, value) in ordered(table) {
            let at = span(value.span);
            match key.name.as_ref() {
                "velocities" => {
                    velocities = Some(self.names(value, "[reduction] velocities", Some("velocity"))?);
                }
                "kinematics" => {
                    kinematics = Some((self.items(value, "[reduction] kinematics", None)?, at));
                }
                "group" => group = self.names(value, "[reduction] group", None)?,
                "shape" => shape = self.items(value, "[reduction] shape", Some("shape variable"))?,
                "state" => state = Some((self.names(value, "[reduction] state", None)?, at)),
                _ => return Err(self.unknown_key(key, "[reduction]", &KEYS)),
            }
        }
        let velocities = velocities.ok_or_else(|| {
            self.missing(
                v,
                "[reduction]",
                "velocities",
                "list the independent velocities, e.g. velocities = [\"u\", \"w\"]",
            )
        })?;
        let (kinematics, kinematics_span) = kinematics.ok_or_else(|| {
            self.missing(
                v,
                "[reduction]",
                "kinematics",
                "give each coordinate's velocity in terms of the velocities, e.g. \
                 kinematics = { x_dot = \"u*cos(theta)\", ... }",
            )
        })?;
        let (state, state_span) = state.ok_or_else(|| {
            self.missing(
                v,
                "[reduction]",
                "state",
                "give the order of the reduced state: every velocity and shape variable once",
            )
        })?;
        Ok(RawReduction {
            velocities,
            kinematics,
            kinematics_span,
            group,
            shape,
            state,
            state_span,
            span: span(v.span),
        })
    }
}
