#include "render/gl/context.h"

#include <stdexcept>

namespace incise::gl {

// Defined by the backend files that are built (see CMakeLists.txt).
std::unique_ptr<GlContext> createOsmesaContext(int width, int height);
#ifdef INCISE_WITH_GLFW
std::unique_ptr<GlContext> createGlfwContext(int width, int height);
#endif
#ifdef INCISE_WITH_EGL
std::unique_ptr<GlContext> createEglContext(int width, int height);
#endif

const char* backendName(Backend b) {
  switch (b) {
    case Backend::OSMesa:
      return "osmesa";
    case Backend::Glfw:
      return "glfw";
    case Backend::Egl:
      return "egl";
  }
  return "?";
}

Backend backendFromName(const std::string& name) {
  if (name == "osmesa") return Backend::OSMesa;
  if (name == "glfw") return Backend::Glfw;
  if (name == "egl") return Backend::Egl;
  throw std::invalid_argument("unknown GL backend '" + name + "'; expected osmesa, glfw or egl");
}

GlContext::~GlContext() {
  if (isCurrent()) setCurrentFunctions(nullptr);
}

void GlContext::makeCurrent() {
  makeCurrentImpl();
  setCurrentFunctions(&functions_);
}

void GlContext::initialize() {
  functions_.load([this](const char* name) { return getProcAddress(name); });
  setCurrentFunctions(&functions_);
  GLint major = 0, minor = 0, profile = 0;
  functions_.glGetIntegerv(GL_MAJOR_VERSION, &major);
  functions_.glGetIntegerv(GL_MINOR_VERSION, &minor);
  functions_.glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  auto str = [&](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(functions_.glGetString(e));
    return std::string(s ? s : "");
  };
  renderer_ = str(GL_RENDERER);
  version_ = str(GL_VERSION);
  if (major * 10 + minor < 45 || !(profile & GL_CONTEXT_CORE_PROFILE_BIT))
    throw std::runtime_error(std::string(backendName(backend())) + " context: expected OpenGL 4.5 core, got '" +
                             version_ + "' (" + renderer_ + ")");
}

bool backendAvailable(Backend backend) {
  switch (backend) {
    case Backend::OSMesa:
      return true;
#ifdef INCISE_WITH_GLFW
    case Backend::Glfw:
      return true;
#endif
#ifdef INCISE_WITH_EGL
    case Backend::Egl:
      return true;
#endif
    default:
      return false;
  }
}

std::unique_ptr<GlContext> createContext(Backend backend, int width, int height) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("createContext: expected a positive size, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  switch (backend) {
    case Backend::OSMesa:
      return createOsmesaContext(width, height);
#ifdef INCISE_WITH_GLFW
    case Backend::Glfw:
      return createGlfwContext(width, height);
#endif
#ifdef INCISE_WITH_EGL
    case Backend::Egl:
      return createEglContext(width, height);
#endif
    default:
      break;
  }
  throw std::runtime_error(std::string("GL backend '") + backendName(backend) + "' was not built (INCISE_WITH_" +
                           (backend == Backend::Glfw ? "GLFW" : "EGL") + "=OFF)");
}

}  // namespace incise::gl
