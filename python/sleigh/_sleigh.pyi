"""Type stubs of the extension module (python/src/): the model class and the raw analysis
functions, which return dicts that ``sleigh/__init__.py`` turns into its result classes."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.ArrayLike, Sequence[float]]

class Model:
    """A model of sleigh: a compiled model or an interpreted spec, at fixed parameter values."""

    @property
    def name(self) -> str: ...
    @property
    def state_names(self) -> List[str]: ...
    @property
    def param_names(self) -> List[str]: ...
    @property
    def group_names(self) -> List[str]: ...
    @property
    def params(self) -> Dict[str, float]: ...
    @property
    def dim(self) -> int: ...
    def with_params(self, **values: float) -> "Model": ...
    def rhs(self, x: ArrayLike, t: float = 0.0) -> np.ndarray: ...
    def jacobian(self, x: ArrayLike, t: float = 0.0) -> np.ndarray: ...
    def energy(self, x: ArrayLike, t: float = 0.0) -> float: ...
    def power(self, x: ArrayLike, t: float = 0.0) -> float: ...
    def mass_matrix(self, x: ArrayLike) -> np.ndarray: ...
    def forces(self, x: ArrayLike, t: float = 0.0) -> Tuple[np.ndarray, np.ndarray]: ...

def load(name_or_path: str) -> Model: ...
def loads(text: str, file: str = "<string>") -> Model: ...
def models() -> List[str]: ...
def simulate(
    model: Model,
    x0: ArrayLike,
    t_end: float,
    samples: int = 1000,
    group0: Optional[ArrayLike] = None,
    conservative: bool = False,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_steps: int = 10_000_000,
) -> Dict[str, Any]: ...
def find_orbit(
    model: Model, guess: ArrayLike, periods: int = 1, forcing_param: Optional[str] = None, weight: str = "1"
) -> Dict[str, Any]: ...
def continue_orbit(
    model: Model,
    guess: ArrayLike,
    param: str,
    range: Tuple[float, float],
    periods: int = 1,
    forcing_param: Optional[str] = None,
) -> Dict[str, Any]: ...
def continue_bifurcation(
    model: Model,
    kind: str,
    param: str,
    value: float,
    state0: ArrayLike,
    param2: str,
    range: Tuple[float, float],
    range2: Tuple[float, float],
    periods: int = 1,
    forcing_param: Optional[str] = None,
) -> Dict[str, Any]: ...
def equilibria(model: Model, energy: float, shape_box: Optional[Tuple[float, float]] = None) -> List[Dict[str, Any]]: ...
def equilibrium(model: Model, guess: ArrayLike) -> Dict[str, Any]: ...
def continue_equilibria(
    model: Model,
    energy: Optional[float],
    param: str,
    range: Tuple[float, float],
    start: Optional[ArrayLike] = None,
    shape_box: Optional[Tuple[float, float]] = None,
) -> List[Dict[str, Any]]: ...
def basin_shard(
    model: Model,
    base: ArrayLike,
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
) -> Tuple[str, Optional[str]]: ...
def merge_shards(shards: List[str]) -> str: ...
def continue_equilibrium_curve(
    model: Model,
    start: ArrayLike,
    param: str,
    param2: str,
    kind: str,
    range: Tuple[float, float],
    range2: Tuple[float, float],
) -> Dict[str, Any]: ...
def cycle(model: Model, guess: ArrayLike, period: Optional[float] = None, segments: int = 1) -> Dict[str, Any]: ...
def continue_cycle(
    model: Model,
    param: str,
    range: Tuple[float, float],
    guess: Optional[ArrayLike] = None,
    period: Optional[float] = None,
    from_hopf: Optional[int] = None,
    start: Optional[ArrayLike] = None,
    amplitude: Optional[float] = None,
    segments: int = 1,
) -> Dict[str, Any]: ...
def lyapunov(
    model: Model,
    state: ArrayLike,
    t_end: float,
    transient: float = 0.0,
    interval: float = 1.0,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_steps: int = 1_000_000,
) -> Dict[str, Any]: ...
def regime_shard(
    model: Model,
    state: ArrayLike,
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
) -> Tuple[str, Optional[str]]: ...
