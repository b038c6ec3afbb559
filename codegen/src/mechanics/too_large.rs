//! Located reports of an exhausted size budget.
//!
//! The derivation runs inside [`crate::symbolic::budget::within`] (see [`super::derive_within`]),
//! so no operation can grow without bound; an excess poisons the scope and surfaces at the next
//! *checkpoint*. The checkpoints are placed so that the first one after an excess names the spec
//! item that caused it:
//!
//! - the spec converter checks after every syntax node, so an expression that is too large as
//!   written (a power of a sum, a product of big sums, nested definitions) is reported at the
//!   innermost node whose own operation exceeded the budget (`(x + 1)^1000` at the `^`);
//! - each step of the mechanics checks after the work it does on one spec item (the derivatives
//!   of the potential, the kinetic energy of a body, a kinematics entry, a force) and before it
//!   draws any conclusion from the results, which are placeholders once the scope is poisoned;
//! - steps that combine several items (the projection on the kinematics, the Jacobians) name
//!   *suspects*: when the step is too large, each suspect is differentiated alone, as the step
//!   differentiates it, under a fresh budget, and the first that is too large by itself is named
//!   (a deeply nested potential or kinematics entry, say); otherwise the item the step is derived
//!   from (the kinetic energy, where the equations of motion come from).
//!
//! The first report is kept: every later checkpoint returns it again, so the diagnostic does not
//! depend on how far a poisoned computation got.

use std::cell::RefCell;

use super::convert::Converter;
use crate::symbolic::Symbol;
use crate::symbolic::budget::{self, Budget, Exceeded};
use model_spec::{Diagnostic, Span, Spec};

/// What grew too large, for the message.
#[derive(Clone, Copy, Debug)]
pub enum Subject {
    /// The spec expression at the span, as written.
    Itself,
    /// What a step of the derivation computes from the spec item at the span: "the derivatives
    /// of this potential".
    Derived(&'static str),
}

/// The first located report of an excess.
#[derive(Default)]
pub struct Reporter {
    first: RefCell<Option<Diagnostic>>,
}

impl Reporter {
    /// The report for an excess `x` found at a checkpoint for `span`: the first one made, which
    /// this one becomes if it is the first.
    pub fn report(&self, spec: &Spec, span: Span, subject: Subject, x: Exceeded) -> Diagnostic {
        self.first
            .borrow_mut()
            .get_or_insert_with(|| diagnostic(spec, span, subject, x))
            .clone()
    }

    /// Whether a checkpoint has made a report (later ones only repeat it).
    pub fn has_reported(&self) -> bool {
        self.first.borrow().is_some()
    }

    /// The first report, if any checkpoint made one.
    pub fn take(&self) -> Option<Diagnostic> {
        self.first.borrow_mut().take()
    }
}

/// `file:line:col: expression too large: <what> <why>; <what to do>`.
pub fn diagnostic(spec: &Spec, span: Span, subject: Subject, x: Exceeded) -> Diagnostic {
    let what = match subject {
        Subject::Itself => "it",
        Subject::Derived(what) => what,
    };
    let help = match (x, subject) {
        (Exceeded::Number(limit), _) => format!(
            "exact numbers are limited to {limit} bits (about {} digits): make a large constant a parameter, or write it with fewer digits",
            limit * 3 / 10
        ),
        (Exceeded::Depth(_), _) => "nest functions and powers less deeply (definitions are substituted, so a chain of definitions nests like one expression)".to_string(),
        (Exceeded::Size(_) | Exceeded::Work(_), Subject::Itself) => "lower the power or the number of sums multiplied out, or make a constant part a parameter (definitions are substituted, so splitting the expression into definitions does not make it smaller)".to_string(),
        (Exceeded::Size(_) | Exceeded::Work(_), Subject::Derived(_)) => "nested sin, cos and tan double in size with every derivative, so nest them less deeply; otherwise make constant parts parameters".to_string(),
    };
    spec.diagnostic(span, format!("expression too large: {what} {x}"), Some(help))
}

/// A spec item that feeds a combined step, with the derivatives the step takes of it: with
/// respect to each of `first`, then each of those with respect to each of `second` (if any).
pub struct Suspect<'s> {
    pub expr: &'s model_spec::Expr,
    pub subject: &'static str,
    pub first: Vec<Symbol>,
    pub second: Vec<Symbol>,
}

/// Every kinematics entry, differentiated twice in the coordinates, or in the coordinates and
/// then in `then` (the parameters, for parameter Jacobians): the kinematics enter every force
/// through `S`, the drift `(d S nu / d q) S nu` and their Jacobians.
pub fn kinematics_suspects<'s>(conv: &Converter<'s>, then: Option<&[Symbol]>) -> Vec<Suspect<'s>> {
    let n = conv.spec.coordinates.len();
    let coords: Vec<Symbol> = (0..n).map(|i| conv.symbols.coord(i)).collect();
    let second = then.map_or_else(|| coords.clone(), <[Symbol]>::to_vec);
    conv.spec
        .reduction
        .kinematics
        .iter()
        .map(|e| Suspect {
            expr: e,
            subject: "the second derivatives of this kinematics entry",
            first: coords.clone(),
            second: second.clone(),
        })
        .collect()
}

/// The first suspect whose derivatives exceed a fresh budget of the same limits by themselves.
///
/// Runs while the derivation's own scope is poisoned: each test has its own nested scope and
/// verdict, and converts the suspect through a converter with a scratch reporter, so that
/// nothing found here can become the derivation's report (every suspect was converted earlier
/// under the same limits without excess, so its conversion does not exceed them here either).
pub fn first_too_large<'s, 'a>(
    conv: &Converter,
    suspects: &'a [Suspect<'s>],
    limits: Budget,
) -> Option<&'a Suspect<'s>> {
    let scratch = Reporter::default();
    let quiet = conv.reporting_to(&scratch);
    suspects.iter().find(|s| {
        budget::within(limits, || {
            let Ok(e) = quiet.convert(s.expr) else {
                return;
            };
            for &a in &s.first {
                let d = e.diff(a);
                for &b in &s.second {
                    let _ = d.diff(b);
                }
            }
        })
        .is_err()
    })
}
