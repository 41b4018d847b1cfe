#pragma once
// Binding helpers shared by the GL renderers: a texture on a named unit
// (render/common/units.h) and a std140 block uploaded to a named binding.
#include "render/common/units.h"
#include "render/gl/gl_functions.h"
#include "render/gl/handles.h"
#include "render/scene.h"

namespace incise {

// Binds `texture` to `unit` (unit::X) and leaves GL_TEXTURE0 active.
void bindTexture(GLuint unit, GLenum target, GLuint texture);

// Uploads `block` (a std140 mirror struct) into `ubo` and binds it to `binding` (block::X).
template <class T>
void uploadBlock(const gl::Buffer& ubo, GLuint binding, const T& block) {
  const auto& g = gl::fn();
  g.glBindBuffer(GL_UNIFORM_BUFFER, ubo.id());
  g.glBufferData(GL_UNIFORM_BUFFER, sizeof(T), &block, GL_DYNAMIC_DRAW);
  g.glBindBufferBase(GL_UNIFORM_BUFFER, binding, ubo.id());
  g.glBindBuffer(GL_UNIFORM_BUFFER, 0);
}

// The GLSL codes of the clip mode and combination (0 probe / 1 cut, 0 union / 1 intersection).
inline int clipModeCode(ClipMode m) { return m == ClipMode::Probe ? 0 : 1; }
inline int clipCombineCode(ClipCombine c) { return c == ClipCombine::Union ? 0 : 1; }

}  // namespace incise
