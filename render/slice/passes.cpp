#include "render/slice/passes.h"

namespace incise::slice {

void bindPassTexture(GLenum target, GLuint u, GLuint tex, const gl::Program& p, const char* name) {
  const auto& g = gl::fn();
  g.glActiveTexture(GLenum(GL_TEXTURE0 + u));
  g.glBindTexture(target, tex);
  g.glUniform1i(p.uniform(name), GLint(u));
}

}  // namespace incise::slice
