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
from typing import List, Optional, Sequence, Tuple, Union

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
    "basin_shard",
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
    ``|det Phi exp(-int tr J) - 1|`` and the fields of ``sleigh orbit --json``."""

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
    model: Model, guess: Sequence[float], periods: int = 1, forcing_param: Optional[str] = None
) -> Orbit:
    """The ``periods``-periodic orbit of the forced system near ``guess``: a fixed point of
    the stroboscopic map over ``periods`` forcing periods ``2 pi / forcing_param``, by Newton
    shooting, with its Floquet multipliers (``sleigh orbit``)."""
    return Orbit(**_sleigh.find_orbit(model, guess, periods, forcing_param))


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
    if warning is not None:
        import warnings

        warnings.warn(warning, RuntimeWarning, stacklevel=2)
    return text


def merge_shards(shards: Sequence[str]) -> str:
    """The shards of a sweep (texts, in any order) merged into the whole sweep (``sleigh
    merge``), after checking that they are every task of one sweep, each once."""
    return _sleigh.merge_shards(list(shards))
