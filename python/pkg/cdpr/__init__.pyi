"""Type stubs of cdpr (the native module cdpr._cdpr and cdpr._support)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
#: A design file: a dict (its JSON's structure), the JSON text, a path, or a Design.
Model = Union["Design", Mapping[str, Any], str, "os.PathLike[str]"]
#: A candidate of explore/merge: {"index": int, "transmission": [[0/1]], "global": {...}}.
Candidate = Dict[str, Any]

class DesignError(ValueError):
    """A design, pose or argument the core cannot use; str(e) is the command's message."""

    message: str
    field: Optional[str]
    cable: Optional[int]
    actuator: Optional[int]
    def __init__(
        self,
        message: str,
        field: Optional[str] = ...,
        cable: Optional[int] = ...,
        actuator: Optional[int] = ...,
    ) -> None: ...

class Design:
    """A validated design file (see help(cdpr.Design))."""

    def __init__(self, model: Model) -> None: ...
    @staticmethod
    def from_link(link: str) -> Design: ...
    @staticmethod
    def from_caspr(
        bodies: Union[str, "os.PathLike[str]"],
        cables: Union[str, "os.PathLike[str]"],
        trajectories: Optional[Union[str, "os.PathLike[str]"]] = None,
        cable_set: Optional[str] = None,
        trajectory: Optional[str] = None,
    ) -> Design: ...
    def to_json(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def link(self, url: str = "") -> str: ...
    def evaluate(
        self,
        nx: Optional[int] = None,
        ny: Optional[int] = None,
        over: str = "wcw",
        maps: bool = True,
    ) -> Evaluation: ...
    def pose(self, x: float, y: float, phi: Optional[float] = None) -> Pose: ...
    def motion(self, dt: Optional[float] = None) -> Motion: ...
    def synthesise(
        self,
        seed: Optional[int] = None,
        evaluations: Optional[int] = None,
        threads: Optional[int] = None,
        top: Optional[int] = None,
    ) -> Synthesis: ...
    @property
    def name(self) -> str: ...
    @property
    def platform(self) -> str: ...
    @property
    def cables(self) -> int: ...
    @property
    def actuators(self) -> int: ...
    @property
    def transmission(self) -> List[List[int]]: ...

class Evaluation:
    """Global indices and maps over the grid (see help(cdpr.Evaluation))."""

    name: str
    platform: str
    poses: int
    grid: Dict[str, Any]
    global_: Dict[str, Any]
    maps: Dict[str, FloatArray]
    x: FloatArray
    y: FloatArray
    characteristic_length: Optional[float]
    note: Optional[str]
    # the maps, also as attributes ((ny, nx) float64; present as in `cdpr eval --maps`)
    dexterity: FloatArray
    stiffness_index: FloatArray
    stiffness_magnitude: FloatArray
    wrench_closure: FloatArray
    wrench_feasible: FloatArray
    capacity_margin: FloatArray
    interference_free: FloatArray
    orientation_fraction: FloatArray
    orientation_fraction_wrench_feasible: FloatArray
    def __getattr__(self, name: str) -> FloatArray: ...

class Pose:
    """Matrices, indices and forces at one pose (see help(cdpr.Pose))."""

    name: str
    platform: str
    x: float
    y: float
    phi: Optional[float]
    A: FloatArray
    J: FloatArray
    K: FloatArray
    lengths: FloatArray
    unit_vectors: FloatArray
    total_lengths: FloatArray
    indices: Dict[str, Any]
    forces: Optional[Dict[str, Any]]
    interference: List[Tuple[int, int]]
    platform_crossing: List[int]
    characteristic_length: Optional[float]
    note: Optional[str]

class Motion:
    """A trajectory's samples, one row a sample (see help(cdpr.Motion)); = `cdpr motion`."""

    name: str
    platform: str
    t: FloatArray  # (n,)
    pose: FloatArray  # (n, dof): dof 2 (point) or 3 (rigid)
    velocity: FloatArray  # (n, dof)
    acceleration: FloatArray  # (n, dof)
    lengths: FloatArray  # (n, k)
    actuator_lengths: FloatArray  # (n, m)
    actuator_speeds: FloatArray  # (n, m)
    tensions: FloatArray  # (n, m), NaN rows where none hold the wrench
    tension_margin: FloatArray  # (n,), NaN where undefined
    capacity_margin: FloatArray  # (n,), NaN where undefined
    wrench_feasible: Optional[BoolArray]  # (n,); None without a forces section
    wrench_closure: BoolArray  # (n,)
    infeasible_samples: BoolArray  # (n,)
    interference: List[List[Tuple[int, int]]]
    platform_crossing: List[List[int]]
    summary: Dict[str, Any]
    infeasible: List[List[float]]  # [t0, t1] intervals
    def __len__(self) -> int: ...

class Synthesis:
    """The design found for a synthesis section (see help(cdpr.Synthesis)); = `cdpr synth`."""

    design: Design
    objective: float
    certificate: Dict[str, Any]
    evaluations: int
    candidates: int
    pruned: int
    top: List[Dict[str, Any]]
    pareto: Optional[List[Dict[str, Any]]]
    seconds: float

def preset(name: str) -> Design: ...
def presets() -> List[Dict[str, Any]]: ...
def candidates(design: Model, actuators: int, allow_unused: bool = False) -> int: ...
def explore(
    design: Model,
    actuators: int,
    *,
    shard: Optional[Tuple[int, int]] = None,
    rank: Optional[str] = None,
    top: Optional[int] = 20,
    min: Optional[Mapping[str, float]] = None,
    pareto: Union[None, str, Tuple[str, str]] = None,
    distinct: bool = False,
    allow_unused: bool = False,
    nx: Optional[int] = None,
    ny: Optional[int] = None,
    over: str = "wcw",
    threads: Optional[int] = None,
    max_candidates: int = 10_000_000,
) -> List[Candidate]: ...
def merge(
    parts: Sequence[Union[Sequence[Candidate], str, "os.PathLike[str]"]],
    *,
    rank: Optional[str] = None,
    top: Optional[int] = 20,
    min: Optional[Mapping[str, float]] = None,
    pareto: Union[None, str, Tuple[str, str]] = None,
    distinct: Optional[Model] = None,
) -> List[Candidate]: ...
