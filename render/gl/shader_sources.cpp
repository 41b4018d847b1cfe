#include "render/gl/shader_sources.h"

namespace incise::gl {

const char* shaderSource(const std::string& name) {
  for (const auto& s : embeddedShaders())
    if (name == s.name) return s.source;
  return nullptr;
}

}  // namespace incise::gl
