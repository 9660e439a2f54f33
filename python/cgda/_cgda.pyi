"""Type stubs of the extension module ``cgda._cgda`` (see ``cgda``)."""

from os import PathLike
from typing import Any, Optional, Sequence, TypedDict, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]
StrPath = Union[str, "PathLike[str]"]

ENGINES: list[str]
"""The search engines, the default first: incremental, naive, pilot, beam."""
DEFAULT_ENGINE: str
EXPORT_FORMATS: list[str]
"""The export formats (`cgda export --to`): ros2-yaml, ros2-json, csv, mcap, ros2-bag, yarp."""
SEARCH_DEFAULTS: dict[str, Any]
"""The engine options' defaults: max_nodes, prune, candidates, width."""

class CgdaError(Exception):
    """An error of the cgda library; ``str(e)`` is the library's message."""

class Series(TypedDict):
    """A time series, as the CLI's CSV files: ``t`` then named columns."""

    names: list[str]
    t: Array  # (n,), seconds
    values: Array  # (n, len(names))

SeriesLike = Union[Series, ArrayLike]
"""A ``Series`` dict, or an (n × (1 + w)) array whose first column is t."""

class Robot:
    """A serial chain (base → tip, tool point in the tip frame)."""

    @staticmethod
    def teo() -> Robot: ...
    @staticmethod
    def preset(
        name: str,
        base: Optional[str] = None,
        tip: Optional[str] = None,
        tool: Optional[tuple[float, float, float]] = None,
    ) -> Robot: ...
    @staticmethod
    def from_urdf(
        path: StrPath,
        base: Optional[str] = None,
        tip: Optional[str] = None,
        tool: Optional[tuple[float, float, float]] = None,
    ) -> Robot: ...
    @property
    def name(self) -> str: ...
    @property
    def base(self) -> str: ...
    @property
    def tip(self) -> str: ...
    @property
    def tool(self) -> tuple[float, float, float]: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def limits(self) -> Array:
        """(joints × 2): lower, upper, rad (m)."""
    @property
    def velocity_limits(self) -> Array:
        """(joints,): rad/s (m/s), inf for none."""
    def fk(self, q: ArrayLike) -> tuple[Array, Array]:
        """(n × joints) → (n × 3 positions m, n × 4 quaternions qx,qy,qz,qw)."""
    def ik(
        self,
        target: Sequence[float],
        seed: Optional[ArrayLike] = None,
        free: Optional[Sequence[bool]] = None,
        damping: float = 0.02,
        iterations: int = 200,
        starts: int = 8,
        tolerance: float = 1e-5,
    ) -> tuple[Array, float]:
        """→ (q, distance to the target in metres)."""

class Library:
    """A library of relative motor primitives (``library.json``)."""

    @staticmethod
    def load(path: StrPath) -> Library: ...
    @staticmethod
    def from_json(value: Union[str, dict[str, Any]]) -> Library: ...
    def to_json(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def save(self, path: StrPath) -> None: ...
    @property
    def tau_s(self) -> float: ...
    @property
    def rate_hz(self) -> float: ...
    @property
    def joints(self) -> list[str]: ...
    @property
    def xi_rad(self) -> float: ...
    def primitive(self, id: int) -> Array:
        """(samples × joints) offsets, rad; the first row is zero."""
    def __len__(self) -> int: ...

class Generalization(Series):
    """``generalize``'s result: the sampled trajectory and its nodes."""

    node_times: Array  # (N,), seconds
    averages: Array  # (N, w)
    node_samples: list[int]
    weights: Array  # (N, w), the linear RBF's
    duration_s: float
    interval_s: float
    intervals: int
    file: dict[str, Any]  # the sidecar JSON of `cgda generalize`

class Demonstrations(TypedDict):
    names: list[str]
    repetitions: list[Array]  # each (n × (1 + w)), t first

class ExecutionResult(TypedDict):
    joints: Series
    features: Series
    path: Array  # (n × 3) tool points, m

class TimedTrajectory(TypedDict):
    names: list[str]
    t: Array
    positions: Array  # (n × joints), rad
    velocities: Array  # rad/s
    accelerations: Array  # rad/s²
    joints: Series  # what `cgda retime -o` writes
    features: Series
    summary: dict[str, Any]  # the solution's `timing`
    arrivals: Array  # per point, seconds

def generalize(
    demos: Sequence[SeriesLike],
    interval: float,
    names: Optional[Sequence[str]] = None,
    samples: int = 200,
) -> Generalization: ...
def demonstrations(
    task: str, seed: Optional[int] = None, repetitions: Optional[int] = None
) -> Demonstrations: ...
def simulate_guided(
    task: str = "teo-paint", seed: Optional[int] = None, duration: Optional[float] = None
) -> Series: ...
def primitives(
    guided: SeriesLike,
    tau: float,
    count: Optional[int] = None,
    xi: Optional[float] = None,
    robot: Optional[Robot] = None,
    names: Optional[Sequence[str]] = None,
    degrees: bool = False,
    rate: Optional[float] = None,
    allow_out_of_limits: bool = False,
    reversible: bool = False,
    hold: bool = False,
) -> Library: ...
def execute(
    library: Library,
    sequence: Sequence[int],
    scene: Optional[str] = None,
    task: Optional[str] = None,
) -> ExecutionResult: ...
def search(
    library: Library,
    reference: Union[SeriesLike, StrPath],
    task: Optional[str] = None,
    scene: Optional[str] = None,
    engine: str = "incremental",
    epsilon: Optional[float] = None,
    depth: Optional[int] = None,
    points: Optional[int] = None,
    snap: Optional[bool] = None,
    names: Optional[Sequence[str]] = None,
    threads: Optional[int] = None,
    max_nodes: int = 50_000_000,
    time_limit: Optional[float] = None,
    prune: bool = True,
    candidates: int = 10,
    width: int = 8,
    corridor: Optional[float] = None,
    timing: Optional[bool] = None,
    late_tolerance: Optional[float] = None,
    time_budget: Optional[bool] = None,
    rate: Optional[float] = None,
    acceleration: Optional[float] = None,
    velocity: Optional[float] = None,
    output: Optional[StrPath] = None,
) -> dict[str, Any]:
    """The solution, as the dict `cgda search -o solution.json` writes."""
def export(
    solution: Union[dict[str, Any], str],
    library: Optional[Library] = None,
    to: str = "csv",
    output: Optional[StrPath] = None,
    task: Optional[str] = None,
    scene: Optional[str] = None,
    rate: Optional[float] = None,
    acceleration: Optional[float] = None,
    velocity: Optional[float] = None,
    message: str = "goal",
    every: int = 1,
    frame_id: Optional[str] = None,
    goal_tolerance: float = 1.0,
    goal_time_tolerance: float = 0.5,
    port: str = "/teo/rightArm/state:o",
) -> Union[bytes, dict[str, bytes]]:
    """The file `cgda export --to TO -o` writes (a folder format: each
    file's name and bytes)."""
def replay(
    solution: Union[dict[str, Any], str],
    library: Optional[Library] = None,
    task: Optional[str] = None,
    scene: Optional[str] = None,
    fps: float = 25.0,
    title: Optional[str] = None,
    rate: Optional[float] = None,
    acceleration: Optional[float] = None,
    velocity: Optional[float] = None,
    output: Optional[StrPath] = None,
) -> str:
    """The replay page's HTML, as `cgda replay -o` writes it."""
def retime(
    solution: Union[dict[str, Any], str],
    library: Library,
    task: Optional[str] = None,
    scene: Optional[str] = None,
    rate: Optional[float] = None,
    acceleration: Optional[float] = None,
    velocity: Optional[float] = None,
) -> TimedTrajectory: ...
class RecognitionScore(TypedDict):
    action: str
    features: list[str]
    distance: float
    score: float

class Recognition(TypedDict):
    best: str
    scores: list[RecognitionScore]
    skipped: list[dict[str, Any]]
    scales: list[dict[str, Any]]

def recognize(
    query: SeriesLike,
    actions: dict[str, SeriesLike],
    names: Optional[Sequence[str]] = None,
    samples: int = 200,
    window: Optional[float] = None,
    scaling: str = "unit",
) -> Recognition:
    """Scores `query` against every action whose columns it has (DTW over
    rescaled time, features on comparable scales); lowest score best."""
def leave_one_out(
    sets: dict[str, Sequence[SeriesLike]],
    interval: float = 1.0,
    names: Optional[Sequence[str]] = None,
    samples: int = 200,
    window: Optional[float] = None,
    scaling: str = "unit",
) -> dict[str, Any]:
    """Each repetition left out, its action generalized without it, and
    recognized: the confusion matrix and every trial."""
