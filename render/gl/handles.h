#pragma once
// RAII, move-only owners of GL objects and scoped GL state changes. Each handle deletes
// its object through the function table of the context current at destruction, so a
// handle must die while its context (or one sharing its objects) is current.
#include <utility>

#include "render/gl/gl_functions.h"

namespace incise::gl {

// Kind: a traits type with `static GLuint create()` and `static void destroy(GLuint)`.
template <class Kind>
class Handle {
 public:
  // An empty handle (id 0); create() makes a new object.
  Handle() = default;
  static Handle create() { return Handle(Kind::create()); }
  explicit Handle(GLuint adopt) : id_(adopt) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_ != 0) Kind::destroy(id_);
    id_ = 0;
  }
  GLuint release() { return std::exchange(id_, 0); }

 private:
  GLuint id_ = 0;
};

namespace kinds {
#define INCISE_GL_GEN_KIND(Name, gen, del)               \
  struct Name {                                          \
    static GLuint create() {                             \
      GLuint id = 0;                                     \
      fn().gen(1, &id);                                  \
      return id;                                         \
    }                                                    \
    static void destroy(GLuint id) { fn().del(1, &id); } \
  };
INCISE_GL_GEN_KIND(Texture, glGenTextures, glDeleteTextures)
INCISE_GL_GEN_KIND(Buffer, glGenBuffers, glDeleteBuffers)
INCISE_GL_GEN_KIND(Framebuffer, glGenFramebuffers, glDeleteFramebuffers)
INCISE_GL_GEN_KIND(Renderbuffer, glGenRenderbuffers, glDeleteRenderbuffers)
INCISE_GL_GEN_KIND(VertexArray, glGenVertexArrays, glDeleteVertexArrays)
INCISE_GL_GEN_KIND(Query, glGenQueries, glDeleteQueries)
INCISE_GL_GEN_KIND(Sampler, glGenSamplers, glDeleteSamplers)
#undef INCISE_GL_GEN_KIND
struct Program {
  static GLuint create() { return fn().glCreateProgram(); }
  static void destroy(GLuint id) { fn().glDeleteProgram(id); }
};
// Shaders are created with a stage: Shader(fn().glCreateShader(stage)).
struct Shader {
  static void destroy(GLuint id) { fn().glDeleteShader(id); }
};
}  // namespace kinds

using Texture = Handle<kinds::Texture>;
using Buffer = Handle<kinds::Buffer>;
using Framebuffer = Handle<kinds::Framebuffer>;
using Renderbuffer = Handle<kinds::Renderbuffer>;
using VertexArray = Handle<kinds::VertexArray>;
using Query = Handle<kinds::Query>;
using Sampler = Handle<kinds::Sampler>;
using ProgramHandle = Handle<kinds::Program>;
using ShaderHandle = Handle<kinds::Shader>;

// Scoped state changes: restore what they found.
class ScopedEnable {
 public:
  ScopedEnable(GLenum cap, bool enable) : cap_(cap), was_(fn().glIsEnabled(cap) == GL_TRUE) { set(enable); }
  ~ScopedEnable() { set(was_); }
  ScopedEnable(const ScopedEnable&) = delete;
  ScopedEnable& operator=(const ScopedEnable&) = delete;

 private:
  void set(bool on) const { on ? fn().glEnable(cap_) : fn().glDisable(cap_); }
  GLenum cap_;
  bool was_;
};

class ScopedViewport {
 public:
  ScopedViewport(GLint x, GLint y, GLsizei w, GLsizei h) {
    fn().glGetIntegerv(GL_VIEWPORT, saved_);
    fn().glViewport(x, y, w, h);
  }
  ~ScopedViewport() { fn().glViewport(saved_[0], saved_[1], saved_[2], saved_[3]); }
  ScopedViewport(const ScopedViewport&) = delete;
  ScopedViewport& operator=(const ScopedViewport&) = delete;

 private:
  GLint saved_[4] = {0, 0, 0, 0};
};

// Binds a framebuffer for drawing and reading; restores the previous bindings.
class ScopedFramebuffer {
 public:
  explicit ScopedFramebuffer(GLuint fbo) {
    fn().glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_);
    fn().glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_);
    fn().glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  }
  ~ScopedFramebuffer() {
    fn().glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(draw_));
    fn().glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read_));
  }
  ScopedFramebuffer(const ScopedFramebuffer&) = delete;
  ScopedFramebuffer& operator=(const ScopedFramebuffer&) = delete;

 private:
  GLint draw_ = 0, read_ = 0;
};

}  // namespace incise::gl
