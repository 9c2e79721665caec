#!/usr/bin/env bash
# Checkpoints end to end on a short quick-preset run: SIGKILL at random times and resume gives
# the uninterrupted result value for value (apps/scripts/kill_resume_check.sh, 2 trials);
# SIGINT writes an interrupted result and a checkpoint, exits 130, and the resumed run is
# identical too (resumed with `run --resume` and with `granrheo resume CHECKPOINT`, and for the
# rigid engine); a checkpoint of another scene, a damaged one and a missing one are refused
# with a message and exit 2. Prints "N passed, N failed".
set -u
bin=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$here/cli_lib.sh"
python=/usr/bin/python3
"$python" -c 'import h5py' 2>/dev/null || python=python3

check "SIGKILL and resume: identical results" bash "$root/apps/scripts/kill_resume_check.sh" \
  --bin "$bin" --trials 2 --strain 6 > "$tmp/kill.log" 2>&1 || cat "$tmp/kill.log"

scene="$root/apps/scenes/quick_coulomb.toml"
args=(--set run.strain=8 --set run.transient_strain=1 --set threads=2 --set 'output.file="r.h5"'
      --set output.checkpoint_minutes=0 --set run.progress_seconds=0.05)
# interrupt_at DIR PATTERN ARGS...: runs the scene in DIR and sends SIGINT once its log has a
# line matching PATTERN; sets rc to the run's exit status.
interrupt_at() {
  local dir=$1 pattern=$2 pid
  shift 2
  (cd "$dir" && exec "$bin" run "$scene" "$@" > log 2>&1) &
  pid=$!
  for _ in $(seq 600); do
    grep -Eq "$pattern" "$dir/log" 2>/dev/null && break
    sleep 0.05
  done
  kill -INT "$pid"; wait "$pid"; rc=$?
}
mkdir "$tmp/ref" "$tmp/int"
(cd "$tmp/ref" && "$bin" run "$scene" "${args[@]}" > log 2>&1)
# Ctrl-C once the shear stage is past strain 3 (a few hundred steady samples).
interrupt_at "$tmp/int" '^\[shear\] strain ([3-9]|[1-9][0-9])' "${args[@]}"
check "SIGINT exits 130 (got $rc)" test $rc -eq 130
check "summary says interrupted" grep -q '^INTERRUPTED by signal 2' "$tmp/int/log"
check "interrupted result written" test -s "$tmp/int/r.interrupted.h5"
check "no result file" test ! -e "$tmp/int/r.h5"
check "checkpoint written" test -s "$tmp/int/r.checkpoint.h5"
check "status attribute interrupted" "$python" -c "
import h5py, sys
sys.exit(h5py.File('$tmp/int/r.interrupted.h5')['/'].attrs['status'] not in (b'interrupted', 'interrupted'))"
# The interrupted averages are those of a run as long as its samples: run to the strain of its
# last sample and compare the steady values.
last=$("$python" -c "import h5py; print(repr(float(h5py.File('$tmp/int/r.interrupted.h5')['series/strain'][-1])))")
mkdir "$tmp/same"
(cd "$tmp/same" && "$bin" run "$scene" "${args[@]}" --set "run.strain=$last" > log 2>&1)
check "interrupted averages equal a run of the same length (strain $last)" "$python" -c "
import h5py, sys
a, b = h5py.File('$tmp/int/r.interrupted.h5'), h5py.File('$tmp/same/r.h5')
names = list(a['results'].keys())
sys.exit(not names or names != list(b['results'].keys()) or
         any(a['results'][n][()].tobytes() != b['results'][n][()].tobytes() for n in names))"

out=$(cd "$tmp/int" && "$bin" run "$scene" "${args[@]}" --set run.strain=7 --resume 2>&1); rc=$?
check "another scene refused, exit 2 (got $rc)" test $rc -eq 2
check "message names the difference" grep -q "written for another scene" <<< "$out"

"$python" - "$tmp/int/r.checkpoint.h5" "$tmp/damaged.checkpoint.h5" <<'PY'
import random, sys
data = bytearray(open(sys.argv[1], "rb").read())
random.seed(3)
for _ in range(20):
    k = random.randrange(len(data) // 2, len(data))
    data[k] ^= 0xFF
open(sys.argv[2], "wb").write(data)
PY
out=$("$bin" resume "$tmp/damaged.checkpoint.h5" --quiet 2>&1); rc=$?
check "damaged checkpoint refused, exit 2 (got $rc)" test $rc -eq 2
check "damaged: one clear line" grep -q "cannot" <<< "$out"
out=$(cd "$tmp/ref" && "$bin" run "$scene" "${args[@]}" --set 'output.file="none.h5"' --resume 2>&1); rc=$?
check "missing checkpoint refused, exit 2 (got $rc)" test $rc -eq 2

cp -r "$tmp/int" "$tmp/int2"
(cd "$tmp/int" && "$bin" run "$scene" "${args[@]}" --resume > log2 2>&1); rc=$?
check "resume exits 0 (got $rc)" test $rc -eq 0
check "resumed result identical" "$python" "$root/apps/scripts/compare_run_files.py" "$tmp/ref/r.h5" "$tmp/int/r.h5"
check "checkpoint and interrupted file removed" test ! -e "$tmp/int/r.checkpoint.h5" -a ! -e "$tmp/int/r.interrupted.h5"
(cd "$tmp/int2" && "$bin" resume r.checkpoint.h5 --quiet > log3 2>&1); rc=$?
check "granrheo resume CHECKPOINT exits 0 (got $rc)" test $rc -eq 0
check "granrheo resume CHECKPOINT: identical result" "$python" "$root/apps/scripts/compare_run_files.py" "$tmp/ref/r.h5" "$tmp/int2/r.h5"

# The rigid engine: SIGINT between samples, resume, the same result bit for bit.
rigid=(--set 'engine.kind="rigid"' --set 'drive.mode="volume"' --set drive.volume_fraction=0.55
       --set drive.shear_rate=20 --set ~drive.pressure --set ~drive.inertial_number --set run.strain=6
       --set run.transient_strain=1 --set 'output.file="r.h5"' --set output.checkpoint_minutes=0
       --set run.progress_seconds=0.05)
mkdir "$tmp/rref" "$tmp/rint"
(cd "$tmp/rref" && "$bin" run "$scene" "${rigid[@]}" > log 2>&1); rc=$?
check "rigid reference run exits 0 (got $rc)" test $rc -eq 0
interrupt_at "$tmp/rint" '^\[shear\] strain [2-5]' "${rigid[@]}"
check "rigid: SIGINT exits 130 (got $rc)" test $rc -eq 130
check "rigid: checkpoint and interrupted result written" test -s "$tmp/rint/r.checkpoint.h5" -a -s "$tmp/rint/r.interrupted.h5"
(cd "$tmp/rint" && "$bin" resume r.checkpoint.h5 --quiet > log2 2>&1); rc=$?
check "rigid: resume exits 0 (got $rc)" test $rc -eq 0
check "rigid: resumed result identical" "$python" "$root/apps/scripts/compare_run_files.py" "$tmp/rref/r.h5" "$tmp/rint/r.h5"
# The result cannot be written at the end (its directory is gone): it goes to the temporary
# directory, the message says where, exit 74.
mkdir "$tmp/vanish"
(cd "$tmp" && exec "$bin" run "$scene" --set run.strain=4 --set threads=2 --set run.progress_seconds=0.05 \
   --set "output.file=\"$tmp/vanish/r.h5\"" > vanish.log 2>&1) &
pid=$!
for _ in $(seq 600); do grep -q '^\[shear\]' "$tmp/vanish.log" 2>/dev/null && break; sleep 0.05; done
rm -rf "$tmp/vanish"; wait "$pid"; rc=$?
check "result elsewhere: exit 74 (got $rc)" test $rc -eq 74
fallback=$(grep -o '/[^ ]*granrheo-[0-9]*-r\.h5' "$tmp/vanish.log" | head -1)
check "the message names where the result went ($fallback)" test -n "$fallback" -a -s "$fallback"
[[ -n "$fallback" ]] && rm -f "$fallback"
finish
