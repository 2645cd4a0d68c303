"""trigrasp: robust three-finger grasps of 2D objects, planned and validated in physics engines.

Type stub of the compiled module (python/src/*.cpp); docs/python.md describes the API.
"""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__all__ = [
    "Error",
    "Experiment",
    "Grasp",
    "InputError",
    "JudgeReport",
    "NonFiniteStateError",
    "Object",
    "Plan",
    "SimulateReport",
    "ValidateReport",
    "engines",
    "judge",
    "load_experiment",
    "plan",
    "run_experiment",
    "simulate",
    "validate",
]

__version__: str

Progress = Callable[[str, int, int], None]
"""progress(phase, done, total): called in the calling thread as the work advances."""
EngineArg = Union[str, Sequence[str]]
"""An engine name, a comma list ("box2d,bullet") or a list of names."""
Columns = Dict[str, np.ndarray]
"""One numpy array per column (int64, uint64, float64 or str)."""

class InputError(ValueError):
    """Bad input: the message is the trigrasp CLI's for the same input."""

class Error(RuntimeError):
    """A failure of the library that is not bad input."""

class NonFiniteStateError(Error):
    """A physics engine's state became NaN or infinite during a trial."""

class Object:
    """A sampled closed object boundary with inward normal angles."""

    def __init__(self, points: npt.ArrayLike, name: str = "object") -> None:
        """points: an (N, 2) array of x, y, or (N, 3) with the inward normal angle theta."""
    @staticmethod
    def from_csv(path: Union[str, PathLike[str]]) -> Object:
        """The object of a CSV file (x,y or x,y,theta), read as the CLI reads --object."""
    @staticmethod
    def from_png(
        path: Union[str, PathLike[str]],
        points: int = 200,
        threshold: int = 128,
        sigma: float = 1.0,
        invert: bool = False,
        allow_border: bool = False,
    ) -> Object:
        """The object of a silhouette PNG, as `trigrasp import-silhouette` makes it."""
    @property
    def points(self) -> npt.NDArray[np.float64]:
        """(N, 2) x, y."""
    @property
    def theta(self) -> npt.NDArray[np.float64]:
        """(N,) inward normal angles (radians)."""
    @property
    def normals(self) -> npt.NDArray[np.float64]:
        """(N, 2) unit inward normals."""
    @property
    def perimeter(self) -> float: ...
    @property
    def area(self) -> float: ...
    @property
    def counter_clockwise(self) -> bool: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str:
        """The file it was read from ('' for arrays)."""
    def to_csv(self) -> str: ...
    def __len__(self) -> int: ...

class Grasp:
    """A certified grasp: regions I, J, K (1-based (first, last) samples) and certified arcs."""

    @property
    def I(self) -> Tuple[int, int]: ...
    @property
    def J(self) -> Tuple[int, int]: ...
    @property
    def K(self) -> Tuple[int, int]: ...
    @property
    def sizes(self) -> Tuple[int, int, int]: ...
    @property
    def min_region(self) -> int:
        """Samples in the shortest region."""
    @property
    def verified(self) -> bool: ...
    @property
    def checked_triples(self) -> int: ...
    @property
    def arcs_certified(self) -> bool: ...
    @property
    def arcs(self) -> Optional[npt.NDArray[np.float64]]:
        """(3, 2) 1-based positions (begin, end) of the certified arcs, or None."""
    @property
    def arc_lengths(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def upper_bound(self) -> Optional[int]: ...
    @property
    def gap(self) -> Optional[int]: ...

class Plan:
    """What plan() returns."""

    @property
    def method(self) -> str: ...
    @property
    def mu(self) -> float: ...
    @property
    def friction_margin(self) -> float:
        """D: the grasps were planned at mu (1 - D)."""
    @property
    def min_quality(self) -> float: ...
    @property
    def cells(self) -> Dict[str, npt.NDArray[np.int32]]:
        """'i', 'j': (M, 2) 1-based runs; 'c': (M,) index C."""
    @property
    def grasps(self) -> List[Grasp]: ...
    @property
    def upper_bound(self) -> Optional[int]: ...
    @property
    def gap(self) -> Optional[int]: ...
    @property
    def boxes(self) -> int: ...
    @property
    def timings(self) -> Dict[str, float]:
        """Seconds: partition, regions, arcs, total."""
    def to_json(self) -> str:
        """The text of `trigrasp plan --json -` (its timings_us line holds this run's times)."""
    def report(self) -> str: ...
    def write_figures(self, dir: Union[str, PathLike[str]]) -> None: ...

class SimulateReport:
    """What simulate() returns."""

    @property
    def held(self) -> bool: ...
    @property
    def agree(self) -> bool: ...
    @property
    def json(self) -> str: ...
    @property
    def data(self) -> Dict[str, Any]: ...
    @property
    def summary(self) -> str: ...
    def per_direction(self, engine: int = 0) -> Columns: ...

class ValidateReport:
    """What validate() returns."""

    @property
    def json(self) -> str: ...
    @property
    def data(self) -> Dict[str, Any]: ...
    @property
    def csv(self) -> str: ...
    @property
    def trials(self) -> Columns:
        """One row per trial, one array per CSV column."""
    @property
    def summary(self) -> str: ...
    @property
    def results(self) -> List[Dict[str, Any]]:
        """Per engine: engine, found, regions and baseline arm counts (held_rate, ci95, ...)."""
    @property
    def agreement(self) -> Optional[Dict[str, Any]]: ...

class JudgeReport:
    """What judge() returns."""

    @property
    def json(self) -> str: ...
    @property
    def data(self) -> Dict[str, Any]: ...
    @property
    def markdown(self) -> str: ...
    @property
    def summary(self) -> str: ...
    @property
    def trials(self) -> Dict[str, Columns]:
        """'random', 'threshold', 'vertex': the labelled trials of each check."""
    @property
    def passed(self) -> Dict[str, bool]: ...

class Experiment:
    """An experiment folder."""

    @property
    def dir(self) -> str: ...
    @property
    def stats(self) -> Dict[str, Any]: ...
    @property
    def meta(self) -> Dict[str, Any]: ...
    @property
    def trials(self) -> Columns:
        """Every column of trials.csv."""
    @property
    def cells(self) -> Columns:
        """Every column of summary.csv, one row per cell."""
    @property
    def analysis(self) -> Dict[str, Any]: ...
    @property
    def thresholds(self) -> Dict[str, Any]: ...
    @property
    def pairwise(self) -> Columns: ...

def engines() -> List[Dict[str, Any]]:
    """The compiled physics engines: name, version, planar_native, polygon_skin."""

def plan(
    obj: Object,
    mu: float,
    method: str = "optimal",
    grasps: int = 3,
    min_quality: Optional[float] = None,
    threads: int = 0,
    budget: int = 2000000,
    cells: int = 8,
    progress: Optional[Progress] = None,
    friction_margin: float = 0.0,
) -> Plan:
    """Certified independent regions of obj at friction mu, as `trigrasp plan`."""

def simulate(
    obj: Object,
    mu: float,
    contacts: Sequence[float],
    engine: EngineArg = "box2d",
    magnitude: float = 0.05,
    directions: int = 26,
    sweep: bool = False,
) -> SimulateReport:
    """One grasp at 1-based boundary positions contacts against every disturbance direction."""

def validate(
    obj: Object,
    mu: float,
    method: str = "optimal",
    min_quality: Optional[float] = None,
    trials: int = 200,
    seed: int = 1,
    magnitude: float = 0.05,
    engine: EngineArg = "box2d",
    threads: int = 0,
    progress: Optional[Progress] = None,
    friction_margin: float = 0.0,
) -> ValidateReport:
    """Plans obj and simulates trials on its certified arcs and the baseline, as `trigrasp validate`."""

def judge(
    objects: Sequence[Object] = ...,
    out: Optional[Union[str, PathLike[str]]] = None,
    seed: int = 1,
    threads: int = 0,
    engine: str = "box2d",
    triples: int = 100,
    threshold_triples: int = 25,
    vertex_triples: int = 40,
    progress: Optional[Progress] = None,
) -> JudgeReport:
    """Checks the physics judge against theory, as `trigrasp judge`."""

def run_experiment(
    spec_path: Union[str, PathLike[str]],
    out: Optional[Union[str, PathLike[str]]] = None,
    shard: Optional[str] = None,
    threads: int = 0,
    restart: bool = False,
    progress: Optional[Progress] = None,
    log: Optional[Callable[[str], None]] = None,
) -> Experiment:
    """Runs a robustness experiment spec, as `trigrasp experiment`."""

def load_experiment(dir: Union[str, PathLike[str]]) -> Experiment:
    """An experiment folder written by run_experiment or `trigrasp experiment`."""
