#!/usr/bin/env bash
# Renders a run's force chains with ParaView off screen (Debian: apt-get install paraview
# python3-paraview xvfb): render_force_chains.sh RUN.xdmf OUT.png. A 24-bit virtual screen;
# ParaView 5.11 under Xvfb sometimes fails to open its window ("bad X server connection",
# SIGABRT, about one start in three here), so a start that aborts is tried again, 4 times in all.
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
[[ $# -eq 2 ]] || { echo "usage: $0 RUN.xdmf OUT.png"; exit 2; }
command -v pvbatch > /dev/null && command -v xvfb-run > /dev/null ||
  { echo "render_force_chains: needs pvbatch and xvfb-run (apt-get install paraview python3-paraview xvfb)"; exit 3; }
for try in 1 2 3 4; do
  out=$(xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch "$here/render_force_chains.py" "$1" "$2" 2>&1); rc=$?
  if [[ $rc -ne 134 ]] || ! grep -q "bad X server connection" <<< "$out"; then
    grep "^render_force_chains" <<< "$out" || tail -5 <<< "$out"
    exit $rc
  fi
done
echo "render_force_chains: ParaView could not open a window in 4 tries"
exit 1
