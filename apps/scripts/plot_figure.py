#!/usr/bin/env python3
"""Renders a figure written by `granrheo figure` (FIG.h5, apps/figures/figure_data.hpp) as
PNG and PDF: panels with their axes and scales, points with error bars (coloured by a value
where the series has one), lines, snapshots of spheres, and the figure's question on top.
Legends go below their panels, off the data; the findings (closing numbers) are the caption
file FIG.md beside the figure, not text on it.

usage: plot_figure.py FIG.h5 OUT_STEM      (writes OUT_STEM.png and OUT_STEM.pdf)
"""
import os
import sys

import granrheo_env  # beside this script

granrheo_env.require("h5py", "matplotlib", "numpy")
import h5py  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def text(attrs, name, default=""):
    v = attrs.get(name, default)
    if isinstance(v, bytes):
        return v.decode("utf-8")
    return str(v)


def array(group, name):
    return np.asarray(group[name][()]) if name in group else None


def ordered(group):
    return [group[k] for k in sorted(group.keys(), key=int)]


def resolve_color(color):
    """A matplotlib colour, or "MAP:t" for the colour map MAP at t in [0, 1]."""
    if color and ":" in color:
        name, t = color.split(":", 1)
        if name in plt.colormaps():
            return plt.get_cmap(name)(min(max(float(t), 0.0), 1.0))
    return color or None


def draw_series(ax, s, colorbars, fig):
    kind = text(s.attrs, "kind", "points")
    label = text(s.attrs, "label") or None
    color = resolve_color(text(s.attrs, "color"))
    x, y = array(s, "x"), array(s, "y")
    if x is None or y is None:
        return
    if kind == "spheres":
        size = array(s, "size")
        patches = [Circle((xi, yi), di / 2) for xi, yi, di in zip(x, y, size)]
        ax.add_collection(PatchCollection(patches, facecolor=color, edgecolor="k", linewidths=0.2,
                                          alpha=0.9))
        ax.autoscale_view()
        if label:
            ax.plot([], [], "o", color=color, label=label)
        return
    linestyle = text(s.attrs, "linestyle", "-")
    if kind == "line":
        ax.plot(x, y, linestyle=linestyle, color=color, label=label, lw=1.3)
        return
    c = array(s, "c")
    marker = text(s.attrs, "marker", "o")
    hollow = float(s.attrs.get("open", 0)) > 0
    xerr, yerr = array(s, "xerr"), array(s, "yerr")
    if c is not None:
        norm = LogNorm(vmin=c.min(), vmax=c.max()) if float(s.attrs.get("log_color", 0)) > 0 and c.min() > 0 \
            else Normalize(vmin=c.min(), vmax=c.max() if c.max() > c.min() else c.min() + 1)
        cmap = plt.get_cmap(text(s.attrs, "colormap", "viridis"))
        if xerr is not None or yerr is not None:
            ax.errorbar(x, y, xerr=xerr, yerr=yerr, fmt="none", ecolor="0.5", elinewidth=0.7, zorder=1)
        sc = ax.scatter(x, y, c=c, cmap=cmap, norm=norm, marker=marker, edgecolors="k", linewidths=0.4,
                        label=label, zorder=2)
        clabel = text(s.attrs, "color_label")
        if clabel and clabel not in colorbars:
            colorbars[clabel] = fig.colorbar(sc, ax=ax, label=clabel)
        return
    ax.errorbar(x, y, xerr=xerr, yerr=yerr, fmt=marker, linestyle=linestyle if linestyle != "-" else "none",
                color=color, mfc="none" if hollow else color, label=label, ms=5, elinewidth=0.8, capsize=1.5)


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    path, stem = argv[1], argv[2]
    with h5py.File(path, "r") as f:
        if text(f.attrs, "format") != "granrheo-figure":
            print("plot_figure.py: %s is not a granrheo figure file" % path, file=sys.stderr)
            return 1
        rows, cols = int(f.attrs["rows"]), int(f.attrs["cols"])
        fig = plt.figure(figsize=(float(f.attrs["width"]), float(f.attrs["height"])), layout="constrained")
        grid = fig.add_gridspec(rows, cols)
        panels = ordered(f["panels"])
        axes = []
        for p in panels:
            if float(p.attrs["inset"]) > 0:
                host = axes[int(p.attrs["host"])]
                ax = host.inset_axes([0.6, 0.1, 0.37, 0.35])
                ax.tick_params(labelsize=6)
            else:
                ax = fig.add_subplot(grid[int(p.attrs["row"]), int(p.attrs["col"])])
            axes.append(ax)
        colorbars = {}
        for s in ordered(f["series"]):
            draw_series(axes[int(s.attrs["panel"])], s, colorbars, fig)
        for ax, p in zip(axes, panels):
            ax.set_xscale(text(p.attrs, "xscale", "linear"))
            ax.set_yscale(text(p.attrs, "yscale", "linear"))
            ax.set_xlabel(text(p.attrs, "xlabel"))
            ax.set_ylabel(text(p.attrs, "ylabel"))
            if "xlim" in p:
                ax.set_xlim(*p["xlim"][()])
            if "ylim" in p:
                ax.set_ylim(*p["ylim"][()])
            if float(p.attrs["equal_aspect"]) > 0:
                ax.set_aspect("equal")
            label = text(p.attrs, "label")
            if label:
                ax.set_title(label, loc="left", fontsize=12)
            note = text(p.attrs, "note")
            if note:
                ax.text(0.02, 0.02, note, transform=ax.transAxes, fontsize=7, va="bottom",
                        bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.85))
            ax.xaxis.label.set_size(11)
            ax.yaxis.label.set_size(11)
            handles, labels = ax.get_legend_handles_labels()
            if labels and float(p.attrs["inset"]) == 0:
                # Below the panel, so that it covers no data.
                ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2 if len(labels) > 3 else 1,
                          frameon=False)
            elif labels:
                ax.legend(fontsize=6, loc="best", framealpha=0.8)
        question = text(f.attrs, "question")
        title = text(f.attrs, "title")
        fig.suptitle(title + ("\n" + question if question else ""), fontsize=11)
        for ext in ("png", "pdf"):
            out = "%s.%s" % (stem, ext)
            tmp = out + ".tmp." + ext
            fig.savefig(tmp, dpi=130)
            os.replace(tmp, out)
            print("wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
