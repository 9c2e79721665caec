"""Type stubs of granrheo.network."""
from os import PathLike
from typing import Any

def analyse(run: Any | str | PathLike[str], snapshot: str | int = "all", *, rattler_threshold: int = 2,
            law: str | None = None, mu1: float = 0.2, mu2: float = 0.7, critical_force_pd2: float = 1.0,
            transition_width_ratio: float = 0.1) -> dict[str, Any]:
    """The network observables of a run with contact snapshots (values, histograms, friction, normal_forces [N])."""
