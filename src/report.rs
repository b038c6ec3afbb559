//! The results in the shape of the command line's JSON (docs/cli.md): `orbit` (and its gait
//! observables), `continue-orbit` and `continue-bifurcation`, and the accuracy warning of
//! `lyapunov`. Field names are the contract (complex numbers
//! are `[re, im]`); the `type` field of a special point is [`SpecialReport::kind`] (a Rust
//! keyword otherwise), its label the string to print. Serialization is the command line's; the
//! Python front builds its results from the same reports, so both give the same numbers.

use sleigh_analysis::integrate::Tolerances;
use sleigh_analysis::linalg::pairs;
use sleigh_analysis::lyapunov::Spectrum;
use sleigh_analysis::periodic::{
    BifurcationCurve, GaitObservables, Orbit, OrbitBranch, OrbitError, OrbitOptions, OrbitSpecialKind,
    OrbitSpecialPoint, OrbitSummary, SummaryOptions, UserZero, summarize, summarize_branch_with_spare,
};
use sleigh_generated::{Model, ModelInfo};

/// `sleigh orbit`.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitReport {
    /// The orbit's state at `t = 0`: the fixed point of the stroboscopic map.
    pub state0: Vec<f64>,
    /// The return time `T = 2 pi K / Omega` of `K` forcing periods.
    pub period: f64,
    /// The Floquet multipliers (eigenvalues of the monodromy matrix), each `[re, im]`.
    pub multipliers: Vec<[f64; 2]>,
    /// Every multiplier strictly inside the unit circle.
    pub stable: bool,
    /// `[min, max]` of the energy along the orbit.
    pub energy_range: [f64; 2],
    /// The time average of each state component over the return time.
    pub mean: Vec<f64>,
    /// `|det Phi exp(-int tr J) - 1|`: the relative Liouville check of the variational equations.
    pub liouville_defect: f64,
    /// `|det Phi - exp(int tr J)|`: the same check in absolute terms.
    pub liouville_defect_absolute: f64,
    /// Newton iterations of the shooting.
    pub newton_iterations: usize,
    /// `|P(x) - x|_inf` at the orbit, `P` the stroboscopic map.
    pub residual: f64,
    /// Extra fields (allowed by the contract): the residual history, the accuracy warnings,
    /// the turning rate (null for a model whose spec declares no heading).
    pub residual_history: Vec<f64>,
    /// Accuracy warnings of the Floquet analysis (empty when the result is trustworthy).
    pub warnings: Vec<String>,
    /// The mean turning rate (`None`, the JSON's null, for a model whose spec declares no heading).
    pub turning_rate: Option<f64>,
    /// The gait observables (the JSON's `observables`).
    pub observables: GaitObservables,
}

impl OrbitReport {
    /// The report of `orbit` with its `summary` (made with the options the caller chose).
    pub fn new(orbit: &Orbit, summary: &OrbitSummary) -> Self {
        OrbitReport {
            state0: orbit.state0.clone(),
            period: orbit.period,
            multipliers: pairs(&orbit.floquet.multipliers),
            stable: orbit.floquet.stable,
            energy_range: summary.energy_range,
            mean: summary.mean.clone(),
            liouville_defect: orbit.floquet.liouville_defect,
            liouville_defect_absolute: orbit.floquet.liouville_defect_absolute,
            newton_iterations: orbit.newton_iterations,
            residual: orbit.residual,
            residual_history: orbit.residual_history.clone(),
            warnings: orbit.floquet.warnings.clone(),
            turning_rate: summary.turning_rate,
            observables: summary.observables.clone(),
        }
    }

    /// Summarize `orbit` with default sampling and build the report.
    pub fn compute<M: Model + ?Sized>(model: &M, orbit: &Orbit) -> Result<Self, OrbitError> {
        let summary = summarize(model, orbit, &SummaryOptions::default())?;
        Ok(OrbitReport::new(orbit, &summary))
    }
}

/// The gait observables of an orbit as reported (`orbit --json`'s `observables`): the values
/// by name (`None` where the model declares no heading or path), the cost of transport at
/// `weight`, and the mean of each output the spec declares.
#[derive(Clone, Debug, PartialEq)]
pub struct ObservablesReport {
    /// `mean_speed`, `forward_speed`, `net_displacement`, `heading_change`, `turning_radius`,
    /// `mean_input_power` and `cost_of_transport`, in that order.
    pub values: Vec<(&'static str, Option<f64>)>,
    /// The weight the cost of transport divides by.
    pub weight: f64,
    /// The period mean of each declared output, by name.
    pub output_means: Vec<(String, f64)>,
    /// Per constraint, by name: the largest `|lambda|` over the period and the phase (in
    /// `[0, 1)` of the return time) where it occurs.
    pub constraint_force_max: Vec<(String, f64, f64)>,
}

impl ObservablesReport {
    /// The report of `o`, observed on a model described by `info`.
    pub fn new(info: &ModelInfo, o: &GaitObservables, weight: f64) -> Self {
        ObservablesReport {
            values: vec![
                ("mean_speed", o.mean_speed),
                ("forward_speed", o.forward_speed),
                ("net_displacement", o.net_displacement),
                ("heading_change", o.heading_change),
                ("turning_radius", o.turning_radius),
                ("mean_input_power", Some(o.mean_input_power)),
                ("cost_of_transport", o.cost_of_transport(weight)),
            ],
            weight,
            output_means: info
                .output_names
                .iter()
                .cloned()
                .zip(o.output_means.iter().copied())
                .collect(),
            constraint_force_max: info
                .constraint_names
                .iter()
                .zip(&o.constraint_force_max)
                .map(|(name, p)| (name.clone(), p.max_abs, p.phase))
                .collect(),
        }
    }
}

/// The weight in the cost of transport, given as text (the setting `spelled`): a positive
/// number, or the name of the parameter whose value it is.
pub fn weight(model: &dyn Model, text: &str, spelled: &str) -> Result<f64, String> {
    positive_setting(model, text, spelled, "the weight in the cost of transport")
}

/// A setting (spelled `spelled`, meaning `what`) given as text: a positive number, or the name
/// of the parameter whose value it is.
pub fn positive_setting(model: &dyn Model, text: &str, spelled: &str, what: &str) -> Result<f64, String> {
    let info = model.info();
    let value = match text.trim().parse::<f64>() {
        Ok(w) => w,
        Err(_) => match info.parameter_index(text.trim()) {
            Some(k) => model.params()[k],
            None => {
                return Err(format!(
                    "{spelled}: `{text}` is neither a number nor a parameter of `{}` ({})",
                    info.name,
                    info.parameter_names.join(", ")
                ));
            }
        },
    };
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(format!(
            "{spelled}: {text} = {value}; {what} must be positive and finite"
        ))
    }
}

/// One point of `continue-orbit`.
#[derive(Clone, Debug, PartialEq)]
pub struct PointReport {
    /// The continued parameter.
    pub param: f64,
    /// The orbit's state at `t = 0`.
    pub state0: Vec<f64>,
    /// The Floquet multipliers, each `[re, im]`.
    pub multipliers: Vec<[f64; 2]>,
    /// Every multiplier strictly inside the unit circle.
    pub stable: bool,
    /// The gait observables, once [`ContinueOrbitReport::observe`] has computed them.
    pub observables: Option<GaitObservables>,
    /// Whether the orbit is symmetric (`None`: the model declares no half-period symmetry).
    pub symmetric: Option<bool>,
}

/// A special point of `continue-orbit` (`type`: LP, PD, NS, BP, EP or UZ).
#[derive(Clone, Debug, PartialEq)]
pub struct SpecialReport {
    /// The JSON field `type`.
    pub kind: String,
    /// The continued parameter there.
    pub param: f64,
    /// The orbit's state at `t = 0` there.
    pub state0: Vec<f64>,
    /// The Floquet multipliers there, each `[re, im]`.
    pub multipliers: Vec<[f64; 2]>,
    /// Extra: how it was located or why the branch ended.
    pub note: Option<String>,
    /// Extra: whether the location met its tolerance (ends: true); when not, the note says why.
    pub located: bool,
    /// A user zero (`type` UZ): the observable's name and the value it takes there.
    pub zero: Option<(String, f64)>,
    /// A BP that is the symmetry-breaking pitchfork of a symmetric family.
    pub symmetry_breaking: bool,
}

impl SpecialReport {
    fn new(s: &OrbitSpecialPoint) -> Self {
        SpecialReport {
            kind: s.kind.label().into(),
            param: s.param,
            state0: s.state0.clone(),
            multipliers: pairs(&s.multipliers),
            note: s.note.clone(),
            located: s.located,
            zero: None,
            symmetry_breaking: s.symmetry_breaking,
        }
    }
}

/// `sleigh continue-orbit`.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinueOrbitReport {
    /// The points, ordered along the branch.
    pub points: Vec<PointReport>,
    /// The special points, by arclength, end points included.
    pub special_points: Vec<SpecialReport>,
    /// Where the branch left the symmetric family with no pitchfork located (the parameter at
    /// the first asymmetric point of each departure).
    pub left_symmetric_family: Vec<f64>,
    /// The branch was continued on the symmetric subspace.
    pub symmetric_subspace: bool,
}

impl ContinueOrbitReport {
    /// The report of a continued branch of orbits.
    pub fn new(branch: &OrbitBranch) -> Self {
        ContinueOrbitReport {
            points: branch
                .points
                .iter()
                .map(|p| PointReport {
                    param: p.param,
                    state0: p.state0.clone(),
                    multipliers: pairs(&p.multipliers),
                    stable: p.stable,
                    observables: None,
                    symmetric: p.symmetric,
                })
                .collect(),
            special_points: branch.special_points.iter().map(SpecialReport::new).collect(),
            left_symmetric_family: branch.left_symmetric_family.clone(),
            symmetric_subspace: branch.symmetric_subspace,
        }
    }

    /// This report with the user zeros of `branch` (the branch it was built from, its UZ points
    /// located for `zeros`) named.
    pub fn with_zeros(mut self, branch: &OrbitBranch, zeros: &[UserZero]) -> Self {
        for (r, s) in self.special_points.iter_mut().zip(&branch.special_points) {
            if let OrbitSpecialKind::UZ(i) = s.kind {
                r.zero = zeros.get(i).map(|z| (z.name.clone(), z.value));
            }
        }
        self
    }

    /// The gait observables of every point of `branch` (the branch this report was built from,
    /// computed with the settings `orbit`), integrated at `tol`, the tolerances of the branch
    /// points ([`OrbitContinuationOptions::point_tolerances`](sleigh_analysis::periodic::OrbitContinuationOptions::point_tolerances)):
    /// a point is only known to its corrector's residual (`1e-9` by default), so a tighter
    /// integration of its period would not make its observables more accurate. Half of them
    /// on `spare`, a copy of `model` with the same parameters, in a second thread, when it is
    /// given (the same numbers either way).
    pub fn observe<M: Model + ?Sized>(
        &mut self,
        model: &mut M,
        spare: Option<&mut M>,
        branch: &OrbitBranch,
        orbit: &OrbitOptions,
        tol: Tolerances,
    ) -> Result<(), OrbitError> {
        let mut options = SummaryOptions::default();
        options.integration.tol = tol;
        let summaries = summarize_branch_with_spare(model, spare, branch, orbit, &options)?;
        for (p, s) in self.points.iter_mut().zip(summaries) {
            p.observables = Some(s.observables);
        }
        Ok(())
    }
}

/// One point of `continue-bifurcation`.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePointReport {
    /// The first parameter (`--param`) at the point.
    pub param: f64,
    /// The second parameter (`--param2`) at the point.
    pub param2: f64,
    /// The critical orbit's state at `t = 0`.
    pub state0: Vec<f64>,
    /// Its Floquet multipliers, each `[re, im]`.
    pub multipliers: Vec<[f64; 2]>,
    /// `cos theta` of the critical pair (NS curves; the JSON field `cos_theta`).
    pub cos_theta: Option<f64>,
    /// The first Lyapunov coefficient (NS curves; `first_lyapunov_coefficient`).
    pub first_lyapunov: Option<f64>,
}

/// A special point of `continue-bifurcation` (`type`: CP, LPPD, R1..R4, LPNS, PDNS, CH or EP).
#[derive(Clone, Debug, PartialEq)]
pub struct CurveSpecialReport {
    /// The JSON field `type`.
    pub kind: String,
    /// The first parameter there.
    pub param: f64,
    /// The second parameter there.
    pub param2: f64,
    /// How it was located or why the curve ended.
    pub note: Option<String>,
}

/// `sleigh continue-bifurcation`.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinueBifurcationReport {
    /// The points of the curve, ordered along it.
    pub curve: Vec<CurvePointReport>,
    /// The codimension-two points and the ends of the curve, by arclength.
    pub special_points: Vec<CurveSpecialReport>,
}

impl ContinueBifurcationReport {
    /// The report of a continued curve of LP, PD or NS points.
    pub fn new(curve: &BifurcationCurve) -> Self {
        ContinueBifurcationReport {
            curve: curve
                .points
                .iter()
                .map(|p| CurvePointReport {
                    param: p.param,
                    param2: p.param2,
                    state0: p.state0.clone(),
                    multipliers: pairs(&p.multipliers),
                    cos_theta: p.kappa,
                    first_lyapunov: p.first_lyapunov,
                })
                .collect(),
            special_points: curve
                .special_points
                .iter()
                .map(|s| CurveSpecialReport {
                    kind: s.kind.label().into(),
                    param: s.param,
                    param2: s.param2,
                    note: s.note.clone(),
                })
                .collect(),
        }
    }
}

/// Relative Liouville difference of a Lyapunov spectrum above which the run is reported as
/// inaccurate: far above what the default tolerances give (1e-10 to 1e-8 in the tests), far
/// below a useful exponent.
const LIOUVILLE_WARNING: f64 = 1e-6;

/// The warning of `sleigh lyapunov` when the spectrum's sum differs from the mean trace of the
/// Jacobian (the Liouville identity, exact for the exact flow) beyond what the integration
/// tolerances explain; `tolerances` names the settings to tighten.
pub fn liouville_warning(s: &Spectrum, tolerances: &str) -> Option<String> {
    let scale = 1.0 + s.exponents.iter().map(|l| l.abs()).sum::<f64>();
    (s.liouville_difference.abs() > LIOUVILLE_WARNING * scale).then(|| {
        format!(
            "warning: the sum of the exponents differs from the mean trace of J by {:.2e} (relative {:.1e}): the \
             variational integration is inaccurate; tighten {tolerances}",
            s.liouville_difference,
            s.liouville_difference.abs() / scale
        )
    })
}
