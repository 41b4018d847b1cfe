#pragma once
// Loud GL errors, framebuffer checks, float render targets and their readback.
#include <stdexcept>
#include <string>

#include "io/image_write.h"
#include "render/gl/handles.h"

namespace incise::gl {

struct GlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* glErrorName(GLenum e);
// Throws GlError "<operation>: GL_INVALID_OPERATION (0x0502)" if glGetError reports
// anything (all queued errors are drained and named).
void checkGlError(const std::string& operation);
// Throws GlError naming `what` and the status unless the bound framebuffer is complete.
void checkFramebuffer(const std::string& what, GLenum target = GL_FRAMEBUFFER);

// A colour render target: an FBO with one float texture attached (RGBA32F by default;
// RGBA8 loses low opacities under blending, so only float formats are accepted).
struct ColorTarget {
  Framebuffer fbo;
  Texture colour;
  int width = 0, height = 0;
  GLenum format = GL_RGBA32F;
};
ColorTarget makeColorTarget(int width, int height, GLenum internalFormat = GL_RGBA32F);

// Reads colour attachment `attachment` of `fbo` as floats; row 0 of the image is the
// top row (GL rows are bottom-up, docs/conventions.md).
ImageRGBA readColor(GLuint fbo, int width, int height, GLenum attachment = GL_COLOR_ATTACHMENT0);
inline ImageRGBA readColor(const ColorTarget& t) { return readColor(t.fbo.id(), t.width, t.height); }

}  // namespace incise::gl
