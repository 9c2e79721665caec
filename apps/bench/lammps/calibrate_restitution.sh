#!/usr/bin/env bash
# Calibrate the e_input of LAMMPS "pair_style granular" (hertz/material ...
# damping tsuji) against the TRUE restitution coefficient of a head-on
# binary collision (e = |v_rel,after| / |v_rel,before|).
#
# LAMMPS maps e_input to the Tsuji damping prefactor alpha with a fixed
# polynomial; this script measures the actual rebound with two-grain runs
# (collision.in) and bisects on e_input inside one LAMMPS process per case
# (calibrate.in).  Grains: d = 1 mm, rho = 2500 kg/m^3, E = 1e7 Pa, nu = 0.3.
#
# Usage: calibrate_restitution.sh [--quick]
#   --quick  only the main table (skips the speed and frozen-grain checks)
# Env:   LMP (default: lmp)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
LMP="${LMP:-lmp}"
quick=0
[[ "${1:-}" == "--quick" ]] && quick=1

command -v "$LMP" >/dev/null 2>&1 || { echo "error: LAMMPS executable '$LMP' not found" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

targets=(0.2 0.5 0.9)

# bisect TARGET VREL DTFAC MODE -> prints "einput etrue"
bisect() {
  local log="$work/log.$1.$2.$3.$4"
  if ! "$LMP" -in "$here/calibrate.in" -log "$log" -screen none \
        -var tpl "$here/collision.in" -var etarget "$1" -var vrel "$2" \
        -var dtfac "$3" -var mode "$4"; then
    echo "error: LAMMPS failed (target=$1 v=$2 dtfac=$3 mode=$4); see below" >&2
    grep -E '^(ERROR|WARNING)' "$log" >&2 || tail -n 5 "$log" >&2
    exit 1
  fi
  awk '/^RESULT/ {print $5, $7}' "$log"
}

# format one e_input; flag it if the target could not be reached
fmt() {  # fmt TARGET EINPUT ETRUE
  awk -v t="$1" -v x="$2" -v e="$3" 'BEGIN {
    d = e - t; if (d < 0) d = -d
    if (d > 1e-4) printf "n/a(e_min=%.3f)", e; else printf "%#.4g", x }'
}

tR=$(awk 'BEGIN { E=1e7; nu=0.3; rho=2500; R=5e-4; G=E/(2*(1+nu));
                  printf "%.6e", 3.141592653589793*R*sqrt(rho/G)/(0.1631*nu+0.8766) }')
echo "# LAMMPS $("$LMP" -h | sed -n 's/^Large-scale.*Simulator - //p' | head -n 1)"
echo "# pair_coeff * * hertz/material 1e7 <e_input> 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji"
echo "# head-on, both grains integrated, v_rel = 0.1 m/s; t_R = $tR s"
echo "# dt->0 column: first-order Richardson extrapolation of the 0.01/0.001 t_R results"
printf "%-7s %-12s %-12s %-12s %-12s\n" "e_true" "dt=0.1tR" "dt=0.01tR" "dt=0.001tR" "dt->0"
for t in "${targets[@]}"; do
  read -r x1 e1 < <(bisect "$t" 0.1 0.1 both)
  read -r x2 e2 < <(bisect "$t" 0.1 0.01 both)
  read -r x3 e3 < <(bisect "$t" 0.1 0.001 both)
  x0=$(awk -v a="$x2" -v b="$x3" 'BEGIN { printf "%.12g", b - (a - b)/9 }')
  printf "%-7s %-12s %-12s %-12s %-12s\n" "$t" "$(fmt "$t" "$x1" "$e1")" \
    "$(fmt "$t" "$x2" "$e2")" "$(fmt "$t" "$x3" "$e3")" "$(fmt "$t" "$x0" "$t")"
done

[[ $quick == 1 ]] && exit 0

echo
echo "# impact-speed dependence (both grains integrated, dt = 0.001 t_R)"
printf "%-7s %-17s %-17s %-17s\n" "e_true" "v=0.01" "v=0.1" "v=1"
for t in "${targets[@]}"; do
  row=()
  for v in 0.01 0.1 1; do
    read -r x e < <(bisect "$t" "$v" 0.001 both)
    row+=("$(fmt "$t" "$x" "$e")")
  done
  printf "%-7s %-17s %-17s %-17s\n" "$t" "${row[@]}"
done

echo
echo "# grain vs frozen grain (v = 0.1 m/s, dt = 0.001 t_R)"
echo "#   excluded: target grain not integrated, LAMMPS m* = m/2 (both masses)"
echo "#   freeze  : target grain in fix freeze, LAMMPS m* = m (moving grain only)"
printf "%-7s %-17s %-17s %-17s\n" "e_true" "grain-grain" "excluded" "freeze"
for t in "${targets[@]}"; do
  row=()
  for m in both frozen freeze; do
    read -r x e < <(bisect "$t" 0.1 0.001 "$m")
    row+=("$(fmt "$t" "$x" "$e")")
  done
  printf "%-7s %-17s %-17s %-17s\n" "$t" "${row[@]}"
done
