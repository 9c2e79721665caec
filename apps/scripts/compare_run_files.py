#!/usr/bin/env python3
"""Compares two granrheo result files value for value: every dataset (bit for bit) and every
attribute, except the cost figures, which depend on the machine and the wall clock
(wall_seconds, cpu_seconds, particle_steps_per_second, collisions_per_second, checkpoints_written).

    compare_run_files.py A.h5 B.h5     exit 0 if identical, 1 with the differences listed
"""
import sys

import h5py
import numpy as np

COST = {"wall_seconds", "cpu_seconds", "particle_steps_per_second", "collisions_per_second", "checkpoints_written"}


def attributes(obj):
    return {k: v for k, v in obj.attrs.items() if k not in COST}


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return a.tobytes() == b.tobytes()
    return bool(np.all(a == b))


def compare(a, b):
    differences = []
    names = set()
    a.visit(names.add)
    b.visit(names.add)
    for obj_a, obj_b, where in [(a, b, "/")] + [
        (a.get(n), b.get(n), "/" + n) for n in sorted(names)
    ]:
        if obj_a is None or obj_b is None:
            differences.append(f"{where}: only in {'B' if obj_a is None else 'A'}")
            continue
        if isinstance(obj_a, h5py.Dataset) != isinstance(obj_b, h5py.Dataset):
            differences.append(f"{where}: a dataset in one file, a group in the other")
            continue
        if isinstance(obj_a, h5py.Dataset) and not same(obj_a[()], obj_b[()]):
            differences.append(f"{where}: values differ")
        attrs_a, attrs_b = attributes(obj_a), attributes(obj_b)
        for k in sorted(set(attrs_a) | set(attrs_b)):
            if k not in attrs_a or k not in attrs_b or not same(attrs_a[k], attrs_b[k]):
                differences.append(f"{where}@{k}: {attrs_a.get(k)!r} != {attrs_b.get(k)!r}")
    return differences


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    with h5py.File(sys.argv[1], "r") as a, h5py.File(sys.argv[2], "r") as b:
        differences = compare(a, b)
    for d in differences:
        print(d)
    print("identical" if not differences else f"{len(differences)} differences")
    return 0 if not differences else 1


if __name__ == "__main__":
    sys.exit(main())
