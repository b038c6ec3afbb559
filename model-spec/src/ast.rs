//! Expression trees: `RawExpr` as parsed, with names as written, and `Expr` after name
//! resolution, with names as indices into the `Spec`.

use num_rational::BigRational;

use crate::span::Span;

/// A resolved expression. Spans point into `Spec::source`.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// The node: a number, a name or an operation on subexpressions.
    pub kind: ExprKind,
    /// The source text of the whole subexpression (for a binary node, from its left operand to
    /// its right one).
    pub span: Span,
}

/// The nodes of a resolved expression.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// Exact: "0.15" is 3/20, "1e-3" is 1/1000. Literals are never negative: a minus sign is
    /// a `Neg` node.
    Number(BigRational),
    /// A declared name, or `t`, or `pi`.
    Name(Name),
    /// Unary minus, `-a` (a unary `+` leaves no node).
    Neg(Box<Expr>),
    /// `a op b`, left operand first.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `f(a)`, written either as a call or in method form (`a.f()`).
    Call(Func, Box<Expr>),
}

/// The binary operators of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// `a + b`.
    Add,
    /// `a - b`.
    Sub,
    /// `a * b`.
    Mul,
    /// `a / b`.
    Div,
    /// `a ^ b`, right associative; also `a.powi(b)` and `a.powf(b)`. The exponent must be a
    /// constant rational number, which the mechanics checks.
    Pow,
}

impl BinOp {
    /// The operator as written in the spec language (`^` for [`BinOp::Pow`]).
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

/// The functions of the expression language, of one real argument; angles are in radians.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    /// `sin(x)`.
    Sin,
    /// `cos(x)`.
    Cos,
    /// `tan(x)`, `sin(x)/cos(x)`.
    Tan,
    /// `exp(x)`, `e^x`.
    Exp,
    /// `ln(x)`, the natural logarithm, defined for `x > 0`.
    Ln,
    /// `sqrt(x)`, the non-negative square root, defined for `x >= 0`.
    Sqrt,
    /// `abs(x)`, `|x|`: differentiable except at 0, where `d|x|/dx = x/|x|` is undefined.
    Abs,
}

impl Func {
    /// Every function, in the order the error messages list them.
    pub const ALL: [Func; 7] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Exp,
        Func::Ln,
        Func::Sqrt,
        Func::Abs,
    ];

    /// The name in the spec language, the same in call form (`sin(x)`) and method form
    /// (`x.sin()`).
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

    /// The function called `name` in the spec language (the inverse of [`Func::name`]); `None`
    /// for any other identifier.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// Resolved names: indices into the corresponding `Spec` vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Name {
    /// `Spec::parameters[i]`.
    Parameter(usize),
    /// `Spec::definitions[i]`, indexed in dependency order, not file order.
    Definition(usize),
    /// The generalized coordinate `Spec::coordinates[i]`.
    Coordinate(usize),
    /// q_dot of coordinate i.
    CoordinateRate(usize),
    /// Quasi-velocity nu_i of `[reduction] velocities`.
    Velocity(usize),
    /// The shape variable `Spec::reduction.shape[i]`. Never in the expressions of a spec, where
    /// shape variables cannot be named (one named like its coordinate resolves to the
    /// coordinate); the reduced expressions of later stages use it.
    Shape(usize),
    /// The time `t`.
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
    /// The node: a number, a name or an operation on subexpressions.
    pub kind: RawKind,
    /// The source text of the whole subexpression.
    pub span: Span,
}

/// The nodes of a parsed expression: those of [`ExprKind`], with names as written.
#[derive(Clone, Debug, PartialEq)]
pub enum RawKind {
    /// An exact, non-negative literal, as in [`ExprKind::Number`].
    Number(BigRational),
    /// An identifier, not yet checked against the declarations (`t` and `pi` included).
    Name(String),
    /// Unary minus, `-a`.
    Neg(Box<RawExpr>),
    /// `a op b`, left operand first.
    Binary(BinOp, Box<RawExpr>, Box<RawExpr>),
    /// `f(a)`, from either the call or the method form.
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
