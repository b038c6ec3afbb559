//! The expression grammar, by recursive descent, from tokens to a `RawExpr`.
//!
//! Lowest to highest precedence:
//!
//! ```text
//! sum      = product (("+" | "-") product)*
//! product  = unary (("*" | "/") unary)*
//! unary    = ("-" | "+") unary | power
//! power    = postfix ("^" exponent)?
//! exponent = ("-" | "+") exponent | power          (right associative, a^-b = a^(-b))
//! postfix  = primary ("." method "(" arguments? ")")*
//! primary  = number | name | function "(" sum ")" | "(" sum ")"
//! ```
//!
//! So `-x^2` is `-(x^2)`, `-a*b` is `(-a)*b`, `2^3^2` is `2^9`, and a method binds tightest:
//! `-x.sin()` is `-(sin x)`. Trees are at most `MAX_DEPTH` deep and parentheses nest at most
//! `MAX_NESTING` levels, so neither the parser nor a later recursive pass over an expression
//! can exhaust the stack.

use std::fmt;

use crate::ast::{BinOp, Func, RawExpr, RawKind};
use crate::lexer::{Tok, Token, lex};
use crate::span::Span;
use crate::suggest::closest;

/// The deepest expression tree the parser accepts, a flat sum or product counting as one level
/// (see [`MAX_TERMS`]). Later passes over expressions recurse, and this keeps them far from any
/// stack limit.
pub const MAX_DEPTH: usize = 256;

/// The most terms of one flat sum (or factors of one flat product). Its tree is a chain as deep
/// as it is long, so this bounds the recursion of later passes along it, like [`MAX_DEPTH`].
pub const MAX_TERMS: usize = 1024;

/// The deepest nesting of parentheses, signs, powers and call arguments the parser accepts.
/// Each level costs the parser several stack frames, so this is lower than `MAX_DEPTH`.
pub const MAX_NESTING: usize = 64;

/// A syntax error in one expression. The span is relative to the parsed string.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExprError {
    /// Where the error is, in bytes of the parsed string.
    pub span: Span,
    /// What is wrong ("`**` is not an operator").
    pub message: String,
    /// What to write instead ("write powers with `^`, e.g. `x^2`").
    pub help: String,
}

impl ExprError {
    pub(crate) fn new(span: Span, message: impl Into<String>, help: impl Into<String>) -> Self {
        ExprError {
            span,
            message: message.into(),
            help: help.into(),
        }
    }
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at byte {}); {}", self.message, self.span.start, self.help)
    }
}

impl std::error::Error for ExprError {}

const METHODS: [&str; 9] = ["sin", "cos", "tan", "exp", "ln", "sqrt", "abs", "powi", "powf"];
const METHODS_HELP: &str = "the methods are sin, cos, tan, exp, ln, sqrt, abs (as in `x.sin()`), \
                            powi and powf (as in `x.powi(2)`)";
const FUNCTIONS_HELP: &str = "the functions are sin, cos, tan, exp, ln, sqrt and abs";

/// Parses one expression. Names stay unresolved; spans are byte offsets into `text`.
pub fn parse_expression(text: &str) -> Result<RawExpr, ExprError> {
    let tokens = lex(text)?;
    let mut parser = Parser {
        text,
        tokens,
        pos: 0,
        nesting: 0,
        end: Token {
            tok: Tok::End,
            span: Span::new(text.len(), text.len()),
        },
    };
    if parser.peek() == &Tok::End {
        return Err(ExprError::new(
            Span::new(0, text.len()),
            "empty expression",
            "write an expression, e.g. \"0\", or leave the key out",
        ));
    }
    let (expr, _) = parser.sum().map_err(|e| *e)?;
    parser.finish()?;
    Ok(*expr)
}

struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    pos: usize,
    nesting: usize,
    /// Returned when reading past the last token, which the lexer makes `End` anyway.
    end: Token,
}

/// An expression with the depth of its tree.
///
/// Boxed on both sides: deeply nested input runs through the recursive functions many times
/// over, and small return values keep their stack frames small. The boxes are the ones the
/// tree needs anyway.
type Parsed = Result<(Box<RawExpr>, usize), Box<ExprError>>;

struct Arguments {
    items: Vec<(Box<RawExpr>, usize)>,
    commas: Vec<Span>,
    close: Span,
}

impl Parser<'_> {
    fn current(&self) -> &Token {
        self.tokens.get(self.pos).unwrap_or(&self.end)
    }

    fn peek(&self) -> &Tok {
        &self.current().tok
    }

    /// Moves past the current token and returns its span.
    fn bump(&mut self) -> Span {
        let span = self.current().span;
        if self.pos < self.tokens.len() {
            self.pos += 1;
        }
        span
    }

    /// Moves past the current token and returns it; each token is taken at most once.
    fn take(&mut self) -> Token {
        let token = match self.tokens.get_mut(self.pos) {
            // Only names and numbers are taken, and messages about a token already read
            // use its text, not its kind: any placeholder does.
            Some(t) => std::mem::replace(&mut t.tok, Tok::Comma),
            None => Tok::End,
        };
        let span = self.bump();
        Token { tok: token, span }
    }

    fn describe(&self, token: &Token) -> String {
        match &token.tok {
            Tok::End => "the end of the expression".to_string(),
            _ => format!("`{}`", self.text.get(token.span.start..token.span.end).unwrap_or("?")),
        }
    }

    fn enter(&mut self, at: Span) -> Result<(), Box<ExprError>> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return Err(too_nested(at));
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.nesting = self.nesting.saturating_sub(1);
    }

    fn node(&self, kind: RawKind, span: Span, depth: usize) -> Parsed {
        if depth > MAX_DEPTH {
            return Err(too_deep(span));
        }
        Ok((Box::new(RawExpr { kind, span }), depth))
    }

    fn binary(&self, op: BinOp, (a, da): (Box<RawExpr>, usize), (b, db): (Box<RawExpr>, usize)) -> Parsed {
        let span = a.span.to(b.span);
        self.node(RawKind::Binary(op, a, b), span, da.max(db) + 1)
    }

    fn sum(&mut self) -> Parsed {
        self.chain(Self::product, |t| match t {
            Tok::Plus => Some(BinOp::Add),
            Tok::Minus => Some(BinOp::Sub),
            _ => None,
        })
    }

    fn product(&mut self) -> Parsed {
        self.chain(Self::unary, |t| match t {
            Tok::Star => Some(BinOp::Mul),
            Tok::Slash => Some(BinOp::Div),
            _ => None,
        })
    }

    /// `operand (op operand)*`, left associative. A flat chain counts as one level of depth,
    /// however many terms it has (a potential that is a sum of 300 terms is not nested), and
    /// has at most [`MAX_TERMS`] terms: its tree is still as deep as it is long, and later passes
    /// recurse along it.
    fn chain(&mut self, operand: fn(&mut Self) -> Parsed, operator: fn(&Tok) -> Option<BinOp>) -> Parsed {
        let (mut lhs, mut depth) = operand(self)?;
        let mut terms = 1;
        while let Some(op) = operator(self.peek()) {
            self.bump();
            let (rhs, d) = operand(self)?;
            terms += 1;
            let span = lhs.span.to(rhs.span);
            if terms > MAX_TERMS {
                return Err(too_many_terms(span));
            }
            depth = depth.max(d);
            lhs = Box::new(RawExpr {
                kind: RawKind::Binary(op, lhs, rhs),
                span,
            });
        }
        if terms == 1 {
            return Ok((lhs, depth));
        }
        if depth + 1 > MAX_DEPTH {
            return Err(too_deep(lhs.span));
        }
        Ok((lhs, depth + 1))
    }

    fn unary(&mut self) -> Parsed {
        match self.peek() {
            Tok::Minus | Tok::Plus => self.signed(Self::unary),
            _ => self.power(),
        }
    }

    /// A leading sign, then `operand`: `-` makes a `Neg` node, `+` is dropped.
    fn signed(&mut self, operand: fn(&mut Self) -> Parsed) -> Parsed {
        let minus = self.peek() == &Tok::Minus;
        let sign = self.bump();
        self.enter(sign)?;
        let (inner, depth) = operand(self)?;
        self.leave();
        if !minus {
            return Ok((inner, depth));
        }
        let span = sign.to(inner.span);
        self.node(RawKind::Neg(inner), span, depth + 1)
    }

    fn power(&mut self) -> Parsed {
        let base = self.postfix()?;
        if self.peek() != &Tok::Caret {
            return Ok(base);
        }
        let caret = self.bump();
        self.enter(caret)?;
        let exponent = self.exponent()?;
        self.leave();
        self.binary(BinOp::Pow, base, exponent)
    }

    fn exponent(&mut self) -> Parsed {
        match self.peek() {
            Tok::Minus | Tok::Plus => self.signed(Self::exponent),
            _ => self.power(),
        }
    }

    fn postfix(&mut self) -> Parsed {
        let mut receiver = self.primary()?;
        while self.peek() == &Tok::Dot {
            receiver = self.method_call(receiver)?;
        }
        Ok(receiver)
    }

    /// `.name(arguments)` applied to `receiver`; the `.` is the current token.
    fn method_call(&mut self, receiver: (Box<RawExpr>, usize)) -> Parsed {
        self.bump();
        let name_token = self.take();
        let Tok::Ident(name) = &name_token.tok else {
            return Err(self.no_method_name(&name_token));
        };
        if self.peek() != &Tok::LParen {
            return Err(method_without_parentheses(name, name_token.span));
        }
        let open = self.bump();
        let arguments = self.arguments(open)?;
        self.method(receiver, name, name_token.span, arguments)
    }

    /// The arguments after `(` up to and including the matching `)`.
    fn arguments(&mut self, open: Span) -> Result<Arguments, Box<ExprError>> {
        self.enter(open)?;
        let mut items = Vec::new();
        let mut commas = Vec::new();
        if self.peek() == &Tok::RParen {
            let close = self.bump();
            self.leave();
            return Ok(Arguments { items, commas, close });
        }
        loop {
            items.push(self.sum()?);
            match self.peek() {
                Tok::Comma => commas.push(self.bump()),
                Tok::RParen => {
                    let close = self.bump();
                    self.leave();
                    return Ok(Arguments { items, commas, close });
                }
                Tok::End => return Err(unclosed(open)),
                _ => return Err(self.bad_argument_end()),
            }
        }
    }

    /// Exactly one argument, or an error saying that `name` takes one.
    fn single(&self, mut arguments: Arguments, name: &str, method: bool) -> Parsed {
        if arguments.items.len() == 1
            && let Some(arg) = arguments.items.pop()
        {
            return Ok(arg);
        }
        Err(arity_error(&arguments, name, method))
    }

    fn method(
        &self,
        (receiver, depth): (Box<RawExpr>, usize),
        name: &str,
        name_span: Span,
        arguments: Arguments,
    ) -> Parsed {
        let span = receiver.span.to(arguments.close);
        if let Some(func) = Func::from_name(name) {
            if let Some((arg, _)) = arguments.items.first() {
                return Err(method_with_arguments(name, arg.span));
            }
            return self.node(RawKind::Call(func, receiver), span, depth + 1);
        }
        match name {
            "powi" | "powf" => {
                let (exponent, de) = self.single(arguments, name, true)?;
                if name == "powi" && !is_integer_literal(&exponent) {
                    return Err(powi_not_integer(exponent.span));
                }
                let kind = RawKind::Binary(BinOp::Pow, receiver, exponent);
                self.node(kind, span, depth.max(de) + 1)
            }
            _ => Err(unknown_method(name, name_span)),
        }
    }

    fn primary(&mut self) -> Parsed {
        match self.peek() {
            Tok::Number(_) => {
                let token = self.take();
                match token.tok {
                    Tok::Number(value) => self.node(RawKind::Number(value), token.span, 1),
                    _ => Err(self.expected_operand(&token)),
                }
            }
            Tok::Ident(_) => self.name_or_call(),
            Tok::LParen => self.group(),
            _ => Err(self.expected_operand(self.current())),
        }
    }

    fn name_or_call(&mut self) -> Parsed {
        let token = self.take();
        let Tok::Ident(name) = token.tok else {
            return Err(self.expected_operand(&token));
        };
        let func = Func::from_name(&name);
        if self.peek() != &Tok::LParen {
            if func.is_some() {
                return Err(function_without_parentheses(&name, token.span));
            }
            return self.node(RawKind::Name(name), token.span, 1);
        }
        let Some(func) = func else {
            return Err(unknown_function(&name, token.span));
        };
        let open = self.bump();
        let arguments = self.arguments(open)?;
        let close = arguments.close;
        let (arg, depth) = self.single(arguments, func.name(), false)?;
        self.node(RawKind::Call(func, arg), token.span.to(close), depth + 1)
    }

    fn group(&mut self) -> Parsed {
        let open = self.bump();
        self.enter(open)?;
        let (mut inner, depth) = self.sum()?;
        self.leave();
        if self.peek() != &Tok::RParen {
            return Err(self.unclosed_group(open));
        }
        let close = self.bump();
        // The parentheses belong to the operand, so a later error about it points at its `(`.
        inner.span = open.to(close);
        Ok((inner, depth))
    }

    // Everything below formats messages, out of the recursive functions' frames.

    #[cold]
    #[inline(never)]
    fn no_method_name(&self, found: &Token) -> Box<ExprError> {
        error(
            found.span,
            format!("expected a method name after `.`, found {}", self.describe(found)),
            METHODS_HELP,
        )
    }

    #[cold]
    #[inline(never)]
    fn bad_argument_end(&self) -> Box<ExprError> {
        let found = self.current();
        error(
            found.span,
            format!("expected `,` or `)` after an argument, found {}", self.describe(found)),
            "put an operator between the two parts, or close the parentheses",
        )
    }

    #[cold]
    #[inline(never)]
    fn unclosed_group(&self, open: Span) -> Box<ExprError> {
        let found = self.current();
        if found.tok == Tok::End {
            return unclosed(open);
        }
        error(
            found.span,
            format!("expected an operator or `)`, found {}", self.describe(found)),
            "put an operator between the two parts, e.g. `a*b`",
        )
    }

    #[cold]
    #[inline(never)]
    fn expected_operand(&self, found: &Token) -> Box<ExprError> {
        let previous = self.pos.checked_sub(1).and_then(|i| self.tokens.get(i));
        let after = previous
            .map(|p| format!(" after {}", self.describe(p)))
            .unwrap_or_default();
        let help = match (&found.tok, previous.map(|p| &p.tok)) {
            (Tok::Dot, _) => "write decimals with a digit before the point, e.g. `0.5`",
            (Tok::RParen, Some(Tok::LParen)) => "put an expression inside the parentheses",
            (Tok::End, _) => "complete the expression",
            _ => "remove the extra operator or write the missing operand",
        };
        error(
            found.span,
            format!("expected an expression{after}, found {}", self.describe(found)),
            help,
        )
    }

    fn finish(&self) -> Result<(), ExprError> {
        let token = self.current();
        let (message, help) = match token.tok {
            Tok::End => return Ok(()),
            Tok::RParen => (
                "unmatched `)`".to_string(),
                "remove it, or add a matching `(` before it",
            ),
            Tok::Comma => (
                "unexpected `,`".to_string(),
                "commas only separate the arguments of `.powi(...)` and `.powf(...)`; \
                 functions take one argument",
            ),
            _ => (
                format!("unexpected {} after a complete expression", self.describe(token)),
                "put an operator between the two parts, e.g. `a*b`",
            ),
        };
        Err(ExprError::new(token.span, message, help))
    }
}

fn error(at: Span, message: impl Into<String>, help: impl Into<String>) -> Box<ExprError> {
    Box::new(ExprError::new(at, message, help))
}

fn is_integer_literal(e: &RawExpr) -> bool {
    match &e.kind {
        RawKind::Number(r) => r.is_integer(),
        RawKind::Neg(inner) => matches!(&inner.kind, RawKind::Number(r) if r.is_integer()),
        _ => false,
    }
}

#[cold]
#[inline(never)]
fn arity_error(arguments: &Arguments, name: &str, method: bool) -> Box<ExprError> {
    let found = arguments.items.len();
    let (at, found) = match arguments.commas.first() {
        Some(&comma) if found > 1 => (comma, format!("{found} arguments")),
        _ => (arguments.close, "no argument".to_string()),
    };
    let (what, help) = match (method, name) {
        (true, "powi") => (
            "`.powi()`".to_string(),
            "write an integer exponent, e.g. `x.powi(2)`".to_string(),
        ),
        (true, _) => (
            format!("`.{name}()`"),
            format!("write the exponent, e.g. `x.{name}(0.5)`"),
        ),
        (false, _) => (format!("`{name}`"), format!("write `{name}(x)`")),
    };
    error(at, format!("{what} takes exactly one argument, found {found}"), help)
}

#[cold]
#[inline(never)]
fn method_without_parentheses(name: &str, at: Span) -> Box<ExprError> {
    let example = if name.starts_with("pow") { "2" } else { "" };
    error(
        at,
        format!("method `{name}` needs parentheses"),
        format!("write `x.{name}({example})`"),
    )
}

#[cold]
#[inline(never)]
fn method_with_arguments(name: &str, at: Span) -> Box<ExprError> {
    error(
        at,
        format!("`.{name}()` takes no arguments"),
        format!("the receiver is the argument: `x.{name}()` is `{name}(x)`"),
    )
}

#[cold]
#[inline(never)]
fn powi_not_integer(at: Span) -> Box<ExprError> {
    error(
        at,
        "`.powi()` takes an integer exponent",
        "use `.powf(...)` or `^` for other exponents",
    )
}

#[cold]
#[inline(never)]
fn unknown_method(name: &str, at: Span) -> Box<ExprError> {
    let help = match closest(name, METHODS) {
        Some(m) => format!("did you mean `.{m}()`? {METHODS_HELP}"),
        None => METHODS_HELP.to_string(),
    };
    error(at, format!("unknown method `.{name}()`"), help)
}

#[cold]
#[inline(never)]
fn function_without_parentheses(name: &str, at: Span) -> Box<ExprError> {
    error(
        at,
        format!("function `{name}` needs an argument in parentheses"),
        format!("write `{name}(x)` or `x.{name}()`"),
    )
}

#[cold]
#[inline(never)]
fn too_deep(at: Span) -> Box<ExprError> {
    error(
        at,
        format!("expression is nested too deeply (more than {MAX_DEPTH} levels)"),
        "split it into named parts in [definitions]",
    )
}

#[cold]
#[inline(never)]
fn too_many_terms(at: Span) -> Box<ExprError> {
    error(
        at,
        format!("expression has too many terms in one sum or product (more than {MAX_TERMS})"),
        "split it into named parts in [definitions]",
    )
}

#[cold]
#[inline(never)]
fn too_nested(at: Span) -> Box<ExprError> {
    error(
        at,
        format!("expression is nested too deeply (more than {MAX_NESTING} levels)"),
        "split it into named parts in [definitions]",
    )
}

fn unclosed(open: Span) -> Box<ExprError> {
    error(open, "unclosed `(`", "add a matching `)`")
}

#[cold]
#[inline(never)]
fn unknown_function(name: &str, span: Span) -> Box<ExprError> {
    let help = match name {
        "powi" | "powf" => format!("`{name}` is a method: write `x.{name}(2)`"),
        "pow" => "write powers as `x^2`, `x.powi(2)` or `x.powf(y)`".to_string(),
        "log" => "the natural logarithm is `ln(x)`".to_string(),
        _ => match closest(name, Func::ALL.map(Func::name)) {
            Some(f) => format!("did you mean `{f}`?"),
            None => format!("{FUNCTIONS_HELP}; to multiply, write `{name}*(...)`"),
        },
    };
    error(span, format!("unknown function `{name}`"), help)
}
