"""Type stubs of granrheo (units in the docstrings: SI, cell lengths in grain diameters d)."""
from collections.abc import Callable, Iterator, Mapping, Sequence
from os import PathLike
from typing import Any, overload

import numpy
import numpy.typing as npt

from . import meanfield as meanfield
from . import network as network

class InputError(ValueError):
    """A bad scene key, option or file; the message names the key, the value and what is allowed."""
    key: str | None
    value: str | None
    allowed: str | None

class SimulationError(RuntimeError):
    """A numerical limit was exceeded during a run (overlap, unstable servo, a grain escaping)."""

class Scene:
    """A shear-cell scene (docs/scene.md), validated as the CLI validates it at every change."""
    @staticmethod
    def load(path: str) -> Scene: ...
    @staticmethod
    def from_toml(text: str, source: str = "<string>") -> Scene: ...
    def __getitem__(self, key: str) -> Any:
        """The value at a dotted key, e.g. scene["friction.mu"] (a table as a dict); KeyError if unset."""
    def __setitem__(self, key: str, value: bool | int | float | str | dict[str, Any] | list[Any]) -> None:
        """Sets a dotted key (a dict replaces the whole table); InputError if the CLI would refuse it."""
    def __contains__(self, key: str) -> bool: ...
    def unset(self, key: str) -> None: ...
    def to_toml(self) -> str: ...
    def copy(self) -> Scene: ...
    @property
    def source(self) -> str: ...
    @property
    def overrides(self) -> list[str]: ...

class SteadyValue:
    """A steady-state mean with its block-averaged standard error, in `unit`."""
    name: str
    mean: float
    error: float
    unit: str
    def __float__(self) -> float: ...

class Snapshot:
    """The grains at one time (SI units, one row per grain)."""
    time: float                         # [s]
    strain: float                       # [-]
    @property
    def position(self) -> npt.NDArray[numpy.float64]: ...          # [m] N x 3
    @property
    def velocity(self) -> npt.NDArray[numpy.float64]: ...          # [m/s] N x 3
    @property
    def angular_velocity(self) -> npt.NDArray[numpy.float64]: ...  # [rad/s] N x 3 (final state only)
    @property
    def radius(self) -> npt.NDArray[numpy.float64]: ...            # [m] N
    @property
    def id(self) -> npt.NDArray[numpy.uint32]: ...
    @property
    def body(self) -> npt.NDArray[numpy.uint8]: ...                # 0 free, 1 bottom plate, 2 top plate
    @property
    def contacts(self) -> dict[str, npt.NDArray[Any]] | None: ...  # i, j, normal_force [N], ..., branch [m] M x 3
    def __len__(self) -> int: ...

class Progress:
    stage: str              # "compression" | "shear"
    strain: float           # [-]
    target_strain: float    # [-]
    wall_seconds: float     # [s]
    eta_seconds: float      # [s]
    pressure: float         # [Pa]
    mu: float               # [-]
    volume_fraction: float  # [-]
    inertial_number: float  # [-]

class Result(Mapping[str, SteadyValue]):
    """One run: its steady values by name (mu, volume_fraction, inertial_number, pressure [Pa], ...)."""
    def __getitem__(self, name: str) -> SteadyValue: ...
    def __iter__(self) -> Iterator[str]: ...
    def __len__(self) -> int: ...
    def keys(self) -> list[str]: ...  # type: ignore[override]
    def values(self) -> list[SteadyValue]: ...  # type: ignore[override]
    def items(self) -> list[tuple[str, SteadyValue]]: ...  # type: ignore[override]
    def get(self, name: str, default: Any = None) -> SteadyValue | Any: ...
    @property
    def series(self) -> dict[str, npt.NDArray[numpy.float64]]: ...  # one row per sample
    @property
    def series_units(self) -> dict[str, str]: ...
    @property
    def profile(self) -> dict[str, npt.NDArray[numpy.float64]]: ...  # z [m], velocity_x [m/s], volume_fraction [-]
    @property
    def final_state(self) -> Snapshot | None: ...
    @property
    def final_top_plane(self) -> float: ...  # [m]
    @property
    def scene(self) -> Scene: ...
    @property
    def attributes(self) -> dict[str, float | str]: ...
    @property
    def cost(self) -> dict[str, float]: ...  # wall_seconds, cpu_seconds, steps, particle_steps_per_second
    @property
    def status(self) -> str: ...  # "complete" | "interrupted"
    @property
    def snapshots(self) -> Sequence[Snapshot]: ...  # read from the file when indexed
    @property
    def snapshot_count(self) -> int: ...
    def snapshot(self, k: int) -> Snapshot: ...
    path: str
    stop_reason: str
    warnings: list[str]
    code_version: str
    seed: int

def run(scene: Scene | str | PathLike[str], progress: Callable[[Progress], object] | None = None,
        threads: int | None = None, *, output: str | PathLike[str] | None = None, resume: bool = False) -> Result:
    """Runs a scene as `granrheo run` does (the GIL released; Ctrl-C writes the interrupted file
    and raises KeyboardInterrupt)."""

def read(path: str) -> Result:
    """The Result of any run file."""

def sweep(spec: str | PathLike[str] | dict[str, Any], jobs: int | None = None, threads: int | None = None,
          out: str | PathLike[str] | None = None, *, retry_failed: bool = False,
          verbose: bool = False) -> Any:
    """Runs a sweep as `granrheo sweep` does; its index as a pandas DataFrame (or a dict of numpy arrays)."""
