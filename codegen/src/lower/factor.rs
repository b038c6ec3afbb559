//! Lowering canonical expressions onto a tape, with parameter-only factors hoisted, and sums of
//! kernels folded back into products where the sum would lose relative accuracy.
//!
//! Every expression is regrouped as `sum_s C_s(p) * s(xi, t)`, where `s` is a product of state
//! atoms times at most one trigonometric kernel with a state-dependent argument, and `C_s` is a
//! canonical expression in the parameters alone. Each distinct `C_s` (up to sign) becomes one
//! precomputed constant, evaluated once per parameter set, so the per-call code only multiplies
//! and adds; rational `C_s` become literals.
//!
//! # Products instead of sums
//!
//! The canonical form is a Fourier form: `b cos(Omega t) sin(theta)` is stored as
//! `b/2 sin(Omega t + theta) - b/2 sin(Omega t - theta)`, and `sin(theta)^2` as
//! `1/2 - 1/2 cos(2 theta)`. Evaluated as written, such a sum is the difference of two nearly
//! equal numbers wherever the product is small (theta near 0 here; `sin(alpha - theta) +
//! sin(alpha + theta)` near theta = pi/2), and loses relative accuracy as `eps / |value|`
//! (6e-7 at theta = 1e-8; all of it for `1 - cos(2e-8)`, which is 0 in f64). A product of sines
//! and cosines of exact (or once-rounded) arguments is accurate to a few ulps relative
//! everywhere, so within each group of terms with the same state monomial, pairs of kernels are
//! lowered as products by the sum-to-product identities, with `a = (u + v)/2`, `b = (u - v)/2`:
//!
//! ```text
//! C sin u + C sin v = 2C sin a cos b        C sin u - C sin v = 2C cos a sin b
//! C cos u + C cos v = 2C cos a cos b        C cos u - C cos v = -2C sin a sin b
//! ```
//!
//! A term without a kernel is `cos 0` (so `C - C cos 2x = 2C sin x sin x`). The pair must have
//! coefficients equal up to sign: then the sum vanishes on a whole hypersurface (`u = v` or
//! `u = -v` modulo 2 pi for sines, `u +- v = pi` or `u = +-v` for cosines) on which the product's
//! factors vanish individually; with coefficients `C` and `-rC`, `r != 1`, the sum is `(1 - r) C`
//! times a kernel there and no such cancellation exists. The rule applies again to the
//! products, as long as two of them differ in one kernel (`sin(Omega t) sin(theta) cos(delta)`
//! is four kernels in canonical form, two products after one round, one after two), which is how
//! sums of more kernels fold. A factor whose argument depends on parameters only (`sin alpha`)
//! joins the hoisted coefficient. Among several partners of a kernel the one whose product has
//! the fewest argument terms is taken (the first in canonical order on a tie): the products
//! the canonical form came from have simpler arguments than the sums (`Omega t` and `theta`
//! against `Omega t +- theta`), and their kernels are usually computed anyway.
//!
//! Kernels without such a partner stay as they are: the `cos(theta_i - theta_j)` of a chain,
//! whose coefficients are distinct products of masses and lengths, keep their cost. Only the
//! pairs with a cancellation are rewritten, and everything depends on the canonical form alone,
//! so the tape stays deterministic.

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

/// One term of a kernel group: a coefficient in the parameters and a product of kernels with
/// state-dependent arguments (empty: the constant kernel).
struct Item {
    coefficient: Expr,
    kernels: Vec<Trig>,
}

/// `(common, only_x, only_y)` if the sorted kernel lists differ in at most one kernel each.
fn differ_in_one(x: &[Trig], y: &[Trig]) -> Option<(Vec<Trig>, Option<Trig>, Option<Trig>)> {
    let (mut i, mut j) = (0, 0);
    let (mut common, mut only_x, mut only_y) = (Vec::new(), Vec::new(), Vec::new());
    loop {
        match (x.get(i), y.get(j)) {
            (Some(a), Some(b)) if a == b => {
                common.push(a.clone());
                i += 1;
                j += 1;
            }
            (Some(a), Some(b)) if a < b => {
                only_x.push(a.clone());
                i += 1;
            }
            (Some(_), Some(b)) => {
                only_y.push(b.clone());
                j += 1;
            }
            (Some(a), None) => {
                only_x.push(a.clone());
                i += 1;
            }
            (None, Some(b)) => {
                only_y.push(b.clone());
                j += 1;
            }
            (None, None) => break,
        }
        if only_x.len() > 1 || only_y.len() > 1 {
            return None;
        }
    }
    if only_x.is_empty() && only_y.is_empty() {
        return None;
    }
    Some((common, only_x.pop(), only_y.pop()))
}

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
        let mut groups: BTreeMap<Vec<(Atom, i32)>, BTreeMap<Trig, Expr>> = BTreeMap::new();
        for (c, m, k) in e.terms() {
            let (coefficient, (factors, trig)) = self.split_term(c, m, k);
            let slot = groups.entry(factors).or_default().entry(trig).or_default();
            *slot = slot.add(&coefficient);
        }
        let mut acc: Option<Val> = None;
        for (factors, kernels) in groups {
            let items = kernels
                .into_iter()
                .filter(|(_, c)| !c.is_zero())
                .map(|(trig, coefficient)| Item {
                    coefficient,
                    kernels: match trig {
                        Trig::One => Vec::new(),
                        k => vec![k],
                    },
                })
                .collect();
            for item in self.fold_pairs(items) {
                let state_part = self.state_part(&factors, &item.kernels);
                let (negative, magnitude) = self.coefficient_value(&item.coefficient);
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
        }
        acc.unwrap_or_else(|| self.tape.literal(0.0))
    }

    /// Folds pairs of kernels back into products (see the module documentation), until no pair
    /// is left. Each pass takes the first item, in canonical order, that has a partner, and the
    /// partner whose product has the cheapest arguments (the first such in canonical order), so
    /// the result depends only on the canonical form.
    fn fold_pairs(&self, mut items: Vec<Item>) -> Vec<Item> {
        'pass: loop {
            for i in 0..items.len() {
                let mut best: Option<(usize, u64, Item)> = None;
                for j in i + 1..items.len() {
                    let Some((cost, folded)) = self.fold(&items[i], &items[j]) else {
                        continue;
                    };
                    if best.as_ref().is_none_or(|(_, c, _)| cost < *c) {
                        best = Some((j, cost, folded));
                    }
                }
                if let Some((j, _, folded)) = best {
                    items.remove(j);
                    if folded.coefficient.is_zero() {
                        items.remove(i);
                    } else {
                        items[i] = folded;
                    }
                    continue 'pass;
                }
            }
            return items;
        }
    }

    /// `x + y` as one product, if the two differ in one kernel of the same kind (a missing
    /// kernel being `cos 0`) and their coefficients are equal up to sign; with the cost of the
    /// product's new arguments (their terms; one argument counted once).
    fn fold(&self, x: &Item, y: &Item) -> Option<(u64, Item)> {
        let sign = if x.coefficient == y.coefficient {
            1
        } else if x.coefficient == y.coefficient.neg() {
            -1
        } else {
            return None;
        };
        let (common, kx, ky) = differ_in_one(&x.kernels, &y.kernels)?;
        let zero = Expr::zero();
        let (sine, u, v) = match (&kx, &ky) {
            (Some(Trig::Sin(u)), Some(Trig::Sin(v))) => (true, u, v),
            (Some(Trig::Cos(u)), Some(Trig::Cos(v))) => (false, u, v),
            (Some(Trig::Cos(u)), None) => (false, u, &zero),
            (None, Some(Trig::Cos(v))) => (false, &zero, v),
            _ => return None,
        };
        let half = Rational::new(1.into(), 2.into());
        let a = u.add(v).scale(&half);
        let b = u.sub(v).scale(&half);
        // sin u + sin v = 2 sin a cos b      sin u - sin v = 2 cos a sin b
        // cos u + cos v = 2 cos a cos b      cos u - cos v = -2 sin a sin b
        let (fa, fb, factor) = match (sine, sign) {
            (true, 1) => (a.sin(), b.cos(), 2),
            (true, _) => (a.cos(), b.sin(), 2),
            (false, 1) => (a.cos(), b.cos(), 2),
            (false, _) => (a.sin(), b.sin(), -2),
        };
        let cost = if a == b || a == b.neg() {
            a.len()
        } else {
            a.len() + b.len()
        } as u64;
        let mut coefficient = x.coefficient.scale(&Rational::from_integer(factor.into()));
        let mut kernels = common;
        for f in [fa, fb] {
            let Some((c, _, k)) = f.terms().next().map(|(c, m, k)| (c.clone(), m.clone(), k.clone())) else {
                // sin 0: the pair cancels exactly (not produced by distinct canonical kernels).
                return Some((
                    cost,
                    Item {
                        coefficient: Expr::zero(),
                        kernels,
                    },
                ));
            };
            coefficient = coefficient.scale(&c);
            match k {
                Trig::One => {}
                Trig::Sin(ref arg) | Trig::Cos(ref arg) if self.is_parametric(arg) => {
                    coefficient = coefficient.mul(&k.to_expr());
                }
                k => kernels.push(k),
            }
        }
        kernels.sort();
        Some((cost, Item { coefficient, kernels }))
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

    fn state_part(&mut self, factors: &[(Atom, i32)], kernels: &[Trig]) -> Option<Val> {
        let mut acc: Option<Val> = None;
        for (atom, power) in factors {
            let base = self.atom(atom);
            let v = self.power(base, *power);
            acc = Some(match acc {
                None => v,
                Some(a) => self.tape.push(Op::Mul(a, v)),
            });
        }
        let mut trig_value: Option<Val> = None;
        for k in kernels {
            let v = match k {
                Trig::One => continue,
                Trig::Sin(a) => {
                    let x = self.lower(a);
                    self.tape.push(Op::Sin(x))
                }
                Trig::Cos(a) => {
                    let x = self.lower(a);
                    self.tape.push(Op::Cos(x))
                }
            };
            trig_value = Some(match trig_value {
                None => v,
                Some(t) => self.tape.push(Op::Mul(t, v)),
            });
        }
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

    /// theta, delta: state; t: time; Omega, alpha: parameters.
    fn symbols() -> [Expr; 5] {
        [0, 1, 2, 3, 4].map(|i| Expr::symbol(Symbol(i)))
    }

    fn classify(s: Symbol) -> Option<Input> {
        match s.0 {
            0 | 1 => Some(Input::State(s.0 as u16)),
            2 => Some(Input::Time),
            _ => None,
        }
    }

    /// Lowers `e` and runs its tape in f64 at `values` (indexed by symbol).
    fn run(e: &Expr, values: &[f64; 5]) -> (f64, Vec<Op>) {
        let mut constants = Constants::default();
        let mut lowerer = Lowerer::new(&mut constants, &classify);
        let out = lowerer.lower(e);
        let ops = lowerer.tape.ops.clone();
        let k: Vec<f64> = constants
            .exprs
            .iter()
            .map(|c| c.eval(&|s| values[s.0 as usize]))
            .collect();
        let mut r: Vec<f64> = Vec::new();
        for op in &ops {
            let v = match *op {
                Op::Input(Input::State(i)) => values[i as usize],
                Op::Input(Input::Time) => values[2],
                Op::Input(Input::Constant(i)) => k[i as usize],
                Op::Literal(b) => f64::from_bits(b),
                Op::Add(a, b) => r[a as usize] + r[b as usize],
                Op::Sub(a, b) => r[a as usize] - r[b as usize],
                Op::Mul(a, b) => r[a as usize] * r[b as usize],
                Op::Neg(a) => -r[a as usize],
                Op::Sin(a) => r[a as usize].sin(),
                Op::Cos(a) => r[a as usize].cos(),
                other => panic!("not used here: {other:?}"),
            };
            r.push(v);
        }
        (r[out as usize], ops)
    }

    #[test]
    fn products_folded_into_sums_are_lowered_as_products_again() {
        let [theta, delta, t, omega, alpha] = symbols();
        let wt = omega.mul(&t);
        let half_pi = Expr::pi().scale(&Rational::new(1.into(), 2.into()));
        // Each pairs the canonical (sum) form with the product it equals, evaluated in f64 as
        // a product: a few ulps relative at any point.
        type Product = Box<dyn Fn(&[f64; 5]) -> f64>;
        let cases: Vec<(&str, Expr, Product)> = vec![
            (
                "cos(Omega t) sin(theta)",
                wt.cos().mul(&theta.sin()),
                Box::new(|v| (v[3] * v[2]).cos() * v[0].sin()),
            ),
            (
                "sin(alpha) cos(theta), theta near pi/2",
                alpha.sin().mul(&theta.add(&half_pi).cos()),
                Box::new(|v| -(v[4].sin() * v[0].sin())),
            ),
            (
                "sin(theta)^2",
                theta.sin().mul(&theta.sin()),
                Box::new(|v| v[0].sin() * v[0].sin()),
            ),
            (
                "sin(Omega t) sin(theta) cos(delta)",
                Expr::product([wt.sin(), theta.sin(), delta.cos()]),
                Box::new(|v| (v[3] * v[2]).sin() * v[0].sin() * v[1].cos()),
            ),
            (
                "cos(Omega t) cos(theta) - 1",
                wt.cos().mul(&theta.cos()).sub(&wt.cos()),
                Box::new(|v| -2.0 * (v[3] * v[2]).cos() * (v[0] / 2.0).sin().powi(2)),
            ),
        ];
        for (what, e, product) in &cases {
            assert!(e.len() >= 2, "{what}: the canonical form is a sum");
            for small in [1e-4, 1e-8, 1e-12] {
                let values = [small, 0.3, 0.7, 2.1, 0.4];
                let (lowered, _) = run(e, &values);
                let exact = product(&values);
                let ulps = ((lowered - exact) / exact).abs() / f64::EPSILON;
                assert!(
                    ulps <= 8.0,
                    "{what} at theta = {small:e}: {lowered:e} vs {exact:e}, {ulps:.1} ulps"
                );
            }
        }
    }

    #[test]
    fn kernels_without_a_partner_keep_their_sum_form() {
        let [theta, delta, ..] = symbols();
        // The kernels of a chain, with distinct coefficients: three cosines of the arguments
        // as they stand, and nothing else.
        let e = Expr::sum([
            theta.sub(&delta).cos().scale(&Rational::from_integer(2.into())),
            theta.cos().scale(&Rational::from_integer(3.into())),
            delta.cos(),
        ]);
        let (_, ops) = run(&e, &[0.1, 0.2, 0.0, 0.0, 0.0]);
        let trig = ops.iter().filter(|op| matches!(op, Op::Sin(_) | Op::Cos(_))).count();
        assert_eq!(trig, 3, "{ops:?}");
        assert!(ops.iter().all(|op| !matches!(op, Op::Sin(_))), "{ops:?}");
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
