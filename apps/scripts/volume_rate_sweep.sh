#!/usr/bin/env bash
# Imposed-volume rate sweep: Bagnold scaling P ~ gamma-dot^2 in the rigid limit and its bend
# into the elastic regime at high rates (seed paper Fig. 3a, Eq. 9). Prints one line per rate:
#   gamma_dot [1/s], P [Pa] +- error, P/(rho d^2 gamma_dot^2), gamma_dot d sqrt(rho/E), P/E
# Usage: volume_rate_sweep.sh [SCENE] [RATES (comma separated)] [extra --set options ...]
# Default: apps/scenes/volume_bagnold.toml, rates 10,20,40,80,160,320.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
scene="${1:-$root/apps/scenes/volume_bagnold.toml}"
rates="${2:-10,20,40,80,160,320}"
shift $(( $# > 2 ? 2 : $# ))
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
printf '%10s %12s %10s %12s %14s %10s\n' gamma_dot P P_err P_rescaled rate_reduced P_over_E
for rate in ${rates//,/ }; do
  out=$("$root/build/bin/granrheo" run "$scene" --quiet --set "drive.shear_rate=$rate" \
        --set "output.file=$work/run.h5" "$@")
  value() { echo "$out" | sed -n '/^steady state/,$p' | awk -v k="$1" '$1 == k {print $2, $3}'; }
  read -r g _ <<< "$(value shear_rate)"
  read -r p perr <<< "$(value pressure)"
  read -r pr _ <<< "$(value pressure_rescaled)"
  e=$(echo "$out" | awk '$1 == "youngs_modulus" {print $3}')
  rho=$(echo "$out" | awk '$1 == "density" && $2 == "=" {print $3; exit}')
  d=$(echo "$out" | awk '$1 == "diameter" && $2 == "=" {print $3; exit}')
  awk -v g="$g" -v p="$p" -v pe="$perr" -v pr="$pr" -v e="$e" -v rho="$rho" -v d="$d" \
      'BEGIN {printf "%10.4g %12.4g %10.2g %12.4g %14.4g %10.3g\n", g, p, pe, pr, g * d * sqrt(rho / e), p / e}'
done
