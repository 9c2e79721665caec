#!/usr/bin/env bash
# Cost per particle-step and memory per grain from 1e3 to 1e6 grains on the same state: a dense
# periodic random packing (phi 0.6, Coulomb mu_p = 0.5, E = 1e7 Pa, e = 0.2) whose grains
# start with random velocities (granrheo bench), run for the same number of steps at every
# size (the contacts per grain change as the state evolves, so equal steps give equal states).
# Small sizes repeat the measurement until 2e7 particle-steps and report the median. For each
# size: packing time, cost per particle-step, contacts per grain, its cost relative to the
# reference size, the engine's bytes per grain and the process's peak resident memory per grain.
#   scaling.sh [--sizes "1000 10000 100000 1000000"] [--threads N] [--steps S] [--reference N]
# Defaults: those four sizes, 2 threads, 200 steps, reference 10000 grains.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/build/bin/granrheo"
sizes="1000 10000 100000 1000000" threads=2 steps=200 reference=10000
while (($#)); do
  case "$1" in
    --sizes) sizes="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --reference) reference="$2"; shift 2 ;;
    *) echo "scaling.sh: unknown option '$1' (allowed --sizes --threads --steps --reference)" >&2; exit 2 ;;
  esac
done
[[ -x "$bin" ]] || { echo "scaling.sh: $bin missing: run 'bash setup.sh' first" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "scaling.sh: /usr/bin/time missing (apt-get install time)" >&2; exit 1; }
source "$here/bench_lib.sh"
log="$(mktemp)"; trap 'rm -f "$log"' EXIT

declare -A cost
printf '%-9s %-10s %-14s %-12s %-16s %-14s\n' grains packing_s ns_per_p_step contacts engine_B_per_grain peak_B_per_grain
for n in $sizes; do
  repeats=$(awk -v n="$n" -v s="$steps" 'BEGIN {r = int(2e7 / (n * s)); print (r < 1 ? 1 : (r > 15 ? 15 : r))}')
  rates=()
  for ((k = 0; k < repeats; ++k)); do
    OMP_NUM_THREADS=$threads /usr/bin/time -f "peak_kb=%M" "$bin" bench --grains "$n" --phi 0.6 \
      --steps "$steps" --threads "$threads" > "$log" 2>&1 || { cat "$log" >&2; exit 1; }
    rates+=("$(field particle_steps_per_s < "$log")")
  done
  rate=$(printf '%s\n' "${rates[@]}" | median)
  packing=$(sed -n 's/^packing built in \([^ ]*\) s.*/\1/p' "$log")
  held=$(field bytes_per_grain_held < "$log")
  contacts=$(field contacts_per_grain < "$log")
  peak=$(field peak_kb < "$log")
  ns=$(awk -v r="$rate" 'BEGIN {printf "%.1f", 1e9 / r}')
  cost[$n]=$ns
  printf '%-9s %-10s %-14s %-12s %-16s %-14s\n' "$n" "$packing" "$ns" "$contacts" "$held" \
    "$(awk -v k="$peak" -v n="$n" 'BEGIN {printf "%.0f", k * 1024 / n}')"
done
if [[ -n "${cost[$reference]:-}" ]]; then
  for n in $sizes; do
    echo "cost at $n grains / cost at $reference: $(awk -v a="${cost[$n]}" -v b="${cost[$reference]}" 'BEGIN {printf "%.2f", a / b}')"
  done
fi
echo "threads=$threads, $steps steps per measurement"
