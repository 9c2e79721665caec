#!/usr/bin/env bash
# `granrheo run` and `granrheo export-lammps` end to end on a short quick-preset run: progress,
# summary and an HDF5 file readable by h5py; a killed run leaves no file that looks complete;
# export-lammps writes an input and a data file, and refuses a force-dependent friction law.
# Prints "N passed, N failed".
set -u
bin=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"

cat > "$tmp/short.toml" <<TOML
preset = "quick"
[friction]
law = "coulomb"
mu = 0.5
[run]
strain = 1.0
transient_strain = 0.2
progress_seconds = 0.1
[output]
file = "$tmp/short.h5"
snapshot_strain = 0.5
snapshot_contacts = true
TOML
out=$("$bin" run "$tmp/short.toml" 2>&1); rc=$?
check "short run exits 0 (got $rc)" test $rc -eq 0
check "scene echoed" grep -q '^\[drive\]' <<< "$out"
check "progress line" grep -q '^\[shear\] strain' <<< "$out"
check "summary with mu" grep -Eq '^mu +[0-9.]+ +[0-9.e-]+ +-' <<< "$out"
check "cost line" grep -q 'particle-steps/s' <<< "$out"
check "result file" test -s "$tmp/short.h5"
check "xdmf beside it" test -s "$tmp/short.xdmf"
check "no temporary left" test -z "$(find "$tmp" -name '*.tmp')"
for py in python3 /usr/bin/python3; do
  if "$py" -c 'import h5py' 2>/dev/null; then
    check "h5py reads it" "$py" "$root/apps/scripts/check_run_file.py" "$tmp/short.h5" > /dev/null
    break
  fi
done

# A run killed before its end leaves neither the result nor a temporary file.
sed -e 's/strain = 1.0/strain = 100.0/' -e "s#short.h5#killed.h5#" "$tmp/short.toml" > "$tmp/long.toml"
"$bin" run "$tmp/long.toml" --quiet > /dev/null 2>&1 &
pid=$!
sleep 2
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
check "killed run leaves no result" test ! -e "$tmp/killed.h5"
check "killed run leaves no temporary" test -z "$(find "$tmp" -name 'killed*')"

mkdir -p "$tmp/lammps"
"$bin" export-lammps "$tmp/short.toml" --dir "$tmp/lammps" > /dev/null 2>&1; rc=$?
check "export-lammps exits 0 (got $rc)" test $rc -eq 0
check "LAMMPS input written" grep -q 'fix             load_top top aveforce' "$tmp/lammps/shear.in"
check "LAMMPS data written" grep -q '^3 atom types' "$tmp/lammps/shear.data"
err=$("$bin" export-lammps "$tmp/short.toml" --set friction.law=tanh --set friction.mu1=0.2 \
      --set friction.mu2=0.7 --set friction.critical_force_pd2=1 --set friction.mu=0.5 --dir "$tmp/lammps" 2>&1 >/dev/null); rc=$?
check "export-lammps refuses a non-Coulombian law (exit $rc: $err)" test $rc -eq 2
err=$("$bin" export-lammps "$root/apps/scenes/quick_tanh.toml" --dir "$tmp/lammps" 2>&1 >/dev/null); rc=$?
check "export-lammps names the law (exit $rc: $err)" grep -q 'friction.law' <<< "$err"

finish
