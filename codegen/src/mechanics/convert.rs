//! Spec expressions (syntax trees with spans) to canonical symbolic expressions.
//!
//! Definitions are substituted as they are met, so derivation only ever sees the base symbols.
//! Every algebraic failure (division by an exact zero, a non-constant exponent, ...) is reported
//! at the node where it happens, and so is an exhausted size budget (see [`super::too_large`]):
//! the budget is checked after every node.

use super::identity::Identities;
use super::symbols::SymbolTable;
use super::too_large::{self, Reporter, Subject, Suspect};
use crate::symbolic::budget::{self, Budget};
use crate::symbolic::{Expr, SymbolicError};
use model_spec::{BinOp, Diagnostic, ExprKind, Func, Name, Span, Spec};

pub struct Converter<'a> {
    pub spec: &'a Spec,
    pub symbols: &'a SymbolTable,
    pub definitions: Vec<Expr>,
    /// Decides the identities the spec contract requires, with witnesses.
    pub identities: Identities<'a>,
    reporter: &'a Reporter,
    /// The budget the derivation runs under, for tests of single items on an excess.
    limits: Budget,
}

impl<'a> Converter<'a> {
    /// Converts every definition in dependency order (model-spec guarantees each uses only
    /// earlier ones).
    pub fn new(
        spec: &'a Spec,
        symbols: &'a SymbolTable,
        reporter: &'a Reporter,
        limits: Budget,
    ) -> Result<Self, Diagnostic> {
        let mut conv = Converter {
            spec,
            symbols,
            definitions: Vec::with_capacity(spec.definitions.len()),
            identities: Identities::new(symbols, spec.parameters.iter().map(|p| p.value).collect()),
            reporter,
            limits,
        };
        for def in &spec.definitions {
            let e = conv.convert(&def.expr)?;
            conv.definitions.push(e);
        }
        Ok(conv)
    }

    /// A checkpoint of the size budget: `Err` with the located report (the first one made) once
    /// the budget is exhausted, blaming `span` if no earlier checkpoint did.
    pub fn fits(&self, span: Span, subject: Subject) -> Result<(), Diagnostic> {
        budget::check().map_err(|x| self.reporter.report(self.spec, span, subject, x))
    }

    /// The same converter reporting to `reporter` instead (for conversions whose excesses are
    /// answers, not errors: the tests of single items in [`too_large`]).
    pub fn reporting_to<'b>(&'b self, reporter: &'b Reporter) -> Converter<'b> {
        Converter {
            spec: self.spec,
            symbols: self.symbols,
            definitions: self.definitions.clone(),
            identities: Identities::new(self.symbols, self.spec.parameters.iter().map(|p| p.value).collect()),
            reporter,
            limits: self.limits,
        }
    }

    /// A checkpoint after a step that combines several items: on an excess, blames the first of
    /// `suspects` that is too large by itself (see [`too_large`]), else `span`.
    pub fn fits_blaming(
        &self,
        span: Span,
        subject: Subject,
        suspects: impl FnOnce() -> Vec<Suspect<'a>>,
    ) -> Result<(), Diagnostic> {
        if budget::check().is_ok() {
            return Ok(());
        }
        if self.reporter.has_reported() {
            // An earlier checkpoint already named the culprit: no need to look for one.
            return self.fits(span, subject);
        }
        let suspects = suspects();
        match too_large::first_too_large(self, &suspects, self.limits) {
            Some(s) => self.fits(s.expr.span, Subject::Derived(s.subject)),
            None => self.fits(span, subject),
        }
    }

    /// The spec expression as a canonical expression; `Err` at the innermost node that cannot be
    /// converted or that exhausts the budget.
    pub fn convert(&self, e: &model_spec::Expr) -> Result<Expr, Diagnostic> {
        let value = self.convert_node(e)?;
        self.fits(e.span, Subject::Itself)?;
        Ok(value)
    }

    fn convert_node(&self, e: &model_spec::Expr) -> Result<Expr, Diagnostic> {
        let fail = |err: SymbolicError| {
            // After an excess the operands are placeholders, so any other error is an artefact.
            if let Err(d) = self.fits(e.span, Subject::Itself) {
                return d;
            }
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
            ExprKind::Name(Name::Pi) => Expr::pi(),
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
                    Func::Abs => a.abs(),
                }
            }
        })
    }
}
