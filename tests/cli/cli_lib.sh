# Shared by the CLI test scripts (source it after setting tmp): pass/fail counting.
passed=0 failed=0
# check NAME CONDITION...: runs CONDITION, counts it, prints NAME if it failed.
check() {
  local name="$1"; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
# finish: prints the counts; the script's exit status is non-zero if anything failed.
finish() {
  echo "$passed passed, $failed failed"
  [[ $failed -eq 0 ]]
}
