//! Expression trees: `RawExpr` as parsed, with names as written, and `Expr` after name
//! resolution, with names as indices into the `Spec`.

use num_rational::BigRational;

use crate::span::Span;

/// A resolved expression. Spans point into `Spec::source`.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// Exact: "0.15" is 3/20, "1e-3" is 1/1000. Literals are never negative: a minus sign is
    /// a `Neg` node.
    Number(BigRational),
    Name(Name),
    Neg(Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    Call(Func, Box<Expr>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

impl BinOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Sqrt,
    Abs,
}

impl Func {
    pub const ALL: [Func; 7] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Exp,
        Func::Ln,
        Func::Sqrt,
        Func::Abs,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sqrt => "sqrt",
            Func::Abs => "abs",
        }
    }

    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// Resolved names: indices into the corresponding `Spec` vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Name {
    Parameter(usize),
    Definition(usize),
    Coordinate(usize),
    /// q_dot of coordinate i.
    CoordinateRate(usize),
    /// Quasi-velocity nu_i of `[reduction] velocities`.
    Velocity(usize),
    Shape(usize),
    Time,
    /// The number pi.
    Pi,
}

impl Expr {
    /// Every name in the expression, left to right, with the span of its occurrence.
    pub fn for_each_name(&self, f: &mut impl FnMut(Name, Span)) {
        match &self.kind {
            ExprKind::Number(_) => {}
            ExprKind::Name(n) => f(*n, self.span),
            ExprKind::Neg(a) | ExprKind::Call(_, a) => a.for_each_name(f),
            ExprKind::Binary(_, a, b) => {
                a.for_each_name(f);
                b.for_each_name(f);
            }
        }
    }
}

/// An expression as parsed: names are the identifiers as written.
///
/// Spans are byte offsets into the parsed string when it comes from `parse_expression`, and
/// into the spec file once it is part of a spec.
#[derive(Clone, Debug, PartialEq)]
pub struct RawExpr {
    pub kind: RawKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum RawKind {
    Number(BigRational),
    Name(String),
    Neg(Box<RawExpr>),
    Binary(BinOp, Box<RawExpr>, Box<RawExpr>),
    Call(Func, Box<RawExpr>),
}

impl RawExpr {
    /// The same tree with every span zeroed, for comparing structure alone.
    pub fn without_spans(&self) -> RawExpr {
        let kind = match &self.kind {
            RawKind::Number(r) => RawKind::Number(r.clone()),
            RawKind::Name(n) => RawKind::Name(n.clone()),
            RawKind::Neg(a) => RawKind::Neg(Box::new(a.without_spans())),
            RawKind::Binary(op, a, b) => RawKind::Binary(*op, Box::new(a.without_spans()), Box::new(b.without_spans())),
            RawKind::Call(f, a) => RawKind::Call(*f, Box::new(a.without_spans())),
        };
        RawExpr {
            kind,
            span: Span::default(),
        }
    }

    /// Every name, left to right, with the span of its occurrence.
    pub fn for_each_name<'a>(&'a self, f: &mut impl FnMut(&'a str, Span)) {
        match &self.kind {
            RawKind::Number(_) => {}
            RawKind::Name(n) => f(n, self.span),
            RawKind::Neg(a) | RawKind::Call(_, a) => a.for_each_name(f),
            RawKind::Binary(_, a, b) => {
                a.for_each_name(f);
                b.for_each_name(f);
            }
        }
    }

    pub(crate) fn map_spans(&mut self, f: &impl Fn(Span) -> Span) {
        self.span = f(self.span);
        match &mut self.kind {
            RawKind::Number(_) | RawKind::Name(_) => {}
            RawKind::Neg(a) | RawKind::Call(_, a) => a.map_spans(f),
            RawKind::Binary(_, a, b) => {
                a.map_spans(f);
                b.map_spans(f);
            }
        }
    }

    /// Resolves every name through `resolve`, which has already been checked to succeed; a
    /// name it cannot resolve becomes `Name::Time` rather than a panic.
    pub(crate) fn resolve(&self, resolve: &impl Fn(&str) -> Option<Name>) -> Expr {
        let kind = match &self.kind {
            RawKind::Number(r) => ExprKind::Number(r.clone()),
            RawKind::Name(n) => ExprKind::Name(resolve(n).unwrap_or(Name::Time)),
            RawKind::Neg(a) => ExprKind::Neg(Box::new(a.resolve(resolve))),
            RawKind::Binary(op, a, b) => {
                ExprKind::Binary(*op, Box::new(a.resolve(resolve)), Box::new(b.resolve(resolve)))
            }
            RawKind::Call(f, a) => ExprKind::Call(*f, Box::new(a.resolve(resolve))),
        };
        Expr { kind, span: self.span }
    }
}
