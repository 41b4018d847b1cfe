#!/usr/bin/env bash
# Renders the image strip of docs/optical-model.md: the lit segmentation phantom cut by a
# sphere, with each clip-surface model, at dx = 2, 1, 0.5, 0.25 mm, by the CPU reference
# integrating at exactly that dx. Needs a build (scripts/setup.sh).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$here/docs/images"
mkdir -p "$out"
scene="$(mktemp --suffix=.json)"
trap 'rm -f "$scene"' EXIT
for model in skin impregnation surface; do
  cat > "$scene" <<JSON
{
  "volume": {"phantom": "segmentation", "phantom_size": 80},
  "camera": {"target": [0, 0, 0], "distance": 420, "azimuth": 30, "elevation": 20, "fov_y": 30, "near": 200, "far": 700},
  "transfer_function": {"preset": "ct-soft-tissue"},
  "render": {"width": 160, "height": 160, "background": [0.08, 0.08, 0.1]},
  "clip": {"technique": "analytic", "mode": "cut",
           "objects": [{"shape": "sphere", "centre": [-10, -45, 25], "radius": 45}]},
  "shading": {"enabled": true, "clip_surface": "$model", "weight": "linear", "layer_thickness_mm": 3}
}
JSON
  for dx in 2 1 0.5 0.25; do
    "$here/build/app/incise" render --scene "$scene" --backend cpu --step "$dx" --reference-step "$dx" \
      --out "$out/convergence-$model-dx$dx.png"
  done
done
