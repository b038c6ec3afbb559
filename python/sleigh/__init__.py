"""sleigh: constrained mechanical systems from a declarative spec, and their dynamics.

The models are reduced systems ``N(xi) xi' = g(xi) + f(t, xi)``: the compiled ones by name
(``sleigh.models()``), any spec file by path or spec text, interpreted with the same numbers and
no compiler. The analysis is that of the command line (docs/cli.md), with numpy arrays in and out::

    import sleigh
    m = sleigh.load("two_link_sleigh")
    m.rhs([23.0852, 20.3774, 2.6547, 1.8896])            # numpy (dim,)
    o = sleigh.find_orbit(m, [23.0852, 20.3774, 2.6547, 1.8896])
    b = sleigh.continue_orbit(m, o.state0, param="Omega", range=(17, 27))
    [(s.kind, s.param) for s in b.special_points]

Long computations release the GIL and stop on Ctrl-C. Errors: :class:`SpecError` for a bad
spec, ``ValueError`` for wrong shapes, dtypes or names, :class:`NumericalError` when the numbers
fail.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _sleigh
from ._errors import NumericalError, SpecError
from ._sleigh import Model, load, loads, models

__all__ = [
    "Model",
    "load",
    "loads",
    "models",
    "simulate",
    "find_orbit",
    "continue_orbit",
    "continue_bifurcation",
    "equilibria",
    "equilibrium",
    "continue_equilibria",
    "continue_equilibrium_curve",
    "cycle",
    "continue_cycle",
    "lyapunov",
    "basin_shard",
    "regime_shard",
    "merge_shards",
    "Trajectory",
    "Orbit",
    "OrbitBranch",
    "SpecialPoint",
    "BifurcationCurve",
    "CurveSpecialPoint",
    "Equilibrium",
    "EquilibriumBranch",
    "EquilibriumSpecialPoint",
    "HalfPlanes",
    "SteadyState",
    "SteadyBranch",
    "SteadySpecialPoint",
    "EquilibriumCurve",
    "EquilibriumCurveSpecialPoint",
    "Cycle",
    "CycleBranch",
    "CycleSpecialPoint",
    "LyapunovSpectrum",
    "SpecError",
    "NumericalError",
]

Range = Tuple[float, float]


@dataclass(frozen=True)
class Trajectory:
    """Samples of a trajectory at ``samples + 1`` evenly spaced times: ``t`` (n,), ``states``
    (n, dim), ``group`` (n, number of group coordinates: the path in the plane), ``energy`` (n,)."""

    t: np.ndarray
    states: np.ndarray
    group: np.ndarray
    energy: np.ndarray
    steps: int
    state_names: List[str]
    group_names: List[str]


@dataclass(frozen=True)
class Orbit:
    """A periodic orbit: its state at t = 0, period ``K 2 pi / Omega``, Floquet multipliers
    (complex), stability (every ``|mu| < 1``), the Liouville defect
    ``|det Phi exp(-int tr J) - 1|`` and the fields of ``sleigh orbit --json``.

    ``observables`` is the gait over one period, the dict of ``orbit --json``'s
    ``observables``: ``mean_speed``, ``forward_speed``, ``net_displacement``,
    ``heading_change``, ``turning_radius`` (``None`` for a model without a declared path or
    heading), ``mean_input_power``, ``cost_of_transport`` (mean input power / (weight x mean
    speed)), ``weight`` and ``output_means`` (name -> period mean of each declared output)."""

    state0: np.ndarray
    period: float
    multipliers: np.ndarray
    stable: bool
    energy_range: Tuple[float, float]
    mean: np.ndarray
    liouville_defect: float
    liouville_defect_absolute: float
    newton_iterations: int
    residual: float
    residual_history: np.ndarray
    turning_rate: float
    observables: Dict[str, Any]
    warnings: List[str]


@dataclass(frozen=True)
class SpecialPoint:
    """A special point of an orbit branch: ``kind`` is the AUTO label (LP fold, PD flip, NS
    Neimark-Sacker, BP branch point, EP end point), ``param`` the parameter's value there."""

    kind: str
    param: float
    state0: np.ndarray
    multipliers: np.ndarray
    note: Optional[str]
    branch_param: str
    periods: int
    forcing_param: Optional[str]


@dataclass(frozen=True)
class OrbitBranch:
    """A branch of periodic orbits in ``param``: one row per point of ``params`` (n,),
    ``states`` (n, dim), ``multipliers`` (n, dim) complex, ``stable`` (n,) bool."""

    param: str
    params: np.ndarray
    states: np.ndarray
    multipliers: np.ndarray
    stable: np.ndarray
    special_points: List[SpecialPoint]
    max_liouville_defect: float
    max_liouville_defect_absolute: float


@dataclass(frozen=True)
class CurveSpecialPoint:
    """A codimension-2 point of a curve (CP, LPPD, R1..R4, LPNS, PDNS, CH, EP)."""

    kind: str
    param: float
    param2: float
    note: Optional[str]


@dataclass(frozen=True)
class BifurcationCurve:
    """A curve of LP, PD or NS points in ``(param, param2)``: ``params``, ``params2`` (n,),
    ``states`` (n, dim), ``multipliers`` (n, dim) complex; on NS curves ``cos_theta`` and
    ``first_lyapunov_coefficient`` (n,), else ``None``."""

    kind: str
    param: str
    param2: str
    params: np.ndarray
    params2: np.ndarray
    states: np.ndarray
    multipliers: np.ndarray
    cos_theta: Optional[np.ndarray]
    first_lyapunov_coefficient: Optional[np.ndarray]
    special_points: List[CurveSpecialPoint]


@dataclass(frozen=True)
class Equilibrium:
    """An equilibrium of the conservative part on an energy level: its eigenvalues restricted
    to the level (dim - 1, complex) and their verdict ``stability``."""

    state: np.ndarray
    energy: float
    eigenvalues: np.ndarray
    stable: bool
    stability: str
    residual: float
    energy_residual: float


@dataclass(frozen=True)
class EquilibriumSpecialPoint:
    """A special point of a family of equilibria (LP fold, H Hopf, BP, ...)."""

    kind: str
    param: float
    state: np.ndarray
    eigenvalues: np.ndarray
    converged: bool
    note: Optional[str]


@dataclass(frozen=True)
class EquilibriumBranch:
    """A family of equilibria: ``params`` (n,), ``states`` (n, dim), ``stable`` (n,) bool,
    ``eigenvalues`` (n, dim - 1) complex; ``ends`` says why each side stopped."""

    params: np.ndarray
    states: np.ndarray
    stable: np.ndarray
    eigenvalues: np.ndarray
    special_points: List[EquilibriumSpecialPoint]
    ends: List[str]
    energy: float


@dataclass(frozen=True)
class HalfPlanes:
    """How many eigenvalues lie left of the imaginary axis, on it (real part within
    ``1e-8 max(1, max |lambda|)`` of zero) and right of it."""

    left: int
    axis: int
    right: int


@dataclass(frozen=True)
class SteadyState:
    """An equilibrium of the full system (every part of the model on): ``state`` (dim,), the
    largest ``|rhs|`` there, the Newton steps taken, the eigenvalues of the Jacobian (dim,
    complex, by decreasing real part), ``stable`` (all in the left half plane) and the class
    ``stability`` ("stable node", "stable focus", "saddle", "unstable node", "unstable focus",
    "non-hyperbolic" or "unstable")."""

    state: np.ndarray
    residual: float
    newton_iterations: int
    eigenvalues: np.ndarray
    stable: bool
    stability: str
    half_planes: HalfPlanes


@dataclass(frozen=True)
class SteadySpecialPoint:
    """A special point of a branch of equilibria of the full system: ``kind`` LP (fold), BP
    (branch point), H (Hopf), NSA (neutral saddle) or EP (end point). At an H point,
    ``frequency`` is ``omega`` of the pair ``+- i omega`` and ``first_lyapunov_coefficient`` is
    ``l1`` (``None`` where the formula breaks down), ``criticality`` its verdict
    ("supercritical" ``l1 < 0``, "subcritical", "degenerate" or "unknown: ..."); elsewhere the
    three are ``None``."""

    kind: str
    param: float
    state: np.ndarray
    eigenvalues: np.ndarray
    stability: str
    residual: float
    test_value: float
    converged: bool
    note: Optional[str]
    frequency: Optional[float]
    first_lyapunov_coefficient: Optional[float]
    criticality: Optional[str]


@dataclass(frozen=True)
class SteadyBranch:
    """A branch of equilibria of the full system in a parameter: ``params`` (n,), ``states``
    (n, dim), ``stable`` (n,) bool, ``stability`` (n classes), ``eigenvalues`` (n, dim) complex
    (of the Jacobian), and its special points in the order of the branch (the ends as EP)."""

    params: np.ndarray
    states: np.ndarray
    stable: np.ndarray
    stability: List[str]
    eigenvalues: np.ndarray
    special_points: List[SteadySpecialPoint]


@dataclass(frozen=True)
class EquilibriumCurveSpecialPoint:
    """A codimension-2 point of a curve of equilibria: CP (cusp) or BT (Bogdanov-Takens) on an
    LP curve; GH (generalized Hopf), BT, ZH (zero-Hopf) or HH (double Hopf) on an H curve; EP
    where the curve ends. ``test_value`` is the test function there, ``located`` whether its
    location met the tolerance (``note`` says how, or why not)."""

    kind: str
    param: float
    param2: float
    state: np.ndarray
    eigenvalues: np.ndarray
    test_value: float
    located: bool
    note: Optional[str]


@dataclass(frozen=True)
class EquilibriumCurve:
    """A curve of folds (``kind`` LP) or Hopf points (H) of equilibria in ``(param, param2)``:
    ``params``, ``params2`` (n,), ``states`` (n, dim), ``eigenvalues`` (n, dim) complex, the
    test functions of its codimension-2 points along it (``tests``: name -> (n,)), the point of
    the branch in ``param`` it started from (``start``) and its special points."""

    kind: str
    param: str
    param2: str
    start: SteadySpecialPoint
    params: np.ndarray
    params2: np.ndarray
    states: np.ndarray
    eigenvalues: np.ndarray
    tests: Dict[str, np.ndarray]
    special_points: List[EquilibriumCurveSpecialPoint]


@dataclass(frozen=True)
class Cycle:
    """A limit cycle of an autonomous model (``sleigh cycle --json``): ``state0`` where the
    phase condition holds, the period, the parameters, the Floquet multipliers (dim, complex)
    of which ``multipliers[trivial_multiplier]`` is the trivial one (along the flow;
    ``trivial_defect`` is its distance from 1, ``eigenvector_defect`` how far its eigenvector
    is from the flow direction), ``stable`` (every non-trivial ``|mu| < 1``)."""

    state0: np.ndarray
    period: float
    params: Dict[str, float]
    multipliers: np.ndarray
    trivial_multiplier: int
    trivial_defect: float
    eigenvector_defect: float
    stable: bool
    liouville_defect: float
    liouville_defect_absolute: float
    segments: int
    newton_iterations: int
    residual: float
    residual_history: np.ndarray
    warnings: List[str]


@dataclass(frozen=True)
class CycleSpecialPoint:
    """A special point of a branch of limit cycles: ``kind`` LP (fold), BP (branch point), PD
    (flip), NS (torus) or EP (end point), with the cycle there."""

    kind: str
    param: float
    period: float
    state0: np.ndarray
    multipliers: np.ndarray
    trivial_multiplier: int
    trivial_defect: float
    stable: bool
    located: bool
    note: Optional[str]


@dataclass(frozen=True)
class CycleBranch:
    """A branch of limit cycles in ``param`` (``sleigh continue-cycle --json``): one row per
    point of ``params``, ``periods`` (n,), ``states`` (n, dim), ``multipliers`` (n, dim)
    complex, ``trivial_multiplier`` and ``trivial_defect`` (n,), ``stable`` (n,) bool; the first
    cycle ``start``; at a start from a Hopf point, ``hopf`` is that H point (as a
    :class:`SteadySpecialPoint` dict) with ``start_param``, ``amplitude``, ``transversality``
    and ``predicted_period``, else ``None``; ``evaluations`` counts the shooting runs."""

    param: str
    start: Cycle
    hopf: Optional[Dict[str, Any]]
    params: np.ndarray
    periods: np.ndarray
    states: np.ndarray
    multipliers: np.ndarray
    trivial_multiplier: np.ndarray
    trivial_defect: np.ndarray
    stable: np.ndarray
    special_points: List[CycleSpecialPoint]
    evaluations: int


@dataclass(frozen=True)
class LyapunovSpectrum:
    """The Lyapunov exponents (``sleigh lyapunov --json``), largest first, averaged over
    ``[transient, t_end]``; their ``sum`` against the ``mean_trace`` of the Jacobian along the
    run (Liouville: equal for the exact flow, ``liouville_difference``); for an autonomous
    model, ``zero_exponent`` names the exponent of the flow direction (``index``,
    ``flow_exponent``: its own estimate), else ``None``. ``running_t`` (n,) and
    ``running_exponents`` (n, dim) are the running estimate after every interval (the JSON's
    ``running``, in full)."""

    exponents: np.ndarray
    sum: float
    mean_trace: float
    liouville_difference: float
    zero_exponent: Optional[Dict[str, Any]]
    final_state: np.ndarray
    steps: int
    running_t: np.ndarray
    running_exponents: np.ndarray


def _warn(warning: Optional[str]) -> None:
    """A warning of the computation (failed cells, an inaccurate run) for the caller's caller."""
    if warning is not None:
        import warnings

        warnings.warn(warning, RuntimeWarning, stacklevel=3)


def simulate(
    model: Model,
    x0: Sequence[float],
    t_end: float,
    samples: int = 1000,
    group0: Optional[Sequence[float]] = None,
    conservative: bool = False,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_steps: int = 10_000_000,
) -> Trajectory:
    """Integrates the reduced system and its reconstruction from ``x0`` (group coordinates
    ``group0``, default 0) at t = 0 to ``t_end`` (DOP853), sampled at ``samples + 1`` evenly
    spaced times, as ``sleigh simulate --csv``. ``conservative`` drops the Rayleigh function and
    every force (the energy is then conserved). A failed integration raises
    :class:`NumericalError` whose ``partial`` is the trajectory up to the failure."""
    try:
        d = _sleigh.simulate(model, x0, t_end, samples, group0, conservative, rtol, atol, max_steps)
    except NumericalError as e:
        if isinstance(e.partial, dict):
            e.partial = Trajectory(**e.partial)
        raise
    return Trajectory(**d)


def find_orbit(
    model: Model,
    guess: Sequence[float],
    periods: int = 1,
    forcing_param: Optional[str] = None,
    weight: Union[float, str] = 1.0,
) -> Orbit:
    """The ``periods``-periodic orbit of the forced system near ``guess``: a fixed point of
    the stroboscopic map over ``periods`` forcing periods ``2 pi / forcing_param``, by Newton
    shooting, with its Floquet multipliers and its gait observables (``sleigh orbit
    --weight``): the cost of transport divides by ``weight``, a positive number or the name of
    the parameter whose value it is."""
    return Orbit(**_sleigh.find_orbit(model, guess, periods, forcing_param, str(weight)))


def continue_orbit(
    model: Model,
    guess: Sequence[float],
    param: str,
    range: Range,
    periods: int = 1,
    forcing_param: Optional[str] = None,
) -> OrbitBranch:
    """The branch of the orbit near ``guess`` continued in ``param`` over ``range`` (which
    must contain the current value) by pseudo-arclength continuation, with its special points
    located (``sleigh continue-orbit``)."""
    d = _sleigh.continue_orbit(model, guess, param, tuple(range), periods, forcing_param)
    d["special_points"] = [
        SpecialPoint(branch_param=param, periods=periods, forcing_param=forcing_param, **s)
        for s in d["special_points"]
    ]
    d["stable"] = np.array(d["stable"], dtype=bool)
    return OrbitBranch(**d)


def continue_bifurcation(
    model: Model, point: SpecialPoint, param2: str, range: Range, range2: Range
) -> BifurcationCurve:
    """The curve of the LP, PD or NS point ``point`` of an orbit branch in the branch's
    parameter and ``param2``, over ``range`` x ``range2`` (``sleigh continue-bifurcation``)."""
    d = _sleigh.continue_bifurcation(
        model,
        point.kind,
        point.branch_param,
        point.param,
        point.state0,
        param2,
        tuple(range),
        tuple(range2),
        point.periods,
        point.forcing_param,
    )
    d["special_points"] = [CurveSpecialPoint(**s) for s in d["special_points"]]
    return BifurcationCurve(**d)


def equilibria(
    model: Model, energy: float, shape_box: Optional[Range] = None
) -> List[Equilibrium]:
    """Every equilibrium of the conservative part (no dissipation, no forcing) on the level
    ``E = energy``, the shape variables searched over ``shape_box`` (default (-pi, pi)),
    sorted by state (``sleigh equilibria``)."""
    return [Equilibrium(**e) for e in _sleigh.equilibria(model, energy, shape_box)]


def _steady_state(d: dict) -> SteadyState:
    d["half_planes"] = HalfPlanes(**d["half_planes"])
    return SteadyState(**d)


def equilibrium(model: Model, guess: Sequence[float]) -> SteadyState:
    """The equilibrium of the full system (dissipation and forces on) near ``guess``: damped
    Newton on ``rhs(x) = 0`` with the analytic Jacobian, and the spectrum of that Jacobian
    (``sleigh equilibrium``). A forcing that depends on time is refused (``ValueError``: set
    its amplitude to zero with :meth:`Model.with_params`); a guess from which Newton does not
    converge raises :class:`NumericalError`."""
    return _steady_state(_sleigh.equilibrium(model, guess))


def _branch(d: dict) -> EquilibriumBranch:
    d["special_points"] = [EquilibriumSpecialPoint(**s) for s in d["special_points"]]
    d["stable"] = np.array(d["stable"], dtype=bool)
    return EquilibriumBranch(**d)


def _steady_branch(d: dict) -> SteadyBranch:
    d["special_points"] = [SteadySpecialPoint(**s) for s in d["special_points"]]
    d["stable"] = np.array(d["stable"], dtype=bool)
    return SteadyBranch(**d)


def continue_equilibria(
    model: Model,
    energy: Optional[float] = None,
    param: Optional[str] = None,
    range: Optional[Range] = None,
    start: Optional[Sequence[float]] = None,
    shape_box: Optional[Range] = None,
) -> Union[List[EquilibriumBranch], List[SteadyBranch]]:
    """Branches of equilibria continued in ``param`` over ``range`` (which must contain the
    starting value) by pseudo-arclength continuation (``sleigh continue-equilibria``).

    With ``energy``: the families of equilibria of the conservative part on the level
    ``E = energy``, ``param`` a model parameter or ``"energy"``; only the family through
    ``start`` if given; the search box ``shape_box`` as in :func:`equilibria`. A list of
    :class:`EquilibriumBranch`.

    Without ``energy``: the branch of equilibria of the full system through the one near
    ``start`` (required; polished by Newton as :func:`equilibrium` does), in the model
    parameter ``param``, with its LP, BP, H and NSA points and the first Lyapunov coefficient
    at each H: a list of one :class:`SteadyBranch`. When the continuation fails,
    :class:`NumericalError` carries the starting :class:`SteadyState` as ``partial``."""
    if param is None or range is None:
        raise TypeError("continue_equilibria() needs param= and range=")
    if energy is not None:
        branches = _sleigh.continue_equilibria(model, energy, param, tuple(range), start, shape_box)
        return [_branch(b) for b in branches]
    try:
        branches = _sleigh.continue_equilibria(model, None, param, tuple(range), start, shape_box)
    except NumericalError as e:
        if isinstance(e.partial, dict):
            e.partial = _steady_state(e.partial)
        raise
    return [_steady_branch(b) for b in branches]


def basin_shard(
    model: Model,
    base: Sequence[float],
    x: Tuple[str, float, float, int],
    y: Tuple[str, float, float, int],
    task_id: int = 0,
    tasks: int = 1,
    threads: int = 1,
    periods: int = 200,
    observe: Optional[str] = None,
    threshold: float = 1.0,
    forcing_param: Optional[str] = None,
    max_steps: int = 100_000,
) -> str:
    """Task ``task_id`` of ``tasks`` of a basin map, as the text of its shard file
    (``sleigh basin --task-id I --tasks N``): each start is ``base`` with the states
    ``x = (name, lo, hi, n)`` and ``y`` set to a grid point, integrated ``periods`` forcing
    periods, then classified by the period mean of ``observe`` (|mean| > ``threshold``:
    turning). ``threads`` = 0 uses all cores. :func:`merge_shards` joins the tasks into the
    whole map, byte for byte the unsharded one. Failed cells are warned about with
    ``warnings.warn``."""
    text, warning = _sleigh.basin_shard(
        model,
        base,
        tuple(x),
        tuple(y),
        task_id,
        tasks,
        threads,
        periods,
        observe,
        threshold,
        forcing_param,
        max_steps,
    )
    _warn(warning)
    return text


def continue_equilibrium_curve(
    model: Model,
    start: Sequence[float],
    param: str,
    param2: str,
    kind: str,
    range: Range,
    range2: Range,
) -> EquilibriumCurve:
    """The curve of folds (``kind="LP"``) or Hopf points (``"H"``) of equilibria of the full
    system in ``(param, param2)`` over ``range`` x ``range2`` (each containing its parameter's
    current value): the equilibrium near ``start`` (Newton), its branch in ``param``, the
    first point of ``kind`` on it, followed in both parameters with its codimension-2 points
    (CP, BT on LP curves; GH, BT, ZH, HH on H curves) located (``sleigh
    continue-equilibrium-curve``). A branch without such a point raises
    :class:`NumericalError`."""
    d = _sleigh.continue_equilibrium_curve(model, start, param, param2, kind, tuple(range), tuple(range2))
    d["start"] = SteadySpecialPoint(**d["start"])
    d["special_points"] = [EquilibriumCurveSpecialPoint(**s) for s in d["special_points"]]
    return EquilibriumCurve(**d)


def cycle(
    model: Model, guess: Sequence[float], period: Optional[float] = None, segments: int = 1
) -> Cycle:
    """The limit cycle of the autonomous ``model`` near ``guess`` (``sleigh cycle``): shooting
    with the period free, from ``period`` (default: the first return of the trajectory from
    ``guess`` to the section through it), over ``segments`` segments (1: single shooting; more
    for strongly unstable cycles), with its Floquet multipliers, the trivial one identified. A
    model forced in time or a guess at an equilibrium raises ``ValueError``; no cycle near the
    guess, :class:`NumericalError`."""
    return Cycle(**_sleigh.cycle(model, guess, period, segments))


def continue_cycle(
    model: Model,
    param: str,
    range: Range,
    guess: Optional[Sequence[float]] = None,
    period: Optional[float] = None,
    from_hopf: Optional[int] = None,
    start: Optional[Sequence[float]] = None,
    amplitude: Optional[float] = None,
    segments: int = 1,
) -> CycleBranch:
    """The branch of limit cycles in ``param`` over ``range`` (which must contain the current
    value) with its LP, BP, PD and NS points located (``sleigh continue-cycle``). It starts
    either from the cycle near ``guess`` (with ``period``, as :func:`cycle`), or, with
    ``from_hopf=K``, at the K-th H point (1, 2, ... along the branch) of the equilibrium branch
    through ``start`` in ``param``: the cycle of normal-form amplitude ``amplitude`` (default
    ``0.01 (1 + |x*|)``) born there, continued away from the H point."""
    d = _sleigh.continue_cycle(
        model, param, tuple(range), guess, period, from_hopf, start, amplitude, segments
    )
    d["start"] = Cycle(**d["start"])
    d["special_points"] = [CycleSpecialPoint(**s) for s in d["special_points"]]
    d["stable"] = np.array(d["stable"], dtype=bool)
    d["trivial_multiplier"] = np.array(d["trivial_multiplier"], dtype=np.int64)
    return CycleBranch(**d)


def lyapunov(
    model: Model,
    state: Sequence[float],
    t_end: float,
    transient: float = 0.0,
    interval: float = 1.0,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_steps: int = 1_000_000,
) -> LyapunovSpectrum:
    """The Lyapunov spectrum along the trajectory from ``state`` at t = 0 (``sleigh
    lyapunov``): the variational equations integrated with the trajectory, re-orthonormalised
    (QR) every ``interval``, the logarithms of the stretchings averaged over ``[transient,
    t_end]``; ``max_steps`` bounds the steps per interval. When the Liouville check fails
    beyond what the tolerances explain, a ``RuntimeWarning`` says so."""
    d = _sleigh.lyapunov(model, state, t_end, transient, interval, rtol, atol, max_steps)
    warning = d.pop("warning")
    _warn(warning)
    return LyapunovSpectrum(**d)


def regime_shard(
    model: Model,
    state: Sequence[float],
    x: Tuple[str, float, float, int],
    y: Tuple[str, float, float, int],
    task_id: int = 0,
    tasks: int = 1,
    threads: int = 1,
    transient: int = 200,
    periods: int = 200,
    max_period: int = 8,
    subdivisions: int = 1,
    threshold: float = 1e-3,
    forcing_param: Optional[str] = None,
    max_steps: int = 100_000,
) -> str:
    """Task ``task_id`` of ``tasks`` of a regime map, as the text of its shard file (``sleigh
    regime --task-id I --tasks N``): at each point of the grid of the parameters
    ``x = (name, lo, hi, n)`` and ``y``, the run from ``state`` over ``transient`` forcing
    periods, then ``periods`` more with the variational equations (``subdivisions``
    re-orthonormalisations per period): its largest Lyapunov exponent, the period (up to
    ``max_period``) of the stroboscopic map, and the regime (periodic, chaotic above
    ``threshold``, quasi_periodic, unresolved). ``threads`` = 0 uses all cores.
    :func:`merge_shards` joins the tasks, byte for byte the unsharded map. Failed cells are
    warned about with ``warnings.warn``."""
    text, warning = _sleigh.regime_shard(
        model,
        state,
        tuple(x),
        tuple(y),
        task_id,
        tasks,
        threads,
        transient,
        periods,
        max_period,
        subdivisions,
        threshold,
        forcing_param,
        max_steps,
    )
    _warn(warning)
    return text


def merge_shards(shards: Sequence[str]) -> str:
    """The shards of a sweep (texts, in any order) merged into the whole sweep (``sleigh
    merge``), after checking that they are every task of one sweep, each once."""
    return _sleigh.merge_shards(list(shards))
