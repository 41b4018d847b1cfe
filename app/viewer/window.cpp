#include "app/viewer/window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdexcept>

namespace incise::viewer {

namespace {
std::string gLastError;
void onError(int code, const char* description) {
  gLastError = "GLFW error " + std::to_string(code) + ": " + (description ? description : "");
}
InputSink* sinkOf(GLFWwindow* w) { return static_cast<InputSink*>(glfwGetWindowUserPointer(w)); }
template <class F>
void guarded(GLFWwindow* w, F&& f) {
  InputSink* s = sinkOf(w);
  if (!s) return;
  try {
    f(*s);
  } catch (const std::exception& e) {
    s->onError(e.what());
  }
}
}  // namespace

Window::Window(int width, int height, const std::string& title) : GlContext(width, height) {
  glfwSetErrorCallback(onError);
  if (!glfwInit()) throw std::runtime_error("cannot open a window: glfwInit failed (is DISPLAY set?): " + gLastError);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw std::runtime_error("cannot open a window with an OpenGL 4.5 core context: " + gLastError);
  }
  makeCurrentImpl();
  glfwSwapInterval(0);
  initialize();
}

Window::~Window() {
  if (isCurrent()) glfwMakeContextCurrent(nullptr);
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Window::swapBuffers() { glfwSwapBuffers(window_); }
void* Window::getProcAddress(const char* name) const { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

void Window::makeCurrentImpl() {
  if (!isCurrent()) glfwMakeContextCurrent(nullptr);
  glfwMakeContextCurrent(window_);
}

void Window::setSink(InputSink* sink) {
  glfwSetWindowUserPointer(window_, sink);
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    guarded(w, [&](InputSink& s) { s.onKey(key, action, mods); });
  });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
    guarded(w, [&](InputSink& s) { s.onButton(button, action, mods); });
  });
  glfwSetCursorPosCallback(
      window_, [](GLFWwindow* w, double x, double y) { guarded(w, [&](InputSink& s) { s.onCursor(x, y); }); });
  glfwSetScrollCallback(
      window_, [](GLFWwindow* w, double dx, double dy) { guarded(w, [&](InputSink& s) { s.onScroll(dx, dy); }); });
}

bool Window::shouldClose() const { return glfwWindowShouldClose(window_); }
void Window::requestClose() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }
void Window::framebufferSize(int& w, int& h) const { glfwGetFramebufferSize(window_, &w, &h); }
void Window::cursor(double& x, double& y) const { glfwGetCursorPos(window_, &x, &y); }
void Window::waitEvents(double seconds) {
  if (seconds <= 0.0)
    glfwPollEvents();
  else
    glfwWaitEventsTimeout(seconds);
}

}  // namespace incise::viewer
