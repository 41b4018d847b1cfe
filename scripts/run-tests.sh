#!/usr/bin/env bash
# README command 2: set up, build, and run the whole test suite.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here/build"
ctest --output-on-failure --timeout 900 -j "$(nproc)"
