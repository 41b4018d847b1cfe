#!/usr/bin/env bash
# README command 2: set up, build, and run the whole test suite.
#   1. every test (ctest) on the Release build in ./build;
#   2. the tests of the GL-free libraries (io, segmentation, the render core: CPU reference,
#      optical model, mesh intervals) and the fuzz regression corpus again under
#      AddressSanitizer + UndefinedBehaviorSanitizer in ./build-asan: truncated and corrupt
#      files must fail cleanly, never crash. The GL tests run in step 1 only (llvmpipe under
#      ASan is too slow for CI's 90 minutes).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
jobs="$(nproc)"

echo "== sanitized tests of the GL-free libraries (build-asan)"
cmake -S "$here" -B "$here/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINCISE_SANITIZE=ON > /dev/null
cmake --build "$here/build-asan" --parallel "$jobs" --target incise_io_tests incise_segmentation_tests \
  incise_render_core_tests incise_fuzz_regression_tests
ASAN_OPTIONS=detect_leaks=1 ctest --test-dir "$here/build-asan" -R '^(io|fuzz)\.' --output-on-failure -j "$jobs"
for t in segmentation/incise_segmentation_tests render/incise_render_core_tests; do
  echo "-- $t"
  (cd "$here/build-asan/tests/${t%%/*}" && ASAN_OPTIONS=detect_leaks=1 GTEST_BRIEF=1 "./${t##*/}")
done

echo "== all tests (build)"
ctest --test-dir "$here/build" --output-on-failure --timeout 900 -j "$jobs"
