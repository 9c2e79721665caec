#!/usr/bin/env bash
# The CLI rejects bad parameters with a message naming key, value and allowed range, and a
# non-zero exit; prints "N passed, N failed".
set -u
bin="$1"
passed=0 failed=0
expect() {  # expect "ARGS" "MESSAGE FRAGMENT"
  local out rc
  out=$("$bin" bench --grains 50 --steps 5 --threads 1 $1 2>&1); rc=$?
  if [[ $rc -ne 0 && "$out" == *"$2"* ]]; then passed=$((passed + 1))
  else failed=$((failed + 1)); echo "FAILED: granrheo bench $1 -> rc=$rc, output: $out"; fi
}
expect "--restitution 1.5" "restitution = 1.5 is invalid: allowed in (0, 1]"
expect "--restitution 0" "restitution = 0 is invalid"
expect "--poisson-ratio 0.5" "poisson_ratio = 0.5 is invalid: allowed in (-1, 0.5)"
expect "--youngs-modulus -1e7" "youngs_modulus = -10000000 is invalid"
expect "--mu -0.1" "friction.mu = -0.1 is invalid: allowed >= 0"
expect "--friction glue" "allowed none, coulomb, tanh, step"
expect "--dt-fraction 0" "time_step_fraction = 0 is invalid"
expect "--phi 0.7" "--phi: Value 0.7 not in range"
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
