#pragma once
// The viewer's window: a GLFW window with an OpenGL 4.5 core context, presented to the
// renderers as a gl::GlContext (its own function table through glfwGetProcAddress, so it
// coexists with OSMesa). Input arrives through the callbacks of an InputSink.
#include <string>

#include "render/gl/context.h"

struct GLFWwindow;

namespace incise::viewer {

class InputSink {
 public:
  virtual ~InputSink() = default;
  virtual void onKey(int key, int action, int mods) = 0;
  virtual void onButton(int button, int action, int mods) = 0;
  virtual void onCursor(double x, double y) = 0;
  virtual void onScroll(double dx, double dy) = 0;
  // An exception escaped a handler (it must not unwind through GLFW's C code).
  virtual void onError(const std::string& what) = 0;
};

class Window final : public gl::GlContext {
 public:
  // Throws std::runtime_error with GLFW's reason (no DISPLAY, no 4.5 core context).
  Window(int width, int height, const std::string& title);
  ~Window() override;

  void swapBuffers() override;
  void* getProcAddress(const char* name) const override;
  gl::Backend backend() const override { return gl::Backend::Glfw; }

  GLFWwindow* handle() const { return window_; }
  void setSink(InputSink* sink);
  bool shouldClose() const;
  void requestClose();
  void setTitle(const std::string& title);
  // Framebuffer size in pixels (the window may have been resized).
  void framebufferSize(int& w, int& h) const;
  void cursor(double& x, double& y) const;
  // Waits for input up to `seconds` (0: polls).
  static void waitEvents(double seconds);

 protected:
  void makeCurrentImpl() override;

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace incise::viewer
