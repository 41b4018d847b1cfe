#!/usr/bin/env bash
# The mutation test of issue 14: flip random bytes (nine in ten in the first 2 KiB) of two
# real DICOM files and run `incise info` on each mutant, alone in its folder. Counts the
# runs that died from a signal (abort, crash) or hung; every other exit (0 = read, 1 = refused
# with a message) is fine. Fixed seeds, so runs before and after a change see the same mutants.
#   scripts/dicom-mutation-test.sh [INCISE_BINARY] [KEEP_DIR]
# KEEP_DIR (optional) receives a copy of every mutant that died, named SOURCE-SEED.dcm.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
incise="${1:-$here/build/app/incise}"
keep="${2:-}"
data="${INCISE_SHARED_DATA:-$here/../shared/data}/dcm_qa_ts-transfer-syntaxes/In"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -n "$keep" ] && mkdir -p "$keep"

mutate() {  # mutate SOURCE SEED OUT
  python3 - "$1" "$2" "$3" <<'PY'
import random, sys
src, seed, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
data = bytearray(open(src, 'rb').read())
rng = random.Random(seed)
for _ in range(rng.randint(1, 8)):
    pos = rng.randrange(min(2048, len(data))) if rng.random() < 0.9 else rng.randrange(len(data))
    data[pos] ^= rng.randint(1, 255)
open(out, 'wb').write(data)
PY
}

total_bad=0
for spec in "5.dcm 150 5000" "1.dcm 100 1000"; do
  read -r file count base <<< "$spec"
  signalled=0; hung=0; refused=0; read_ok=0
  for ((i = 0; i < count; ++i)); do
    seed=$((base + i))
    dir="$work/$seed"; mkdir -p "$dir"
    mutate "$data/$file" "$seed" "$dir/$file"
    timeout -s KILL 120 "$incise" info "$dir/$file" > "$dir/out" 2> "$dir/err"
    rc=$?
    if [ $rc -eq 0 ]; then read_ok=$((read_ok + 1))
    elif [ $rc -eq 1 ]; then refused=$((refused + 1))
    else
      if [ $rc -eq 137 ]; then hung=$((hung + 1)); else signalled=$((signalled + 1)); fi
      echo "  $file seed $seed: exit $rc: $(grep -v '^$' "$dir/err" | tail -n 1 | cut -c1-200)"
      [ -n "$keep" ] && cp "$dir/$file" "$keep/${file%.dcm}-$seed.dcm"
    fi
    rm -rf "$dir"
  done
  echo "$file: $count mutants: $read_ok read, $refused refused with a message, $signalled died from a signal, $hung hung (killed after 120 s)"
  total_bad=$((total_bad + signalled + hung))
done
echo "total died or hung: $total_bad"
[ "$total_bad" -eq 0 ]
