#!/usr/bin/env bash
# Runs the five figure apps of the seed paper with one preset, each in its own folder under
# OUT, and copies the PNGs beside them. Resumable: rerun it and only unfinished points run.
#   bash apps/scripts/reproduce_paper.sh quick figures/      # ~2 hours on 2 cores
#   bash apps/scripts/reproduce_paper.sh smoke /tmp/smoke    # ~30 s
set -euo pipefail
preset=${1:-quick}
out=${2:-figures_$preset}
bin=${GRANRHEO:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/build/bin/granrheo}
mkdir -p "$out"
for f in fig1 fig2 fig3 fig4 fig5; do
  "$bin" figure "$f" --preset "$preset" --out "$out/$f" | tee "$out/$f.log"
  cp "$out/$f/$f.png" "$out/$f.png" 2> /dev/null || true
done
