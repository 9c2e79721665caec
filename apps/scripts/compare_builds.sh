#!/usr/bin/env bash
# Value-for-value comparison of two builds of granrheo (a redesign changes structure, not
# results): both run the quick Coulomb cell (strain 12, 2 threads), the volume-imposed cell
# with the rigid engine (strain 6, 1 thread) and the smoke presets of every figure; the run
# files are compared with compare_run_files.py (every dataset bit for bit, attributes but the
# cost and the version) and the figures' CSVs byte for byte (index.csv without its timing
# columns).
#   apps/scripts/compare_builds.sh OLD/granrheo NEW/granrheo OUT_DIR
# Exit 0 when everything is the same, 1 with the differences listed.
set -u
old=$(realpath "$1"); new=$(realpath "$2"); out=$(realpath -m "$3")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
scenes="$here/../scenes"
python=/usr/bin/python3
"$python" -c 'import h5py' 2>/dev/null || python=python3
mkdir -p "$out"
run_all() {  # run_all BIN DIR
  local bin=$1 dir=$2
  mkdir -p "$dir"
  (cd "$dir" &&
   "$bin" run "$scenes/quick_coulomb.toml" --set run.strain=12 --set threads=2 --set output.file='"qc.h5"' --quiet > qc.log 2>&1
   "$bin" run "$scenes/volume_bagnold.toml" --set 'engine.kind="rigid"' --set run.strain=6 --set threads=1 \
     --set output.file='"vb.h5"' --quiet > vb.log 2>&1
   for f in fig1 fig2 fig3 fig4 fig5 s-curve; do "$bin" figure "$f" --preset smoke --out "$f" --no-plot > "$f.log" 2>&1; done)
}
run_all "$old" "$out/old"
run_all "$new" "$out/new"
status=0
for r in qc vb; do
  # The scene text differs in output.file only when the folders differ: both ran in their own.
  if ! diffs=$("$python" "$here/compare_run_files.py" "$out/old/$r.h5" "$out/new/$r.h5" | grep -v '^/@code_version\|differences$\|^identical$'); then :; fi
  if [[ -n "$diffs" ]]; then echo "$r.h5 differs:"; echo "$diffs"; status=1; else echo "$r.h5: same"; fi
done
for f in fig1 fig2 fig3 fig4 fig5 s-curve; do
  while IFS= read -r csv; do
    if [[ "$(basename "$csv")" == index.csv ]]; then
      same=$("$python" - "$out/old/$f/$csv" "$out/new/$f/$csv" <<'PY'
import csv, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:])
skip = {"wall_seconds", "cpu_seconds"}
print("yes" if len(a) == len(b) and all({k: v for k, v in x.items() if k not in skip} == {k: v for k, v in y.items() if k not in skip} for x, y in zip(a, b)) else "no")
PY
)
    else
      cmp -s "$out/old/$f/$csv" "$out/new/$f/$csv" && same=yes || same=no
    fi
    if [[ $same == yes ]]; then echo "$f/$csv: same"; else echo "$f/$csv: DIFFERS"; status=1; fi
  done < <(cd "$out/old/$f" && find . -name '*.csv' | sort)
done
exit $status
