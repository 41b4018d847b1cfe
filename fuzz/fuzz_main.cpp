// One libFuzzer harness: INCISE_FUZZ_TARGET names the target of fuzz_targets.cpp.
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const incise::fuzz::Target* target = [] {
    const auto* t = incise::fuzz::findTarget(INCISE_FUZZ_TARGET);
    if (!t) {
      std::fprintf(stderr, "unknown fuzz target %s\n", INCISE_FUZZ_TARGET);
      std::abort();
    }
    return t;
  }();
  target->run(data, size);
  return 0;
}
