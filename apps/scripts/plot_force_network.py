#!/usr/bin/env python3
"""Plots the output of `granrheo network` (an HDF5 file, docs/network.md):
  (a) P(Fn) of every run, rescaled as F0 P(Fn) against Fn/F0 (seed paper Fig. 5a), log scale;
  (b) <Fn>/(P d^2) against I over the runs with Eq. (8), F0/(P d^2) = 1.2 + 23 I^2 (Fig. 5b).
Usage: plot_force_network.py NETWORK.h5 OUT.png
Needs Debian's python3-h5py and python3-matplotlib."""
import sys

import granrheo_env  # beside this script

granrheo_env.require("h5py", "matplotlib", "numpy")
try:
    import h5py
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # pragma: no cover
    sys.exit(f"plot_force_network.py: {e.name} missing: apt-get install python3-h5py python3-matplotlib")


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: plot_force_network.py NETWORK.h5 OUT.png")
    try:
        f = h5py.File(argv[1], "r")
    except OSError as e:
        sys.exit(f"plot_force_network.py: cannot open {argv[1]}: {e}")
    fmt = f.attrs.get("format", b"")
    if (fmt.decode("utf-8") if isinstance(fmt, bytes) else str(fmt)) != "granrheo-network":  # fixed-length: bytes
        sys.exit(f"plot_force_network.py: {argv[1]} is not a granrheo network file")
    runs = [f["runs"][k] for k in sorted(f["runs"])]
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(10, 4.2))
    inertial, mean_force, mean_error = [], [], []
    for run in runs:
        v = run["values"]
        f0 = v["f0"][0]
        h = run["force_linear"]
        x, y, e = h["center"][:] / f0, h["density"][:] * f0, h["error"][:] * f0
        keep = y > 0
        label = f"I = {run.attrs['inertial_number']:.3g}"
        ax_a.errorbar(x[keep], y[keep], yerr=e[keep], fmt="o", ms=3, label=label)
        inertial.append(run.attrs["inertial_number"])
        mean_force.append(v["mean_force_pd2"][0])
        mean_error.append(v["mean_force_pd2"][1])
    xs = np.linspace(0, 8, 100)
    ax_a.plot(xs, np.exp(-xs), "k--", label="exp(-F/F0)")
    ax_a.set_yscale("log")
    ax_a.set_xlabel("Fn / F0")
    ax_a.set_ylabel("F0 P(Fn)")
    ax_a.set_title("(a) normal force distribution")
    ax_a.legend(fontsize=8)
    order = np.argsort(inertial)
    ax_b.errorbar(np.array(inertial)[order], np.array(mean_force)[order],
                  yerr=np.array(mean_error)[order], fmt="s", label="measured <Fn>/(P d^2)")
    grid = np.linspace(0, max(inertial) * 1.2 if inertial else 0.5, 100)
    ax_b.plot(grid, 1.2 + 23 * grid**2, "k-", label="Eq. (8): 1.2 + 23 I^2")
    ax_b.set_xlabel("I")
    ax_b.set_ylabel("<Fn> / (P d^2)")
    ax_b.set_title("(b) mean normal force")
    ax_b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)


if __name__ == "__main__":
    main(sys.argv)
