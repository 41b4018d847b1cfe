// The default backend: an offscreen OSMesa (llvmpipe) context, OpenGL 4.5 core.
// OSMesa needs a client colour buffer for its default framebuffer; the renderers draw
// into FBOs, so the buffer only satisfies OSMesaMakeCurrent.
// context.h (GL/glcorearb.h) must come before GL/osmesa.h (GL/gl.h): gl.h claims the
// GL 1.x version macros, which would hide glcorearb.h's 1.x function-pointer types.
#include "render/gl/context.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

namespace incise::gl {

namespace {

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int width, int height) : GlContext(width, height), buffer_(size_t(width) * height * 4) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw std::runtime_error("OSMesa: OSMesaCreateContextAttribs failed for an OpenGL 4.5 core context");
    makeCurrentImpl();
    initialize();
  }
  ~OsmesaContext() override {
    if (isCurrent()) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx_);
  }

  void* getProcAddress(const char* name) const override { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }
  Backend backend() const override { return Backend::OSMesa; }

 protected:
  void makeCurrentImpl() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width(), height()))
      throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed (" + std::to_string(width()) + "x" +
                               std::to_string(height()) + ")");
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> createOsmesaContext(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace incise::gl
