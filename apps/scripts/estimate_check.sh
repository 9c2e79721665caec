#!/usr/bin/env bash
# The cost estimate against the measured wall time: for each scene, `granrheo run --estimate`
# then the run itself, and the ratio measured / estimated (docs/accuracy.md). Extra arguments
# after the scenes' list are passed to every run (e.g. --set run.strain=10).
#   bash apps/scripts/estimate_check.sh [--repeat N] [SCENE.toml ...] [-- --set ...]
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=${GRANRHEO_BIN:-$here/build/bin/granrheo}
repeat=1
scenes=()
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --repeat) repeat=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) scenes+=("$1"); shift ;;
  esac
done
[ ${#scenes[@]} -gt 0 ] || scenes=("$here/apps/scenes/quick_coulomb.toml" "$here/apps/scenes/paper_coulomb.toml"
                                  "$here/apps/scenes/volume_bagnold.toml")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-28s %10s %10s %10s %10s %8s\n' scene est_wall_s wall_s est_cpu_s cpu_s ratio
for ((r = 1; r <= repeat; r++)); do
  for s in "${scenes[@]}"; do
    out=$("$bin" run "$s" --quiet --set "output.file=\"$work/run.h5\"" "${extra[@]}" 2>&1) || { echo "$s: run failed"; echo "$out" | tail -3; continue; }
    est=$(grep '^estimate:' <<< "$out")
    ew=$(sed 's/.*wall_s=\([^ ]*\).*/\1/' <<< "$est"); ec=$(sed 's/.*cpu_s=\([^ ]*\).*/\1/' <<< "$est")
    cost=$(grep -E '^cost( \(rigid engine\))?:' <<< "$out")
    w=$(sed 's/.*wall \([0-9.e+-]*\) s.*/\1/' <<< "$cost"); c=$(sed 's/.*CPU \([0-9.e+-]*\) s.*/\1/' <<< "$cost")
    printf '%-28s %10.4g %10.4g %10.4g %10.4g %8.3f\n' "$(basename "$s")" "$ew" "$w" "$ec" "$c" "$(python3 -c "print($w/$ew)")"
  done
done
