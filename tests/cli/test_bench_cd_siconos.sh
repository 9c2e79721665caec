#!/usr/bin/env bash
# bench_cd_siconos (contact dynamics against Siconos' NSGS on the same problems): a short run
# prints its per-step lines, the engine's bookkeeping check and the medians; bad options are
# refused with a message naming the option and a non-zero exit. Prints "N passed, N failed".
set -u
bin="$1"
passed=0 failed=0
expect() {  # expect "ARGS" "MESSAGE FRAGMENT"
  local out rc
  out=$("$bin" $1 2>&1); rc=$?
  if [[ $rc -ne 0 && $rc -lt 128 && "$out" == *"$2"* ]]; then passed=$((passed + 1))
  else failed=$((failed + 1)); echo "FAILED: bench_cd_siconos $1 -> rc=$rc, output: $out"; fi
}
out=$("$bin" --grains 300 --steps 2 --warmup-strain 0.02 2>&1); rc=$?
check=$(echo "$out" | sed -n 's/^check: max |W r + q - u| \/ max |q| = \(.*\)$/\1/p')
if [[ $rc -eq 0 && -n "$check" ]] && awk -v c="$check" 'BEGIN { exit !(c < 1e-12) }' &&
   [[ "$out" == *"step 1:"* && "$out" == *"Siconos / engine median"* ]]; then passed=$((passed + 1))
else failed=$((failed + 1)); echo "FAILED: short run -> rc=$rc, output: $out"; fi
expect "--phi 0.9" "--phi"
expect "--grains 10" "--grains"
expect "--tolerance 0" "--tolerance"
expect "--bogus 1" "bogus"
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
