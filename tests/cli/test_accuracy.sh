#!/usr/bin/env bash
# What accuracy costs, end to end (docs/accuracy.md): `run --estimate` prints the cost and its
# machine-readable line and runs nothing; every run prints the same line first; a damaged
# calibration file is refused naming it; `granrheo accuracy` on a tiny cell writes its CSV,
# findings and PNG, reuses finished runs, and answers an error target from its own fronts;
# bad knobs, values and flags are refused with exit 2. Prints "N passed, N failed".
set -u
bin=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$here/cli_lib.sh"
cd "$tmp"
export GRANRHEO_CALIBRATION="$tmp/calibration.toml"   # none: the built-in figures

# A 6 d cell at imposed pressure, a few strain units: seconds.
cat > tiny.toml <<TOML
preset = "quick"
[cell]
lx_d = 6
ly_d = 6
height_d = 6
[run]
strain = 4.0
sample_strain = 0.02
central_exclusion_d = 1.5
progress_seconds = 0
[output]
file = "tiny.h5"
TOML

out=$("$bin" run tiny.toml --estimate 2>&1); rc=$?
check "--estimate exits 0 (got $rc)" test $rc -eq 0
check "--estimate ends with the machine-readable line" \
  grep -Eq '^estimate: particle_steps=[0-9.e+]+ wall_s=[0-9.e+-]+ cpu_s=[0-9.e+-]+$' <<< "$(tail -1 <<< "$out")"
check "--estimate says the machine is uncalibrated" grep -q 'uncalibrated' <<< "$out"
check "--estimate runs nothing" test ! -e tiny.h5
out=$("$bin" run tiny.toml --quiet 2>&1); rc=$?
check "a run prints the estimate before it starts" grep -q '^estimate: particle_steps=' <<< "$out"
check "... and runs (rc $rc)" test $rc -eq 0 -a -s tiny.h5

echo 'soft = [ {threads = 0} ]' > "$GRANRHEO_CALIBRATION"
out=$("$bin" run tiny.toml --estimate 2>&1); rc=$?
check "a damaged calibration file: exit 2 (got $rc)" test $rc -eq 2
check "... naming the file and the key" grep -q "calibration.toml: soft\[0\].threads" <<< "$out"
rm -f "$GRANRHEO_CALIBRATION"

out=$("$bin" accuracy tiny.toml --knob skin --values 0.1,0.3 --out acc --estimate 2>&1); rc=$?
check "accuracy --estimate exits 0 (got $rc)" test $rc -eq 0
check "... prints the estimate" grep -q '^estimate: particle_steps=' <<< "$out"
check "... and writes nothing" test ! -e acc
out=$("$bin" accuracy tiny.toml --knob skin --values 0.1,0.3 --out acc --jobs 2 --threads 1 2>&1); rc=$?
check "accuracy --knob skin exits 0 (got $rc)" test $rc -eq 0
check "... writes the CSV with a row per value" test "$(grep -vc '^#' acc/accuracy_skin.csv 2>/dev/null)" -eq 3
check "... and the findings" grep -q 'unchanged by the skin' acc/accuracy_skin.txt
check "... and says how far its estimates were" grep -q 'measured / estimated wall' <<< "$out"
if "$root/apps/scripts/granrheo-python" -c 'import matplotlib' 2>/dev/null; then
  check "... and the PNG" test -s acc/accuracy_skin.png
fi
out=$("$bin" accuracy tiny.toml --knob skin --values 0.1,0.3 --out acc --no-plot 2>&1); rc=$?
check "a second call reuses the finished runs" grep -q '0 to run' <<< "$out"
out=$("$bin" accuracy tiny.toml --knob strain --values 0.5,1,2 --out acc --no-plot 2>&1); rc=$?
check "accuracy --knob strain exits 0 (got $rc)" test $rc -eq 0
check "... fits the statistical error" grep -q 'statistical error = ' acc/accuracy_strain.txt
out=$("$bin" run tiny.toml --estimate --target-error 0.05 --budget 1000 --fronts acc 2>&1); rc=$?
check "--target-error exits 0 (got $rc)" test $rc -eq 0
check "... names the cheapest setting" grep -q '^  cheapest: dt/t_R' <<< "$out"
check "... with its machine-readable line" grep -Eq '^target: reachable=1 within_budget=[01] dt_fraction=' <<< "$out"
check "... and still ends with the estimate" grep -q '^estimate: ' <<< "$(tail -1 <<< "$out")"

expect_refusal() {  # description, expected message, command...
  local what=$1 message=$2
  shift 2
  local out rc
  out=$("$@" 2>&1); rc=$?
  check "$what: exit 2 (got $rc)" test $rc -eq 2
  check "$what: says '$message'" grep -qF -- "$message" <<< "$out"
}
expect_refusal "unknown knob" "--knob dtt is not a known knob" "$bin" accuracy tiny.toml --knob dtt
expect_refusal "dt out of range" "--values 0.9 is invalid for --knob dt" "$bin" accuracy tiny.toml --knob dt --values 0.1,0.9
expect_refusal "one skin" "at least two distinct values" "$bin" accuracy tiny.toml --knob skin --values 0.2
expect_refusal "target without --estimate" "allowed only with --estimate" "$bin" run tiny.toml --target-error 0.01
expect_refusal "fronts without a strain front" "no accuracy_strain.csv" "$bin" run tiny.toml --estimate --target-error 0.01 --fronts "$tmp"
finish
