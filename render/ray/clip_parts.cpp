// Fading (clip.fade_width_mm) and the exploded view (clip.explode_offset_mm) in the ray
// caster (shaders/ray/clip_parts.glsl): the whole ray integrated as the CPU reference's
// traceFadedOrExploded does, on top of the clip technique's intervals (analytic shapes or
// the clip volume; the exploded part's intervals with probe and cut swapped) and its
// distance (fading). Binds the fade width and the explode offset. What these views do not
// draw (a clip-surface model, ray-depth) is refused by the feature matrix
// (render/feature_matrix.cpp), before any technique's check.
#include "render/gl/gl_util.h"
#include "render/ray/techniques.h"

namespace incise::ray {

namespace {

class ClipParts final : public RayPart {
 public:
  void bind(const Frame& f) override {
    const auto& g = gl::fn();
    const ClipSettings& c = f.scene.clip;
    if (f.key.has(Feature::ClipFade))
      g.glUniform2f(f.program.uniform("uFade"), float(c.fadeWidthMm), c.mode == ClipMode::Cut ? 1.0f : -1.0f);
    if (f.key.has(Feature::ClipExplode))
      g.glUniform3f(f.program.uniform("uExplodeOffset"), float(c.explodeOffsetMm.x), float(c.explodeOffsetMm.y),
                    float(c.explodeOffsetMm.z));
  }
};

}  // namespace

std::unique_ptr<RayPart> makeClipParts() { return std::make_unique<ClipParts>(); }

}  // namespace incise::ray
