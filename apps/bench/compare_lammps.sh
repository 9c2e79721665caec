#!/usr/bin/env bash
# granrheo versus LAMMPS on the same dense periodic packing (same Hertz-Mindlin physics, same
# true restitution, dt, skin and number of cores). Repeats the pair of runs and prints the
# throughputs, their ratio per repetition (measured back to back) and the medians.
#   compare_lammps.sh [--repeat N] [--grains N] [--steps N] [--threads N]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/build/bin/granrheo"
repeat=3 grains=10000 steps=1000 threads=2
while (($#)); do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --grains) grains="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "compare_lammps.sh: unknown option '$1' (allowed --repeat --grains --steps --threads)" >&2; exit 2 ;;
  esac
done
source "$here/bench_lib.sh"
require_tools "$bin"

# LAMMPS 29 Sep 2021 maps its damping input through Marshall's polynomial; 0.07036 gives the
# true head-on restitution e = 0.2 (apps/bench/lammps/calibrate_restitution.sh measures it).
einput=0.07036
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
data="$work/bench.data"


g_rates=() l_rates=() ratios=()
for ((r = 1; r <= repeat; ++r)); do
  out=$(OMP_NUM_THREADS=$threads "$bin" bench --grains "$grains" --steps "$steps" \
        --threads "$threads" --write-lammps "$data")
  dt=$(echo "$out" | sed -n 's/.*dt = \([^ ]*\) s.*/\1/p')
  g=$(echo "$out" | grep "^threads=" | field particle_steps_per_s)
  g_ke=$(echo "$out" | grep "^threads=" | field translational_ke_J)
  lout=$(bash "$here/lammps/run_bench.sh" "$data" "$steps" "$threads" -var dt "$dt" -var einput "$einput")
  l=$(echo "$lout" | field lammps_particle_steps_per_s)
  l_ke=$(echo "$lout" | field translational_ke_J)
  ratio=$(awk -v a="$g" -v b="$l" 'BEGIN {printf "%.3f", a / b}')
  echo "run $r: granrheo $g particle-steps/s, LAMMPS $l particle-steps/s ($threads threads/ranks), ratio $ratio; final translational KE granrheo $g_ke J, LAMMPS $l_ke J"
  g_rates+=("$g") l_rates+=("$l") ratios+=("$ratio")
done
echo "median: granrheo $(printf '%s\n' "${g_rates[@]}" | median), LAMMPS $(printf '%s\n' "${l_rates[@]}" | median), ratio $(printf '%s\n' "${ratios[@]}" | median) (grains $grains, steps $steps, threads/ranks $threads)"
