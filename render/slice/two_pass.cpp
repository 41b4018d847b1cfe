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
    if (sweep == 0) {
      faces_.frontAndBack(f, f.compositeFbo);  // z_front, closed by the near plane
      // Sweep 0 keeps z < z_front, sweep 1 z > z_back (the composite depth then holds the
      // back faces as back() does: the same pass).
      hasTiles_ = f.tile > 0;
      if (hasTiles_) {
        const std::vector<float> front = readDepthTexture(faces_.closedFront(), f.width, f.height);
        const std::vector<float> back = readDepthTexture(faces_.back(), f.width, f.height);
        tileRanges(tiles_, 2, 0, f, nullptr, &front);
        tileRanges(tiles_, 2, 1, f, &back, nullptr);
      }
    } else {
      faces_.draw(f, f.compositeFbo, true);  // z_back
    }
    p.use();
    const auto& g = gl::fn();
    g.glEnable(GL_DEPTH_TEST);
    g.glDepthMask(GL_FALSE);
    g.glDepthFunc(sweep == 0 ? GL_LESS : GL_GREATER);
  }

  const SliceTileDepths* keptDepths(int sweep, int& first, int& n) const override {
    first = sweep;
    n = 1;
    return hasTiles_ ? &tiles_ : nullptr;
  }

 private:
  FacePass faces_;
  bool surface_ = false;
  SliceTileDepths tiles_;
  bool hasTiles_ = false;
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeTwoPass() { return std::make_unique<TwoPass>(); }

}  // namespace incise::slice
