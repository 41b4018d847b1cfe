// Paper 3.2, two-pass convex cutting, in the slice renderer (GLSL: render/shaders/slice/clip_depth_test.glsl).
#include "render/slice/passes.h"

namespace incise::slice {

namespace {

// 3.2: convex cutting in two passes: the part in front of the front faces (depth test
// "less"), then the part behind the back faces ("greater"), composited in that order.
class TwoPass final : public SliceClipTechnique {
 public:
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::TwoPass); }
  int prepare(const SliceClipFrame&) override { return 2; }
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
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeTwoPass() { return std::make_unique<TwoPass>(); }

}  // namespace incise::slice
