#!/usr/bin/env bash
# One place decides which Python granrheo uses (apps/scripts/granrheo-python): a python3 first
# on PATH that lacks h5py/matplotlib (pyenv, conda, a virtualenv) is passed over for Debian's;
# scripts run by hand with such a python3 re-run themselves with the chosen one; the apps plot
# through it; a bad GRANRHEO_PYTHON is named. Prints "N passed, N failed".
set -u
bin=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$here/cli_lib.sh"
launcher="$root/apps/scripts/granrheo-python"

if ! /usr/bin/python3 -c 'import h5py, matplotlib, numpy' 2>/dev/null; then
  echo "skipped: Debian's python3-h5py and python3-matplotlib are not installed (bash setup.sh)"
  echo "0 passed, 0 failed"
  exit 0
fi

# A python3 without the site packages, first on PATH: imports neither h5py nor matplotlib.
mkdir -p "$tmp/bare"
printf '#!/bin/sh\nexec /usr/bin/python3 -S "$@"\n' > "$tmp/bare/python3"
chmod +x "$tmp/bare/python3"
export PATH="$tmp/bare:$PATH"
check "the bare python3 is first on PATH and lacks h5py" test "$(command -v python3)" = "$tmp/bare/python3" -a \
  "$(python3 -c 'import h5py' > /dev/null 2>&1; echo $?)" -ne 0

check "granrheo-python passes it over for Debian's" test "$(bash "$launcher" --which)" = /usr/bin/python3
check "GRANRHEO_PYTHON wins when usable" test "$(GRANRHEO_PYTHON=/usr/bin/python3 bash "$launcher" --which)" = /usr/bin/python3
err=$(GRANRHEO_PYTHON="$tmp/bare/python3" bash "$launcher" --which 2>&1); rc=$?
check "an unusable GRANRHEO_PYTHON is refused (exit $rc)" test $rc -eq 1
check "and named ($err)" grep -q "GRANRHEO_PYTHON=$tmp/bare/python3 cannot import h5py" <<< "$err"

cat > "$tmp/run.toml" <<TOML
[cell]
lx_d = 6
ly_d = 6
height_d = 7
[run]
strain = 0.5
transient_strain = 0.1
central_exclusion_d = 2
progress_seconds = 0
[output]
file = "$tmp/run.h5"
snapshot_strain = 0.25
snapshot_contacts = true
TOML
"$bin" run "$tmp/run.toml" --quiet > /dev/null 2>&1
check "a short run for the scripts" test -s "$tmp/run.h5"
out=$(python3 "$root/apps/scripts/check_run_file.py" "$tmp/run.h5" 2>&1); rc=$?
check "check_run_file.py run by the bare python3 re-runs itself and works (exit $rc: $out)" test $rc -eq 0
check "and summarises the file" grep -Eq '^ +mu +[0-9.]+' <<< "$out"
out=$(python3 "$root/apps/scripts/pressure_at_common_phi.py" a:"$tmp/run.h5" b:"$tmp/run.h5" 2>&1); rc=$?
check "pressure_at_common_phi.py compares a run with itself: ratio 1 (exit $rc: $out)" grep -q "b / a = 1.000" <<< "$out"
out=$(python3 "$root/apps/scripts/pressure_at_common_phi.py" --blocks 1 a:"$tmp/run.h5" 2>&1); rc=$?
check "and refuses --blocks 1, naming it (exit $rc: $out)" test $rc -eq 1 -a -n "$(grep -- '--blocks 1 is out of range' <<< "$out")"
out=$(cd "$tmp" && "$bin" network "$tmp/run.h5" --output "$tmp/net" 2>&1); rc=$?
check "granrheo network plots through the chosen Python (exit $rc)" test -s "$tmp/net.png"
finish
