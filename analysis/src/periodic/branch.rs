//! Continuation of a family of forced periodic orbits in one parameter, with its special
//! points.
//!
//! From a guess, the orbit is first converged by single shooting at the current parameter
//! value ([`super::shooting`]); the branch of `H(x, p) = P(x; p) - x = 0`
//! ([`super::problem`]) is then followed by pseudo-arclength continuation in both directions
//! until the parameter range ends or the branch ends ([`crate::continuation`]), folds included.
//!
//! Special points. Every computed orbit carries its multipliers, hence the three test
//! functions `psi_LP`, `psi_PD`, `psi_NS` of [`super::bifurcation`]; a sign change between two
//! consecutive orbits is a special point in that step, located by [`super::locate`]:
//!
//! - `psi_LP` with the parameter component of the tangent changing sign too: a fold (LP),
//!   located by Newton on its minimally augmented system from the Hermite estimate of the
//!   tangent's zero; with the tangent not turning: a branch point (BP, two families cross),
//!   located on the arclength at the zero of `psi_LP` with the tight location corrector (and
//!   replacing the engine's own branch point in the same step, from the sign of
//!   `det [dH/dy; t^T]` with the continuation's loose corrector); a branch point that does not
//!   meet the location tolerance is kept with `located: false` and the reason in its note;
//! - `psi_PD`: a flip (PD), by its minimally augmented system from the Hermite point at the
//!   secant zero of the test;
//! - `psi_NS`: at a complex pair, by Newton on the NS system of [`super::neimark_sacker`] in
//!   `(x, p, cos theta)` from the Hermite point at the secant zero of the test; kept as NS only
//!   at a complex pair (neutral saddles, two real multipliers with product 1, are dropped).
//!
//! The extended systems converge quadratically to the bifurcation, to the accuracy of the map
//! (about `1e-11` in the parameter for the sleigh); when one fails or lands outside the step,
//! the arclength location (Illinois, every trial re-corrected onto the branch, `location_tol`
//! in arclength, hence in the parameter as `|dp/ds| <= 1`) is used instead, and the note says
//! so. The engine's own fold test is off (the tangent sign is used here with `psi_LP`), and the
//! multiplier tests are computed here rather than inside the engine, so that the location can
//! start from both ends of the step.
//!
//! Each end of the branch is an EP point whose note says why it ended: range end, point limit,
//! or step-size underflow with the last failure (no convergence, an escaping orbit, a model
//! that returned NaN, a parameter far outside the range).

use super::bifurcation::{OrbitSpecialKind, TEST_NAMES, is_neimark_sacker, test_values};
use super::error::OrbitError;
use super::extended::ExtendedKind;
use super::floquet::Floquet;
use super::floquet::squares;
use super::locate::{hermite, locate_extended, locate_neimark_sacker, locate_on_arclength, within_step};
use super::options::OrbitOptions;
use super::problem::OrbitProblem;
use super::shooting::find_orbit;
use super::symmetric::{half_period_symmetry, is_symmetric, locate_symmetry_breaking};
use super::symmetric_branch::{classify, departures};
use crate::continuation::{
    BranchEnd, BranchPoint, ContinuationOptions, SpecialKind, continue_branch, continue_branch_parallel,
};
use crate::integrate::Tolerances;
use crate::linalg::c64;
use crate::newton::NewtonOptions;
use crate::parameter::parameter_index;
use sleigh_generated::Model;

/// Settings of [`continue_orbit`].
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitContinuationOptions {
    /// The map, shooting and Floquet settings; its integration tolerances are those of the
    /// start orbit and of the special points (their location and multipliers).
    pub orbit: OrbitOptions,
    /// The integration tolerances of the orbits computed on the way between special points
    /// (`None`: those of `orbit`; never tighter than those, see
    /// [`OrbitContinuationOptions::point_tolerances`]). Looser by default (`1e-10` against `1e-12`): a branch point
    /// only needs to be accurate enough to step on, detect sign changes and report its
    /// multipliers, and an order-8 integrator takes `100^(1/8)`, about 1.8 times, fewer steps
    /// (the buckled sleigh: 34 instead of 59 per period). The special points are then
    /// located at the tolerances of `orbit`, from the branch points on either side, so the
    /// located values are those of a run at the tight tolerance throughout (to 1e-11 on the
    /// sleigh; see tests/periodic_sleigh.rs).
    pub branch_tolerances: Option<Tolerances>,
    /// The engine's settings: range, steps, point limit, corrector, location tolerance and
    /// budget (for the arclength location). Its own fold test is replaced by `psi_LP` (so
    /// `detect_folds` is ignored).
    pub continuation: ContinuationOptions,
    /// Smallest `|Im mu| / |mu|` of a complex pair for an NS label.
    pub ns_rel_im: f64,
    /// The corrector of the location trials (tighter than the continuation's own, whose
    /// points only need to be accurate enough to step on).
    pub location_corrector: NewtonOptions,
    /// Continue on the symmetric subspace: solve `G(x) = x` instead of `P(x) = x`
    /// ([`OrbitProblem::on_symmetric_subspace`]); the start must be a symmetric orbit.
    pub symmetric_subspace: bool,
}

impl Default for OrbitContinuationOptions {
    fn default() -> Self {
        OrbitContinuationOptions {
            orbit: OrbitOptions::default(),
            branch_tolerances: Some(Tolerances {
                rtol: 1e-10,
                atol: 1e-10,
            }),
            continuation: ContinuationOptions {
                initial_step: 0.15,
                min_step: 1e-7,
                max_step: 2.0,
                max_points: 400,
                // Points only need to be accurate enough to step on (special points are
                // located with `location_corrector`); one halving of a step that increases
                // |H| makes a diverging corrector fail after two or three evaluations.
                corrector: NewtonOptions {
                    max_iterations: 4,
                    residual_tol: 1e-9,
                    step_tol: 1e-12,
                    damped: true,
                    max_backtracks: 1,
                },
                max_tangent_angle: 0.5,
                location_tol: 1e-12,
                ..ContinuationOptions::default()
            },
            ns_rel_im: 1e-6,
            location_corrector: NewtonOptions {
                max_iterations: 8,
                residual_tol: 1e-11,
                step_tol: 1e-12,
                damped: false,
                max_backtracks: 0,
            },
            symmetric_subspace: false,
        }
    }
}

impl OrbitContinuationOptions {
    /// These options with the continued parameter in `[lo, hi]`.
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.continuation.param_min = lo;
        self.continuation.param_max = hi;
        self
    }

    /// These options with the map, shooting and Floquet settings `orbit`.
    pub fn with_orbit(mut self, orbit: OrbitOptions) -> Self {
        self.orbit = orbit;
        self
    }

    /// Integration tolerances of the branch points (`None`: those of the special points).
    pub fn with_branch_tolerances(mut self, tol: Option<Tolerances>) -> Self {
        self.branch_tolerances = tol;
        self
    }

    /// The tolerances the branch points are integrated at: `branch_tolerances`, but never
    /// tighter than those of the special points (`orbit`).
    pub fn point_tolerances(&self) -> Tolerances {
        let special = self.orbit.integration.tol;
        self.branch_tolerances.map_or(special, |t| Tolerances {
            rtol: t.rtol.max(special.rtol),
            atol: t.atol.max(special.atol),
        })
    }

    /// These options with the continuation restricted to the symmetric subspace (or not).
    pub fn on_symmetric_subspace(mut self, on: bool) -> Self {
        self.symmetric_subspace = on;
        self
    }

    /// These options with the initial, minimal and maximal arclength steps.
    pub fn with_steps(mut self, initial: f64, min: f64, max: f64) -> Self {
        self.continuation = self.continuation.with_steps(initial, min, max);
        self
    }
}

/// A computed orbit of the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitBranchPoint {
    /// The continued parameter.
    pub param: f64,
    /// The orbit's state at the section time `t0`: a fixed point of the stroboscopic map.
    pub state0: Vec<f64>,
    /// `(re, im)`, by decreasing modulus.
    pub multipliers: Vec<c64>,
    /// Every multiplier strictly inside the unit circle.
    pub stable: bool,
    /// The relative Liouville defect `|det Phi exp(-int tr J) - 1|`, a check of the monodromy (see
    /// [`floquet`](fn@crate::periodic::floquet)).
    pub liouville_defect: f64,
    /// The absolute Liouville defect `|det Phi - exp(int tr J)|`.
    pub liouville_defect_absolute: f64,
    /// Signed pseudo-arclength from the start orbit.
    pub arclength: f64,
    /// `|P(x) - x|_inf` (`|G(x) - x|_inf` on the symmetric subspace).
    pub residual: f64,
    /// For a model with a half-period symmetry: whether the orbit is symmetric
    /// ([`super::is_symmetric`]); `None` for a model without one.
    pub symmetric: Option<bool>,
}

/// A special point of the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitSpecialPoint {
    /// LP, PD, NS, BP or EP.
    pub kind: OrbitSpecialKind,
    /// The continued parameter at the located point.
    pub param: f64,
    /// The orbit's state at the section time there.
    pub state0: Vec<f64>,
    /// Its Floquet multipliers, `(re, im)` by decreasing modulus.
    pub multipliers: Vec<c64>,
    /// Every multiplier strictly inside the unit circle.
    pub stable: bool,
    /// Signed pseudo-arclength from the start orbit, which orders it among the points.
    pub arclength: f64,
    /// The located test function's value (0 for end points).
    pub test_value: f64,
    /// The location met its tolerance (end points: true).
    pub located: bool,
    /// For a point located by the extended system (LP, PD): `|dp|` of its last Newton step, an
    /// estimate of the location error in the parameter; `None` otherwise.
    pub polish_shift: Option<f64>,
    /// How it was located, or why the branch ended there (EP).
    pub note: Option<String>,
    /// A BP that is the symmetry-breaking pitchfork of a symmetric family, detected by its
    /// own test function `det(DG + I)` (the module `periodic::symmetric_branch`).
    pub symmetry_breaking: bool,
}

/// A branch of orbits in one parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitBranch {
    /// The name of the continued parameter.
    pub param_name: String,
    /// Its index among the model's parameters.
    pub param_index: usize,
    /// `K`.
    pub periods: usize,
    /// Ordered along the branch.
    pub points: Vec<OrbitBranchPoint>,
    /// By arclength; end points included.
    pub special_points: Vec<OrbitSpecialPoint>,
    /// Why each side ended, one entry per side computed.
    pub ends: Vec<BranchEnd>,
    /// Index of the start orbit in `points`.
    pub start_index: usize,
    /// Variational runs of the map (the cost of the run).
    pub map_evaluations: usize,
    /// The parameter values where the branch left the symmetric family without a located
    /// pitchfork: at each, the first asymmetric point after a symmetric one, walking away
    /// from the start (the module `periodic::symmetric_branch`). Empty for a model without a half-period
    /// symmetry.
    pub left_symmetric_family: Vec<f64>,
    /// The branch was continued on the symmetric subspace (`G(x) = x`).
    pub symmetric_subspace: bool,
}

impl OrbitBranch {
    /// The special points of one kind.
    pub fn special(&self, kind: OrbitSpecialKind) -> impl Iterator<Item = &OrbitSpecialPoint> {
        self.special_points.iter().filter(move |s| s.kind == kind)
    }

    /// The largest Liouville defect over the points of the branch.
    pub fn max_liouville_defect(&self) -> f64 {
        self.points.iter().map(|p| p.liouville_defect).fold(0.0, f64::max)
    }

    /// The largest absolute Liouville defect `|det Phi - exp(int tr J)|` over the points.
    pub fn max_liouville_defect_absolute(&self) -> f64 {
        self.points
            .iter()
            .map(|p| p.liouville_defect_absolute)
            .fold(0.0, f64::max)
    }
}

/// Follow the family of orbits through (a guess near) `guess` in the parameter `param`.
///
/// `model` is left with its parameters as they were on entry.
pub fn continue_orbit<M: Model + ?Sized>(
    model: &mut M,
    guess: &[f64],
    param: &str,
    options: &OrbitContinuationOptions,
) -> Result<OrbitBranch, OrbitError> {
    continue_orbit_with_spare(model, None, guess, param, options)
}

/// The continuation from an orbit start `state0` known to lie on the branch at the model's
/// current parameter value, without the initial shooting.
pub fn continue_orbit_from<M: Model + ?Sized>(
    model: &mut M,
    state0: &[f64],
    param: &str,
    options: &OrbitContinuationOptions,
) -> Result<OrbitBranch, OrbitError> {
    let k = parameter_index(&*model, param)?;
    let saved = model.params().to_vec();
    let result = follow(model, None, state0, k, options);
    model.set_params(&saved);
    result.map(|mut b| {
        b.param_name = param.into();
        b
    })
}

/// [`continue_orbit`], on two threads when `spare` is given: `spare` is a copy of `model`
/// with the same parameters, on which the backward side of the branch is traced while `model`
/// traces the forward one ([`continue_branch_parallel`]), and on which half of the special
/// points are located. Each side and each location is a function of its start alone, so the
/// branch is the same bit for bit with or without `spare`; only the wall time differs.
/// `model` and `spare` are left with their parameters as they were on entry.
pub fn continue_orbit_with_spare<M: Model + ?Sized>(
    model: &mut M,
    spare: Option<&mut M>,
    guess: &[f64],
    param: &str,
    options: &OrbitContinuationOptions,
) -> Result<OrbitBranch, OrbitError> {
    let k = parameter_index(&*model, param)?;
    let saved = model.params().to_vec();
    let result = match spare {
        Some(spare) => {
            let saved_spare = spare.params().to_vec();
            let r = run(model, Some(&mut *spare), guess, k, options);
            spare.set_params(&saved_spare);
            r
        }
        None => run(model, None, guess, k, options),
    };
    model.set_params(&saved);
    result.map(|mut b| {
        b.param_name = param.into();
        b
    })
}

fn run<M: Model + ?Sized>(
    model: &mut M,
    spare: Option<&mut M>,
    guess: &[f64],
    k: usize,
    options: &OrbitContinuationOptions,
) -> Result<OrbitBranch, OrbitError> {
    let p0 = model.params()[k];
    let c = &options.continuation;
    if !(p0 >= c.param_min && p0 <= c.param_max) {
        return Err(OrbitError::invalid(format!(
            "the start value {} = {p0} lies outside the range [{}, {}]",
            model.info().parameter_names[k],
            c.param_min,
            c.param_max
        )));
    }
    let orbit = find_orbit(&*model, guess, &options.orbit)?;
    follow(model, spare, &orbit.state0, k, options)
}

fn follow<M: Model + ?Sized>(
    model: &mut M,
    spare: Option<&mut M>,
    state0: &[f64],
    k: usize,
    options: &OrbitContinuationOptions,
) -> Result<OrbitBranch, OrbitError> {
    let n = model.dim();
    let p0 = model.params()[k];
    let param_name = model.info().parameter_names[k].clone();
    let c = &options.continuation;
    let width = if (c.param_max - c.param_min).is_finite() {
        c.param_max - c.param_min
    } else {
        f64::INFINITY
    };
    let margin = c.max_step + 0.1 * width;
    let half = options.symmetric_subspace;
    if half {
        half_period_symmetry(&*model)?;
        if is_symmetric(&*model, state0, &options.orbit)? != Some(true) {
            return Err(OrbitError::invalid(format!(
                "the start orbit at {param_name} = {p0} (state {state0:?}) is not symmetric (G(x) != x): the \
                 continuation on the symmetric subspace starts from a symmetric orbit; start from one, or continue \
                 without the restriction"
            )));
        }
    }
    let problem_of = |model| -> Result<OrbitProblem<'_, M>, OrbitError> {
        let mut problem = OrbitProblem::new(model, k, &options.orbit)?
            .with_window(c.param_min - margin, c.param_max + margin)
            .with_engine_tests(false);
        if half {
            problem = problem.on_symmetric_subspace()?;
        }
        problem.set_tolerances(options.point_tolerances());
        Ok(problem)
    };
    let mut problem = problem_of(model)?;
    let mut second = spare.map(problem_of).transpose()?;
    let mut y0 = state0.to_vec();
    y0.push(p0);
    let mut copts = options.continuation.clone();
    copts.detect_folds = false;
    copts.refine_folds = false;
    let branch = match &mut second {
        Some(second) => {
            let branch = continue_branch_parallel(&mut problem, second, &y0, &copts)?;
            problem.absorb_records(second);
            branch
        }
        None => continue_branch(&mut problem, &y0, &copts)?,
    };

    // The tests see the multipliers of the problem's own map (those of `DG` on the symmetric
    // subspace); the points report those of `P`.
    let mut tests = Vec::with_capacity(branch.points.len());
    let mut points = Vec::with_capacity(branch.points.len());
    for bp in &branch.points {
        let fl = recorded(&mut problem, &bp.y);
        let own = fl.as_ref().map(|f| f.multipliers.clone()).unwrap_or_default();
        tests.push(test_values(&own));
        points.push(OrbitBranchPoint {
            param: bp.param,
            state0: bp.y[..n].to_vec(),
            multipliers: period_multipliers(half, own),
            stable: fl.as_ref().is_some_and(|f| f.stable),
            liouville_defect: fl.as_ref().map_or(f64::NAN, |f| f.liouville_defect),
            liouville_defect_absolute: fl.as_ref().map_or(f64::NAN, |f| f.liouville_defect_absolute),
            arclength: bp.arclength,
            residual: bp.residual,
            symmetric: half.then_some(true),
        });
    }
    // Off the symmetric subspace, a model with a half-period symmetry: each point's symmetry
    // and the pitchfork test `det(DG + I)` where it is symmetric.
    let symmetry = if !half && half_period_symmetry(problem.model()).is_ok() && options.orbit.periods == 1 {
        let ys: Vec<Vec<f64>> = branch.points.iter().map(|bp| bp.y.clone()).collect();
        let sym = classify(problem.model_mut(), k, &ys, &options.orbit, options.point_tolerances())?;
        for (p, s) in points.iter_mut().zip(&sym) {
            p.symmetric = Some(s.symmetric);
        }
        Some(sym)
    } else {
        None
    };

    let mut specials: Vec<OrbitSpecialPoint> = Vec::new();
    // End points and the engine's branch points.
    for sp in &branch.special_points {
        let kind = match &sp.kind {
            SpecialKind::EP => OrbitSpecialKind::EP,
            SpecialKind::BP => OrbitSpecialKind::BP,
            _ => continue,
        };
        let fl = recorded(&mut problem, &sp.y);
        specials.push(OrbitSpecialPoint {
            kind,
            param: sp.param,
            state0: sp.y[..n].to_vec(),
            multipliers: period_multipliers(half, fl.as_ref().map(|f| f.multipliers.clone()).unwrap_or_default()),
            stable: fl.as_ref().is_some_and(|f| f.stable),
            arclength: sp.arclength,
            test_value: sp.test_value,
            located: sp.converged,
            polish_shift: None,
            note: sp.note.clone(),
            symmetry_breaking: false,
        });
    }
    // Sign changes of the multiplier tests between consecutive points, located at the
    // tolerances of the special points.
    let mut jobs = Vec::new();
    for (i, pair) in branch.points.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        let (psi_a, psi_b) = (tests[i], tests[i + 1]);
        // The pitchfork test between two symmetric points, and a step that leaves (or joins)
        // the symmetric family: the pitchfork is looked for from its symmetric end.
        let pitchfork = symmetry.as_ref().and_then(|sym| {
            let (sa, sb) = (sym[i], sym[i + 1]);
            match (sa.psi, sb.psi) {
                (Some(ga), Some(gb)) if crosses(ga, gb) => Some(PitchforkStart::Crossing(ga, gb)),
                (Some(_), None) => Some(PitchforkStart::From(a.y.clone())),
                (None, Some(_)) => Some(PitchforkStart::From(b.y.clone())),
                _ => None,
            }
        });
        let crossing = matches!(pitchfork, Some(PitchforkStart::Crossing(..)));
        if let Some(start) = pitchfork {
            jobs.push(Crossing {
                step: i,
                which: 0,
                kind: OrbitSpecialKind::BP,
                psi: (psi_a[0], psi_b[0]),
                pitchfork: Some(start),
            });
        }
        for (which, label) in TEST_NAMES.iter().enumerate() {
            if !crosses(psi_a[which], psi_b[which]) {
                continue;
            }
            let turns = a.tangent[n] * b.tangent[n] <= 0.0;
            let kind = match (*label, turns) {
                ("LP", true) => OrbitSpecialKind::LP,
                // The pitchfork's own job covers the branch point of P in its step.
                ("LP", false) if crossing => continue,
                ("LP", false) => OrbitSpecialKind::BP,
                // On the symmetric subspace a flip of G is the pitchfork.
                ("PD", _) if half => OrbitSpecialKind::BP,
                ("PD", _) => OrbitSpecialKind::PD,
                _ => OrbitSpecialKind::NS,
            };
            jobs.push(Crossing {
                step: i,
                which,
                kind,
                psi: (psi_a[which], psi_b[which]),
                pitchfork: None,
            });
        }
    }
    if symmetry.is_some() {
        // The engine's branch points (a sign change of det [dH/dy; t^T]) include the
        // pitchfork crossed between the two orbits of an asymmetric pair, whose multipliers
        // are equal, so that no multiplier test changes sign: looked for from each.
        for sp in branch
            .special_points
            .iter()
            .filter(|sp| matches!(sp.kind, SpecialKind::BP))
        {
            let step = branch.points.windows(2).position(|w| {
                let (a, b) = (w[0].arclength, w[1].arclength);
                a.min(b) <= sp.arclength && sp.arclength <= a.max(b)
            });
            if let Some(i) = step {
                jobs.push(Crossing {
                    step: i,
                    which: 0,
                    kind: OrbitSpecialKind::BP,
                    psi: (tests[i][0], tests[i + 1][0]),
                    pitchfork: Some(PitchforkStart::From(sp.y.clone())),
                });
            }
        }
    }
    let context = Context {
        steps: &branch.points,
        points: &points,
        options,
        half,
        pitchforks: symmetry.is_some(),
    };
    problem.set_tolerances(options.orbit.integration.tol);
    let located: Vec<Option<OrbitSpecialPoint>> = match &mut second {
        Some(second) => {
            second.set_tolerances(options.orbit.integration.tol);
            // Every other crossing on the second thread: each location starts from its own
            // step, so which problem computes it does not change it.
            let (mine, theirs): (Vec<_>, Vec<_>) = jobs.iter().enumerate().partition(|(j, _)| j % 2 == 0);
            let (mut mine, mut theirs) = std::thread::scope(|scope| {
                let context = &context;
                let other = scope.spawn(move || {
                    let found: Vec<_> = theirs.iter().map(|(_, job)| context.locate(second, job)).collect();
                    found
                });
                let found: Vec<_> = mine.iter().map(|(_, job)| context.locate(&mut problem, job)).collect();
                (
                    found.into_iter(),
                    other
                        .join()
                        .unwrap_or_else(|e| std::panic::resume_unwind(e))
                        .into_iter(),
                )
            });
            (0..jobs.len())
                .map(|j| if j % 2 == 0 { mine.next() } else { theirs.next() }.flatten())
                .collect()
        }
        None => jobs.iter().map(|job| context.locate(&mut problem, job)).collect(),
    };
    for (job, found) in jobs.iter().zip(located) {
        if job.kind == OrbitSpecialKind::BP && found.is_some() {
            // The engine's determinant test may have found this branch point already, but
            // with the continuation's loose corrector (a few iterations, the parameter off
            // by up to the step): it is located again here on psi_LP, like the folds' and
            // flips' fallback, with the tight location corrector.
            let (a, b) = (&branch.points[job.step], &branch.points[job.step + 1]);
            let (lo, hi) = (a.arclength.min(b.arclength), a.arclength.max(b.arclength));
            specials.retain(|s| !(s.kind == OrbitSpecialKind::BP && s.arclength >= lo && s.arclength <= hi));
        }
        specials.extend(found);
    }
    if let Some(second) = &mut second {
        problem.absorb_records(second);
    }
    // A step where the pitchfork was located reports it once: not also as the branch point
    // of P's fold test (found in a step that leaves the family).
    let pitchfork_steps: Vec<(f64, f64)> = specials
        .iter()
        .filter(|s| s.symmetry_breaking)
        .filter_map(|s| {
            points
                .windows(2)
                .map(|w| (w[0].arclength, w[1].arclength))
                .find(|&(a, b)| a.min(b) <= s.arclength && s.arclength <= a.max(b))
        })
        .collect();
    specials.retain(|s| {
        s.kind != OrbitSpecialKind::BP
            || s.symmetry_breaking
            || !pitchfork_steps
                .iter()
                .any(|&(a, b)| a.min(b) <= s.arclength && s.arclength <= a.max(b))
    });
    specials.sort_by(|a, b| a.arclength.total_cmp(&b.arclength));
    let left_symmetric_family = symmetry.map_or_else(Vec::new, |sym| {
        let explained = |i: usize| {
            let (a, b) = (points[i].arclength, points[i + 1].arclength);
            let (lo, hi) = (a.min(b), a.max(b));
            specials
                .iter()
                .any(|s| s.symmetry_breaking && s.located && s.arclength >= lo && s.arclength <= hi)
        };
        departures(&sym, branch.start_index, explained)
            .into_iter()
            .map(|j| points[j].param)
            .collect()
    });
    Ok(OrbitBranch {
        param_name,
        param_index: k,
        periods: options.orbit.periods,
        points,
        special_points: specials,
        ends: branch.ends,
        start_index: branch.start_index,
        map_evaluations: problem.evaluations,
        left_symmetric_family,
        symmetric_subspace: half,
    })
}

/// A sign change of the multiplier test `which` between the points `step` and `step + 1`.
struct Crossing {
    step: usize,
    which: usize,
    kind: OrbitSpecialKind,
    /// The test's values at the two points.
    psi: (f64, f64),
    /// A symmetry-breaking pitchfork of `P`'s branch: where its location starts.
    pitchfork: Option<PitchforkStart>,
}

/// Where the location of a symmetry-breaking pitchfork in a step starts.
enum PitchforkStart {
    /// `det(DG + I)` changes sign from the first value to the second between two symmetric
    /// points: at its secant zero.
    Crossing(f64, f64),
    /// The step leaves (or joins) the symmetric family: from its symmetric end `(x, p)`.
    From(Vec<f64>),
}

/// What every location reads: the engine's points and the orbit points made from them.
struct Context<'b> {
    steps: &'b [BranchPoint],
    points: &'b [OrbitBranchPoint],
    options: &'b OrbitContinuationOptions,
    /// The branch is on the symmetric subspace (its problem is `G(x) - x`).
    half: bool,
    /// The model has a half-period symmetry and the branch is `P`'s: a branch point may be
    /// its pitchfork, crossed between two asymmetric points (the pair on either side).
    pitchforks: bool,
}

impl Context<'_> {
    /// The special point of `job`, located on `problem` (`None`: a neutral saddle, no
    /// bifurcation).
    fn locate<M: Model + ?Sized>(
        &self,
        problem: &mut OrbitProblem<'_, M>,
        job: &Crossing,
    ) -> Option<OrbitSpecialPoint> {
        let (options, c) = (self.options, &self.options.continuation);
        let n = problem.model().dim();
        let (a, b) = (&self.steps[job.step], &self.steps[job.step + 1]);
        let (kind, which, (pa, pb)) = (job.kind, job.which, job.psi);
        let (ya, ta, yb, tb) = (&a.y, &a.tangent, &b.y, &b.tangent);
        // On the symmetric subspace, a zero of the PD test of G is the pitchfork.
        let symmetry_breaking = job.pitchfork.is_some() || (self.half && which == 1);
        let mut pitchfork_failure = None;
        if let Some(start) = &job.pitchfork {
            match self.locate_pitchfork(problem, job, start) {
                Ok(found) => return Some(found),
                // Only a sign change of the test is a pitchfork to report when the location
                // fails (then on the arclength, on P's fold test); a step off the family
                // without one is reported as a departure.
                Err(_) if matches!(start, PitchforkStart::From(_)) => return None,
                Err(e) => pitchfork_failure = Some(format!("the pitchfork's system: {e}")),
            }
        }
        let attempt = match kind {
            _ if job.pitchfork.is_some() => None,
            OrbitSpecialKind::LP | OrbitSpecialKind::PD => {
                let ext = if kind == OrbitSpecialKind::LP {
                    ExtendedKind::LP
                } else {
                    ExtendedKind::PD
                };
                Some(locate_extended(problem, ya, ta, yb, tb, pa, pb, ext))
            }
            OrbitSpecialKind::BP if symmetry_breaking => {
                Some(locate_extended(problem, ya, ta, yb, tb, pa, pb, ExtendedKind::PD))
            }
            // Only a complex pair can be an NS point (the test also vanishes at neutral
            // saddles, real multipliers with product 1).
            OrbitSpecialKind::NS
                if is_neimark_sacker(&self.points[job.step].multipliers, 0.0)
                    || is_neimark_sacker(&self.points[job.step + 1].multipliers, 0.0) =>
            {
                Some(locate_neimark_sacker(problem, ya, ta, yb, tb, pa, pb))
            }
            _ => None,
        };
        let (located, failure) = match attempt {
            Some(Ok(l)) => (Some(l), None),
            Some(Err(e)) => (None, Some(format!("extended system: {e}"))),
            None => (None, pitchfork_failure),
        };
        let located = match located {
            Some(l) => l,
            None => {
                let mut l = locate_on_arclength(
                    problem,
                    &a.y,
                    &a.tangent,
                    &b.y,
                    pa,
                    pb,
                    which,
                    c.location_tol,
                    c.max_location_evaluations,
                    &options.location_corrector,
                );
                if let Some(f) = failure {
                    l.note = format!("{} ({f})", l.note);
                }
                l
            }
        };
        if kind == OrbitSpecialKind::BP && !symmetry_breaking && self.pitchforks {
            // An asymmetric branch through the pitchfork passes from one orbit of the pair to
            // the other without a symmetric point: a branch point there is the pitchfork.
            if let Ok(found) = self.locate_pitchfork(problem, job, &PitchforkStart::From(located.y.clone())) {
                return Some(found);
            }
        }
        let fl = problem.floquet_at(&located.y).ok();
        let own = fl.as_ref().map(|f| f.multipliers.clone()).unwrap_or_default();
        if kind == OrbitSpecialKind::NS && !is_neimark_sacker(&own, options.ns_rel_im) {
            // A neutral saddle: two real multipliers with product 1, no bifurcation.
            return None;
        }
        let multipliers = period_multipliers(self.half, own);
        Some(OrbitSpecialPoint {
            kind,
            param: located.y[n],
            state0: located.y[..n].to_vec(),
            stable: fl.as_ref().is_some_and(|f| f.stable),
            multipliers,
            arclength: a.arclength + located.fraction * (b.arclength - a.arclength),
            test_value: located.test_value,
            located: located.converged,
            polish_shift: located.last_param_step,
            note: Some(located.note),
            symmetry_breaking,
        })
    }

    /// The symmetry-breaking pitchfork of `job` on `P`'s branch, by Newton on the minimally
    /// augmented system of a flip of `G` ([`locate_symmetry_breaking`]) from `start`; it must
    /// land in the step.
    fn locate_pitchfork<M: Model + ?Sized>(
        &self,
        problem: &mut OrbitProblem<'_, M>,
        job: &Crossing,
        start: &PitchforkStart,
    ) -> Result<OrbitSpecialPoint, OrbitError> {
        let (a, b) = (&self.steps[job.step], &self.steps[job.step + 1]);
        let y0 = match start {
            PitchforkStart::Crossing(ga, gb) => {
                let theta = ga / (ga - gb);
                hermite(&a.y, &a.tangent, &b.y, &b.tangent, theta)
            }
            PitchforkStart::From(y) => y.clone(),
        };
        let k = problem.param();
        let bp = locate_symmetry_breaking(problem.model_mut(), k, &y0, &self.options.orbit, f64::INFINITY)?;
        let mut y = bp.state.clone();
        y.push(bp.param);
        let fraction = within_step(&y, &a.y, &b.y)?;
        let fl = problem.floquet_at(&y)?;
        Ok(OrbitSpecialPoint {
            kind: OrbitSpecialKind::BP,
            param: bp.param,
            state0: bp.state,
            multipliers: fl.multipliers,
            stable: fl.stable,
            arclength: a.arclength + fraction * (b.arclength - a.arclength),
            test_value: bp.test,
            located: true,
            polish_shift: None,
            note: Some(format!(
                "symmetry-breaking pitchfork (an eigenvalue -1 of DG): minimally augmented system of G's flip, {} \
                 Newton iterations",
                bp.iterations
            )),
            symmetry_breaking: true,
        })
    }
}

/// The multipliers of `P` from the eigenvalues `own` of the problem's map: their squares on
/// the symmetric subspace (`P = G^2`), themselves otherwise.
fn period_multipliers(half: bool, own: Vec<c64>) -> Vec<c64> {
    if half { squares(&own) } else { own }
}

/// The Floquet analysis recorded for `y` during the run (or a fresh one).
fn recorded<M: Model + ?Sized>(problem: &mut OrbitProblem<'_, M>, y: &[f64]) -> Option<Floquet> {
    problem
        .records()
        .iter()
        .rev()
        .find(|(r, _)| r.as_slice() == y)
        .map(|(_, f)| f.clone())
        .or_else(|| problem.floquet_at(y).ok())
}

/// A sign change from `a` to `b`: `a` strictly non-zero and `b` opposite or zero (so a test
/// that is exactly zero at a point is reported once).
pub(super) fn crosses(a: f64, b: f64) -> bool {
    a.is_finite() && b.is_finite() && ((a > 0.0 && b <= 0.0) || (a < 0.0 && b >= 0.0))
}
