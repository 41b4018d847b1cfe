#pragma once
// The fuzz targets: one per parser. Each feeds one input to the reader the program uses and
// returns when it was read or refused with an InputError; anything else (a crash, a
// sanitizer report, another exception, an abort) is a finding.
//
// The same functions run in two places: the libFuzzer harnesses (fuzz_main.cpp, built with
// clang++-14 -fsanitize=fuzzer,address when INCISE_FUZZ=ON; scripts/fuzz.sh runs them) and
// the normal test suite, which feeds every file of fuzz/regressions/<target>/ to its target.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace incise::fuzz {

struct Target {
  std::string name;
  std::string what;  // the parser it exercises
  void (*run)(const uint8_t* data, size_t size);
};

const std::vector<Target>& targets();
const Target* findTarget(const std::string& name);

}  // namespace incise::fuzz
