// The shared shading binding (render/common/shading_block.h): the std140 mirror of
// shaders/common/optical_model.glsl's ShadingParams and the gradient texture.
#include "render/common/shading_block.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "render/common/gl_binding.h"

namespace incise {

namespace {

struct ShadingParamsGpu {
  float indexGradToWorld[16];
  float texel[4];     // 1 / dims, gradient epsilon
  float material[4];  // ambient, diffuse, specular, shininess
  float layer[4];     // thickness, weight function, visible side, mark
  int32_t info[4];    // light count
  float lightTravel[kMaxLights][4];
  float lightColour[kMaxLights][4];
};
static_assert(sizeof(ShadingParamsGpu) == 64 + 4 * 16 + 2 * 16 * kMaxLights, "ShadingParams: std140 size");
static_assert(offsetof(ShadingParamsGpu, info) == 64 + 3 * 16 && offsetof(ShadingParamsGpu, lightTravel) == 64 + 4 * 16,
              "ShadingParams: std140 offsets");

void put3(float* dst, const glm::dvec3& v, double w = 0.0) {
  dst[0] = float(v.x);
  dst[1] = float(v.y);
  dst[2] = float(v.z);
  dst[3] = float(w);
}

int weightCode(WeightFunction w) {
  switch (w) {
    case WeightFunction::Step:
      return 0;
    case WeightFunction::Linear:
      return 1;
    case WeightFunction::Smooth:
      return 2;
  }
  return 0;
}

}  // namespace

void ShadingBlock::bind(const Scene& scene, const VolumeData& data, VariantKey key, const gl::Program& program,
                        VolumeTextures& textures) {
  const Shading& sh = scene.shading;
  if (int(sh.lights.size()) > kMaxLights)
    throw std::invalid_argument("shading.lights: the GL ray caster takes at most " + std::to_string(kMaxLights) +
                                " lights, got " + std::to_string(sh.lights.size()));
  ShadingParamsGpu p{};
  const Grid& grid = data.grid;
  const glm::dmat3 toWorld =
      grid.direction * glm::dmat3(glm::dvec3(1.0 / grid.spacing.x, 0, 0), glm::dvec3(0, 1.0 / grid.spacing.y, 0),
                                  glm::dvec3(0, 0, 1.0 / grid.spacing.z));
  // The volume texture holds texel values, physical = texel * scale + offset (the ray
  // caster's integer data, render/common/volume_textures.h): on-the-fly differences scale.
  const glm::mat4 m{glm::mat3(toWorld * textures.valueScale())};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) p.indexGradToWorld[c * 4 + r] = m[c][r];
  put3(p.texel, 1.0 / glm::dvec3(grid.dims), 1e-3 * scene.tf.window);
  p.material[0] = float(sh.ambient);
  p.material[1] = float(sh.diffuse);
  p.material[2] = float(sh.specular);
  p.material[3] = float(sh.shininess);
  p.layer[0] = float(sh.layerThicknessMm);
  p.layer[1] = float(weightCode(sh.weight));
  p.layer[2] = scene.clip.mode == ClipMode::Cut ? 1.0f : -1.0f;
  p.layer[3] = sh.markClipSurface ? 1.0f : 0.0f;
  p.info[0] = int(sh.lights.size());
  const glm::dvec3 forward = scene.camera.frame().forward;
  for (size_t i = 0; i < sh.lights.size(); ++i) {
    put3(p.lightTravel[i], sh.lights[i].headlight ? forward : sh.lights[i].direction);
    put3(p.lightColour[i], sh.lights[i].colour);
  }
  uploadBlock(ubo_, block::Shading, p);
  if (key.has(Feature::GradientTexture)) {
    textures.updateGradients(data);
    bindTexture(unit::Gradient, GL_TEXTURE_3D, textures.gradients());
  }
  if (key.has(Feature::GradientOpacity))
    gl::fn().glUniform1f(program.uniform("uOpacityPerGradient"), float(sh.gradientOpacityScaleMm / scene.tf.window));
}

}  // namespace incise
