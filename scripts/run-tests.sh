#!/usr/bin/env bash
# README command 2: set up, build, and run the whole test suite.
#   1. every test (ctest) on the Release build in ./build;
#   2. the GL-free libraries' tests again under AddressSanitizer + UndefinedBehaviorSanitizer
#      in ./build-asan: io (truncated and corrupt files must fail cleanly, never crash),
#      segmentation (meshes, distance volumes) and the CPU reference. The GL tests stay out:
#      llvmpipe under ASan is too slow for the CI budget.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
jobs="$(nproc)"

echo "== sanitized tests of the GL-free libraries (build-asan)"
cmake -S "$here" -B "$here/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINCISE_SANITIZE=ON > /dev/null
cmake --build "$here/build-asan" --target incise_io_tests incise_segmentation_tests incise_render_core_tests \
  --parallel "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$here/build-asan" -R '^(io|segmentation|render)\.' --output-on-failure -j "$jobs" --timeout 900

echo "== all tests (build)"
ctest --test-dir "$here/build" --output-on-failure --timeout 900 -j "$jobs"
