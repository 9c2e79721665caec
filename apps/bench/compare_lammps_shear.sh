#!/usr/bin/env bash
# granrheo versus LAMMPS at its best on the plane-shear cell: the same scene, the same state at
# strain 0 (written by `granrheo export-lammps`), the same number of shear steps, dt and physics.
# Each code gets its own best Verlet skin: every round runs granrheo at each of its skins and
# LAMMPS (newton on) at each of its skins, for each thread/rank count, interleaved, and takes
# the fastest of each code; the round's ratio is granrheo's best over LAMMPS's best, measured
# back to back. Prints every run, each round's ratios, and the medians over the rounds.
#   compare_lammps_shear.sh [--scene FILE] [--strain S] [--repeat N] [--threads "1 2"]
#                           [--skins "0.1 0.2 0.3"] [--granrheo-skins "0.1"]
# Defaults: apps/scenes/paper_coulomb.toml (20 d cell, ~10,000 grains, imposed pressure),
# strain 2, 3 rounds, 1 and 2 threads / MPI ranks, LAMMPS skins 0.1 0.2 0.3 d, granrheo 0.1 d.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/build/bin/granrheo"
scene="$root/apps/scenes/paper_coulomb.toml" strain=2 repeat=3 threads="1 2"
lammps_skins="0.1 0.2 0.3" granrheo_skins="0.1"
while (($#)); do
  case "$1" in
    --scene) scene="$2"; shift 2 ;;
    --strain) strain="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --skins) lammps_skins="$2"; shift 2 ;;
    --granrheo-skins) granrheo_skins="$2"; shift 2 ;;
    *) echo "compare_lammps_shear.sh: unknown option '$1' (allowed --scene --strain --repeat --threads --skins --granrheo-skins)" >&2; exit 2 ;;
  esac
done
source "$here/bench_lib.sh"
require_tools "$bin"
read -r -a mpirun <<< "${MPIRUN:-mpirun --allow-run-as-root}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
scene="$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")"
sets=(--set "run.strain=$strain" --set "output.file=$work/run.h5")

"$bin" export-lammps "$scene" "${sets[@]}" --dir "$work" > "$work/export.log"
diameter=$(sed -n 's/.* d = \([^ ]*\) m,.*/\1/p' "$work/export.log")  # [m]
[[ -n "$diameter" ]] || { echo "compare_lammps_shear.sh: no diameter in the export-lammps message" >&2; exit 1; }

# granrheo_run T SKIN: sets $g (shear-stage particle-steps per second) and $steps.
granrheo_run() {
  local out
  out=$(OMP_NUM_THREADS=$1 "$bin" run "$scene" "${sets[@]}" --set "threads=$1" --set "time.skin_d=$2" --quiet)
  steps=$(echo "$out" | field shear_steps)
  g=$(echo "$out" | field shear_particle_steps_per_s)
}
# lammps_rate RANKS SKIN_D: particle-steps per second of the same shear stage.
lammps_rate() {
  local launch skin
  if [[ "$1" -gt 1 ]]; then launch=("${mpirun[@]}" -np "$1" lmp); else launch=(lmp); fi
  skin=$(awk -v s="$2" -v d="$diameter" 'BEGIN {printf "%.6g", s * d}')
  (cd "$work" && OMP_NUM_THREADS=1 "${launch[@]}" -in shear.in -var steps "$steps" -var skin "$skin" \
     -log lammps.log -screen none)
  grep "^Loop time of" "$work/lammps.log" | awk '{print $12 * $9 / $4}'  # atoms * steps / seconds
}
best() { sort -g | tail -1; }

declare -A ratios grates lrates
for ((r = 1; r <= repeat; ++r)); do
  for t in $threads; do
    g_all=() l_all=()
    for s in $granrheo_skins; do
      granrheo_run "$t" "$s"; g_all+=("$g")
      echo "round $r, $t thread(s): granrheo skin $s d: $g particle-steps/s ($steps shear steps)"
    done
    for s in $lammps_skins; do
      l=$(lammps_rate "$t" "$s"); l_all+=("$l")
      echo "round $r, $t rank(s): LAMMPS skin $s d: $l particle-steps/s"
    done
    g=$(printf '%s\n' "${g_all[@]}" | best) l=$(printf '%s\n' "${l_all[@]}" | best)
    ratio=$(awk -v a="$g" -v b="$l" 'BEGIN {printf "%.3f", a / b}')
    echo "round $r, $t thread(s)/rank(s): best granrheo $g, best LAMMPS $l, ratio $ratio"
    ratios[$t]+="$ratio " grates[$t]+="$g " lrates[$t]+="$l "
  done
done
med() { tr ' ' '\n' | grep -v '^$' | median; }
for t in $threads; do
  echo "median over $repeat rounds, $t thread(s)/rank(s): granrheo $(echo "${grates[$t]}" | med)," \
       "LAMMPS $(echo "${lrates[$t]}" | med), ratio $(echo "${ratios[$t]}" | med)" \
       "(rounds: ${ratios[$t]% }; $(basename "$scene"), strain $strain)"
done
first=${threads%% *} last=${threads##* }
if [[ "$first" != "$last" ]]; then
  sp=$(echo "${grates[$last]}" | med) s1=$(echo "${grates[$first]}" | med)
  echo "granrheo speedup $first -> $last threads: $(awk -v a="$sp" -v b="$s1" 'BEGIN {printf "%.2f", a / b}') (medians)"
fi
