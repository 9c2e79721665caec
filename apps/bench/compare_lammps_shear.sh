#!/usr/bin/env bash
# granrheo versus LAMMPS on the plane-shear cell: the same scene, the same state at strain 0
# (written by `granrheo export-lammps`), the same number of shear steps, dt, skin and cores.
# Repeats the pair of runs and prints each pair's ratio (measured back to back) and medians.
#   compare_lammps_shear.sh [--scene FILE] [--strain S] [--repeat N] [--threads N]
# Defaults: apps/scenes/paper_coulomb.toml (20 d cell, ~10,000 grains, imposed pressure),
# strain 2, 3 repetitions, 2 threads / MPI ranks.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/build/bin/granrheo"
scene="$root/apps/scenes/paper_coulomb.toml" strain=2 repeat=3 threads=2
while (($#)); do
  case "$1" in
    --scene) scene="$2"; shift 2 ;;
    --strain) strain="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "compare_lammps_shear.sh: unknown option '$1' (allowed --scene --strain --repeat --threads)" >&2; exit 2 ;;
  esac
done
source "$here/bench_lib.sh"
require_tools "$bin"
read -r -a mpirun <<< "${MPIRUN:-mpirun --allow-run-as-root}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
scene="$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")"
sets=(--set "run.strain=$strain" --set "output.file=$work/run.h5" --set "threads=$threads")


"$bin" export-lammps "$scene" "${sets[@]}" --dir "$work" > "$work/export.log"
g_rates=() l_rates=() ratios=()
for ((r = 1; r <= repeat; ++r)); do
  out=$(OMP_NUM_THREADS=$threads "$bin" run "$scene" "${sets[@]}" --quiet)
  steps=$(echo "$out" | field shear_steps)
  g=$(echo "$out" | field shear_particle_steps_per_s)
  if [[ "$threads" -gt 1 ]]; then launch=("${mpirun[@]}" -np "$threads" lmp); else launch=(lmp); fi
  (cd "$work" && "${launch[@]}" -in shear.in -var steps "$steps" -log lammps.log -screen none)
  loop=$(grep "^Loop time of" "$work/lammps.log")
  l=$(echo "$loop" | awk '{print $12 * $9 / $4}')  # atoms * steps / seconds
  ratio=$(awk -v a="$g" -v b="$l" 'BEGIN {printf "%.3f", a / b}')
  echo "run $r: $steps shear steps; granrheo $g particle-steps/s, LAMMPS $l particle-steps/s ($threads threads/ranks), ratio $ratio"
  g_rates+=("$g") l_rates+=("$l") ratios+=("$ratio")
done
echo "median: granrheo $(printf '%s\n' "${g_rates[@]}" | median), LAMMPS $(printf '%s\n' "${l_rates[@]}" | median), ratio $(printf '%s\n' "${ratios[@]}" | median) ($(basename "$scene"), strain $strain, threads/ranks $threads)"
