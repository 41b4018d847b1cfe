#!/usr/bin/env bash
# Bit-identical render check (issue 10): renders the sample scenes and the scenes in
# tests/data/identical-render/ (one or more per clip technique, slice technique, voxel
# mode, tagging and clip-surface model) with the given incise binary, and compares the
# PNG, the float PFM and the saved scene byte for byte (SHA-256) against the manifest
# (and a refused scene's message, for scenes named *refused*) recorded from main before the render reorganization.
#
#   scripts/check-identical-render.sh [--record] [INCISE_BIN] [OUT_DIR]
#
# --record rewrites the manifest (do this only on purpose: a render change is a change).
# Exit status: 0 when every file matches, 1 when any differs or a render fails.
set -u
here="$(cd "$(dirname "$0")/.." && pwd)"
record=0
if [ "${1:-}" = "--record" ]; then record=1; shift; fi
bin="${1:-$here/build/app/incise}"
out="${2:-$here/build/identical-render}"
manifest="$here/tests/data/identical-render/manifest.sha256"
jobs="${INCISE_JOBS:-2}"
[ -x "$bin" ] || { echo "check-identical-render: no incise binary at $bin" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"

scenes=("$here/sample_data/default-scene.json" "$here/sample_data/segmentation-phantom.json")
for f in "$here"/tests/data/identical-render/*.json; do scenes+=("$f"); done

render_one() {  # bin out scene
  local name; name="$(basename "$3" .json)"
  if "$1" render --scene "$3" --no-cache --float --out "$2/$name.png" --save-scene "$2/$name.scene.json" \
       >"$2/$name.log" 2>&1; then
    [[ "$name" != *refused* ]] || echo "RENDERED $name, which the recorded build refused" >&2
  elif [[ "$name" == *refused* ]]; then
    cp "$2/$name.log" "$2/$name.refusal.txt"  # a refusal is behaviour too: its message is compared
  else
    echo "FAILED to render $name (see $2/$name.log)" >&2
  fi
}
export -f render_one
printf '%s\n' "${scenes[@]}" | xargs -P "$jobs" -I{} bash -c 'render_one "$@"' _ "$bin" "$out" {} || true

(cd "$out" && sha256sum -- *.png *.pfm *.scene.json *.refusal.txt | sort -k2) >"$out/actual.sha256"
if [ "$record" = 1 ]; then
  cp "$out/actual.sha256" "$manifest"
  echo "recorded $(wc -l <"$manifest") checksums from $bin into $manifest"
  exit 0
fi
[ -f "$manifest" ] || { echo "check-identical-render: no manifest $manifest" >&2; exit 1; }
if diff -u "$manifest" "$out/actual.sha256" >"$out/diff.txt"; then
  echo "identical: $(wc -l <"$manifest") files (PNG, PFM, saved scene) of ${#scenes[@]} scenes match byte for byte"
  exit 0
fi
echo "DIFFERENT: renders of $bin differ from the manifest:" >&2
cat "$out/diff.txt" >&2
exit 1
