#!/usr/bin/env python3
"""Volume-imposed pressures of several engines compared at one bulk volume fraction.

usage: pressure_at_common_phi.py [--blocks N] LABEL:RUN.h5 [LABEL:RUN.h5 ...]

At an imposed global phi the bulk phi of a run differs from seed to seed and from engine to
engine by ~0.001-0.004 (the layers at the plates take more or less of the volume), and the
Bagnold pressure P/(rho_p d^2 gamma_dot^2) is steep in phi (d ln P / d phi ~ 50-80 near 0.55):
a 0.001 difference in bulk phi is 5-8% in P. So each run's steady part is cut into N blocks
(default 8); each block gives P* = P_bulk / (rho_p d^2 <gamma_dot>^2) and its mean bulk phi,
and ln P* = a_label + b (phi - phi0) is fitted by least squares over all blocks of all runs:
one slope b for all, one intercept per label (runs with the same label are realisations of
the same engine and settings, e.g. other seeds). Prints each run, the slope, each label's
P*(phi0) with its error (from the residual scatter) and each label's ratio to the first.

Exit status 1 with a message when a file is not a granrheo run file or lacks the series.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granrheo_env  # beside this script: re-run with a Python that has h5py and numpy

granrheo_env.require("h5py", "numpy")
import h5py  # noqa: E402
import numpy as np  # noqa: E402


def blocks_of(path, nblocks):
    """(P*, phi) of each block of the run's steady part, and the run's own summary."""
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        sys.exit(f"pressure_at_common_phi.py: cannot open '{path}': {e}")
    for name in ("results/pressure_rescaled", "results/pressure_bulk", "results/shear_rate",
                 "results/transient_strain", "series/pressure_bulk", "series/shear_rate",
                 "series/volume_fraction", "series/strain"):
        if name not in f:
            sys.exit(f"pressure_at_common_phi.py: '{path}' has no '{name}' (not a volume-imposed granrheo run file?)")
    r, s = f["results"], f["series"]
    # rho_p d^2 from the run's own rescaling: P* = P_bulk / (rho_p d^2 gamma_dot^2).
    scale = r["pressure_rescaled"][0] / (r["pressure_bulk"][0] / r["shear_rate"][0] ** 2)
    steady = s["strain"][()] >= r["transient_strain"][0]
    p, g, phi = (s[k][()][steady] for k in ("pressure_bulk", "shear_rate", "volume_fraction"))
    n = len(p) // nblocks
    if n < 2:
        sys.exit(f"pressure_at_common_phi.py: '{path}' has {len(p)} steady samples, too few for {nblocks} blocks")
    out = [(scale * p[b * n:(b + 1) * n].mean() / g[b * n:(b + 1) * n].mean() ** 2, phi[b * n:(b + 1) * n].mean())
           for b in range(nblocks)]
    summary = (r["pressure_rescaled"][0], r["pressure_rescaled"][1], r["volume_fraction"][0], r["mu"][0])
    return out, summary


def main(argv):
    nblocks = 8
    if len(argv) >= 2 and argv[0] == "--blocks":
        try:
            nblocks = int(argv[1])
        except ValueError:
            sys.exit(f"pressure_at_common_phi.py: --blocks '{argv[1]}' is not an integer (allowed: 2 to 100)")
        if not 2 <= nblocks <= 100:
            sys.exit(f"pressure_at_common_phi.py: --blocks {nblocks} is out of range (allowed: 2 to 100)")
        argv = argv[2:]
    if not argv or any(":" not in a for a in argv):
        sys.exit(__doc__.split("\n\n")[1])
    rows, labels = [], []
    for arg in argv:
        label, path = arg.split(":", 1)
        if label not in labels:
            labels.append(label)
        blocks, (pm, pe, phi, mu) = blocks_of(path, nblocks)
        print(f"{label:10s} {path}: P* {pm:.2f} +- {pe:.2f}, bulk phi {phi:.4f}, mu {mu:.4f}")
        rows += [(label, ps, ph) for ps, ph in blocks]
    phi0 = float(np.mean([x[2] for x in rows]))
    a = np.array([[1.0 if x[0] == lab else 0.0 for lab in labels] + [x[2] - phi0] for x in rows])
    y = np.log([x[1] for x in rows])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    dof = len(y) - len(coef)
    if dof < 1:
        sys.exit("pressure_at_common_phi.py: too few blocks for the fit")
    resid = y - a @ coef
    cov = (resid @ resid / dof) * np.linalg.inv(a.T @ a)
    print(f"common slope d ln P*/d phi = {coef[-1]:.1f} +- {np.sqrt(cov[-1, -1]):.1f} over {len(y)} blocks; phi0 = {phi0:.4f}")
    for k, lab in enumerate(labels):
        v = np.exp(coef[k])
        print(f"  {lab}: P*(phi0) = {v:.2f} +- {v * np.sqrt(cov[k, k]):.2f}")
    for k in range(1, len(labels)):
        d = coef[k] - coef[0]
        e = np.sqrt(cov[k, k] + cov[0, 0] - 2 * cov[0, k])
        print(f"  {labels[k]} / {labels[0]} = {np.exp(d):.3f} +- {np.exp(d) * e:.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
