#!/usr/bin/env bash
# The event-driven engine against EDMD "Single" (Smallenburg 2022) on an elastic smooth hard-sphere
# gas: the same fcc start at the same volume fraction, 20 collisions per grain of melting, then
# the same number of collisions per grain timed, one core each, run alternately (every round runs
# EDMD and then granrheo at each shell back to back, so a drift of the machine's speed hits both).
# EDMD is built from its unmodified source with gcc -O3 -march=native and a timer around its
# event loop (apps/bench/edmd/edmd_timer.c); it keeps its own settings (shell 0.5 d, thermostat).
# Prints every run, each round's ratios (granrheo / EDMD collisions per second), and the medians.
#   compare_edmd.sh --edmd DIR [--repeat N] [--cells "10 30"] [--collisions "100 20"]
#                   [--shells "0.4 0.7"] [--phi 0.3]
# DIR: a copy of github.com/FSmallenburg/EDMD (the folder holding Single/mdSingle.c).
# --cells: fcc cells per side (4 n^3 grains: 4000, 108000); --collisions: per grain timed, one
# value per size; --shells: granrheo's neighbour-list shells [largest diameters] ("auto": its
# choice from the state).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/build/bin/granrheo"
edmd="" repeat=5 cells="10 30" collisions="100 20" shells="auto" phi=0.3
while (($#)); do
  case "$1" in
    --edmd) edmd="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    --cells) cells="$2"; shift 2 ;;
    --collisions) collisions="$2"; shift 2 ;;
    --shells) shells="$2"; shift 2 ;;
    --phi) phi="$2"; shift 2 ;;
    *) echo "compare_edmd.sh: unknown option '$1' (allowed --edmd --repeat --cells --collisions --shells --phi)" >&2; exit 2 ;;
  esac
done
source "$here/bench_lib.sh"
[[ -x "$bin" ]] || { echo "compare_edmd.sh: $bin missing: run 'bash setup.sh' first" >&2; exit 1; }
[[ -f "$edmd/Single/mdSingle.c" ]] || {
  echo "compare_edmd.sh: --edmd '$edmd' holds no Single/mdSingle.c; allowed: a copy of github.com/FSmallenburg/EDMD" >&2; exit 2; }
read -r -a cell_list <<< "$cells"
read -r -a collision_list <<< "$collisions"
((${#cell_list[@]} == ${#collision_list[@]})) || {
  echo "compare_edmd.sh: --cells '$cells' and --collisions '$collisions' differ in length; allowed one value each per size" >&2; exit 2; }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
gcc -O3 -march=native -w -I "$edmd/Single" "$here/edmd/edmd_timer.c" -o "$work/edmd_timer" -lm

echo "# CPU: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1); phi = $phi; $repeat rounds"
declare -A ratios
for ((r = 1; r <= repeat; ++r)); do
  for k in "${!cell_list[@]}"; do
    n=${cell_list[$k]} per=${collision_list[$k]} grains=$((4 * cell_list[k] ** 3))
    e=$(cd "$work" && "$work/edmd_timer" "$grains" "$per" "$phi" 2>/dev/null | grep '^edmd ' | field collisions_per_second)
    echo "round $r grains=$grains edmd collisions_per_second=$e"
    for s in $shells; do
      shell_opt=(); [[ "$s" == auto ]] || shell_opt=(--shell "$s")
      g=$("$bin" bench-rigid --cells "$n" --collisions "$per" --phi "$phi" --repeat 1 "${shell_opt[@]}" | field collisions_per_second)
      ratio=$(awk -v a="$g" -v b="$e" 'BEGIN {printf "%.3f", a / b}')
      echo "round $r grains=$grains granrheo shell=$s collisions_per_second=$g ratio=$ratio"
      ratios[$grains,$s]+="$ratio "
    done
  done
done
for k in "${!cell_list[@]}"; do
  grains=$((4 * cell_list[k] ** 3))
  for s in $shells; do
    m=$(tr ' ' '\n' <<< "${ratios[$grains,$s]}" | grep . | median)
    echo "median grains=$grains shell=$s ratio=$m rounds: ${ratios[$grains,$s]}"
  done
done
