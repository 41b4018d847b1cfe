#include "render/gl/gl_functions.h"

#include <stdexcept>

namespace incise::gl {

namespace {
thread_local const GlFunctions* tCurrent = nullptr;
}  // namespace

void GlFunctions::load(const ProcLoader& getProcAddress) {
  std::string missing;
  int nMissing = 0;
#define INCISE_GL_LOAD(name, type)                      \
  name = reinterpret_cast<type>(getProcAddress(#name)); \
  if (!name) {                                          \
    if (!missing.empty()) missing += ", ";              \
    missing += #name;                                   \
    ++nMissing;                                         \
  }
  INCISE_GL_FUNCTIONS(INCISE_GL_LOAD)
#undef INCISE_GL_LOAD
  if (nMissing > 0)
    throw std::runtime_error("GL loader: the context lacks " + std::to_string(nMissing) +
                             " entry point(s) of GL 4.5 core: " + missing);
}

int GlFunctions::count() {
  int n = 0;
#define INCISE_GL_COUNT(name, type) ++n;
  INCISE_GL_FUNCTIONS(INCISE_GL_COUNT)
#undef INCISE_GL_COUNT
  return n;
}

const GlFunctions& fn() {
  if (!tCurrent) throw std::logic_error("GL call without a current context: call GlContext::makeCurrent() first");
  return *tCurrent;
}

void setCurrentFunctions(const GlFunctions* table) { tCurrent = table; }
const GlFunctions* currentFunctions() { return tCurrent; }

}  // namespace incise::gl
