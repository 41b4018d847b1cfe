#pragma once
// The .glsl files of render/shaders/, embedded by the build (cmake/EmbedShaders.cmake
// generates embeddedShaders(); shader_sources.cpp looks names up). Names are file names
// without folders, e.g. "ray/raycast.frag", "ray/clip_analytic.glsl".
#include <string>
#include <vector>

namespace incise::gl {

struct ShaderSource {
  const char* name;
  const char* source;
};
const std::vector<ShaderSource>& embeddedShaders();
// The embedded file `name`, or nullptr when no such file was embedded.
const char* shaderSource(const std::string& name);

}  // namespace incise::gl
