#!/usr/bin/env bash
# `granrheo sweep` end to end on a tiny cell (6 d x 6 d x 7 d, 1 strain unit, ~0.3 s a point):
# the index's shape, resuming, a killed and restarted sweep, shards, MPI ranks against --jobs,
# chained up/down sweeps, a failing point, whole-table overrides, and bad input.
# Prints "N passed, N failed".
set -u
bin=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$here/cli_lib.sh"
cd "$tmp"

tiny='"cell.lx_d=6", "cell.ly_d=6", "cell.height_d=7", "run.central_exclusion_d=2", "run.transient_strain=0.2", "run.progress_seconds=0"'
cat > grid.toml <<TOML
scene = "$root/apps/scenes/quick_coulomb.toml"
output = "grid"
set = [$tiny, "run.strain=1"]
[grid]
"friction.mu" = [0.2, 0.7]
"drive.inertial_number" = [0.05, 0.2]
TOML

rows() { tail -n +2 "$1" | grep -c .; }
column() {  # column FILE NAME: the values of one column of a CSV
  python3 -c 'import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print("\n".join(x[sys.argv[2]] for x in r))' "$1" "$2"
}
all_finite() { python3 -c 'import sys,math; v=[float(x) for x in sys.stdin.read().split()]; sys.exit(0 if v and all(math.isfinite(x) for x in v) else 1)'; }

# --- a grid on 2 jobs: the index ---------------------------------------------------------
out=$("$bin" sweep grid.toml --jobs 2 2>&1); rc=$?
check "grid sweep exits 0 (got $rc: $out)" test $rc -eq 0
check "it prints the number of points and the estimate first" grep -q '^sweep grid.toml: 4 points' <<< "$out"
check "machine-readable estimate" grep -Eq '^estimate: particle_steps=[0-9.e+]+ wall_s=[0-9.e+]+ cpu_s=' <<< "$out"
check "one progress line per point with ETA" test "$(grep -c ' done in .*ETA' <<< "$out")" -eq 4
check "index.csv has 4 rows" test "$(rows grid/index.csv)" -eq 4
check "index.h5 written" test -s grid/index.h5
check "the grid axes are columns, in the file's order" grep -q '^name,status,direction,start_from,friction.mu,drive.inertial_number,' grid/index.csv
check "every point done" test "$(column grid/index.csv status | sort -u)" = done
check "mu finite with errors" all_finite <<< "$(column grid/index.csv mu; column grid/index.csv mu_error)"
check "bulk and global phi, I, P, tau, P/(rho d^2 gdot^2), cost" all_finite <<< "$(for c in volume_fraction volume_fraction_global inertial_number pressure shear_stress pressure_rescaled particle_steps cpu_seconds; do column grid/index.csv $c; done)"
check "names derived from the overrides" test -s grid/points/mu-0.7_inertial_number-0.05.h5
# Costliest units first: I = 0.05 takes 4 times the steps of I = 0.2, so on one worker both
# I = 0.05 points run before either I = 0.2 one (the sweep's order alternates them).
sed 's/^output = "grid"/output = "lpt"/' grid.toml > lpt.toml
out=$("$bin" sweep lpt.toml --jobs 1 2>&1)
check "one worker runs the costliest points first" test "$(grep ' done in ' <<< "$out" | head -2 | grep -c 'inertial_number-0.05 ')" -eq 2
check "the index keeps the sweep's order" test "$(column lpt/index.csv name | sed -n 1,2p | tr '\n' ' ')" = "mu-0.2_inertial_number-0.05 mu-0.2_inertial_number-0.2 "
if /usr/bin/python3 -c 'import h5py' 2>/dev/null; then
  check "index.h5 holds the same rows" /usr/bin/python3 -c '
import h5py, sys
f = h5py.File("grid/index.h5"); p = f["points"]
assert list(p.keys())[:5] == ["name", "status", "direction", "start_from", "friction.mu"], list(p.keys())[:5]
assert len(p["mu"]) == 4 and all(s == b"done" for s in p["status"][:])'
fi

# --- a finished point is never rerun ------------------------------------------------------
stamp=$(stat -c %Y grid/points/*.h5 | md5sum)
out=$("$bin" sweep grid.toml 2>&1); rc=$?
check "rerun exits 0 (got $rc)" test $rc -eq 0
check "rerun has nothing to run" grep -q '4 done, 0 failed before); 0 to run' <<< "$out"
check "rerun touched no result" test "$stamp" = "$(stat -c %Y grid/points/*.h5 | md5sum)"

# --- killed and restarted: only the unfinished points run ---------------------------------
sed -e 's/"run.strain=1"/"run.strain=4"/' -e 's/output = "grid"/output = "killed"/' grid.toml > killed.toml
"$bin" sweep killed.toml --jobs 1 > killed1.log 2>&1 &
pid=$!
results() { ls "$1"/points/*.h5 2>/dev/null | grep -vE '\.(checkpoint|interrupted)\.h5$'; }
# Pids of granrheo processes whose command line holds $1 (read from /proc: no procps needed).
running() {
  local d c
  for d in /proc/[0-9]*; do
    [[ "$(cat "$d/comm" 2>/dev/null)" == granrheo ]] || continue
    c=$(tr '\0' ' ' < "$d/cmdline" 2>/dev/null) || continue
    [[ "$c" == *"$1"* ]] && echo "${d#/proc/}"
  done
  return 0
}
# Stop it while a point after the first finished one runs (not while one ends: that point
# would finish with its result and leave no checkpoint).
live_point() {  # the result files named on the command lines of the running points
  local p
  for p in $(running killed/points); do tr '\0' '\n' < "/proc/$p/cmdline" 2>/dev/null | sed -n 's/^output.file="\(.*\)"$/\1/p'; done
}
for _ in $(seq 600); do
  finished=$(results killed)
  live=$(live_point)
  [[ -n "$finished" && -n "$live" ]] && ! grep -qxF -f <(echo "$finished") <<< "$live" && break
  sleep 0.05
done
kill -TERM "$pid"; wait "$pid"; rc=$?
first=$(results killed | wc -l)
check "the point stopped with the sweep left a checkpoint" test -n "$(ls killed/points/*.checkpoint.h5 2>/dev/null)"
check "interrupted sweep exits 143 (got $rc)" test $rc -eq 143
check "interrupted with 1 to 3 points done (got $first)" test "$first" -ge 1 -a "$first" -le 3
check "no temporary or failure left" test -z "$(find killed -name '*.tmp*' -o -name '*.failed')"
check "no point left running" test -z "$(running killed/points)"
out=$("$bin" sweep killed.toml --jobs 2 2>&1); rc=$?
check "restart exits 0 (got $rc)" test $rc -eq 0
check "restart runs only the $((4 - first)) unfinished points" test "$(grep -c ' done in ' <<< "$out")" -eq $((4 - first))
check "after restart all 4 done" test "$(column killed/index.csv status | grep -c done)" -eq 4
# SIGKILL: the running point dies with the sweep and leaves nothing that looks complete.
rm -rf killed
"$bin" sweep killed.toml --jobs 1 > /dev/null 2>&1 &
pid=$!
# The poll's own answer: asked again, it may fall between two points (each lasts ~1 s).
seen=""
for _ in $(seq 300); do seen=$(running killed/points); [[ -n "$seen" ]] && break; sleep 0.1; done
check "a point runs under the sweep before the kill" test -n "$seen"
sleep 0.5; kill -KILL "$pid"; wait "$pid" 2>/dev/null
# The running point gets SIGTERM with its parent's death and checkpoints before it ends.
for _ in $(seq 600); do [[ -z "$(running killed/points)" ]] && break; sleep 0.05; done
check "SIGKILLed sweep leaves no point running" test -z "$(running killed/points)"
left=$(find killed -name '*.tmp*')
check "SIGKILLed sweep leaves no temporary${left:+ (left: $left)}" test -z "$left"

# --- shards cover every point exactly once ------------------------------------------------
sed 's/output = "grid"/output = "sharded"/' grid.toml > sharded.toml
total=0
for k in 1 2 3; do
  n=$("$bin" sweep sharded.toml --shard $k/3 2>&1 | grep -c ' done in ')
  total=$((total + n))
done
check "3 shards ran 4 points in all (got $total)" test $total -eq 4
check "after all shards the index has every point once" test "$(column sharded/index.csv status | grep -c done)" -eq 4
check "shard results equal the unsharded ones" diff <(column grid/index.csv mu) <(column sharded/index.csv mu)

# --- MPI ranks give the same index as --jobs 2 --------------------------------------------
if command -v mpirun > /dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  out=$(mpirun --oversubscribe -np 2 "$bin" sweep grid.toml --out mpi 2>&1); rc=$?
  check "2-rank mpirun sweep exits 0 (got $rc: $(tail -3 <<< "$out"))" test $rc -eq 0
  check "both ranks ran points" test "$(grep -c 'rank [01]: ' <<< "$out" | head -1)" -eq 4 -a \
        "$(grep -o 'rank [01]:' <<< "$out" | sort -u | wc -l)" -eq 2
  strip() { python3 -c 'import csv,sys
r=list(csv.DictReader(open(sys.argv[1])))
for x in r:
  print(",".join(v for k, v in x.items() if k not in ("wall_seconds", "cpu_seconds")))' "$1"; }
  check "MPI index equals the --jobs 2 index (but for timings)" diff <(strip grid/index.csv) <(strip mpi/index.csv)
  out=$(mpirun --oversubscribe -np 2 "$bin" figure fig1 --preset smoke --out mpifig --no-plot 2>&1); rc=$?
  check "a figure under mpirun: exit 0, drawn once by rank 0 (got $rc)" test $rc -eq 0 -a \
        "$(grep -c '^granrheo figure fig1' <<< "$out")" -eq 1 -a -s mpifig/fig1.h5
fi

# --- chained up- and down-sweep, and whole tables replaced by grid values ------------------
cat > chain.toml <<TOML
scene = "$root/apps/scenes/volume_bagnold.toml"
output = "chain"
set = [$tiny, "run.strain=1"]
[grid]
"drive.shear_rate" = [20.0, 5.0, 10.0]
[chain]
key = "drive.shear_rate"
direction = "both"
set = ["run.strain=0.5"]
TOML
out=$("$bin" sweep chain.toml --jobs 2 2>&1); rc=$?
check "chained sweep exits 0 (got $rc: $(tail -3 <<< "$out"))" test $rc -eq 0
check "6 points: up 5, 10, 20 then down 20, 10, 5" test "$(column chain/index.csv name | tr '\n' ' ')" = \
  "shear_rate-5.0_up shear_rate-10.0_up shear_rate-20.0_up shear_rate-20.0_down shear_rate-10.0_down shear_rate-5.0_down "
check "each starts from its neighbour" test "$(column chain/index.csv start_from | tr '\n' ' ')" = \
  " shear_rate-5.0_up shear_rate-10.0_up shear_rate-20.0_up shear_rate-20.0_down shear_rate-10.0_down "
check "a chained point read its neighbour's state" grep -q 'start_from = ".*shear_rate-5.0_up.h5"' chain/points/shear_rate-10.0_up.log
check "chained points use the chain's strain" grep -q '^strain = 0.5' chain/points/shear_rate-10.0_up.log
check "only the first point compressed from rest" grep -q '^strain = 1.0' chain/points/shear_rate-5.0_up.log
# One chain is one unit: its points run one after another, so on 2 jobs the estimated wall is
# the whole chain's, not half of it (the other worker has nothing to do).
sed 's/direction = "both"/direction = "up"/; s/^output = "chain"/output = "chain-up"/' chain.toml > chain-up.toml
out=$("$bin" sweep chain-up.toml --jobs 2 --threads 1 --estimate 2>&1)
check "a lone chain's estimated wall is its CPU on one thread ($(grep '^estimate:' <<< "$out"))" python3 -c '
import re, sys
w, c = (float(re.search(k + r"=([0-9.e+-]+)", sys.argv[1]).group(1)) for k in ("wall_s", "cpu_s"))
sys.exit(0 if 0.9 * c <= w <= 1.1 * c else 1)' "$out"

# Sub-sweeps: two grids in one sweep, each with its own overrides (and chain).
cat > subs.toml <<TOML
scene = "$root/apps/scenes/quick_coulomb.toml"
output = "subs"
set = [$tiny, "run.strain=1"]
[[sweeps]]
name = "low"
set = ["friction.mu=0.2"]
grid = { "drive.inertial_number" = [0.1, 0.2] }
chain = { key = "drive.inertial_number", set = ["run.strain=0.5"] }
[[sweeps]]
name = "high"
set = ["friction.mu=0.7"]
grid = { "drive.pressure" = [500.0] }
TOML
out=$("$bin" sweep subs.toml --estimate 2>&1); rc=$?
check "sub-sweeps: 3 points in 2 units (exit $rc: $out)" grep -q '^sweep subs.toml: 3 points in 2 units' <<< "$out"
"$bin" sweep subs.toml > /dev/null 2>&1
check "sub-sweeps: names carry the sweep's name" test "$(column subs/index.csv name | tr '\n' ' ')" = \
  "sweep-low_inertial_number-0.1 sweep-low_inertial_number-0.2 sweep-high_pressure-500.0 "
check "sub-sweeps: their own overrides and chain" grep -q '^mu = 0.7' subs/points/sweep-high_pressure-500.0.log
check "sub-sweeps: the chained point starts from its neighbour" test "$(column subs/index.csv start_from | sed -n 2p)" = sweep-low_inertial_number-0.1
bad_sub=$(printf '%s\n' "scene = \"$root/apps/scenes/quick_coulomb.toml\"" 'output = "x"' '[[sweeps]]' 'name = "a"' 'set = []' > badsub.toml; "$bin" sweep badsub.toml 2>&1)
check "a sub-sweep without a grid is named ($bad_sub)" grep -q 'sweeps\[0\] has no grid' <<< "$bad_sub"

cat > tables.toml <<TOML
scene = "$root/apps/scenes/quick_coulomb.toml"
output = "tables"
set = [$tiny, "run.strain=1"]
[grid]
friction = [{law = "coulomb", mu = 0.2}, {law = "tanh", critical_force_pd2 = 0.1}]
[[points]]
name = "broken"
set = ["run.start_from=\"$tmp/no-such-run.h5\""]
TOML
out=$("$bin" sweep tables.toml --jobs 2 2>&1); rc=$?
check "a failed point gives exit 4 (got $rc)" test $rc -eq 4
check "the failed point is reported" grep -q 'broken FAILED' <<< "$out"
check "the others finished" test "$(column tables/index.csv status | tr '\n' ' ')" = "done done failed "
check "the failure's message is in the index" grep -q 'broken,failed.*no such file' tables/index.csv
check "a table value replaced the Coulomb scene's friction" grep -q '^law = "tanh"' tables/points/friction-critical_force_pd2-0.1-law-tanh.log
out=$("$bin" sweep tables.toml 2>&1); rc=$?
check "a failed point is not rerun by default" grep -q '0 to run' <<< "$out"

# --- bad input: a clear error, exit 2, nothing written -------------------------------------
bad() {  # bad NAME EXPECTED TOML
  printf '%s\n' "$3" > bad.toml
  rm -rf badout
  err=$("$bin" sweep bad.toml 2>&1); rc=$?
  check "$1: exit 2 (got $rc: $err)" test $rc -eq 2
  check "$1: message names it ($err)" grep -q -- "$2" <<< "$err"
  check "$1: nothing written" test ! -e badout
}
base="scene = \"$root/apps/scenes/quick_coulomb.toml\"
output = \"badout\""
bad "unknown key" 'grids is not a known sweep key: allowed at the top level scene, output, set, unset, grid, chain, sweeps, points' \
  "$base
[grids]
\"friction.mu\" = [0.1]"
bad "empty grid axis" 'grid."friction.mu" = \[\] is empty' "$base
[grid]
\"friction.mu\" = []"
bad "no points" 'the sweep has no points' "$base"
bad "bad key in point 3" 'point 3 of 3 (mus-0.3): .*friction.mus is not a known key (did you mean friction.mu?)' \
  "$base
[[points]]
set = [\"friction.mu=0.1\"]
[[points]]
set = [\"friction.mu=0.2\"]
[[points]]
set = [\"friction.mus=0.3\"]"
bad "invalid value in a grid point" 'point 2 of 2 (mu--1.0): .*friction.mu = -1 is out of range' "$base
[grid]
\"friction.mu\" = [0.5, -1.0]"
bad "an engine that cannot run a point, refused before any point runs" \
  'point 2 of 2 (kind-rigid): .*engine.kind = "rigid" does not offer imposed pressure on plates' "$base
[grid]
\"engine.kind\" = [\"soft\", \"rigid\"]"
bad "chain along a missing axis" 'chain.key = "drive.shear_rate" is not a grid axis: allowed "friction.mu"' "$base
[grid]
\"friction.mu\" = [0.5]
[chain]
key = \"drive.shear_rate\""
bad "missing scene" 'cannot read the file' "scene = \"$tmp/none.toml\"
output = \"badout\"
[grid]
\"friction.mu\" = [0.5]"
touch afile
printf '%s\n' "scene = \"$root/apps/scenes/quick_coulomb.toml\"" 'output = "afile/sub"' '[grid]' '"friction.mu" = [0.5]' > bad.toml
err=$("$bin" sweep bad.toml 2>&1); rc=$?
check "unwritable output folder: exit 2 (got $rc)" test $rc -eq 2
check "unwritable output folder: named ($err)" grep -q 'output folder "afile/sub" cannot be written' <<< "$err"
err=$("$bin" sweep grid.toml --shard 4/3 2>&1); rc=$?
check "bad shard: exit 2 ($err)" test $rc -eq 2
check "bad shard: named" grep -q -- '--shard 4/3 is invalid: allowed K/N' <<< "$err"
out=$("$bin" sweep grid.toml --out estimate-only --estimate 2>&1); rc=$?
check "--estimate exits 0 and writes nothing" test $rc -eq 0 -a ! -e estimate-only
check "--estimate prints the estimate" grep -q '^estimate: particle_steps=' <<< "$out"
# The points' estimate notes, each once with the number of points it concerns.
cat > volume.toml <<TOML
scene = "$root/apps/scenes/volume_bagnold.toml"
output = "volume"
[grid]
"drive.shear_rate" = [5.0, 10.0, 20.0]
TOML
out=$("$bin" sweep volume.toml --estimate 2>&1); rc=$?
check "a volume-imposed sweep's estimate exits 0 (got $rc)" test $rc -eq 0
check "... and says once, for its 3 points, what the price leaves out ($out)" \
  test "$(grep -c '^  (3 points: imposed volume: priced at the calibration.s contacts per grain' <<< "$out")" -eq 1

finish
