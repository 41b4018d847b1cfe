#pragma once
// Work that a dependency may abort (GDCM is built with assertions; a codec may crash or
// allocate without bound) done in a child process, so that a corrupt file becomes an
// InputError naming it instead of taking the program down.
//
// runIsolated forks one child per batch; the child does the items in order and sends each
// result (bytes) back through a pipe. When the child dies inside an item (signal, exit,
// out of memory, past the time bound), that item fails with the reason (the signal and the
// last line the child wrote to stderr, e.g. GDCM's assertion) and a fresh child carries on
// with the next item. The child runs under an address-space limit (setrlimit) so a runaway
// allocation fails inside it; sanitizer builds, which reserve terabytes of shadow memory,
// skip that limit.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace incise {

struct IsolationLimits {
  double secondsPerItem = 120.0;             // wall time for one item (one file)
  uint64_t extraBytes = uint64_t(12) << 30;  // address space the child may add to the parent's
  std::string field = "DICOM";               // InputError field of an item whose child died or hung
};

struct IsolatedResult {
  bool ok = false;
  std::string data;     // what work() returned (ok)
  std::string field;    // InputError field when work() threw one (not ok)
  std::string problem;  // why it failed (not ok)
};

// work(i) runs in the child; it returns the item's result or throws (an InputError keeps its
// field and message, any other exception its what()). `done(i)` runs in the parent as each
// item finishes (progress). The results are in item order.
std::vector<IsolatedResult> runIsolated(size_t count, const std::function<std::string(size_t)>& work,
                                        const IsolationLimits& limits = {},
                                        const std::function<void(size_t)>& done = {});

// True when the process runs under AddressSanitizer (no address-space limit is set then).
bool underAddressSanitizer();

}  // namespace incise
