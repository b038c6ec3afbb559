//! The kinds of bifurcation curves and of the special points found on them, with the test
//! functions each kind of curve has.

use crate::periodic::bifurcation::OrbitSpecialKind;
use crate::periodic::extended::ExtendedKind;

/// The label of a point of a bifurcation curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurveSpecialKind {
    /// Cusp: two folds meet.
    CP,
    /// Fold-flip: multipliers +1 and -1 together.
    LPPD,
    /// 1:1 resonance on an NS curve (the pair meets at +1).
    R1,
    /// 1:2 resonance (the pair meets at -1).
    R2,
    /// 1:3 resonance (`theta = 2 pi / 3`).
    R3,
    /// 1:4 resonance (`theta = pi / 2`).
    R4,
    /// Fold-NS: another multiplier at +1 on an NS curve.
    LPNS,
    /// Flip-NS: another multiplier at -1 on an NS curve.
    PDNS,
    /// Chenciner (generalized NS): the first Lyapunov coefficient of the NS point vanishes.
    CH,
    /// End point of the computed curve.
    EP,
}

impl CurveSpecialKind {
    /// The label of the command line and its JSON (`"CP"`, `"LPPD"`, `"R1"`, ...).
    pub fn label(&self) -> &'static str {
        match self {
            CurveSpecialKind::CP => "CP",
            CurveSpecialKind::LPPD => "LPPD",
            CurveSpecialKind::R1 => "R1",
            CurveSpecialKind::R2 => "R2",
            CurveSpecialKind::R3 => "R3",
            CurveSpecialKind::R4 => "R4",
            CurveSpecialKind::LPNS => "LPNS",
            CurveSpecialKind::PDNS => "PDNS",
            CurveSpecialKind::CH => "CH",
            CurveSpecialKind::EP => "EP",
        }
    }
}

/// The codimension-two points detected on fold, flip and NS curves (in the order of the
/// test functions).
const FOLD_CURVE_TESTS: [CurveSpecialKind; 3] = [CurveSpecialKind::CP, CurveSpecialKind::LPPD, CurveSpecialKind::R1];
const FLIP_CURVE_TESTS: [CurveSpecialKind; 2] = [CurveSpecialKind::LPPD, CurveSpecialKind::R2];
const NS_CURVE_TESTS: [CurveSpecialKind; 7] = [
    CurveSpecialKind::R1,
    CurveSpecialKind::R2,
    CurveSpecialKind::R3,
    CurveSpecialKind::R4,
    CurveSpecialKind::LPNS,
    CurveSpecialKind::PDNS,
    CurveSpecialKind::CH,
];

/// Which codimension-one points a curve follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurveKind {
    /// Folds.
    LP,
    /// Flips (period doublings).
    PD,
    /// Neimark-Sacker points.
    NS,
    /// Symmetry-breaking pitchforks of symmetric orbits: flips of the half-period map composed
    /// with the reflection, `G` ([`crate::periodic::half_map`]); the model's symmetry must
    /// have a half-period shift.
    BP,
}

impl CurveKind {
    /// `"LP"`, `"PD"`, `"NS"` or `"BP"`.
    pub fn label(&self) -> &'static str {
        match self {
            CurveKind::LP => "LP",
            CurveKind::PD => "PD",
            CurveKind::NS => "NS",
            CurveKind::BP => "BP",
        }
    }

    /// Whether the curve's system is shot on the half-period map `G` instead of the period
    /// map `P`.
    pub(crate) fn half_map(self) -> bool {
        self == CurveKind::BP
    }

    /// The codimension-two points detected on the curve, in the order of its test functions.
    pub(crate) fn tests(self) -> &'static [CurveSpecialKind] {
        match self {
            CurveKind::LP => &FOLD_CURVE_TESTS,
            // On a pitchfork curve, a flip of G: LPPD is where an eigenvalue of DG passes +1 too
            // (a fold of the symmetric family on the pitchfork curve), R2 where -1 is double.
            CurveKind::PD | CurveKind::BP => &FLIP_CURVE_TESTS,
            CurveKind::NS => &NS_CURVE_TESTS,
        }
    }

    /// The value of the test function of `which` among `values` (those of a point), if the
    /// curve has that test.
    pub(crate) fn test_value(self, values: &[f64], which: CurveSpecialKind) -> Option<f64> {
        let k = self.tests().iter().position(|&t| t == which)?;
        values.get(k).copied()
    }

    /// The minimally augmented system of a fold or flip (of `G` on a pitchfork curve).
    pub(crate) fn extended(self) -> Option<ExtendedKind> {
        match self {
            CurveKind::LP => Some(ExtendedKind::LP),
            CurveKind::PD | CurveKind::BP => Some(ExtendedKind::PD),
            CurveKind::NS => None,
        }
    }
}

impl CurveKind {
    /// The curve a special point of an orbit branch lies on (LP, PD, NS; none for EP, UZ, and
    /// for BP: a branch point of an orbit branch is no pitchfork of `G`, see
    /// [`crate::periodic::pitchforks_on_branch`]).
    pub fn of(kind: OrbitSpecialKind) -> Option<CurveKind> {
        match kind {
            OrbitSpecialKind::LP => Some(CurveKind::LP),
            OrbitSpecialKind::PD => Some(CurveKind::PD),
            OrbitSpecialKind::NS => Some(CurveKind::NS),
            OrbitSpecialKind::BP | OrbitSpecialKind::EP | OrbitSpecialKind::UZ(_) => None,
        }
    }
}

impl CurveSpecialKind {
    /// The `cos theta` of a strong resonance.
    pub(crate) fn resonance(self) -> Option<f64> {
        match self {
            CurveSpecialKind::R1 => Some(1.0),
            CurveSpecialKind::R2 => Some(-1.0),
            CurveSpecialKind::R3 => Some(-0.5),
            CurveSpecialKind::R4 => Some(0.0),
            _ => None,
        }
    }
}
