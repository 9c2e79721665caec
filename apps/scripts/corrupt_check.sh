#!/usr/bin/env bash
# Damages copies of a result or checkpoint file (random bytes overwritten, or cut at a random
# offset) and runs a reader on each: every copy must either be read (exit 0: the damage hit
# bytes nothing reads) or be refused with a one-line message and exit 2 -- never a crash, a
# hang or another exit status.
#   corrupt_check.sh FILE [--copies N] [--bytes B] [--truncate] [--reader network|resume]
#                    [--bin PATH]
# Defaults: 100 copies, 20 bytes each, reader `granrheo network` (resume: `granrheo resume`,
# for checkpoints). Prints the counts; exits non-zero if any copy crashed or hung.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/build/bin/granrheo" copies=100 bytes=20 truncate=0 reader=network file=""
while (($#)); do
  case "$1" in
    --copies) copies="$2"; shift 2 ;;
    --bytes) bytes="$2"; shift 2 ;;
    --truncate) truncate=1; shift ;;
    --reader) reader="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    -*) echo "corrupt_check.sh: unknown option '$1' (allowed --copies --bytes --truncate --reader --bin)" >&2; exit 2 ;;
    *) file="$1"; shift ;;
  esac
done
[[ -f "$file" ]] || { echo "corrupt_check.sh: FILE missing or not a file: '$file'" >&2; exit 2; }
case "$reader" in network|resume) ;; *) echo "corrupt_check.sh: --reader '$reader' (allowed network, resume)" >&2; exit 2 ;; esac
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
read_ok=0 refused=0 bad=0
for ((k = 1; k <= copies; ++k)); do
  copy="$tmp/copy.h5"
  python3 - "$file" "$copy" "$k" "$bytes" "$truncate" <<'PY'
import random, sys
src, dst, seed, count, cut = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5] == "1"
data = bytearray(open(src, "rb").read())
rng = random.Random(seed)
if cut:
    data = data[: rng.randrange(len(data))]
else:
    for _ in range(count):
        data[rng.randrange(len(data))] = rng.randrange(256)
open(dst, "wb").write(data)
PY
  set +e
  extra=(); [[ $reader == resume ]] && extra=(--quiet)
  (cd "$tmp" && timeout 120 "$bin" "$reader" "$copy" "${extra[@]}" > "$tmp/out" 2>&1)
  rc=$?
  set -e
  lines=$(grep -c 'granrheo: ' "$tmp/out" || true)
  if [[ $rc -eq 0 ]]; then read_ok=$((read_ok + 1))
  elif [[ $rc -eq 2 && $lines -ge 1 ]]; then refused=$((refused + 1))
  else bad=$((bad + 1)); echo "copy $k: exit $rc: $(tail -2 "$tmp/out" | tr '\n' ' ' | cut -c1-300)"
  fi
done
echo "$copies copies ($([[ $truncate -eq 1 ]] && echo "cut at random offsets" || echo "$bytes random bytes each")), reader $reader: $refused refused with a message, $read_ok read, $bad crashed or hung"
[[ $bad -eq 0 ]]
