#!/usr/bin/env bash
# Cost per particle-step and memory per grain from 1e3 to 1e6 grains on the same kind of state:
# a dense periodic random packing (phi 0.6, Coulomb mu_p = 0.5, E = 1e7 Pa, e = 0.2) whose
# grains start with random velocities (granrheo bench). For each size: the time to build the
# packing, the throughput, its cost relative to the reference size, the engine's bytes per
# grain and the peak resident memory of the whole process per grain.
#   scaling.sh [--sizes "1000 10000 100000 1000000"] [--threads N] [--work PARTICLE_STEPS]
#              [--reference N]
# Defaults: those four sizes, 2 threads, 3e7 particle-steps per size (at least 20 steps),
# reference 10000 grains.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/build/bin/granrheo"
sizes="1000 10000 100000 1000000" threads=2 work=3e7 reference=10000
while (($#)); do
  case "$1" in
    --sizes) sizes="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --reference) reference="$2"; shift 2 ;;
    *) echo "scaling.sh: unknown option '$1' (allowed --sizes --threads --work --reference)" >&2; exit 2 ;;
  esac
done
[[ -x "$bin" ]] || { echo "scaling.sh: $bin missing: run 'bash setup.sh' first" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "scaling.sh: /usr/bin/time missing (apt-get install time)" >&2; exit 1; }
source "$here/bench_lib.sh"
log="$(mktemp)"; trap 'rm -f "$log"' EXIT

declare -A cost
printf '%-9s %-10s %-14s %-12s %-16s %-14s\n' grains packing_s ns_per_p_step contacts engine_B_per_grain peak_B_per_grain
for n in $sizes; do
  steps=$(awk -v w="$work" -v n="$n" 'BEGIN {s = int(w / n); print (s < 20 ? 20 : s)}')
  OMP_NUM_THREADS=$threads /usr/bin/time -f "peak_kb=%M" "$bin" bench --grains "$n" --phi 0.6 \
    --steps "$steps" --threads "$threads" > "$log" 2>&1 || { cat "$log" >&2; exit 1; }
  rate=$(field particle_steps_per_s < "$log")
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
echo "threads=$threads (one run per size: repeat the script and take medians on a noisy machine)"
