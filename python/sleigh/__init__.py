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
from typing import List, Optional, Sequence, Tuple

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


def _branch(d: dict) -> EquilibriumBranch:
    d["special_points"] = [EquilibriumSpecialPoint(**s) for s in d["special_points"]]
    d["stable"] = np.array(d["stable"], dtype=bool)
    return EquilibriumBranch(**d)


def continue_equilibria(
    model: Model,
    energy: float,
    param: str,
    range: Range,
    start: Optional[Sequence[float]] = None,
    shape_box: Optional[Range] = None,
) -> List[EquilibriumBranch]:
    """The families of equilibria of the level ``E = energy`` continued in ``param`` (a model
    parameter, or ``"energy"``) over ``range``; only the family through ``start`` if given
    (``sleigh continue-equilibria``)."""
    branches = _sleigh.continue_equilibria(model, energy, param, tuple(range), start, shape_box)
    return [_branch(b) for b in branches]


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
