#pragma once
// A GL context the renderers draw into. One file per platform backend:
//   osmesa_context.cpp  offscreen, Mesa llvmpipe, GL 4.5 core (the default, used by tests)
//   glfw_context.cpp    a window (INCISE_WITH_GLFW)
//   egl_context.cpp     headless EGL, surfaceless or device platform (INCISE_WITH_EGL)
// Every context owns its own function table (gl_functions.h); makeCurrent() makes that
// table the one gl::fn() returns, so switching contexts switches entry points too.
// Offscreen contexts have no useful default framebuffer: render into an FBO.
#include <memory>
#include <string>

#include "render/gl/gl_functions.h"

namespace incise::gl {

enum class Backend { OSMesa, Glfw, Egl };
const char* backendName(Backend b);
Backend backendFromName(const std::string& name);  // throws std::invalid_argument

class GlContext {
 public:
  virtual ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on this thread and selects its function table.
  void makeCurrent();
  bool isCurrent() const { return currentFunctions() == &functions_; }
  // Swaps the window's buffers (a no-op offscreen).
  virtual void swapBuffers() {}
  virtual void* getProcAddress(const char* name) const = 0;
  virtual Backend backend() const = 0;
  int width() const { return width_; }
  int height() const { return height_; }
  // GL_RENDERER / GL_VERSION strings, read when the context was created.
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }
  const GlFunctions& functions() const { return functions_; }

 protected:
  GlContext(int width, int height) : width_(width), height_(height) {}
  // Backends call this once their context is current for the first time: loads the
  // table, checks the version is at least 4.5 core and reads the strings.
  void initialize();
  virtual void makeCurrentImpl() = 0;

 private:
  int width_, height_;
  std::string renderer_, version_;
  GlFunctions functions_;
};

// Creates a context of `backend` whose default framebuffer (or window) is width x height
// and makes it current. Throws std::runtime_error with the platform's reason on failure
// (no display, no EGL device, GL below 4.5).
std::unique_ptr<GlContext> createContext(Backend backend = Backend::OSMesa, int width = 64, int height = 64);
// Whether the backend was built into this executable.
bool backendAvailable(Backend backend);

}  // namespace incise::gl
