// Paper 3.2, two-pass convex cutting, in the slice renderer (GLSL: render/shaders/slice/clip_depth_test.glsl).
#include "render/slice/passes.h"

namespace incise::slice {

namespace {

// 3.2: convex cutting in two passes: the part in front of the front faces (depth test
// "less"), then the part behind the back faces ("greater"), composited in that order.
class TwoPass final : public SliceClipTechnique {
 public:
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::TwoPass); }
  int prepare(const SliceClipFrame& f) override {
    surface_ = f.clipSurfaceNormals;
    if (surface_) faces_.surface(f, true);  // the second sweep starts on the back faces
    return 2;
  }
  bool bindClipSurface(int sweep, const gl::Program& p) override {
    if (!surface_ || sweep != 1) return false;
    faces_.bindSurface(p);
    return true;
  }
  void beginSweep(int sweep, const gl::Program& p, const SliceClipFrame& f) override {
    if (sweep == 0)
      faces_.frontAndBack(f, f.compositeFbo);  // z_front, closed by the near plane
    else
      faces_.draw(f, f.compositeFbo, true);  // z_back
    p.use();
    const auto& g = gl::fn();
    g.glEnable(GL_DEPTH_TEST);
    g.glDepthMask(GL_FALSE);
    g.glDepthFunc(sweep == 0 ? GL_LESS : GL_GREATER);
  }

 private:
  FacePass faces_;
  bool surface_ = false;
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeTwoPass() { return std::make_unique<TwoPass>(); }

}  // namespace incise::slice
