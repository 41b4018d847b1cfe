// Paper 3.3, depth shift (convex probing), in the slice renderer (GLSL: render/shaders/slice/clip_depth_shift.glsl,
// clip_faces_shifted.frag).
#include "render/slice/passes.h"

namespace incise::slice {

namespace {

// 3.3: convex probing in one pass by shifting every depth by -z_front.
class DepthShift final : public SliceClipTechnique {
 public:
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::DepthShift); }
  int prepare(const SliceClipFrame& f) override {
    faces_.frontAndBack(f);
    faces_.draw(f, f.compositeFbo, true, faces_.closedFront());  // z_back - z_front into the depth buffer
    // A fragment is kept for z_front <= z <= z_front + (z_back - z_front) of the buffer.
    hasTiles_ = f.tile > 0;
    if (hasTiles_) {
      const std::vector<float> front = readDepthTexture(faces_.closedFront(), f.width, f.height);
      const std::vector<float> shifted = readDepthBuffer(f.compositeFbo, f.width, f.height);
      tileRanges(tiles_, 1, 0, f, &front, &front, &shifted);
    }
    surface_ = f.clipSurfaceNormals;
    if (surface_) faces_.surface(f, false);  // the probe starts on the front faces
    return 1;
  }
  bool bindClipSurface(int, const gl::Program& p) override {
    if (surface_) faces_.bindSurface(p);
    return surface_;
  }
  void beginSweep(int, const gl::Program& p, const SliceClipFrame&) override {
    const auto& g = gl::fn();
    p.use();
    bindPassTexture(GL_TEXTURE_2D, unit::SliceClip0, faces_.closedFront(), p, "uZFront");
    g.glEnable(GL_DEPTH_TEST);
    g.glDepthMask(GL_FALSE);
    g.glDepthFunc(GL_LEQUAL);
  }

  const SliceTileDepths* keptDepths(int, int& first, int& n) const override {
    first = 0;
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

std::unique_ptr<SliceClipTechnique> makeDepthShift() { return std::make_unique<DepthShift>(); }

}  // namespace incise::slice
