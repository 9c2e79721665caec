#!/usr/bin/env bash
# Run the LAMMPS reference benchmark (bench.in) on a data file and print one
# machine-readable line:
#   lammps_particle_steps_per_s=<v> loop_time_s=<v> natoms=<N> steps=<S> ranks=<n> neigh_builds=<n>
#
# Usage: run_bench.sh DATAFILE STEPS NRANKS [extra lmp args, e.g. -var skin 2e-4]
# Env:   LMP (default: lmp), MPIRUN (default: mpirun --allow-run-as-root),
#        KEEP=1 keeps the temporary run directory (its path goes to stderr).
set -euo pipefail

die() { echo "run_bench.sh: error: $*" >&2; exit 1; }

[[ $# -ge 3 ]] || die "usage: $0 DATAFILE STEPS NRANKS [extra lmp args]"
data="$1"; steps="$2"; nranks="$3"; shift 3
[[ -r "$data" ]] || die "data file '$data' not readable"
[[ "$steps" =~ ^[0-9]+$ && "$steps" -gt 0 ]] || die "STEPS must be a positive integer"
[[ "$nranks" =~ ^[0-9]+$ && "$nranks" -gt 0 ]] || die "NRANKS must be a positive integer"

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
data="$(cd "$(dirname "$data")" && pwd)/$(basename "$data")"
LMP="${LMP:-lmp}"
command -v "$LMP" >/dev/null 2>&1 || die "LAMMPS executable '$LMP' not found (install lammps or set LMP)"
read -r -a mpirun <<< "${MPIRUN:-mpirun --allow-run-as-root}"
if [[ "$nranks" -gt 1 ]]; then
  command -v "${mpirun[0]}" >/dev/null 2>&1 || die "'${mpirun[0]}' not found (needed for NRANKS > 1)"
  launch=("${mpirun[@]}" -np "$nranks" "$LMP")
else
  launch=("$LMP")
fi

run="$(mktemp -d)"
if [[ "${KEEP:-0}" == 1 ]]; then echo "run_bench.sh: run directory $run" >&2
else trap 'rm -rf "$run"' EXIT; fi

export OMP_NUM_THREADS=1
cd "$run"
if ! "${launch[@]}" -in "$here/bench.in" -log log.lammps -screen screen.txt \
      -var data "$data" -var steps "$steps" "$@" </dev/null; then
  # show the LAMMPS error (log), else the end of the screen output
  grep -m 5 '^ERROR' log.lammps >&2 2>/dev/null || tail -n 20 screen.txt >&2 2>/dev/null || true
  die "LAMMPS run failed"
fi

# "Loop time of T on P procs for S steps with N atoms" / "Neighbor list builds = B"
awk -v want="$steps" '
  $1 == want && NF == 4 { ke = $3 }   # last thermo line: step atoms ke cpu
  /^Loop time of/      { t = $4; p = $6; s = $9; n = $12 }
  /^Neighbor list builds =/ { b = $5 }
  END {
    if (t == "" || b == "" || s != want) { print "run_bench.sh: error: could not parse LAMMPS log" > "/dev/stderr"; exit 1 }
    printf "lammps_particle_steps_per_s=%.6g loop_time_s=%s natoms=%s steps=%s ranks=%s neigh_builds=%s translational_ke_J=%s\n",
           (t > 0 ? n * s / t : 0), t, n, s, p, b, ke
  }' log.lammps
