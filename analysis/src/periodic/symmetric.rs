//! Symmetric forced orbits and their symmetry-breaking pitchforks.
//!
//! A model may declare a symmetry ([`sleigh_generated::Symmetry`], proved by the generator): a
//! linear involution `R` and a time shift `tau` such that `R xi(t + tau)` is a solution whenever
//! `xi(t)` is. With `tau = T/2` (half a forcing period) the *half-period map composed with the
//! reflection*,
//!
//! ```text
//!     G(x) = R phi(t0 + T/2; t0, x),        G(G(x)) = phi(t0 + T; t0, x) = P(x),
//! ```
//!
//! squares to the period map `P` (equivariance moves the second half-period back by `T/2` and
//! `R R = I`). An orbit is *symmetric* when it is its own image, `R xi(t + T/2) = xi(t)`, which
//! is `G(x) = x` at the section; otherwise `G` maps it to its partner, a second, distinct
//! orbit. On a symmetric orbit `DP = DG^2`, so a multiplier `+1` of `P` is an eigenvalue `+1`
//! or `-1` of `DG`: `+1` with an eigenvector that `DG` keeps (a fold of the symmetric family),
//! `-1` with one it reverses, antisymmetric, along which the asymmetric pair `x* +- a v`
//! branches off: the symmetry-breaking pitchfork (Swift & Wiesenfeld, Phys. Rev. Lett. 52,
//! 705, 1984; Kuznetsov, *Elements of Applied Bifurcation Theory*, 7.4). A flip of `P` is a
//! pair `+-i` of `DG`. The pitchfork is therefore a flip of `G`: it is located by the
//! minimally augmented system of a flip ([`super::extended`]) applied to `H(x, p) = G(x; p) -
//! x`, regular there (a pitchfork of `P` is a singular point of `P`'s own fold system).
//!
//! `dG/dp = R (S + F(t0 + T/2, x_half) dt_half/dp)`, the fixed-time sensitivity `S` of the
//! half-period flow plus, for the forcing frequency, the moving end `dt_half/dOmega =
//! -(T/2)/Omega` (as for the period map, [`super::Stroboscopic`]).

use super::error::OrbitError;
use super::extended::{ExtendedKind, ShootingJacobian, refine_special};
use super::options::OrbitOptions;
use super::stroboscopic::Stroboscopic;
use crate::linalg::{Lu, c64, dense, eigenvalues};
use sleigh_generated::{Model, Symmetry};

/// A state this close to its image under `G` (relative to `1 + |x|`) is symmetric: far below
/// the distance of an asymmetric orbit from its partner, far above the shooting residual.
pub const SYMMETRIC_TOLERANCE: f64 = 1e-7;

/// `G` at one point, with its derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct HalfMapEval {
    /// `G(x)`.
    pub image: Vec<f64>,
    /// `DG`, row-major `n x n`.
    pub jacobian: Vec<f64>,
    /// `dG/dp` for the requested parameter.
    pub dp: Option<Vec<f64>>,
    /// `int tr J dt` over the half period.
    pub trace_integral: f64,
    /// `|det Phi exp(-int tr J) - 1|` of the half-period flow `Phi` (`DG = R Phi`).
    pub liouville_defect: f64,
    /// Accepted integration steps.
    pub steps: usize,
}

/// The declared symmetry of `model` with a half-period shift, or why there is none to use.
pub fn half_period_symmetry<M: Model + ?Sized>(model: &M) -> Result<&Symmetry, OrbitError> {
    let info = model.info();
    let symmetry = info.symmetry.as_ref().ok_or_else(|| {
        OrbitError::invalid(format!(
            "model `{}` declares no symmetry: declare one in its spec ([[symmetry]] with map and time_shift)",
            info.name
        ))
    })?;
    if symmetry.time_shift != 0.5 {
        return Err(OrbitError::invalid(format!(
            "symmetry `{}` of model `{}` has no half-period time shift: symmetric orbits of a shift-free map \
             lie in its fixed space, and have no half-period map to analyse",
            symmetry.name, info.name
        )));
    }
    Ok(symmetry)
}

/// `G(x)`, `DG` and, for `param`, `dG/dp` (module doc), from the section time of `strobe`.
pub fn half_map<M: Model + ?Sized>(
    strobe: &mut Stroboscopic,
    model: &M,
    x: &[f64],
    param: Option<usize>,
) -> Result<HalfMapEval, OrbitError> {
    let symmetry = half_period_symmetry(model)?;
    let n = x.len();
    let half = strobe.forcing_period(model)? / 2.0;
    let (ta, tb) = (strobe.t0(), strobe.t0() + half);
    let flow = strobe.segment(model, ta, x, tb, param)?;
    let mut dp = flow.dxdp.clone();
    if param.is_some()
        && param == strobe.forcing_index()
        && let Some(d) = dp.as_mut()
    {
        let omega = strobe.frequency(model)?;
        let mut f = vec![0.0; n];
        model.rhs(tb, &flow.x, &mut f);
        for (di, fi) in d.iter_mut().zip(&f) {
            *di -= fi * half / omega;
        }
    }
    let r = &symmetry.matrix;
    Ok(HalfMapEval {
        image: symmetry.apply(&flow.x),
        jacobian: dense::matmul(r, &flow.phi, n),
        dp: dp.map(|d| symmetry.apply(&d)),
        trace_integral: flow.trace_integral,
        liouville_defect: flow.liouville_defect().abs(),
        steps: flow.stats.accepted_steps,
    })
}

/// Whether the orbit through `x` (a fixed point of the period map at the section time of
/// `options`) is symmetric: `|G(x) - x| <= SYMMETRIC_TOLERANCE (1 + |x|)` (max norms). For a
/// symmetry without time shift `G` is `R` itself (the orbit lies in the fixed space of `R`:
/// `R xi(t)` is a solution through the same state, hence the same orbit). `None` when the
/// model declares no symmetry.
pub fn is_symmetric<M: Model + ?Sized>(
    model: &M,
    x: &[f64],
    options: &OrbitOptions,
) -> Result<Option<bool>, OrbitError> {
    let Some(symmetry) = &model.info().symmetry else {
        return Ok(None);
    };
    let image = if symmetry.time_shift == 0.0 {
        symmetry.apply(x)
    } else {
        let mut strobe = Stroboscopic::new(model, &options.clone().with_periods(1))?;
        half_map(&mut strobe, model, x, None)?.image
    };
    Ok(Some(is_own_image(&image, x)))
}

/// Whether `x` is its own image `image` under the symmetry, to [`SYMMETRIC_TOLERANCE`]
/// relative to `1 + |x|` (max norms).
pub(super) fn is_own_image(image: &[f64], x: &[f64]) -> bool {
    distance(image, x) <= SYMMETRIC_TOLERANCE * (1.0 + norm(x))
}

/// The eigenvalues `(re, im)` of `DG` at `x`: their squares are the Floquet multipliers of a
/// symmetric orbit; a real one through `-1` is the symmetry-breaking pitchfork.
pub fn half_map_eigenvalues<M: Model + ?Sized>(
    model: &M,
    x: &[f64],
    options: &OrbitOptions,
) -> Result<Vec<c64>, OrbitError> {
    let mut strobe = Stroboscopic::new(model, &options.clone().with_periods(1))?;
    let g = half_map(&mut strobe, model, x, None)?;
    eigenvalues(&g.jacobian, x.len()).map_err(|error| OrbitError::Linalg {
        context: "the eigenvalues of the half-period map".into(),
        error,
    })
}

/// `H(x, p) = G(x; p) - x` in the parameter at index `param`: symmetric orbits are its roots.
pub struct SymmetricProblem<'a, M: Model + ?Sized> {
    model: &'a mut M,
    strobe: Stroboscopic,
    param: usize,
}

impl<'a, M: Model + ?Sized> SymmetricProblem<'a, M> {
    /// The problem of `model`'s symmetric orbits in parameter `param` (its symmetry must have a
    /// half-period shift).
    pub fn new(model: &'a mut M, param: usize, options: &OrbitOptions) -> Result<Self, OrbitError> {
        half_period_symmetry(&*model)?;
        if param >= model.params().len() {
            return Err(OrbitError::invalid(format!("parameter index {param} out of range")));
        }
        let strobe = Stroboscopic::new(&*model, &options.clone().with_periods(1))?;
        Ok(SymmetricProblem { model, strobe, param })
    }
}

/// Newton iterations of [`switch_at_symmetry_breaking`].
const MAX_NEWTON: usize = 30;

impl<M: Model + ?Sized> ShootingJacobian for SymmetricProblem<'_, M> {
    fn state_dim(&self) -> usize {
        self.model.dim()
    }

    fn shooting(&mut self, y: &[f64], _with_params: bool) -> Result<(Vec<f64>, Vec<f64>), OrbitError> {
        let n = self.model.dim();
        if y.len() != n + 1 || !y[n].is_finite() {
            return Err(OrbitError::invalid(
                "internal: a point of the symmetric problem is (x, p)",
            ));
        }
        if self.model.params()[self.param] != y[n] {
            self.model.set_param(self.param, y[n]);
        }
        let g = half_map(&mut self.strobe, &*self.model, &y[..n], Some(self.param))?;
        let dp =
            g.dp.ok_or_else(|| OrbitError::invalid("internal: parameter sensitivity missing"))?;
        let h = (0..n).map(|i| g.image[i] - y[i]).collect();
        let mut jac = vec![0.0; n * (n + 1)];
        for i in 0..n {
            jac[i * (n + 1)..i * (n + 1) + n].copy_from_slice(&g.jacobian[i * n..(i + 1) * n]);
            jac[i * (n + 1) + i] -= 1.0;
            jac[i * (n + 1) + n] = dp[i];
        }
        Ok((h, jac))
    }
}

/// A located symmetry-breaking pitchfork.
#[derive(Clone, Debug, PartialEq)]
pub struct SymmetryBreaking {
    /// The symmetric orbit's state at the section time.
    pub state: Vec<f64>,
    /// The parameter value.
    pub param: f64,
    /// The unit antisymmetric direction `v`, `DG v = -v`: the asymmetric pair leaves along it.
    pub direction: Vec<f64>,
    /// The test function at the located point (zero to the tolerance).
    pub test: f64,
    /// Newton iterations on the minimally augmented system.
    pub iterations: usize,
}

/// Locates the pitchfork near `(x, p) = y0` on the symmetric family in parameter `param`: Newton
/// on `[G(x; p) - x; g(x, p)] = 0` with `g` the bordered test of `DG + I` (module doc). Fails
/// when Newton lands farther than `max_move (1 + |y0|)` from the start.
pub fn locate_symmetry_breaking<M: Model + ?Sized>(
    model: &mut M,
    param: usize,
    y0: &[f64],
    options: &OrbitOptions,
    max_move: f64,
) -> Result<SymmetryBreaking, OrbitError> {
    let mut problem = SymmetricProblem::new(model, param, options)?;
    let n = problem.state_dim();
    let refined = refine_special(&mut problem, y0, ExtendedKind::PD, max_move)?;
    let (state, p) = (refined.y[..n].to_vec(), refined.y[n]);
    problem.model.set_param(param, p);
    let g = half_map(&mut problem.strobe, &*problem.model, &state, None)?;
    let direction = super::extended::initial_borders(&g.jacobian, n, ExtendedKind::PD)?.c;
    Ok(SymmetryBreaking {
        state,
        param: p,
        direction,
        test: refined.g,
        iterations: refined.iterations,
    })
}

/// The symmetry-breaking pitchforks of `branch` (a branch of forced orbits of `model` in a
/// parameter of its), with their antisymmetric directions: its located `BP` points with
/// `symmetry_breaking` (the branch found them by the sign of `det(DG + I)` between symmetric
/// points and located them, see [`super::continue_orbit`]), each polished once more by
/// [`locate_symmetry_breaking`] from where the branch located it (Newton starts at the root), in
/// the order of the branch.
pub fn pitchforks_on_branch<M: Model + ?Sized>(
    model: &mut M,
    branch: &super::OrbitBranch,
    options: &OrbitOptions,
) -> Result<Vec<SymmetryBreaking>, OrbitError> {
    half_period_symmetry(&*model)?;
    let param = branch.param_index;
    let saved = model.params().to_vec();
    let found = branch
        .special(super::OrbitSpecialKind::BP)
        .filter(|s| s.symmetry_breaking && s.located)
        .map(|s| {
            let mut y0 = s.state0.clone();
            y0.push(s.param);
            model.set_param(param, s.param);
            locate_symmetry_breaking(&mut *model, param, &y0, options, 1e-3)
        })
        .collect();
    model.set_params(&saved);
    found
}

fn norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m: f64, (p, q)| m.max((p - q).abs()))
}

/// The asymmetric pair at a pitchfork: one orbit found on the branch that leaves `bp` along its
/// antisymmetric direction, and its partner, the image under `G`.
#[derive(Clone, Debug)]
pub struct AsymmetricPair {
    /// The parameter value of both orbits.
    pub param: f64,
    /// The orbit reached from `x* + s v`, `s` the requested offset.
    pub first: super::Orbit,
    /// Its image `G(first)`, polished by shooting: the other orbit of the pair.
    pub second: super::Orbit,
}

/// Switches at `bp` onto the asymmetric branch: Newton on `[P(x; p) - x; v . (x - x*) - s] = 0`
/// in `(x, p)` (`P` the period map, `v` the antisymmetric direction), which meets the branch
/// that leaves the pitchfork along `v` at the offset `s`; the partner is `G` of that orbit,
/// polished by shooting at the same parameter.
pub fn switch_at_symmetry_breaking<M: Model + ?Sized>(
    model: &mut M,
    param: usize,
    bp: &SymmetryBreaking,
    offset: f64,
    options: &OrbitOptions,
) -> Result<AsymmetricPair, OrbitError> {
    use crate::continuation::ContinuationProblem;
    let options = options.clone().with_periods(1);
    let n = bp.state.len();
    let v = &bp.direction;
    let mut y: Vec<f64> = bp.state.iter().zip(v).map(|(x, d)| x + offset * d).collect();
    y.push(bp.param);
    {
        let mut problem = super::OrbitProblem::new(&mut *model, param, &options)?;
        let (mut h, mut jac) = (vec![0.0; n], vec![0.0; n * (n + 1)]);
        let mut converged = false;
        for _ in 0..MAX_NEWTON {
            problem
                .residual_and_jacobian(&y, &mut h, &mut jac)
                .map_err(|e| OrbitError::invalid(e.message))?;
            let along: f64 = (0..n).map(|i| v[i] * (y[i] - bp.state[i])).sum();
            let mut a = jac.clone();
            a.extend_from_slice(v);
            a.push(0.0);
            let mut step: Vec<f64> = h.iter().map(|r| -r).chain(std::iter::once(offset - along)).collect();
            Lu::factor(&a, n + 1)
                .and_then(|lu| lu.solve(&mut step))
                .map_err(|error| OrbitError::Linalg {
                    context: "Newton onto the asymmetric branch".into(),
                    error,
                })?;
            for (yi, d) in y.iter_mut().zip(&step) {
                *yi += d;
            }
            if norm(&step) <= 1e-12 * (1.0 + norm(&y)) {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(OrbitError::invalid(format!(
                "Newton onto the asymmetric branch did not converge in {MAX_NEWTON} iterations (offset {offset})"
            )));
        }
    }
    model.set_param(param, y[n]);
    let first = super::find_orbit(&*model, &y[..n], &options)?;
    let mut strobe = Stroboscopic::new(&*model, &options)?;
    let image = half_map(&mut strobe, &*model, &first.state0, None)?.image;
    let second = super::find_orbit(&*model, &image, &options)?;
    Ok(AsymmetricPair {
        param: y[n],
        first,
        second,
    })
}
