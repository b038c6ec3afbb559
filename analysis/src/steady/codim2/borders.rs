//! The borders `b`, `c` of the bordered test of a curve of folds or Hopf points
//! ([`crate::steady::augmented`]): from the critical eigenvectors at the start, then the unit
//! null vectors of each accepted point, which keeps the bordered matrix well conditioned and
//! orients `v`, `w` continuously along the curve (`c^T v = b^T w = 1`). Shared by the curves of
//! the full system and of energy-level equilibria; each supplies its own matrix whose
//! singularity defines the curve.

use super::kind::SteadyCurveKind;
use super::spectral;
use crate::continuation::ProblemError;
use crate::linalg::dense::transpose;
use crate::linalg::eigen;
use crate::steady::augmented::{Bordered, bordered_test};
use crate::steady::hopf::{PairKind, hopf_borders};

pub(super) fn unit(v: &[f64]) -> Option<Vec<f64>> {
    let s = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (s > 0.0 && s.is_finite()).then(|| v.iter().map(|x| x / s).collect())
}

/// The real unit eigenvector of `a` for its eigenvalue nearest zero.
fn null_vector(a: &[f64], n: usize) -> Result<Vec<f64>, String> {
    let evd = eigen(a, n).map_err(|e| e.to_string())?;
    let k = spectral::nearest_zero(&evd.values)
        .first()
        .copied()
        .ok_or("no eigenvalues")?;
    let re: Vec<f64> = evd.vectors[k].iter().map(|c| c.re).collect();
    let im: Vec<f64> = evd.vectors[k].iter().map(|c| c.im).collect();
    let norm = |x: &[f64]| x.iter().map(|t| t * t).sum::<f64>();
    unit(if norm(&re) >= norm(&im) { &re } else { &im }).ok_or_else(|| "the null vector vanished".into())
}

/// The borders and the start they were first accepted with.
#[derive(Clone, Debug, Default)]
pub(super) struct Borders {
    /// For the left null vector of the bordered matrix.
    pub(super) b: Vec<f64>,
    /// For its right null vector.
    pub(super) c: Vec<f64>,
    /// The first accepted point (the start) and the borders it was accepted with: the driver
    /// starts its second side there, and the start's test values have that orientation of
    /// `v`, `w`, not the one the borders reached at the end of the first side.
    start: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

impl Borders {
    /// Borders from the critical eigenvectors of `a` (`n x n`, singular on the curve through a
    /// fold, or with a pair `+- i omega` through a Hopf point): the null vectors of `a` and
    /// `a^T` on a fold curve, the wedges of the critical planes on a Hopf curve.
    pub(super) fn initial(kind: SteadyCurveKind, a: &[f64], n: usize) -> Result<Borders, String> {
        let (b, c) = match kind {
            SteadyCurveKind::LP => (null_vector(&transpose(a, n), n)?, null_vector(a, n)?),
            SteadyCurveKind::H => match hopf_borders(a, n)? {
                (b, c, PairKind::Hopf { .. }) => (b, c),
                (_, _, PairKind::NeutralSaddle) => {
                    return Err("the start has no pair +- i omega: a neutral saddle, not a Hopf point".into());
                }
            },
        };
        Ok(Borders { b, c, start: None })
    }

    /// The bordered test of `M(a)` for the curve's kind.
    pub(super) fn test(&self, kind: SteadyCurveKind, a: &[f64], n: usize) -> Result<Bordered, String> {
        let (matrix, m) = kind.singular().matrix(a, n);
        bordered_test(&matrix, m, &self.b, &self.c)
    }

    /// The driver accepted `y`: the start's borders back if `y` is the start (the second side
    /// begins), the null vectors of `test` (the test at `y` with the borders in effect) as the
    /// next borders.
    pub(super) fn accept(
        &mut self,
        y: &[f64],
        test: impl FnOnce(&Borders) -> Result<Bordered, ProblemError>,
    ) -> Result<(), ProblemError> {
        match &self.start {
            None => self.start = Some((y.to_vec(), self.b.clone(), self.c.clone())),
            Some((y0, b, c)) if y0.as_slice() == y => (self.b, self.c) = (b.clone(), c.clone()),
            Some(_) => {}
        }
        let test = test(self)?;
        match (unit(&test.w), unit(&test.v)) {
            (Some(b), Some(c)) => {
                self.b = b;
                self.c = c;
                Ok(())
            }
            _ => Err(ProblemError::new(
                "the bordering vectors could not be updated (the critical kernel is no longer simple?)",
            )),
        }
    }
}
