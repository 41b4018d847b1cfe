// Headless EGL: Mesa's surfaceless platform first, then the first EGL device. No
// pbuffer: the context is made current without a surface and renders into FBOs.
// Where neither platform exists the factory throws and callers (tests) may skip.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "render/gl/context.h"

namespace incise::gl {

namespace {

std::string eglErrorName(EGLint e) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", unsigned(e));
  return buf;
}

template <class F>
F eglProc(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

EGLDisplay openDisplay(std::string& why) {
  auto getPlatformDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!getPlatformDisplay) {
    why = "eglGetPlatformDisplayEXT is missing";
    return EGL_NO_DISPLAY;
  }
  EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy != EGL_NO_DISPLAY && eglInitialize(dpy, nullptr, nullptr)) return dpy;
  why = "surfaceless platform: " + eglErrorName(eglGetError());
  auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  if (!queryDevices) return EGL_NO_DISPLAY;
  EGLDeviceEXT devices[8];
  EGLint n = 0;
  if (!queryDevices(8, devices, &n) || n == 0) {
    why += "; no EGL device";
    return EGL_NO_DISPLAY;
  }
  dpy = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
  if (dpy != EGL_NO_DISPLAY && eglInitialize(dpy, nullptr, nullptr)) return dpy;
  why += "; device platform: " + eglErrorName(eglGetError());
  return EGL_NO_DISPLAY;
}

class EglContext final : public GlContext {
 public:
  EglContext(int width, int height) : GlContext(width, height) {
    std::string why;
    dpy_ = openDisplay(why);
    if (dpy_ == EGL_NO_DISPLAY) throw std::runtime_error("EGL: no headless display (" + why + ")");
    if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");
    // No surface is ever made: any OpenGL-renderable config will do (the default
    // EGL_SURFACE_TYPE, window, has none on the surfaceless platform), or none at all
    // where EGL_KHR_no_config_context exists.
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint nConfigs = 0;
    if (!eglChooseConfig(dpy_, configAttribs, &config, 1, &nConfigs) || nConfigs == 0) {
      const char* ext = eglQueryString(dpy_, EGL_EXTENSIONS);
      if (!ext || !std::strstr(ext, "EGL_KHR_no_config_context")) fail("eglChooseConfig (OpenGL renderable)");
      config = EGL_NO_CONFIG_KHR;
    }
    const EGLint contextAttribs[] = {
        EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, contextAttribs);
    if (ctx_ == EGL_NO_CONTEXT) fail("eglCreateContext (OpenGL 4.5 core)");
    makeCurrentImpl();
    initialize();
  }
  ~EglContext() override { destroy(); }

  void* getProcAddress(const char* name) const override { return reinterpret_cast<void*>(eglGetProcAddress(name)); }
  Backend backend() const override { return Backend::Egl; }

 protected:
  void makeCurrentImpl() override {
    // As for GLX: libglvnd may skip a bind it believes is in place, though another
    // platform's context (OSMesa) has rebound Mesa's dispatch since; release first.
    if (!isCurrent()) eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) fail("eglMakeCurrent (surfaceless)");
  }

 private:
  [[noreturn]] void fail(const char* what) {
    const std::string msg = std::string("EGL: ") + what + " failed: " + eglErrorName(eglGetError());
    destroy();
    throw std::runtime_error(msg);
  }
  void destroy() {
    if (dpy_ == EGL_NO_DISPLAY) return;
    if (isCurrent()) eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, ctx_);
    // No eglTerminate: the display is shared by every context on it (EGL counts no references).
    dpy_ = EGL_NO_DISPLAY;
    ctx_ = EGL_NO_CONTEXT;
  }
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> createEglContext(int width, int height) {
  return std::make_unique<EglContext>(width, height);
}

}  // namespace incise::gl
