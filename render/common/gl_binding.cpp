#include "render/common/gl_binding.h"

namespace incise {

void bindTexture(GLuint unit, GLenum target, GLuint texture) {
  const auto& g = gl::fn();
  g.glActiveTexture(GL_TEXTURE0 + unit);
  g.glBindTexture(target, texture);
  g.glActiveTexture(GL_TEXTURE0);
}

}  // namespace incise
