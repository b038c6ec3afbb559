//! Lowering canonical expressions onto a tape, with parameter-only factors hoisted.
//!
//! Every expression is regrouped as `sum_s C_s(p) * s(xi, t)`, where `s` is a product of state
//! atoms times at most one trigonometric kernel with a state-dependent argument, and `C_s` is a
//! canonical expression in the parameters alone. Each distinct `C_s` (up to sign) becomes one
//! precomputed constant, evaluated once per parameter set, so the per-call code only multiplies
//! and adds; rational `C_s` become literals.

use super::tape::{Input, Op, Tape, Val};
use crate::symbolic::{Atom, Expr, Func, Monomial, Rational, Symbol, Trig};
use num_traits::{One, Signed, ToPrimitive};
use std::collections::{BTreeMap, HashMap};

/// The table of hoisted parameter-only subexpressions, shared by all kernels of a model.
#[derive(Default)]
pub struct Constants {
    pub exprs: Vec<Expr>,
    index: BTreeMap<Expr, u32>,
}

impl Constants {
    fn slot(&mut self, e: &Expr) -> u32 {
        if let Some(&i) = self.index.get(e) {
            return i;
        }
        let i = self.exprs.len() as u32;
        self.exprs.push(e.clone());
        self.index.insert(e.clone(), i);
        i
    }
}

pub fn to_f64(r: &Rational) -> f64 {
    r.to_f64().unwrap_or(f64::NAN)
}

fn atom_expr(atom: &Atom) -> Expr {
    match atom {
        Atom::Symbol(s) => Expr::symbol(*s),
        Atom::Pi => Expr::pi(),
        // Rebuilding an atom that the canonical form produced cannot fail: it is the same base and
        // exponent that were accepted when the atom was made.
        Atom::Pow(b, r) => b.pow(&Expr::constant(r.clone())).unwrap_or_else(|_| Expr::zero()),
        Atom::Func(Func::Exp, a) => a.exp(),
        Atom::Func(Func::Tan, a) => a.tan(),
        Atom::Func(Func::Ln, a) => a.ln().unwrap_or_else(|_| Expr::zero()),
        Atom::Func(Func::Abs, a) => a.abs(),
    }
}

fn factor_expr(atom: &Atom, power: i32) -> Expr {
    atom_expr(atom).powi(power).unwrap_or_else(|_| Expr::zero())
}

type StateKey = (Vec<(Atom, i32)>, Trig);

/// Builds kernels: a tape plus the mapping from symbols to inputs.
pub struct Lowerer<'a> {
    pub tape: Tape,
    constants: &'a mut Constants,
    /// `None` for parameters (hoisted), otherwise where the symbol is read from.
    classify: &'a dyn Fn(Symbol) -> Option<Input>,
    powers: HashMap<(Val, i64), Val>,
}

impl<'a> Lowerer<'a> {
    pub fn new(constants: &'a mut Constants, classify: &'a dyn Fn(Symbol) -> Option<Input>) -> Self {
        Lowerer {
            tape: Tape::default(),
            constants,
            classify,
            powers: HashMap::new(),
        }
    }

    /// Depends on parameters and nothing else. Constant non-rational subexpressions (sqrt(2),
    /// cos(1)) are not parametric: they stay on the per-call tape as literals.
    fn is_parametric(&self, e: &Expr) -> bool {
        let free = e.free_symbols();
        !free.is_empty() && free.into_iter().all(|s| (self.classify)(s).is_none())
    }

    fn atom_is_parametric(&self, atom: &Atom) -> bool {
        match atom {
            Atom::Symbol(s) => (self.classify)(*s).is_none(),
            // A constant, not a parameter: stays on the per-call tape as a literal.
            Atom::Pi => false,
            Atom::Pow(b, _) => self.is_parametric(b),
            Atom::Func(_, a) => self.is_parametric(a),
        }
    }

    /// Value of `e` on the tape.
    pub fn lower(&mut self, e: &Expr) -> Val {
        let mut groups: BTreeMap<StateKey, Expr> = BTreeMap::new();
        for (c, m, k) in e.terms() {
            let (coefficient, key) = self.split_term(c, m, k);
            let slot = groups.entry(key).or_default();
            *slot = slot.add(&coefficient);
        }
        let mut acc: Option<Val> = None;
        for ((factors, trig), coefficient) in groups {
            if coefficient.is_zero() {
                continue;
            }
            let state_part = self.state_part(&factors, &trig);
            let (negative, magnitude) = self.coefficient_value(&coefficient);
            let term = match (state_part, magnitude) {
                (Some(s), Some(c)) => self.tape.push(Op::Mul(c, s)),
                (Some(s), None) => s,
                (None, Some(c)) => c,
                (None, None) => self.tape.literal(1.0),
            };
            acc = Some(match (acc, negative) {
                (None, false) => term,
                (None, true) => self.tape.push(Op::Neg(term)),
                (Some(a), false) => self.tape.push(Op::Add(a, term)),
                (Some(a), true) => self.tape.push(Op::Sub(a, term)),
            });
        }
        acc.unwrap_or_else(|| self.tape.literal(0.0))
    }

    fn split_term(&self, c: &Rational, m: &Monomial, k: &Trig) -> (Expr, StateKey) {
        let mut coefficient = Expr::constant(c.clone());
        let mut state = Vec::new();
        for (atom, power) in m.factors() {
            if self.atom_is_parametric(atom) {
                coefficient = coefficient.mul(&factor_expr(atom, *power));
            } else {
                state.push((atom.clone(), *power));
            }
        }
        let trig = match k {
            Trig::One => Trig::One,
            Trig::Sin(a) | Trig::Cos(a) if self.is_parametric(a) => {
                let t = if matches!(k, Trig::Sin(_)) { a.sin() } else { a.cos() };
                coefficient = coefficient.mul(&t);
                Trig::One
            }
            other => other.clone(),
        };
        (coefficient, (state, trig))
    }

    /// `(is_negative, |C|)` with `None` for a magnitude of exactly one.
    fn coefficient_value(&mut self, c: &Expr) -> (bool, Option<Val>) {
        if let Some(r) = c.as_constant() {
            let negative = r.is_negative();
            let magnitude = r.abs();
            if magnitude.is_one() {
                return (negative, None);
            }
            return (negative, Some(self.tape.literal(to_f64(&magnitude))));
        }
        let negative = c.terms().next().is_some_and(|(r, _, _)| r.is_negative());
        let normalized = if negative { c.neg() } else { c.clone() };
        let slot = self.constants.slot(&normalized);
        (negative, Some(self.tape.input(Input::Constant(slot))))
    }

    fn state_part(&mut self, factors: &[(Atom, i32)], trig: &Trig) -> Option<Val> {
        let mut acc: Option<Val> = None;
        for (atom, power) in factors {
            let base = self.atom(atom);
            let v = self.power(base, *power);
            acc = Some(match acc {
                None => v,
                Some(a) => self.tape.push(Op::Mul(a, v)),
            });
        }
        let trig_value = match trig {
            Trig::One => None,
            Trig::Sin(a) => {
                let x = self.lower(a);
                Some(self.tape.push(Op::Sin(x)))
            }
            Trig::Cos(a) => {
                let x = self.lower(a);
                Some(self.tape.push(Op::Cos(x)))
            }
        };
        match (acc, trig_value) {
            (Some(a), Some(t)) => Some(self.tape.push(Op::Mul(a, t))),
            (a, None) => a,
            (None, t) => t,
        }
    }

    fn atom(&mut self, atom: &Atom) -> Val {
        match atom {
            Atom::Symbol(s) => match (self.classify)(*s) {
                Some(input) => self.tape.input(input),
                None => self.lower(&Expr::symbol(*s)),
            },
            Atom::Pi => self.tape.literal(std::f64::consts::PI),
            Atom::Pow(b, r) => {
                let x = self.lower(b);
                if *r == Rational::new(1.into(), 2.into()) {
                    self.tape.push(Op::Sqrt(x))
                } else if let Some(n) = r.to_integer().to_i32().filter(|_| r.is_integer()) {
                    // A negative power of a sum: a division, exact to rounding, not powf.
                    self.power(x, n)
                } else {
                    self.tape.push(Op::Powf(x, to_f64(r).to_bits()))
                }
            }
            Atom::Func(f, a) => {
                let x = self.lower(a);
                self.tape.push(match f {
                    Func::Exp => Op::Exp(x),
                    Func::Ln => Op::Ln(x),
                    Func::Tan => Op::Tan(x),
                    Func::Abs => Op::Abs(x),
                })
            }
        }
    }

    /// `base^e` on the tape, memoised per base. Up to [`LINEAR_POWERS`] by the chain
    /// `x^k = x^(k-1) x`, which shares every lower power; beyond, by squaring, so that an
    /// exponent as large as `i32` allows costs a few dozen operations and stack frames, not one
    /// per unit of the exponent.
    fn power(&mut self, base: Val, e: i32) -> Val {
        if e >= 0 {
            return self.power_of(base, e.unsigned_abs());
        }
        let key = (base, i64::from(e));
        if let Some(&v) = self.powers.get(&key) {
            return v;
        }
        let one = self.tape.literal(1.0);
        let p = self.power_of(base, e.unsigned_abs());
        let v = self.tape.push(Op::Div(one, p));
        self.powers.insert(key, v);
        v
    }

    fn power_of(&mut self, base: Val, k: u32) -> Val {
        match k {
            // Monomial exponents are nonzero; 0 is handled for completeness.
            0 => return self.tape.literal(1.0),
            1 => return base,
            _ => {}
        }
        let key = (base, i64::from(k));
        if let Some(&v) = self.powers.get(&key) {
            return v;
        }
        let v = if k <= LINEAR_POWERS {
            let p = self.power_of(base, k - 1);
            self.tape.push(Op::Mul(p, base))
        } else {
            let half = self.power_of(base, k / 2);
            let square = self.tape.push(Op::Mul(half, half));
            if k.is_multiple_of(2) {
                square
            } else {
                self.tape.push(Op::Mul(square, base))
            }
        };
        self.powers.insert(key, v);
        v
    }
}

/// Exponents up to this are lowered as a chain of products (see [`Lowerer::power`]).
const LINEAR_POWERS: u32 = 8;

/// Lowers the constants table itself: parameter-only expressions over raw parameters.
pub fn lower_constants(constants: &Constants, param_count: usize) -> (Tape, Vec<(usize, Val)>) {
    let classify = |s: Symbol| -> Option<Input> {
        if (s.0 as usize) < param_count {
            Some(Input::Param(s.0 as u16))
        } else {
            None
        }
    };
    let mut scratch = Constants::default();
    let mut lowerer = Lowerer::new(&mut scratch, &classify);
    let entries = constants
        .exprs
        .iter()
        .enumerate()
        .map(|(i, e)| (i, lowerer.lower(e)))
        .collect();
    (lowerer.tape, entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lowered_ops(e: &Expr) -> usize {
        let classify = |s: Symbol| Some(Input::State(s.0 as u16));
        let mut constants = Constants::default();
        let mut lowerer = Lowerer::new(&mut constants, &classify);
        lowerer.lower(e);
        lowerer.tape.ops.len()
    }

    #[test]
    fn huge_exponents_cost_logarithmically_many_operations() {
        let x = Expr::symbol(Symbol(0));
        for e in [i32::MAX, i32::MIN, 100_000_000, -100_000_000] {
            let p = x.powi(e).unwrap_or_default();
            assert!(!p.is_zero());
            assert!(lowered_ops(&p) < 100, "x^{e}: {} operations", lowered_ops(&p));
        }
        // Small powers keep the shared chain: x^2, x^3, x^4 from one another.
        let small = Expr::sum((2..=4).map(|k| x.powi(k).unwrap_or_default()));
        assert!(lowered_ops(&small) <= 8);
    }
}
