#!/usr/bin/env bash
# Kills a quick-preset run with SIGKILL at random times, resumes it from its last checkpoint
# (starting afresh when it died before the first one) until it finishes, and checks that the
# result equals an uninterrupted run's value for value (apps/scripts/compare_run_files.py:
# every dataset and attribute but the cost figures).
#   kill_resume_check.sh [--trials N] [--strain S] [--threads T] [--bin PATH] [--seed K] [--rigid]
# Defaults: 10 trials, strain 30 (the quick preset's), 2 threads, build/bin/granrheo, seed 1.
# --rigid: the event-driven engine on the quick cell at imposed volume (phi 0.55, 20 1/s).
# Prints one line per trial and "N of N identical"; exits non-zero if any differs.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/build/bin/granrheo" trials=10 strain=30 threads=2 seed=1 rigid=0
while (($#)); do
  case "$1" in
    --trials) trials="$2"; shift 2 ;;
    --strain) strain="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --rigid) rigid=1; shift ;;
    *) echo "kill_resume_check.sh: unknown option '$1' (allowed --trials --strain --threads --bin --seed --rigid)" >&2; exit 2 ;;
  esac
done
bin="$(realpath "$bin")"
python=/usr/bin/python3
"$python" -c 'import h5py' 2>/dev/null || python=python3
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
scene="$root/apps/scenes/quick_coulomb.toml"
# Checkpoints every 0.3 s of wall time, the same in the reference (writing one does not
# change the run).
args=(--set "run.strain=$strain" --set "threads=$threads" --set 'output.file="r.h5"'
      --set output.checkpoint_minutes=0.005 --quiet)
((rigid)) && args+=(--set 'engine.kind="rigid"' --set 'drive.mode="volume"' --set drive.volume_fraction=0.55
                    --set drive.shear_rate=20 --set ~drive.pressure --set ~drive.inertial_number)

mkdir "$tmp/reference"
start=$(date +%s.%N)
(cd "$tmp/reference" && "$bin" run "$scene" "${args[@]}" > log 2>&1)
length=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN {print e - s}')
echo "uninterrupted run: ${length} s"
RANDOM=$seed
identical=0
for ((k = 1; k <= trials; ++k)); do
  dir="$tmp/trial$k"; mkdir "$dir"
  delay=$(awk -v r=$RANDOM -v l="$length" 'BEGIN {printf "%.2f", 0.1 * l + 0.8 * l * r / 32767}')
  (cd "$dir" && exec "$bin" run "$scene" "${args[@]}" > log0 2>&1) &
  pid=$!
  sleep "$delay"
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  resumes=0
  while [[ ! -e "$dir/r.h5" ]]; do
    if [[ -e "$dir/r.checkpoint.h5" ]]; then
      (cd "$dir" && "$bin" run "$scene" "${args[@]}" --resume > "log$((resumes + 1))" 2>&1) || { cat "$dir/log$((resumes + 1))"; exit 1; }
    else
      (cd "$dir" && "$bin" run "$scene" "${args[@]}" > "log$((resumes + 1))" 2>&1) || exit 1
    fi
    resumes=$((resumes + 1))
  done
  leftover=$(cd "$dir" && ls ./*.tmp r.checkpoint.h5 2>/dev/null | tr '\n' ' ' || true)
  verdict=$("$python" "$here/compare_run_files.py" "$tmp/reference/r.h5" "$dir/r.h5" | tail -1)
  [[ "$verdict" == identical && -z "$leftover" ]] && identical=$((identical + 1))
  echo "trial $k: SIGKILL after ${delay} s, $resumes resume(s): $verdict${leftover:+, left behind: $leftover}"
done
echo "$identical of $trials identical"
[[ $identical -eq $trials ]]
