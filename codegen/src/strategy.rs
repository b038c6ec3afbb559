//! The choice between the two forms of a generated model.
//!
//! The expanded form ([`crate::program`]) writes every entry of `N`, `g` and their derivatives
//! as one canonical polynomial: the fastest code for small models (the two-link sleigh's
//! right-hand side is a few dozen multiplications), but its size grows about as `B^4.6` in the
//! number of bodies `B` of a chain. The structured form ([`crate::structured`]) generates only
//! the spec's pieces and assembles the equations numerically, with a size about quadratic in
//! `B` and run time about cubic; it covers the specs of [`crate::mechanics::derive_pieces`].
//! [`Strategy::Automatic`] takes the structured form from [`STRUCTURED_FROM_BODIES`] bodies on,
//! when it covers the spec, and the expanded form otherwise.

use model_spec::{Kinetic, Spec};
use std::fmt;
use std::str::FromStr;

/// From this many bodies on, the automatic strategy generates the structured form: where its
/// code, and the time to derive and to compile it, fall below the expanded form's (the table
/// in BENCHMARKS.md, "Structured models").
pub const STRUCTURED_FROM_BODIES: usize = 8;

/// Which form [`crate::choose`] derives a spec in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Strategy {
    /// Every entry written out (any valid spec).
    Expanded,
    /// The pieces, assembled at run time (the specs the structured form covers; others are
    /// refused with the reason).
    Structured,
    /// Structured from [`STRUCTURED_FROM_BODIES`] bodies on when it covers the spec, else
    /// expanded.
    #[default]
    Automatic,
}

impl Strategy {
    /// Every strategy, by its command-line name.
    pub const ALL: [(&'static str, Strategy); 3] = [
        ("expanded", Strategy::Expanded),
        ("structured", Strategy::Structured),
        ("automatic", Strategy::Automatic),
    ];
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = Strategy::ALL.iter().find(|(_, s)| s == self).map_or("?", |(n, _)| n);
        f.write_str(name)
    }
}

impl FromStr for Strategy {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Strategy::ALL
            .iter()
            .find(|(n, _)| *n == s)
            .map(|(_, strategy)| *strategy)
            .ok_or_else(|| format!("unknown strategy `{s}`: expected expanded, structured or automatic"))
    }
}

/// Whether the automatic strategy tries the structured form for `spec`.
pub(crate) fn prefers_structured(spec: &Spec) -> bool {
    matches!(&spec.kinetic, Kinetic::Bodies(b) if b.len() >= STRUCTURED_FROM_BODIES)
}
