"""granrheo from Python: scenes, runs, results, sweeps, the mean field and the contact network.

    import granrheo
    scene = granrheo.Scene.load("apps/scenes/quick_tanh.toml")
    scene["drive.inertial_number"] = 0.05
    result = granrheo.run(scene)
    print(result["mu"].mean, result["mu"].error)

Units are SI throughout (lengths of the cell in grain diameters where a scene key ends in _d);
docs/python.md is the guide, docs/scene.md the reference of every scene key.
"""
from collections.abc import Mapping, Sequence
import os as _os

from . import _granrheo
from ._granrheo import InputError, SimulationError, Scene, Result, SteadyValue, Snapshot, Progress, read
from . import meanfield, network

__all__ = ["Scene", "Result", "SteadyValue", "Snapshot", "Progress", "InputError", "SimulationError",
           "run", "read", "sweep", "meanfield", "network"]


def run(scene, progress=None, threads=None, *, output=None, resume=False):
    """Runs a scene as `granrheo run` does and returns its Result.

    scene: a granrheo.Scene or the path of a scene file.
    progress: None (silent) or a callable taking a granrheo.Progress, called every
        run.progress_seconds of wall time; if it raises, the run stops as if interrupted and
        the exception is raised once the interrupted file is written.
    threads: OpenMP threads (None: the scene's `threads`, 0 there meaning all cores).
    output: the result file (None: the scene's output.file, relative to the working directory).
    resume: continue from the checkpoint beside the result file.

    The GIL is released while the run goes on. Ctrl-C stops it after the current step, writes
    STEM.interrupted.h5 and the checkpoint, and raises KeyboardInterrupt, as the CLI does.
    """
    if not isinstance(scene, Scene):
        scene = Scene.load(_os.fspath(scene))
    return _granrheo._run(scene, progress, threads, None if output is None else _os.fspath(output), resume)


class _Snapshots(Sequence):
    """The snapshots of a result, each read from its file only when asked for."""

    def __init__(self, result):
        self._result = result

    def __len__(self):
        return self._result.snapshot_count

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [self._result.snapshot(i) for i in range(*k.indices(len(self)))]
        if k < 0:
            k += len(self)
        if not 0 <= k < len(self):
            raise IndexError(f"snapshot {k} of {len(self)}")
        return self._result.snapshot(k)

    def __repr__(self):
        return f"<{len(self)} snapshots of {self._result.path}>"


Result.snapshots = property(lambda self: _Snapshots(self),
                            doc="The snapshots (a sequence; each is read when indexed).")
Mapping.register(Result)


def _read_index(folder):
    """DIR/index.csv as a pandas DataFrame, or, without pandas, a dict of numpy arrays."""
    path = _os.path.join(folder, "index.csv")
    try:
        import pandas
    except ImportError:
        pandas = None
    if pandas is not None:
        return pandas.read_csv(path, float_precision="round_trip")  # the exact doubles the CSV holds
    import csv
    import numpy
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for c, name in enumerate(header):
        cells = [r[c] if c < len(r) else "" for r in body]
        try:
            columns[name] = numpy.array([float(x) if x != "" else numpy.nan for x in cells])
        except ValueError:
            columns[name] = numpy.array(cells, dtype=object)
    return columns


def sweep(spec, jobs=None, threads=None, out=None, *, retry_failed=False, verbose=False):
    """Runs a sweep as `granrheo sweep` does and returns its index.

    spec: the path of a sweep file (docs/sweep.md), or a dict in the same format; a dict's
        "scene" may be a path (relative to the working directory) or a granrheo.Scene.
    jobs: points at once (None: all cores); threads: OpenMP threads per point (None: cores/jobs).
    out: the output folder (needed for a dict without "output").
    retry_failed: rerun the points that failed before. verbose: print the sweep's lines.

    Every point is a `granrheo run` process of the build's executable: finished points are
    kept, so calling again resumes; failed points are recorded in the index (column status).
    Returns DIR/index.csv as a pandas DataFrame when pandas is installed (Debian
    python3-pandas), else as a dict of numpy arrays.
    """
    if not isinstance(spec, dict):
        spec = _os.fspath(spec)
    folder = _granrheo._sweep(spec, jobs or 0, threads or 0, "" if out is None else _os.fspath(out),
                              retry_failed, verbose)
    return _read_index(folder)
