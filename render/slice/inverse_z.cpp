// Paper 3.4, the 1/z mapping (convex cutting), in the slice renderer (GLSL: render/shaders/slice/clip_inverse_z.glsl,
// inverse_z_mid_scale.frag).
#include "render/slice/passes.h"

namespace incise::slice {

namespace {

// 3.4: convex cutting in one pass by the 1/z mapping; no depth test at all.
class InverseZ final : public SliceClipTechnique {
 public:
  InverseZ() : midScale_("slice/inverse_z_mid_scale.frag") {}
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::InverseZ); }
  int prepare(const SliceClipFrame& f) override {
    const auto& g = gl::fn();
    faces_.frontAndBack(f);
    if (!ms_ || msW_ != f.width || msH_ != f.height) {
      ms_ = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_2D, ms_.id());
      g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_RG32F, f.width, f.height);
      g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      msW_ = f.width;
      msH_ = f.height;
    }
    midScale_.program().use();
    bindPassTexture(GL_TEXTURE_2D, unit::SliceClip0, faces_.closedFront(), midScale_.program(), "uZFront");
    bindPassTexture(GL_TEXTURE_2D, unit::SliceClip1, faces_.back(), midScale_.program(), "uZBack");
    midScale_.run(ms_.id(), -1, f.width, f.height);
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
    surface_ = f.clipSurfaceNormals;        // the skin model (variantFor refuses the surface model)
    if (surface_) faces_.surface(f, true);  // the cut's far part starts on the back faces
    return 1;
  }
  bool bindClipSurface(int, const gl::Program& p) override {
    if (surface_) faces_.bindSurface(p);
    return surface_;
  }
  void beginSweep(int, const gl::Program& p, const SliceClipFrame&) override {
    p.use();
    bindPassTexture(GL_TEXTURE_2D, unit::SliceClip0, ms_.id(), p, "uZMidScale");
    gl::fn().glDisable(GL_DEPTH_TEST);
  }

 private:
  FacePass faces_;
  FullscreenPass midScale_;
  gl::Texture ms_;
  int msW_ = 0, msH_ = 0;
  bool surface_ = false;
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeInverseZ() { return std::make_unique<InverseZ>(); }

}  // namespace incise::slice
