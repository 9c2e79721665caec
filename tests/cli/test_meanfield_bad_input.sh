#!/usr/bin/env bash
# `granrheo meanfield` rejects bad parameters and data with a message naming key, value and
# what is allowed, and a non-zero exit; prints "N passed, N failed".
set -u
bin="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0
expect() {  # expect "ARGS" "MESSAGE FRAGMENT"
  local out rc
  out=$("$bin" meanfield $1 2>&1); rc=$?
  if [[ $rc -ne 0 && "$out" == *"$2"* ]]; then passed=$((passed + 1))
  else failed=$((failed + 1)); echo "FAILED: granrheo meanfield $1 -> rc=$rc, output: $out"; fi
}
expect_ok() {  # expect_ok "ARGS" "OUTPUT FRAGMENT"
  local out rc
  out=$("$bin" meanfield $1 2>&1); rc=$?
  if [[ $rc -eq 0 && "$out" == *"$2"* ]]; then passed=$((passed + 1))
  else failed=$((failed + 1)); echo "FAILED: granrheo meanfield $1 -> rc=$rc, output: $out"; fi
}
expect "volume --phi 1.2" "phi = 1.2 is invalid: allowed in (0, 1)"
expect "volume --phi -0.5" "phi = -0.5 is invalid: allowed in (0, 1)"
expect "volume --phi 0.3" "phi = 0.3 is invalid: allowed > phi_m = 0.454"
expect "volume --mu1 0.8 --mu2 0.7" "mu1 = 0.8 is invalid: allowed <= mu2 = 0.7"
expect "pressure --mu1 0.8" "mu1 = 0.8 is invalid: allowed <= mu2 = 0.7"
expect "pressure --mu1 -0.1" "mu1 = -0.1 is invalid: allowed >= 0"
expect "pressure --critical-force -1" "critical_force = -1 is invalid: allowed > 0 N"
expect "volume --transition-width -0.1" "transition_width = -0.1 is invalid: allowed >= 0 N"
expect "pressure --force-ratio -1" "force_ratio F*/(P d^2) = -1 is invalid: allowed > 0"
expect "pressure --i-min 0.5 --i-max 0.1" "i_max = 0.1 is invalid"
expect "volume --gamma-min 1 --gamma-max 0.1" "shear_rate_max = 0.1 is invalid"
expect "volume --soft -1e-5" "soft F*/(E d^2) = -1e-05 is invalid"
expect "onset --mu1 0.5 --mu2 0.5" "DST onset"
expect "fit" "exactly one of --data FILE or --synthetic"
expect "fit --data $tmp/missing.csv" "cannot be read"
: > "$tmp/empty.csv"
expect "fit --data $tmp/empty.csv" "no data rows (the file is empty)"
printf 'mu_p,I,mu,phi\n0.3,0.01,0.3\n' > "$tmp/short.csv"
expect "fit --data $tmp/short.csv" "line 2: 3 columns, expected 4 to 6"
printf '0.3,0.01,0.3,0.58\n0.3,abc,0.3,0.58\n' > "$tmp/text.csv"
expect "fit --data $tmp/text.csv" "line 2: \"0.3 abc 0.3 0.58\" is not a row of numbers"
printf '0.3,0.01,0.3,0.58\n0.3,0.02,0.31,0.57\n' > "$tmp/two.csv"
expect "fit --data $tmp/two.csv" "needs more data points than its 2 parameters, got 2"
printf '0.3,0.05,0.3,0.58\n0.3,0.05,0.31,0.58\n0.3,0.05,0.32,0.58\n' > "$tmp/one_rate.csv"
expect "fit --data $tmp/one_rate.csv" "needs at least 2 different I values"
printf '# Fn mu\n0 0.2\n2 0.1\n1 0.7\n' > "$tmp/table.csv"
expect "volume --friction-table $tmp/table.csv" "friction.table.force[2] = 1 is invalid"
printf '0 0.2\n-1 0.7\n' > "$tmp/negative.csv"
expect "pressure --friction-table $tmp/negative.csv" "friction.table.force[1] = -1 is invalid: allowed >= 0 N"
printf '0 0.7\n2 0.2\n' > "$tmp/falling.csv"
expect "volume --friction-table $tmp/falling.csv" "needs mu_p(Fn) that does not decrease"
# And the good paths write their CSV atomically (no .tmp left behind).
expect_ok "volume --phi 0.585 --points 20 --csv $tmp/v.csv" "3 branches"
expect_ok "onset --csv $tmp/o.csv" "phi_DST = 0.5827"
expect_ok "fit --synthetic --csv $tmp/f.csv" "mu_inf rate"
printf '0 0.2\n0.9 0.2\n1.1 0.7\n5 0.7\n' > "$tmp/ramp.csv"
expect_ok "volume --friction-table $tmp/ramp.csv --phi 0.585 --points 20" "branches"
if [[ -s "$tmp/v.csv" && -s "$tmp/o.csv" && -s "$tmp/f.csv" && -z "$(find "$tmp" -name "*.tmp*")" ]]; then
  passed=$((passed + 1))
else failed=$((failed + 1)); echo "FAILED: CSV outputs missing or temporary file left"; fi
expect "volume --csv /nonexistent-dir/x.csv --points 5" "cannot be written"
# Rheology files: the paper's set by name, a fitted set with errors, bad files refused.
expect_ok "onset" "onset: phi_dst=0.58270"
expect_ok "onset --rheology paper" "phi_dst_error=0 gamma_c=0.0812"
expect_ok "fit --synthetic --write-rheology $tmp/r.toml --name syn" "wrote $tmp/r.toml"
expect_ok "onset --rheology $tmp/r.toml" "phi_DST = 0.5826"
expect_ok "volume --rheology $tmp/r.toml --phi 0.585 --points 20" "3 branches"
expect "onset --rheology $tmp/missing.toml" "$tmp/missing.toml: cannot read the file"
sed 's/^version = 1/version = 2/' "$tmp/r.toml" > "$tmp/v2.toml"
expect "pressure --rheology $tmp/v2.toml" "version 2 is not read by this granrheo: allowed 1"
sed 's/^\[laws.mu_inf\]/[laws.mu_infinity]/' "$tmp/r.toml" > "$tmp/bad_law.toml"
expect "onset --rheology $tmp/bad_law.toml" "laws.mu_infinity is not a key of a rheology file: allowed mu_c, mu_inf, phi_c, phi_m"
expect "fit --synthetic --synthetic-mu-p 0.1,0.5,0.9 --write-rheology $tmp/x.toml" "only with runs at 4 or more mu_p"
# Force statistics files: Eq. (8) as a file with errors gives the same onset, with an error.
printf 'format = "granrheo-forces"\nversion = 1\nname = "hand"\n[mean_force]\nconstant = 1.2\ninertial = 23.0\ncovariance = [[0.01, 0.0], [0.0, 4.0]]\n' > "$tmp/f.toml"
expect_ok "onset --forces $tmp/f.toml" "phi_DST = 0.5827037"
expect_ok "onset --forces $tmp/f.toml" "fitted blocks (the mean force F0(I))"
expect_ok "onset --forces $tmp/f.toml --forces-use shape --mean-force-constant 1.3" "F0/(P d^2) = 1.3 + 23 I^2 (Eq. 8)"
expect "onset --forces $tmp/f.toml --mean-force-constant 1.3" "not with --forces"
expect "onset --forces-use shape" "forces_use = shape is invalid: allowed only with --forces"
expect "onset --forces $tmp/f.toml --forces-use all" "allowed mean_force, shape or both"
sed 's/^constant = 1.2/constant = -1.2/' "$tmp/f.toml" > "$tmp/f_bad.toml"
expect "pressure --forces $tmp/f_bad.toml" "mean_force.constant = -1.2 is out of range: allowed > 0"
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
