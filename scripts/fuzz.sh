#!/usr/bin/env bash
# Runs every libFuzzer harness (fuzz/, docs/fuzzing.md) for SECONDS each (default 60).
#   scripts/fuzz.sh [SECONDS] [TARGET...]
# Builds ./build-fuzz with clang++-14 (-fsanitize=fuzzer,address,undefined) on first use,
# seeds build-fuzz/corpus/<target>/ from ../shared/data (fuzz/make_seeds.py) and the kept
# regressions, and leaves any crasher in build-fuzz/findings/<target>/. Prints one line per
# target: executions, corpus size, findings. Exit 1 when something was found.
# INCISE_FUZZ_BIN=DIR runs the harnesses already built in DIR (no configure or build).
# A finding becomes a regression: minimise it (fuzz_<target> -minimize_crash=1 FILE), copy it
# to fuzz/regressions/<target>/, fix the reader; the normal test suite then reads it.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(nifti nrrd nhdr seg_nrrd dicom_file dicom_series dicom_frames mesh label_table scene transfer_function)
build="$here/build-fuzz"
shared="${INCISE_SHARED_DATA:-$here/../shared/data}"

mapfile -t pkgs < <(sed -n 's/^# fuzz: *//p' "$here/deps/debian-packages.txt")
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || apt-get install -y "$p" || exit 2
done
bin="${INCISE_FUZZ_BIN:-}"
if [ -z "$bin" ] && [ ! -f "$build/build.ninja" ]; then
  cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINCISE_FUZZ=ON \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 > "$build.configure.log" 2>&1 \
    || { cat "$build.configure.log"; exit 2; }
fi
if [ -z "$bin" ]; then
  cmake --build "$build" --target incise_fuzzers --parallel "$(nproc)" > "$build/fuzz-build.log" 2>&1 \
    || { tail -n 40 "$build/fuzz-build.log"; exit 2; }
  bin="$build/fuzz"
fi
mkdir -p "$build"
python3 "$here/fuzz/make_seeds.py" "$shared" "$here" "$build/corpus" || exit 2

# The child processes of the DICOM reader get a null (bad_alloc) for absurd sizes instead of
# taking the machine's memory; leaks are not what these runs look for.
export ASAN_OPTIONS="allocator_may_return_null=1:max_allocation_size_mb=4096:detect_leaks=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
found=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"; findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  [ -d "$here/fuzz/regressions/$t" ] && cp -n "$here/fuzz/regressions/$t"/* "$corpus/" 2>/dev/null
  max_len=65536; timeout=60
  case "$t" in nifti) max_len=400000 ;; dicom_file) max_len=400000; timeout=300 ;; esac
  log="$build/fuzz-$t.log"
  "$bin/fuzz_$t" "$corpus" -max_total_time="$seconds" -max_len="$max_len" -timeout="$timeout" \
    -rss_limit_mb=4096 -malloc_limit_mb=4096 -print_final_stats=1 -artifact_prefix="$findings/" > "$log" 2>&1
  rc=$?
  runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)"
  rate="$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)"
  crashes="$(ls "$findings" | wc -l)"
  echo "$t: ${runs:-?} executions in ${seconds} s (${rate:-?}/s), corpus $(ls "$corpus" | wc -l) files, exit $rc, $crashes finding(s) in $findings"
  [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ] && found=1
done
exit $found
