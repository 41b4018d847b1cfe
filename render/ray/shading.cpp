// The optical model in the ray caster (paper 5.1-5.5): Blinn-Phong with the data gradient
// (shaders/common/shade_phong.glsl, gradient_central.glsl or gradient_texture.glsl) and
// the clip surface models (common/clip_surface_{skin,impregnation,layer}.glsl). Binds the
// ShadingBlock both GL renderers share (render/common/shading_block.h).
#include "render/common/shading_block.h"
#include "render/ray/techniques.h"

namespace incise::ray {

namespace {

class ShadingPart final : public RayPart {
 public:
  void bind(const Frame& f) override { block_.bind(f.scene, f.data, f.key, f.program, f.textures); }

 private:
  ShadingBlock block_;
};

}  // namespace

std::unique_ptr<RayPart> makeShading() { return std::make_unique<ShadingPart>(); }

}  // namespace incise::ray
