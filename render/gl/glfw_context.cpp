// A window backend (GLFW: GLX under X11 / Xvfb), OpenGL 4.5 core. Entry points come from
// glfwGetProcAddress of this window's context, so it coexists with OSMesa.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdexcept>
#include <string>

#include "render/gl/context.h"

namespace incise::gl {

namespace {

std::string gLastGlfwError;
void onGlfwError(int code, const char* description) {
  gLastGlfwError = "GLFW error " + std::to_string(code) + ": " + (description ? description : "");
}

// GLFW's library state is shared by all windows: initialised with the first one,
// terminated with the last.
int gWindowCount = 0;

class GlfwContext final : public GlContext {
 public:
  GlfwContext(int width, int height) : GlContext(width, height) {
    glfwSetErrorCallback(onGlfwError);
    if (gWindowCount == 0 && !glfwInit())
      throw std::runtime_error("GLFW: glfwInit failed (is DISPLAY set?): " + gLastGlfwError);
    ++gWindowCount;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, "Incise", nullptr, nullptr);
    if (!window_) {
      release();
      throw std::runtime_error("GLFW: cannot create a 4.5 core window: " + gLastGlfwError);
    }
    makeCurrentImpl();
    initialize();
  }
  ~GlfwContext() override {
    if (isCurrent()) glfwMakeContextCurrent(nullptr);
    glfwDestroyWindow(window_);
    release();
  }

  void swapBuffers() override { glfwSwapBuffers(window_); }
  void* getProcAddress(const char* name) const override { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }
  Backend backend() const override { return Backend::Glfw; }
  GLFWwindow* window() const { return window_; }

 protected:
  void makeCurrentImpl() override {
    // libglvnd skips a glXMakeCurrent to the context it believes is current, but an
    // OSMesa (or EGL) context made current since then has rebound Mesa's dispatch behind
    // its back: release first so the bind really happens.
    if (!isCurrent()) glfwMakeContextCurrent(nullptr);
    glfwMakeContextCurrent(window_);
  }

 private:
  static void release() {
    if (--gWindowCount == 0) glfwTerminate();
  }
  GLFWwindow* window_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> createGlfwContext(int width, int height) {
  return std::make_unique<GlfwContext>(width, height);
}

}  // namespace incise::gl
