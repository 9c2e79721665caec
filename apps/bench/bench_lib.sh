# Shared by the comparison scripts (source it): key=value parsing and medians.
# field KEY: the value of KEY=value on stdin (first match).
field() { sed -n "s/.*$1=\([^ ]*\).*/\1/p" | head -1; }
# median: the median of the numbers on stdin, one per line.
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
# require_tools BIN: granrheo built and lmp installed, or a message saying how.
require_tools() {
  [[ -x "$1" ]] || { echo "$(basename "$0"): $1 missing: run 'bash setup.sh --with-lammps' first" >&2; exit 1; }
  command -v lmp >/dev/null || { echo "$(basename "$0"): lmp missing: run 'bash setup.sh --with-lammps'" >&2; exit 1; }
}
