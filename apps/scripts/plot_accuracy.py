#!/usr/bin/env python3
"""Plots the fronts of `granrheo accuracy` (docs/accuracy.md): for mu, phi and
P/(rho d^2 gdot^2), the relative error of each run against CPU seconds. Filled markers: the
systematic error |x - x_ref|/|x_ref| with its 1-sigma bar (a resolved difference, > 2 sigma);
open triangles: the 95% upper bound where the difference is not resolved; crosses: the run's
own statistical error; the line: the Pareto front of the total error. With a binary-collision
CSV (dt knob), a fourth panel shows the errors of e and t_c against the steps per collision.
The findings of the run (ACCURACY.txt beside the CSV) are written under the title.
Usage: plot_accuracy.py ACCURACY.csv OUT.png KNOB [COLLISIONS.csv]"""
import csv
import math
import os
import sys

import granrheo_env  # beside this script

granrheo_env.require("matplotlib", "numpy")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover
    sys.exit(f"plot_accuracy.py: {e.name} missing: apt-get install python3-matplotlib")

OBSERVABLES = [("mu", r"$\mu$"), ("volume_fraction", r"$\phi$"), ("pressure_rescaled", r"$P/(\rho d^2\dot\gamma^2)$")]


def read_csv(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(lines))


def label(row, knob):
    if row["rigid"] == "1":
        return "rigid"
    v = float(row["value"])
    return f"{v:g}"


def pareto(cost, err):
    order = sorted(range(len(cost)), key=lambda k: (cost[k], err[k]))
    front, best = [], math.inf
    for k in order:
        if err[k] < best:
            front.append(k)
            best = err[k]
    return front


def main(argv):
    if len(argv) not in (4, 5):
        sys.exit("usage: plot_accuracy.py ACCURACY.csv OUT.png KNOB [COLLISIONS.csv]")
    rows = read_csv(argv[1])
    knob = argv[3]
    if not rows:
        sys.exit(f"plot_accuracy.py: {argv[1]} has no rows")
    notes = []
    txt = os.path.splitext(argv[1])[0] + ".txt"
    if os.path.exists(txt):
        with open(txt) as f:
            lines = f.read().splitlines()
        notes = lines[:1] + [line.strip() for line in lines[1:] if line.strip()]
    panels = len(OBSERVABLES) + (1 if len(argv) == 5 else 0)
    fig, axes = plt.subplots(1, panels, figsize=(4.6 * panels, 4.6))
    cpu = [float(r["cpu_seconds"]) for r in rows]
    for ax, (name, tex) in zip(axes, OBSERVABLES):
        sys_err = [abs(float(r[name + "_systematic"])) for r in rows]
        sys_sig = [float(r[name + "_systematic_error"]) for r in rows]
        stat = [float(r[name + "_statistical"]) for r in rows]
        upper = [float(r[name + "_upper"]) for r in rows]
        total = []
        for k, r in enumerate(rows):
            ref = r["reference"] == "1"
            if knob == "strain":
                total.append(stat[k])
                continue
            total.append(math.hypot(upper[k], stat[k]))
            if ref:
                ax.plot(cpu[k], stat[k], "*", ms=12, color="k", label="reference (its statistical error)")
                continue
            if sys_err[k] > 2 * sys_sig[k]:
                ax.errorbar(cpu[k], sys_err[k], yerr=sys_sig[k], fmt="o", color="C0", capsize=3,
                            label="systematic (resolved, 1$\\sigma$)" if "sysr" not in ax.__dict__ else None)
                ax.__dict__["sysr"] = True
            else:
                ax.plot(cpu[k], upper[k], "v", mfc="none", color="C0",
                        label="systematic: 95% bound (not resolved)" if "sysu" not in ax.__dict__ else None)
                ax.__dict__["sysu"] = True
            ax.annotate(label(r, knob), (cpu[k], max(upper[k], 1e-6)), textcoords="offset points", xytext=(4, 4),
                        fontsize=7)
        ax.plot(cpu, stat, "x", color="C3", label="statistical (the run's own)")
        if knob == "strain":
            for k, r in enumerate(rows):
                ax.annotate(label(r, knob), (cpu[k], stat[k]), textcoords="offset points", xytext=(4, 4), fontsize=7)
            dev = [abs(float(r[name + "_systematic"])) for r in rows if r["reference"] != "1"]
            dcpu = [cpu[k] for k, r in enumerate(rows) if r["reference"] != "1"]
            ax.plot(dcpu, dev, "o", mfc="none", color="C0", label="|mean - mean of the longest|")
        front = pareto(cpu, total)
        ax.plot([cpu[k] for k in front], [total[k] for k in front], "-", color="0.5", lw=1, zorder=0,
                label="Pareto front (total error)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("CPU seconds")
        ax.set_ylabel("relative error of " + tex)
        ax.set_title(tex)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    if len(argv) == 5:
        c = read_csv(argv[4])
        ax = axes[-1]
        steps = [float(r["steps_in_contact"]) for r in c]
        for key, name, m in (("restitution_error", "restitution e", "o"), ("contact_time_error", "contact time $t_c$", "s")):
            ax.plot(steps, [abs(float(r[key])) for r in c], m + "-", label=name)
        for r, s in zip(c, steps):
            ax.annotate(f"{float(r['dt_fraction']):g}", (s, abs(float(r["restitution_error"])) or 1e-12),
                        textcoords="offset points", xytext=(4, 4), fontsize=7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("steps per collision (cost)")
        ax.set_ylabel("relative error against dt = t_R/1000")
        ax.set_title("binary collision (labels: dt/t_R)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    title = f"granrheo accuracy --knob {knob}"
    if notes:
        title += ": " + notes[0]
    fig.suptitle(title, fontsize=10)
    if len(notes) > 1:
        fig.text(0.01, 0.01, "\n".join(n[:190] for n in notes[1:]), fontsize=7, va="bottom", family="monospace")
    fig.tight_layout(rect=(0, 0.04 + 0.028 * max(0, len(notes) - 1), 1, 0.95))
    fig.savefig(argv[2], dpi=110)


if __name__ == "__main__":
    main(sys.argv)
