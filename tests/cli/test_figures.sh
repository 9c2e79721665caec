#!/usr/bin/env bash
# The smoke presets of every figure app: each runs its sweep, writes CSV + HDF5 and renders PNG
# + PDF; the data has the expected shape (points per panel, finite values, the mean-field and
# fit lines); a second run reuses the finished points; bad names and presets are refused.
# Prints "N passed, N failed".
set -u
bin=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$here/cli_lib.sh"
cd "$tmp"
shape() { python3 "$here/check_figure_csv.py" "$@"; }
plots=1
bash "$root/apps/scripts/granrheo-python" --which > /dev/null 2>&1 || plots=0

figure() {  # figure NAME FINDING SHAPE...
  local name=$1 finding=$2; shift 2
  out=$("$bin" figure "$name" --preset smoke --out "$name" 2>&1); rc=$?
  check "$name smoke exits 0 (got $rc: $(tail -5 <<< "$out"))" test $rc -eq 0
  check "$name prints its expected cost first" grep -q '^estimate: particle_steps=' <<< "$out"
  check "$name prints its actual cost" grep -q '^cost: ' <<< "$out"
  check "$name states what it shows ($finding)" grep -q -- "$finding" <<< "$out"
  check "$name CSV and HDF5 written" test -s "$name/$name.csv" -a -s "$name/$name.h5"
  check "$name data has the expected shape" shape "$name/$name.csv" "$@"
  if [[ $plots == 1 ]]; then
    check "$name PNG and PDF rendered" test -s "$name/$name.png" -a -s "$name/$name.pdf"
  fi
}
figure fig1 'mu_p(F\*) = 0.45' 'lines=300'
figure fig2 'branch position f' '(a)=12' '(b)=12' 'lines=400'
figure fig3 'mean-field DST onset' '(a)=6' '(b)=2' '(c)=4' 'lines=100'
figure fig4 'mu_p=0.4: mu_c' '(a)=12' '(b)=12' '(c)=4' '(d)=4' '(e)=4' '(f)=4' 'lines=100'
figure fig5 'Eq. (8): rms relative difference' '(a)=10' '(b)=3' '(c)=2' 'lines=100'
figure s-curve 'force balance: the plate' '(a)=7' '(b)=7' 'lines=100'
# The smoke cell's DST sweeps are chaotic: which points localise and which curves the onset
# criterion finds move with the machine's round-off (AVX2 against AVX-512 builds: 12 and 10
# points in (a), 4 and 3 in (b)), so the shape asks for what every outcome draws.
figure dst-onset 'DEM onset: phi_DST' '(a)=8' '(b)=2' 'lines=4'
if [[ $plots == 1 ]]; then
  check "fig1's section of the cell holds plate and flowing grains" bash "$root/apps/scripts/granrheo-python" -c '
import h5py, sys
f = h5py.File("fig1/fig1.h5")
n = [len(s["x"]) for s in f["series"].values() if s.attrs["kind"] in (b"spheres", "spheres")]
sys.exit(0 if len(n) == 2 and min(n) > 10 else 1)'
fi
# The cell's own fits: fig4 and fig5 write them, fig2 finds them in its folder, fig3 takes them by option.
check "fig4 wrote its fitted laws and its caption" test -s fig4/rheology.toml -a -s fig4/fig4.md
check "fig5 wrote its force statistics" grep -q 'format = "granrheo-forces"' fig5/forces.toml
out=$("$bin" network fig5/points/sweep-forces_*.h5 fig5/points/sweep-pressures_*.h5 --no-plot --output net --write-forces net_forces.toml 2>&1)
check "granrheo network writes force statistics too ($(tail -2 <<< "$out"))" grep -q 'format = "granrheo-forces"' net_forces.toml
cp fig4/rheology.toml fig5/forces.toml fig2/
out=$("$bin" figure fig2 --preset smoke --out fig2 --no-plot 2>&1)
check "fig2 draws the own mean field found in its folder" grep -q 'distance from the own mean field (fig4 smoke laws, fig5 smoke forces)' <<< "$out"
check "fig2's caption file holds its findings" grep -q 'own mean field' fig2/fig2.md
out=$("$bin" figure fig3 --preset smoke --out fig3 --no-plot --rheology fig4/rheology.toml 2>&1)
check "fig3 takes own laws by option ($(tail -3 <<< "$out"))" grep -q 'own mean field (fig4 smoke laws, Eqs. 7-8)' <<< "$out"
err=$("$bin" figure fig1 --preset smoke --out fig1 --no-plot --rheology fig4/rheology.toml 2>&1); rc=$?
check "fig1 refuses --rheology (rc $rc)" grep -q 'only for fig2, fig3, s-curve and dst-onset' <<< "$err"
err=$("$bin" figure fig2 --preset smoke --out fig2 --no-plot --forces missing.toml 2>&1); rc=$?
check "a missing --forces file is named (rc $rc)" grep -q 'missing.toml: cannot read the file' <<< "$err"
check "fig3 calibrated bulk against global phi first" grep -q 'calibration (4 runs' <<< "$("$bin" figure fig3 --preset smoke --out fig3 --no-plot 2>&1)"

out=$("$bin" figure fig1 --preset smoke --out fig1 --no-plot 2>&1)
check "a second run reuses the finished points" grep -q '1 done, 0 failed before); 0 to run' <<< "$out"
err=$("$bin" figure fig9 --preset smoke 2>&1); rc=$?
check "unknown figure: exit 2 ($err)" test $rc -eq 2
check "unknown figure: named with the allowed ones" grep -q 'figure fig9 is not a known figure: allowed fig1, fig2, fig3, fig4, fig5, s-curve' <<< "$err"
err=$("$bin" figure fig1 --preset fast --out nothing 2>&1); rc=$?
check "unknown preset: exit 2 and nothing written ($err)" test $rc -eq 2 -a ! -e nothing
check "unknown preset: named" grep -q -- '--preset fast is not a known preset: allowed smoke, quick, paper' <<< "$err"
finish
