//! Expressions back to text in the spec language, with the fewest parentheses that parse back
//! to the same tree.
//!
//! Numbers print exactly: as a decimal when one exists ("0.15"), otherwise as a parenthesized
//! quotient ("(1/3)", which parses back to a division of the same value).

use std::fmt;

use crate::ast::{BinOp, Expr, ExprKind, Name, RawExpr};
use crate::number::to_decimal;
use num_rational::BigRational;
use num_traits::Signed;

const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const NEG: u8 = 3;
const POWER: u8 = 4;
const ATOM: u8 = 5;

fn precedence(e: &Expr) -> u8 {
    match &e.kind {
        ExprKind::Number(_) | ExprKind::Name(_) | ExprKind::Call(..) => ATOM,
        ExprKind::Neg(_) => NEG,
        ExprKind::Binary(BinOp::Add | BinOp::Sub, ..) => SUM,
        ExprKind::Binary(BinOp::Mul | BinOp::Div, ..) => PRODUCT,
        ExprKind::Binary(BinOp::Pow, ..) => POWER,
    }
}

/// Writes `e`, spelling each name with `name`.
pub(crate) fn write_expr(out: &mut String, e: &Expr, name: &dyn Fn(Name) -> String) {
    match &e.kind {
        ExprKind::Number(r) => write_number(out, r),
        ExprKind::Name(n) => out.push_str(&name(*n)),
        ExprKind::Neg(a) => {
            out.push('-');
            // `-a*b` would read as `(-a)*b`; signs, powers and atoms need no parentheses.
            write_operand(out, a, precedence(a) < NEG, name);
        }
        ExprKind::Call(f, a) => {
            out.push_str(f.name());
            out.push('(');
            write_expr(out, a, name);
            out.push(')');
        }
        ExprKind::Binary(BinOp::Pow, a, b) => {
            // `^` is right associative and binds tighter than a sign: `(a^b)^c` and `(-a)^b`
            // keep their parentheses, `a^b^c` and `a^-b` need none.
            write_operand(out, a, precedence(a) <= POWER, name);
            out.push('^');
            write_operand(out, b, precedence(b) < NEG, name);
        }
        ExprKind::Binary(op, a, b) => {
            let own = precedence(e);
            write_operand(out, a, precedence(a) < own, name);
            match op {
                BinOp::Add | BinOp::Sub => {
                    out.push(' ');
                    out.push_str(op.symbol());
                    out.push(' ');
                }
                _ => out.push_str(op.symbol()),
            }
            // Left associative: an equal-precedence right operand keeps its parentheses.
            write_operand(out, b, precedence(b) <= own, name);
        }
    }
}

fn write_operand(out: &mut String, e: &Expr, parenthesize: bool, name: &dyn Fn(Name) -> String) {
    if parenthesize {
        out.push('(');
        write_expr(out, e, name);
        out.push(')');
    } else {
        write_expr(out, e, name);
    }
}

fn write_number(out: &mut String, r: &BigRational) {
    match to_decimal(r) {
        Some(text) => out.push_str(&text),
        None => match to_decimal(&-r) {
            Some(text) if r.is_negative() => {
                out.push_str("(-");
                out.push_str(&text);
                out.push(')');
            }
            _ => {
                out.push('(');
                out.push_str(&r.numer().to_string());
                out.push('/');
                out.push_str(&r.denom().to_string());
                out.push(')');
            }
        },
    }
}

impl fmt::Display for RawExpr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Borrow the printer of resolved expressions: number the names in order of appearance.
        let mut names: Vec<String> = Vec::new();
        self.for_each_name(&mut |n, _| {
            if !names.iter().any(|m| m == n) {
                names.push(n.to_string());
            }
        });
        let expr = self.resolve(&|n: &str| names.iter().position(|m| m == n).map(Name::Parameter));
        let mut out = String::new();
        write_expr(&mut out, &expr, &|n| match n {
            Name::Parameter(i) => names.get(i).cloned().unwrap_or_default(),
            _ => String::new(),
        });
        f.write_str(&out)
    }
}
