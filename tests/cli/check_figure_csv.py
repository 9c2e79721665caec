"""Checks the shape of a figure's data (FIG.csv written by `granrheo figure`): every value
finite where given, and at least the expected number of points per panel.

usage: check_figure_csv.py FIG.csv PANEL=MIN_POINTS [PANEL=MIN_POINTS ...] [lines=MIN_LINES]
Only the standard library: runs under any python3."""
import csv
import math
import sys


def main(argv):
    path, expectations = argv[1], argv[2:]
    points, lines = {}, 0
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("%s: no rows" % path)
        return 1
    for r in rows:
        for key in ("x", "y", "xerr", "yerr", "c"):
            if r[key] != "" and not math.isfinite(float(r[key])):
                print("%s: non-finite %s in series %s (%s)" % (path, key, r["series"], r["label"]))
                return 1
        if r["x"] == "" or r["y"] == "":
            print("%s: a row without x or y in series %s" % (path, r["series"]))
            return 1
        if r["kind"] == "points":
            points[r["panel"]] = points.get(r["panel"], 0) + 1
        elif r["kind"] == "line":
            lines += 1
    ok = True
    for e in expectations:
        key, n = e.split("=")
        got = lines if key == "lines" else points.get(key, 0)
        if got < int(n):
            print("%s: %s has %d %s, expected at least %s" % (path, key, got, "line points" if key == "lines" else "points", n))
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
