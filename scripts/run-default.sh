#!/usr/bin/env bash
# README command 1: set up, build, and render the built-in default scene offscreen.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
mkdir -p "$here/out"
"$here/build/app/incise" render --out "$here/out/default.png"
