#!/usr/bin/env bash
# The mutation test of issue 14: flip random bytes (nine in ten in the first 2 KiB) of two
# real DICOM files and run `incise info` on each mutant, alone in its folder. Counts the
# runs that died from a signal (abort, crash) or hung; every other exit (0 = read, 1 = refused
# with a message) is fine. Fixed seeds, so runs before and after a change see the same mutants.
#   scripts/dicom-mutation-test.sh [INCISE_BINARY] [KEEP_DIR]
# KEEP_DIR (optional) receives a copy of every mutant that died, named SOURCE-SEED.dcm.
# JOBS=N runs N mutants at a time (default: the number of cores). RESULTS=FILE keeps the
# outcome of every mutant ("FILE SEED read|refused|signal|hung [reason]", refusals with their
# message), to compare two builds on the same mutants (diff the files).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
incise="$(realpath "${1:-$here/build/app/incise}")"
keep="${2:-}"
data="${INCISE_SHARED_DATA:-$here/../shared/data}/dcm_qa_ts-transfer-syntaxes/In"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -n "$keep" ] && mkdir -p "$keep" && keep="$(realpath "$keep")"
export incise keep data work

one() {  # one FILE SEED: prints "FILE SEED STATUS [reason]"
  local file=$1 seed=$2 dir="$work/$2"
  mkdir -p "$dir"
  python3 - "$data/$file" "$seed" "$dir/$file" <<'PY'
import random, sys
src, seed, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
data = bytearray(open(src, 'rb').read())
rng = random.Random(seed)
for _ in range(rng.randint(1, 8)):
    pos = rng.randrange(min(2048, len(data))) if rng.random() < 0.9 else rng.randrange(len(data))
    data[pos] ^= rng.randint(1, 255)
open(out, 'wb').write(data)
PY
  timeout -s KILL 120 "$incise" info "$dir/$file" > "$dir/out" 2> "$dir/err"
  local rc=$? status
  case $rc in 0) status=read ;; 1) status=refused ;; 137) status=hung ;; *) status=signal ;; esac
  if [ "$status" = hung ] || [ "$status" = signal ]; then
    echo "$file $seed $status exit $rc: $(grep -v '^$' "$dir/err" | tail -n 1 | cut -c1-200)"
    [ -n "$keep" ] && cp "$dir/$file" "$keep/${file%.dcm}-$seed.dcm"
  elif [ "$status" = refused ]; then
    echo "$file $seed $status: $(grep -v '^$' "$dir/err" | tail -n 1 | sed "s#$dir/##" | cut -c1-300)"
  else
    echo "$file $seed $status"
  fi
  rm -rf "$dir"
}
export -f one

{ for i in $(seq 0 149); do echo "5.dcm $((5000 + i))"; done
  for i in $(seq 0 99); do echo "1.dcm $((1000 + i))"; done; } |
  xargs -P "${JOBS:-$(nproc)}" -n 2 bash -c 'one "$@"' _ > "$work/results"

[ -n "${RESULTS:-}" ] && sort -k1,1 -k2,2n "$work/results" > "$RESULTS"
total_bad=0
for file in 5.dcm 1.dcm; do
  count() { grep -c "^$file [0-9]* $1" "$work/results"; }
  grep -E "^$file [0-9]+ (signal|hung)" "$work/results" | sed 's/^/  /'
  echo "$file: $(grep -c "^$file " "$work/results") mutants: $(count read) read, $(count refused) refused with a message, $(count signal) died from a signal, $(count hung) hung (killed after 120 s)"
  total_bad=$((total_bad + $(count signal) + $(count hung)))
done
echo "total died or hung: $total_bad"
[ "$total_bad" -eq 0 ]
