//! The kinds of curves of equilibria in two parameters and of the codimension-two points on
//! them, with the test functions each kind of curve has.

use crate::steady::SteadySpecialKind;
use crate::steady::augmented::Singular;

/// Which codimension-one points of equilibria a curve follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SteadyCurveKind {
    /// Folds (limit points): a real eigenvalue zero.
    LP,
    /// Hopf points: a pair `+- i omega`.
    H,
}

/// The label of a point of a curve of equilibria (AUTO's and MatCont's).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SteadyCurveSpecialKind {
    /// Cusp, on fold curves: the fold's quadratic coefficient vanishes.
    CP,
    /// Bogdanov-Takens: a double zero eigenvalue (a Jordan block), where a fold curve and a
    /// Hopf curve meet.
    BT,
    /// Generalized Hopf (Bautin), on Hopf curves: the first Lyapunov coefficient vanishes.
    GH,
    /// Zero-Hopf (fold-Hopf): a zero eigenvalue and a pair `+- i omega` together.
    ZH,
    /// Hopf-Hopf (double Hopf): two pairs on the imaginary axis.
    HH,
    /// End point of the computed curve.
    EP,
}

impl SteadyCurveKind {
    /// The AUTO label of the points the curve follows.
    pub fn label(&self) -> &'static str {
        match self {
            SteadyCurveKind::LP => "LP",
            SteadyCurveKind::H => "H",
        }
    }

    /// The curve a special point of an equilibrium branch lies on (LP, H; none for the others).
    pub fn of(kind: SteadySpecialKind) -> Option<SteadyCurveKind> {
        match kind {
            SteadySpecialKind::LP => Some(SteadyCurveKind::LP),
            SteadySpecialKind::H => Some(SteadyCurveKind::H),
            SteadySpecialKind::BP | SteadySpecialKind::NSA | SteadySpecialKind::EP => None,
        }
    }

    /// The codimension-two points detected on the curve, in the order of its test functions.
    pub fn tests(self) -> &'static [SteadyCurveSpecialKind] {
        use SteadyCurveSpecialKind::*;
        match self {
            SteadyCurveKind::LP => &[CP, BT, ZH],
            SteadyCurveKind::H => &[BT, GH, ZH, HH],
        }
    }

    /// The matrix of `J` that is singular on the curve.
    pub(crate) fn singular(self) -> Singular {
        match self {
            SteadyCurveKind::LP => Singular::Fold,
            SteadyCurveKind::H => Singular::Hopf,
        }
    }
}

impl SteadyCurveSpecialKind {
    /// The AUTO/MatCont label.
    pub fn label(&self) -> &'static str {
        match self {
            SteadyCurveSpecialKind::CP => "CP",
            SteadyCurveSpecialKind::BT => "BT",
            SteadyCurveSpecialKind::GH => "GH",
            SteadyCurveSpecialKind::ZH => "ZH",
            SteadyCurveSpecialKind::HH => "HH",
            SteadyCurveSpecialKind::EP => "EP",
        }
    }
}
