#!/usr/bin/env python3
"""What the Python call costs: a tiny run (the Python tests' smoke cell, strain 0.2) from
granrheo.run against the same scene by the CLI (`granrheo run --quiet`), interleaved, medians.

    PYTHONPATH=build/python /usr/bin/python3 apps/bench/python_overhead.py [--repeats 7]

Prints per repetition the wall time of each call as the caller sees it, and the run's own
wall_seconds (its record), then the medians and the difference."""
import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
t0 = time.perf_counter()
import granrheo  # noqa: E402
IMPORT_SECONDS = time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--exe", default=os.environ.get("GRANRHEO_EXECUTABLE", str(ROOT / "build" / "bin" / "granrheo")))
    a = ap.parse_args()
    tmp = pathlib.Path(tempfile.mkdtemp())
    scene = granrheo.Scene.load(str(ROOT / "tests" / "python" / "smoke.toml"))
    scene["run.transient_strain"] = 0.05
    scene["run.strain"] = 0.2
    scene["run.sample_strain"] = 0.005
    scene["output.snapshot_strain"] = 0.0
    scene["threads"] = a.threads
    path = tmp / "tiny.toml"
    path.write_text(scene.to_toml())
    rows = []
    for k in range(a.repeats):
        t = time.perf_counter()
        r = granrheo.run(scene, output=str(tmp / "py.h5"))
        py_wall = time.perf_counter() - t
        t = time.perf_counter()
        subprocess.run([a.exe, "run", str(path), "--quiet", "--set", f"output.file=\"{tmp / 'cli.h5'}\""], check=True,
                       stdout=subprocess.DEVNULL)
        cli_wall = time.perf_counter() - t
        cli = granrheo.read(str(tmp / "cli.h5"))
        rows.append((py_wall, r.cost["wall_seconds"], cli_wall, cli.cost["wall_seconds"]))
        print(f"{k}: python {py_wall:.4f} s (run {r.cost['wall_seconds']:.4f} s)  cli {cli_wall:.4f} s "
              f"(run {cli.cost['wall_seconds']:.4f} s)  mu equal: {r['mu'].mean == cli['mu'].mean}")
    med = [statistics.median(c) for c in zip(*rows)]
    print(f"import granrheo: {IMPORT_SECONDS:.3f} s (once)")
    print(f"median wall as the caller sees it: python {med[0]:.4f} s, cli {med[2]:.4f} s; ratio {med[0] / med[2]:.3f}")
    print(f"median outside the run itself: python {med[0] - med[1]:.4f} s, cli {med[2] - med[3]:.4f} s")
    print(f"overhead: python_minus_cli_s={med[0] - med[2]:.4f} python_outside_run_s={med[0] - med[1]:.4f} "
          f"cli_outside_run_s={med[2] - med[3]:.4f}")


if __name__ == "__main__":
    sys.exit(main())
