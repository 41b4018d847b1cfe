#!/usr/bin/env bash
# README command 2: set up, build, and run the whole test suite.
#   1. every test (ctest) on the Release build in ./build;
#   2. the I/O tests again under AddressSanitizer + UndefinedBehaviorSanitizer in
#      ./build-asan: truncated and corrupt files must fail cleanly, never crash.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
jobs="$(nproc)"

echo "== sanitized I/O tests (build-asan)"
cmake -S "$here" -B "$here/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINCISE_SANITIZE=ON > /dev/null
cmake --build "$here/build-asan" --target incise_io_tests --parallel "$jobs"
ASAN_OPTIONS=detect_leaks=1 ctest --test-dir "$here/build-asan" -R '^io\.' --output-on-failure -j "$jobs"

echo "== all tests (build)"
ctest --test-dir "$here/build" --output-on-failure --timeout 900 -j "$jobs"
