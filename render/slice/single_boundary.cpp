// Paper 3.1, single boundary, in the slice renderer (GLSL: render/shaders/slice/clip_depth_test.glsl).
#include "render/slice/passes.h"

namespace incise::slice {

namespace {

// 3.1: the clip geometry's front faces in the depth buffer; the depth test keeps the
// volume in front of it (cut) or behind it (probe). View-dependent by design (Fig. 9h).
class SingleBoundary final : public SliceClipTechnique {
 public:
  explicit SingleBoundary(ClipMode mode) : mode_(mode) {}
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::SingleBoundary); }
  int prepare(const SliceClipFrame& f) override {
    faces_.draw(f, f.compositeFbo, false);
    // The depth test keeps z < z_front (cut) or z > z_front (probe).
    hasTiles_ = f.tile > 0;
    if (hasTiles_) {
      const std::vector<float> z = readDepthBuffer(f.compositeFbo, f.width, f.height);
      tileRanges(tiles_, 1, 0, f, mode_ == ClipMode::Cut ? nullptr : &z, mode_ == ClipMode::Cut ? &z : nullptr);
    }
    surface_ = f.clipSurfaceNormals && mode_ == ClipMode::Probe;  // a cut ends on the faces, no interval starts there
    if (surface_) faces_.surface(f, false);
    return 1;
  }
  bool bindClipSurface(int, const gl::Program& p) override {
    if (surface_) faces_.bindSurface(p);
    return surface_;
  }
  void beginSweep(int, const gl::Program&, const SliceClipFrame&) override {
    const auto& g = gl::fn();
    g.glEnable(GL_DEPTH_TEST);
    g.glDepthMask(GL_FALSE);
    g.glDepthFunc(mode_ == ClipMode::Cut ? GL_LESS : GL_GREATER);
  }

  const SliceTileDepths* keptDepths(int, int& first, int& n) const override {
    first = 0;
    n = 1;
    return hasTiles_ ? &tiles_ : nullptr;
  }

 private:
  ClipMode mode_;
  FacePass faces_;
  SliceTileDepths tiles_;
  bool hasTiles_ = false;
  bool surface_ = false;
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeSingleBoundary(ClipMode mode) { return std::make_unique<SingleBoundary>(mode); }

}  // namespace incise::slice
