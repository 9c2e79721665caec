#!/usr/bin/env bash
# `granrheo network`: a short run with contact snapshots is analysed (summary, HDF5, CSV);
# bad input (a run without contact snapshots, a file that is not a run file, a missing file,
# a snapshot index out of range, an unknown trial law) gives one clear line and a non-zero
# exit, and writes nothing. Prints "N passed, N failed".
set -u
bin=$(realpath "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
scene() {  # scene FILE SNAPSHOT_CONTACTS
  cat > "$tmp/$1.toml" <<TOML
preset = "quick"
[friction]
law = "coulomb"
mu = 0.5
[run]
strain = 1.0
transient_strain = 0.2
progress_seconds = 0.0
[output]
file = "$tmp/$1.h5"
snapshot_strain = 0.25
snapshot_contacts = $2
TOML
  "$bin" run "$tmp/$1.toml" --quiet > /dev/null
}
scene with true
scene without false

out=$(cd "$tmp" && "$bin" network "$tmp/with.h5" --output "$tmp/net" --no-plot 2>&1); rc=$?
check "analysis exits 0 (got $rc: $out)" test $rc -eq 0
check "summary names <Fn>/(P d^2)" grep -q 'mean_force_pd2' <<< "$out"
check "Eq. (8) compared" grep -q 'Eq. (8)' <<< "$out"
check "HDF5 written" test -s "$tmp/net.h5"
check "CSV written" grep -q '^file,inertial_number' "$tmp/net.csv"
out=$("$bin" network "$tmp/with.h5" --snapshot 1 --law tanh --critical-force-pd2 2 --output "$tmp/one" --no-plot 2>&1); rc=$?
check "one snapshot with a trial law exits 0 (got $rc)" test $rc -eq 0
check "mean-field comparison printed" grep -q 'measured P(F) shape' <<< "$out"

# expect FRAGMENT ARGS...: exit 2, one line on stderr containing FRAGMENT, no output files.
expect() {
  local fragment="$1" err rc lines
  shift
  err=$("$bin" network "$@" --output "$tmp/bad" --no-plot 2>&1 >/dev/null); rc=$?
  lines=$(printf '%s' "$err" | grep -c '')
  local why=""
  [[ $rc -ne 0 ]] || why+=" exit status 0;"
  [[ $lines -eq 1 ]] || why+=" $lines lines on stderr;"
  [[ "$err" == *"$fragment"* ]] || why+=" no '$fragment';"
  [[ -z "$(find "$tmp" -name 'bad*')" ]] || why+=" output written;"
  if [[ -z "$why" ]]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: network $* ->$why stderr: $err"; fi
}
expect "has no contact snapshots" "$tmp/without.h5"
echo "not a run" > "$tmp/text.h5"
expect "text.h5" "$tmp/text.h5"
expect "missing.h5" "$tmp/missing.h5"
expect "allowed all or an index in 0.." "$tmp/with.h5" --snapshot 99
expect "allowed all or an index in 0.." "$tmp/with.h5" --snapshot -1
expect "--law = linear is invalid: allowed tanh, step" "$tmp/with.h5" --law linear

finish
