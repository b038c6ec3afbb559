//! Spec expressions (syntax trees with spans) to canonical symbolic expressions.
//!
//! Definitions are substituted as they are met, so derivation only ever sees the base symbols.
//! Every algebraic failure (division by an exact zero, a non-constant exponent, ...) is reported
//! at the node where it happens.

use super::symbols::SymbolTable;
use crate::symbolic::{Expr, SymbolicError};
use model_spec::{BinOp, Diagnostic, ExprKind, Func, Name, Spec};

pub struct Converter<'a> {
    pub spec: &'a Spec,
    pub symbols: &'a SymbolTable,
    pub definitions: Vec<Expr>,
}

impl<'a> Converter<'a> {
    /// Converts every definition in dependency order (model-spec guarantees each uses only
    /// earlier ones).
    pub fn new(spec: &'a Spec, symbols: &'a SymbolTable) -> Result<Self, Diagnostic> {
        let mut conv = Converter {
            spec,
            symbols,
            definitions: Vec::with_capacity(spec.definitions.len()),
        };
        for def in &spec.definitions {
            let e = conv.convert(&def.expr)?;
            conv.definitions.push(e);
        }
        Ok(conv)
    }

    pub fn convert(&self, e: &model_spec::Expr) -> Result<Expr, Diagnostic> {
        let fail = |err: SymbolicError| {
            self.spec.diagnostic(
                e.span,
                format!("cannot use this expression: {err}"),
                Some(
                    "rewrite it so that it is defined for every state (constant exponents, no division by zero)".into(),
                ),
            )
        };
        Ok(match &e.kind {
            ExprKind::Number(r) => Expr::constant(r.clone()),
            ExprKind::Name(Name::Definition(i)) => match self.definitions.get(*i) {
                Some(d) => d.clone(),
                None => {
                    return Err(self.spec.diagnostic(
                        e.span,
                        "definition used before it is defined",
                        Some("reorder [definitions] so that each uses only earlier ones".into()),
                    ));
                }
            },
            ExprKind::Name(name) => match self.symbols.of(*name) {
                Some(s) => Expr::symbol(s),
                None => return Err(self.spec.diagnostic(e.span, "unresolved name", None)),
            },
            ExprKind::Neg(a) => self.convert(a)?.neg(),
            ExprKind::Binary(op, a, b) => {
                let (a, b) = (self.convert(a)?, self.convert(b)?);
                match op {
                    BinOp::Add => a.add(&b),
                    BinOp::Sub => a.sub(&b),
                    BinOp::Mul => a.mul(&b),
                    BinOp::Div => a.div(&b).map_err(fail)?,
                    BinOp::Pow => a.pow(&b).map_err(fail)?,
                }
            }
            ExprKind::Call(f, a) => {
                let a = self.convert(a)?;
                match f {
                    Func::Sin => a.sin(),
                    Func::Cos => a.cos(),
                    Func::Tan => a.tan(),
                    Func::Exp => a.exp(),
                    Func::Ln => a.ln().map_err(fail)?,
                    Func::Sqrt => a.sqrt().map_err(fail)?,
                }
            }
        })
    }
}
