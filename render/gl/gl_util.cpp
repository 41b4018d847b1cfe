#include "render/gl/gl_util.h"

#include <cstdio>
#include <cstring>

namespace incise::gl {

const char* glErrorName(GLenum e) {
  switch (e) {
    case GL_NO_ERROR:
      return "GL_NO_ERROR";
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case GL_STACK_OVERFLOW:
      return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW:
      return "GL_STACK_UNDERFLOW";
    default:
      return "unknown GL error";
  }
}

namespace {
std::string hex(unsigned v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", v);
  return buf;
}
const char* framebufferStatusName(GLenum s) {
  switch (s) {
    case GL_FRAMEBUFFER_UNDEFINED:
      return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
      return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
      return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER:
      return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
    case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER:
      return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
    case GL_FRAMEBUFFER_UNSUPPORTED:
      return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
      return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS:
      return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
    default:
      return "unknown framebuffer status";
  }
}
}  // namespace

void checkGlError(const std::string& operation) {
  const auto& g = fn();
  std::string errors;
  for (int i = 0; i < 16; ++i) {  // bounded: a lost context may report errors forever
    const GLenum e = g.glGetError();
    if (e == GL_NO_ERROR) break;
    errors += (errors.empty() ? "" : ", ") + std::string(glErrorName(e)) + " (" + hex(e) + ")";
  }
  if (!errors.empty()) throw GlError(operation + ": " + errors);
}

void checkFramebuffer(const std::string& what, GLenum target) {
  const GLenum s = fn().glCheckFramebufferStatus(target);
  if (s != GL_FRAMEBUFFER_COMPLETE)
    throw GlError(what + ": framebuffer incomplete: " + framebufferStatusName(s) + " (" + hex(s) + ")");
}

ColorTarget makeColorTarget(int width, int height, GLenum internalFormat) {
  if (internalFormat != GL_RGBA32F && internalFormat != GL_RGBA16F)
    throw std::invalid_argument("makeColorTarget: expected GL_RGBA32F or GL_RGBA16F, got " + hex(internalFormat));
  const auto& g = fn();
  ColorTarget t;
  t.width = width;
  t.height = height;
  t.format = internalFormat;
  t.colour = Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, t.colour.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, internalFormat, width, height);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  g.glBindTexture(GL_TEXTURE_2D, 0);
  t.fbo = Framebuffer::create();
  ScopedFramebuffer bind(t.fbo.id());
  g.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.colour.id(), 0);
  const GLenum drawBuffer = GL_COLOR_ATTACHMENT0;
  g.glDrawBuffers(1, &drawBuffer);
  checkFramebuffer("colour target " + std::to_string(width) + "x" + std::to_string(height));
  checkGlError("makeColorTarget");
  return t;
}

ImageRGBA readColor(GLuint fbo, int width, int height, GLenum attachment) {
  const auto& g = fn();
  ImageRGBA img;
  img.width = width;
  img.height = height;
  img.rgba.resize(size_t(width) * height * 4);
  std::vector<float> rows(img.rgba.size());
  GLint prevRead = 0;
  g.glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &prevRead);
  g.glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  g.glReadBuffer(attachment);
  g.glPixelStorei(GL_PACK_ALIGNMENT, 4);
  g.glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
  g.glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(prevRead));
  checkGlError("glReadPixels of a " + std::to_string(width) + "x" + std::to_string(height) + " colour attachment");
  const size_t rowFloats = size_t(width) * 4;
  for (int y = 0; y < height; ++y)  // GL row 0 is the bottom
    std::memcpy(&img.rgba[size_t(y) * rowFloats], &rows[size_t(height - 1 - y) * rowFloats], rowFloats * sizeof(float));
  return img;
}

}  // namespace incise::gl
