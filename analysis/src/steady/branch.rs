//! Continuation of equilibria of the full system in a parameter, with their special points: LP
//! and BP from the engine, zeros of the Hopf test polished and told apart (H with its first
//! Lyapunov coefficient, or a neutral saddle), and EP.

use super::autonomy::check_autonomous;
use super::error::SteadyError;
use super::hopf::{PairKind, critical_pair_kind, refine_hopf};
use super::lyapunov::first_lyapunov_coefficient;
use super::problem::{HOPF, SteadyProblem};
use super::spectrum::Spectrum;
use crate::continuation::{BranchEnd, ContinuationOptions, SpecialKind, SpecialPoint, continue_branch};
use crate::equilibria::branch::Restore;
use sleigh_generated::Model;

/// Settings of [`continue_steady`].
#[derive(Clone, Debug, PartialEq)]
pub struct BranchOptions {
    /// The engine's settings; its parameter range is replaced by the `range` argument.
    pub continuation: ContinuationOptions,
    /// Relative tolerance of the half planes (see [`spectrum`](crate::steady::Spectrum)).
    pub stability_tol: f64,
    /// Detect Hopf points and neutral saddles (above [`super::problem::MAX_HOPF_DIM`] states
    /// from the eigenvalues and located on the arclength only).
    pub hopf: bool,
}

impl Default for BranchOptions {
    fn default() -> Self {
        BranchOptions {
            continuation: ContinuationOptions {
                initial_step: 1e-2,
                min_step: 1e-9,
                max_step: 0.1,
                max_points: 5000,
                ..ContinuationOptions::default()
            },
            stability_tol: 1e-8,
            hopf: true,
        }
    }
}

/// The type of a special point of an equilibrium branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SteadySpecialKind {
    /// A fold in the parameter (a real eigenvalue crosses zero, the branch turns back).
    LP,
    /// A branch point: two branches cross.
    BP,
    /// A Hopf point: a conjugate pair crosses the imaginary axis.
    H,
    /// A neutral saddle: two eigenvalues sum to zero without being a pair on the axis; no
    /// bifurcation.
    NSA,
    /// An end of the computed branch.
    EP,
}

impl SteadySpecialKind {
    /// `LP`, `BP`, `H`, `NSA` (neutral saddle), `EP`.
    pub fn label(&self) -> &'static str {
        match self {
            SteadySpecialKind::LP => "LP",
            SteadySpecialKind::BP => "BP",
            SteadySpecialKind::H => "H",
            SteadySpecialKind::NSA => "NSA",
            SteadySpecialKind::EP => "EP",
        }
    }
}

/// A point of an equilibrium branch.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyPoint {
    /// The continued model parameter.
    pub param: f64,
    /// The equilibrium state, in the model's state order.
    pub state: Vec<f64>,
    /// The eigenvalues of the Jacobian there and the class of the equilibrium.
    pub spectrum: Spectrum,
    /// Signed pseudo-arclength from the start point (negative on the backward side).
    pub arclength: f64,
}

/// The normal form at a Hopf point.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfData {
    /// `omega` of the pair `+- i omega`.
    pub frequency: f64,
    /// The first Lyapunov coefficient (with `|q| = 1`, see [`super::lyapunov`]), or why it could
    /// not be computed.
    pub lyapunov: Result<f64, String>,
}

impl HopfData {
    /// What the first Lyapunov coefficient says of the cycle born here
    /// ([`super::lyapunov::criticality`]), or `unknown: ` and why it could not be computed.
    pub fn criticality(&self) -> String {
        match &self.lyapunov {
            Ok(l1) => super::lyapunov::criticality(*l1).to_string(),
            Err(why) => format!("unknown: {why}"),
        }
    }
}

/// A located special point.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadySpecialPoint {
    /// LP, BP, H, NSA or EP.
    pub kind: SteadySpecialKind,
    /// The continued parameter at the located point.
    pub param: f64,
    /// The equilibrium state there.
    pub state: Vec<f64>,
    /// The eigenvalues of the Jacobian there and the class of the equilibrium.
    pub spectrum: Spectrum,
    /// `|rhs|_inf` at the located point.
    pub residual: f64,
    /// The test function there (the minimally augmented `g` for a refined LP or H).
    pub test_value: f64,
    /// Whether the location met its tolerance (end points: always).
    pub converged: bool,
    /// How the point was located, or why its location is less accurate than asked, or (for an end
    /// point) why the branch ended.
    pub note: Option<String>,
    /// Signed pseudo-arclength from the start point, which orders it among the points.
    pub arclength: f64,
    /// At H points.
    pub hopf: Option<HopfData>,
}

/// A continued branch of equilibria.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyBranch {
    /// The index of the continued model parameter.
    pub param: usize,
    /// The points, ordered along the branch: the backward side from its end, the start, the
    /// forward side.
    pub points: Vec<SteadyPoint>,
    /// Sorted by arclength, ends included.
    pub special_points: Vec<SteadySpecialPoint>,
    /// Why each side ended, one entry per side computed.
    pub ends: Vec<BranchEnd>,
    /// Index of the start point in `points`.
    pub start_index: usize,
}

/// Continue the equilibria through `start` (an equilibrium, or a guess close to one, at the
/// model's current parameters) in the model parameter `param` over `range`. The model's
/// parameters are restored afterwards.
pub fn continue_steady<M: Model + ?Sized>(
    model: &mut M,
    start: &[f64],
    param: usize,
    range: (f64, f64),
    options: &BranchOptions,
) -> Result<SteadyBranch, SteadyError> {
    let n = model.dim();
    if param >= model.params().len() {
        return Err(SteadyError::InvalidInput {
            message: format!(
                "parameter index {param} out of range ({} parameters)",
                model.params().len()
            ),
        });
    }
    if start.len() != n || !start.iter().all(|v| v.is_finite()) {
        return Err(SteadyError::InvalidInput {
            message: format!("the start must be {n} finite numbers, one per state"),
        });
    }
    check_autonomous(&*model, start)?;
    let guard = Restore {
        params: model.params().to_vec(),
        parts: model.parts(),
        model,
    };
    let mut y0 = start.to_vec();
    y0.push(guard.model.params()[param]);
    let mut problem = SteadyProblem::new(&mut *guard.model, param, options.stability_tol, options.hopf);
    let cont = options.continuation.clone().with_range(range.0, range.1);
    let branch = continue_branch(&mut problem, &y0, &cont)?;
    let spectrum_of = |problem: &mut SteadyProblem<M>, y: &[f64]| {
        problem
            .spectrum(y)
            .unwrap_or_else(|_| Spectrum::classify(Vec::new(), options.stability_tol))
    };
    let points = branch
        .points
        .iter()
        .map(|p| SteadyPoint {
            param: p.param,
            state: p.y[..n].to_vec(),
            spectrum: spectrum_of(&mut problem, &p.y),
            arclength: p.arclength,
        })
        .collect();
    let special_points = branch
        .special_points
        .iter()
        .map(|s| special(&mut problem, s, n, options.stability_tol))
        .collect();
    Ok(SteadyBranch {
        param,
        points,
        special_points,
        ends: branch.ends.clone(),
        start_index: branch.start_index,
    })
}

/// The engine's special point as an equilibrium special point; zeros of the Hopf test polished.
fn special<M: Model + ?Sized>(
    problem: &mut SteadyProblem<M>,
    s: &SpecialPoint,
    n: usize,
    tol: f64,
) -> SteadySpecialPoint {
    let base = |kind, y: &[f64], problem: &mut SteadyProblem<M>| SteadySpecialPoint {
        kind,
        param: y[n],
        state: y[..n].to_vec(),
        spectrum: problem
            .spectrum(y)
            .unwrap_or_else(|_| Spectrum::classify(Vec::new(), tol)),
        residual: s.residual,
        test_value: s.test_value,
        converged: s.converged,
        note: s.note.clone(),
        arclength: s.arclength,
        hopf: None,
    };
    let kind = match &s.kind {
        SpecialKind::LP => SteadySpecialKind::LP,
        SpecialKind::BP => SteadySpecialKind::BP,
        SpecialKind::User(label) if label == HOPF => {
            return hopf_point(problem, s, n, tol);
        }
        _ => SteadySpecialKind::EP,
    };
    base(kind, &s.y, problem)
}

/// A zero of the Hopf test: refined, classified, with `l1` at a Hopf point.
fn hopf_point<M: Model + ?Sized>(
    problem: &mut SteadyProblem<M>,
    s: &SpecialPoint,
    n: usize,
    tol: f64,
) -> SteadySpecialPoint {
    use crate::continuation::ContinuationProblem;
    let refined = if problem.bialternate_hopf() {
        refine_hopf(problem, &s.y)
    } else {
        Err(format!(
            "not refined: its bordered bialternate system would have n (n - 1) / 2 = {} rows, above {} \
             states",
            n * (n - 1) / 2,
            super::problem::MAX_HOPF_DIM
        ))
    };
    let (y, kind, test_value, note) = match refined {
        Ok(r) => (
            r.y,
            Some(r.kind),
            r.g,
            format!(
                "refined by the minimally augmented system in {} Newton iterations",
                r.iterations
            ),
        ),
        Err(e) => {
            let kind = problem
                .spectrum(&s.y)
                .ok()
                .and_then(|sp| critical_pair_kind(&sp.eigenvalues))
                .map(|(_, _, k)| k);
            (
                s.y.clone(),
                kind,
                s.test_value,
                format!("located on the arclength only (extended system: {e})"),
            )
        }
    };
    let mut h = vec![0.0; n];
    let residual = match problem.residual(&y, &mut h) {
        Ok(()) => h.iter().fold(0.0, |a: f64, b| a.max(b.abs())),
        Err(_) => f64::NAN,
    };
    let spectrum = problem
        .spectrum(&y)
        .unwrap_or_else(|_| Spectrum::classify(Vec::new(), tol));
    let (kind, hopf) = match kind {
        Some(PairKind::Hopf { omega }) => (
            SteadySpecialKind::H,
            Some(HopfData {
                frequency: omega,
                lyapunov: first_lyapunov_coefficient(problem, &y, omega),
            }),
        ),
        _ => (SteadySpecialKind::NSA, None),
    };
    SteadySpecialPoint {
        kind,
        param: y[n],
        state: y[..n].to_vec(),
        spectrum,
        residual,
        test_value,
        converged: s.converged,
        note: Some(note),
        arclength: s.arclength,
        hopf,
    }
}
