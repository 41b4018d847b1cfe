// Paper 3.5, the shadow test, in the slice renderer (GLSL: render/shaders/slice/clip_shadow_test.glsl).
#include "render/slice/passes.h"

namespace incise::slice {

namespace {

// 3.5: convex probing or cutting by two shadow tests, result to alpha, alpha test.
class ShadowTest final : public SliceClipTechnique {
 public:
  explicit ShadowTest(ClipMode mode) : mode_(mode) {
    // The depth textures are plain; these samplers make their units shadow lookups.
    shadow_ = gl::Sampler::create();
    const auto& g = gl::fn();
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  }
  ~ShadowTest() override {
    gl::fn().glBindSampler(unit::SliceClip0, 0);
    gl::fn().glBindSampler(unit::SliceClip1, 0);
  }
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::ShadowTest); }
  int prepare(const SliceClipFrame& f) override {
    faces_.frontAndBack(f);
    // Probing keeps z_front < z <= z_back, cutting z <= z_front or z > z_back.
    hasTiles_ = f.tile > 0;
    if (hasTiles_) {
      const std::vector<float> front = readDepthTexture(faces_.closedFront(), f.width, f.height);
      const std::vector<float> back = readDepthTexture(faces_.back(), f.width, f.height);
      if (mode_ == ClipMode::Probe) {
        tileRanges(tiles_, 1, 0, f, &front, &back);
      } else {
        tileRanges(tiles_, 2, 0, f, nullptr, &front);
        tileRanges(tiles_, 2, 1, f, &back, nullptr);
      }
    }
    // Probing starts on the front faces, cutting (skin only: variantFor refuses its surface
    // model) on the back faces.
    surface_ = f.clipSurfaceNormals;
    if (surface_) faces_.surface(f, mode_ == ClipMode::Cut);
    return 1;
  }
  bool bindClipSurface(int, const gl::Program& p) override {
    if (surface_) faces_.bindSurface(p);
    return surface_;
  }
  void beginSweep(int, const gl::Program& p, const SliceClipFrame&) override {
    p.use();
    bindPassTexture(GL_TEXTURE_2D, unit::SliceClip0, faces_.closedFront(), p, "uShadowFront");
    bindPassTexture(GL_TEXTURE_2D, unit::SliceClip1, faces_.back(), p, "uShadowBack");
    gl::fn().glBindSampler(unit::SliceClip0, shadow_.id());
    gl::fn().glBindSampler(unit::SliceClip1, shadow_.id());
    gl::fn().glUniform1i(p.uniform("uCut"), mode_ == ClipMode::Cut ? 1 : 0);
    gl::fn().glDisable(GL_DEPTH_TEST);
  }

  const SliceTileDepths* keptDepths(int, int& first, int& n) const override {
    first = 0;
    n = tiles_.count;
    return hasTiles_ ? &tiles_ : nullptr;
  }

 private:
  ClipMode mode_;
  FacePass faces_;
  gl::Sampler shadow_;
  SliceTileDepths tiles_;
  bool hasTiles_ = false;
  bool surface_ = false;
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeShadowTest(ClipMode mode) { return std::make_unique<ShadowTest>(mode); }

}  // namespace incise::slice
