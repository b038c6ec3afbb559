//! Splitting an expression: by monomials in selected symbols, or by a predicate on terms.
//!
//! For a predicate `p` on symbols, every term `c m k` factors uniquely as `m_p * (c m' k)` where
//! `m_p` collects the top-level symbol factors of `m` whose symbol satisfies `p` and `m'` the
//! rest. Grouping by `m_p` gives `e = sum_j m_j * e_j`. With `p` selecting velocities, a kinetic
//! energy splits into its quadratic form: the coefficient of `v_i v_j` is (half of, for
//! `i != j`) the mass-matrix entry. Symbols satisfying `p` that occur inside atoms or kernel
//! arguments stay in the coefficients; check with [`Expr::depends_on_any`] if that matters.

use std::collections::BTreeMap;

use super::expr::Term;
use super::{Atom, Expr, Monomial, Symbol};

impl Expr {
    /// `e = sum over keys m of m * value(m)`, keys being monomials in the symbols satisfying
    /// `pred` (top-level factors only), values free of those top-level factors.
    pub fn coefficient_split(&self, pred: &dyn Fn(Symbol) -> bool) -> BTreeMap<Monomial, Expr> {
        let mut groups: BTreeMap<Monomial, Vec<Term>> = BTreeMap::new();
        for t in self.terms_slice() {
            let (selected, rest): (Vec<_>, Vec<_>) = t
                .mono
                .factors()
                .iter()
                .cloned()
                .partition(|(a, _)| matches!(a, Atom::Symbol(s) if pred(*s)));
            // Both parts are subsequences of a canonical monomial, hence canonical.
            groups.entry(Monomial::from_sorted(selected)).or_default().push(Term {
                mono: Monomial::from_sorted(rest),
                trig: t.trig.clone(),
                coeff: t.coeff.clone(),
            });
        }
        groups.into_iter().map(|(k, v)| (k, Expr::from_raw(v))).collect()
    }

    /// The sum of the terms satisfying `pred`, each term handed to `pred` as a one-term
    /// expression (e.g. `e.filter_terms(&|t| t.depends_on(time))` is the explicitly
    /// time-dependent part of `e`). The selected terms keep their canonical order.
    pub fn filter_terms(&self, pred: &dyn Fn(&Expr) -> bool) -> Expr {
        let kept = self
            .terms_slice()
            .iter()
            .filter(|t| pred(&Expr::from_canonical(vec![(*t).clone()])))
            .cloned()
            .collect();
        // A subsequence of a canonical sum is canonical.
        Expr::from_canonical(kept)
    }
}
