#!/usr/bin/env python3
"""Summarise a granrheo run file (docs/output.md).

usage: check_run_file.py RUN.h5

Prints the first line of the scene, the steady-state results (name, mean, error, unit), the
number of time-series rows and the number of snapshots. Exits with status 1 and a message on
stderr if RUN.h5 is not a granrheo run file, 2 on bad usage, 3 if h5py is missing.
"""
import os
import sys

FORMAT = "granrheo-run"
FORMAT_VERSIONS = (1, 2)  # 2: fixed-length strings, checksummed datasets


def text(value):
    """h5py gives str or bytes (or a numpy scalar of either) for HDF5 strings."""
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, bytes):
        return value.decode("utf-8", errors="replace")
    return str(value)


class NotARunFile(Exception):
    pass


def in_creation_order(group):
    """Member names in creation order when the group tracks it (the writer's order)."""
    import h5py

    try:
        names = []
        group.id.links.iterate(names.append, idx_type=h5py.h5.INDEX_CRT_ORDER)
        return [text(n) for n in names]
    except Exception:  # creation order not tracked: name order
        return list(group.keys())


def summarise(path):
    import h5py

    if not os.path.exists(path):
        raise NotARunFile("no such file")
    if os.path.isdir(path) or not h5py.is_hdf5(path):
        raise NotARunFile("not an HDF5 file, so not a granrheo run file")
    with h5py.File(path, "r") as f:
        fmt = text(f.attrs["format"]) if "format" in f.attrs else None
        if fmt != FORMAT:
            raise NotARunFile("not a granrheo run file (root attribute format is %s)"
                              % ("missing" if fmt is None else repr(fmt)))
        version = int(f.attrs.get("format_version", -1))
        if version not in FORMAT_VERSIONS:
            raise NotARunFile("format_version %d is not supported (expected one of %s)"
                              % (version, ", ".join(map(str, FORMAT_VERSIONS))))
        for name in ("scene", "series", "results", "snapshots"):
            if name not in f:
                raise NotARunFile("malformed granrheo run file: /%s is missing" % name)

        scene = text(f["scene"][()])
        lines = scene.splitlines()
        print("scene: %s" % (lines[0] if lines else ""))
        print("code_version: %s" % text(f.attrs.get("code_version", "")))
        print("seed: %d" % int(f.attrs.get("seed", 0)))

        results = f["results"]
        rows = []
        for name in in_creation_order(results):
            ds = results[name]
            rows.append((name, float(ds.attrs["mean"]), float(ds.attrs["error"]),
                         text(ds.attrs.get("unit", ""))))
        width = max([len("name")] + [len(r[0]) for r in rows])
        print("results:")
        print("  %-*s  %14s  %12s  %s" % (width, "name", "mean", "error", "unit"))
        for name, mean, error, unit in rows:
            print("  %-*s  %14.7g  %12.4g  %s" % (width, name, mean, error, unit))

        series = f["series"]
        columns = in_creation_order(series)
        n_rows = series[columns[0]].shape[0] if columns else 0
        print("series rows: %d (%d columns: %s)" % (n_rows, len(columns), ", ".join(columns)))
        print("snapshots: %d" % len(f["snapshots"]))


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    import granrheo_env  # beside this script
    granrheo_env.require("h5py")
    try:
        import h5py  # noqa: F401
    except ImportError:
        print("check_run_file.py: needs h5py (Debian: apt install python3-h5py)", file=sys.stderr)
        return 3
    path = argv[1]
    try:
        summarise(path)
    except NotARunFile as e:
        print("check_run_file.py: %s: %s" % (path, e), file=sys.stderr)
        return 1
    except (KeyError, OSError, ValueError, TypeError) as e:
        print("check_run_file.py: %s: malformed granrheo run file (%s)" % (path, e),
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
