#!/usr/bin/env bash
# No HDF5 file granrheo writes holds a variable-length string (or any variable-length type):
# one file of each kind - a run file, a checkpoint, a network file, a sweep index, figure
# data - is written on a tiny cell and every attribute and dataset type is checked with h5py's
# low-level API. Prints "N passed, N failed".
set -u
bin=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$here/cli_lib.sh"
cd "$tmp"
python=/usr/bin/python3
if ! "$python" -c 'import h5py' 2>/dev/null; then echo "no h5py (python3-h5py): skipped"; echo "0 passed, 0 failed"; exit 0; fi

tiny=(--set cell.lx_d=6 --set cell.ly_d=6 --set cell.height_d=7 --set run.central_exclusion_d=2
      --set run.transient_strain=0.2 --set run.progress_seconds=0)
# A run file with contact snapshots, and the network file of it.
"$bin" run "$root/apps/scenes/quick_coulomb.toml" "${tiny[@]}" --set run.strain=1 --set output.file='"run.h5"' \
  --set output.snapshot_strain=0.5 --set output.snapshot_contacts=true --quiet > run.log 2>&1
check "run exits 0 ($(tail -2 run.log))" test -s run.h5
"$bin" network run.h5 --output net --no-plot > net.log 2>&1
check "network exits 0 ($(tail -2 net.log))" test -s net.h5
# A checkpoint: a longer run stopped by SIGINT once it has written one.
"$bin" run "$root/apps/scenes/quick_coulomb.toml" "${tiny[@]}" --set run.strain=200 --set output.file='"long.h5"' \
  --set output.checkpoint_minutes=0.002 --quiet > long.log 2>&1 &
pid=$!
for _ in $(seq 600); do [[ -s long.checkpoint.h5 ]] && break; sleep 0.05; done
kill -INT "$pid"; wait "$pid"
check "checkpoint written" test -s long.checkpoint.h5
# A sweep index of one point, and the figure data of fig1's smoke preset.
cat > sweep.toml <<TOML
scene = "$root/apps/scenes/quick_coulomb.toml"
output = "sweep"
set = ["cell.lx_d=6", "cell.ly_d=6", "cell.height_d=7", "run.central_exclusion_d=2", "run.transient_strain=0.2", "run.strain=1", "run.progress_seconds=0"]
[grid]
"friction.mu" = [0.3]
TOML
"$bin" sweep sweep.toml > sweep.log 2>&1
check "sweep index written ($(tail -2 sweep.log))" test -s sweep/index.h5
"$bin" figure fig1 --preset smoke --out fig --no-plot > fig.log 2>&1
check "figure data written ($(tail -2 fig.log))" test -s fig/fig1.h5

for f in run.h5 long.checkpoint.h5 long.interrupted.h5 net.h5 sweep/index.h5 fig/fig1.h5; do
  out=$("$python" - "$f" <<'PY'
import sys
import h5py

def bad_type(t):
    """Why an HDF5 type is not allowed (a variable-length string or sequence), or None."""
    c = t.get_class()
    if c == h5py.h5t.STRING and t.is_variable_str():
        return "a variable-length string"
    if c == h5py.h5t.VLEN:
        return "a variable-length sequence"
    return None

found, checked = [], 0
def visit(name, obj):
    global checked
    where = "/" + name
    if isinstance(obj, h5py.Dataset):
        checked += 1
        why = bad_type(obj.id.get_type())
        if why: found.append(f"{where}: {why}")
    for a in obj.attrs:
        checked += 1
        why = bad_type(obj.attrs.get_id(a).get_type())
        if why: found.append(f"{where}@{a}: {why}")

with h5py.File(sys.argv[1], "r") as f:
    visit("", f)
    f.visititems(visit)
print(f"{checked} types checked", *found, sep="\n")
sys.exit(1 if found or checked == 0 else 0)
PY
)
  check "$f: no variable-length type ($out)" test $? -eq 0
done
finish
