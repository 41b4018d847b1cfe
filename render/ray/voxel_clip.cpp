// ClipTechnique::VoxelBinary / VoxelDistance in the ray caster (paper section 4,
// shaders/ray/clip_voxel.glsl): the clip volume as an R32F 3D texture (mask nearest,
// distance linear), uploaded once per geometry id.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include <glm/gtc/type_ptr.hpp>

#include "render/gl/gl_util.h"
#include "render/ray/techniques.h"

namespace incise::ray {

namespace {

class VoxelClip final : public RayPart {
 public:
  void bind(const Frame& f) override;

 private:
  gl::Texture texture_;
  uint64_t uploadedId_ = 0;
  bool binary_ = false;
};

// Sphere tracing's bound (shaders/ray/clip_voxel.glsl): the distance volume (an EDT, an
// exact SDF sampled, or their min / max) changes by at most one voxel spacing per voxel along
// each axis, so its trilinear interpolant has |d field / d object mm| <= sqrt(3) along any
// unit direction; in world mm the field is scaled by the pose's scale (uClipVoxel.w) and the
// object point moves by at most |pose^-1| per world mm. The factor is the inverse of the
// product: along a unit ray no sign change lies closer than |field| x factor.
double safeStepFactor(const glm::dmat4& pose) {
  const glm::dmat3 a(pose);
  const double scale = std::cbrt(std::abs(glm::determinant(a)));
  const glm::dmat3 inv = glm::inverse(a);
  // Spectral norm of inv: power iteration on inv^T inv (a few steps converge for the
  // similarity and near-similarity poses met here; 1.01 covers what is left).
  const glm::dmat3 m = glm::transpose(inv) * inv;
  glm::dvec3 x(0.577, 0.579, 0.575);
  double lambda = 0.0;
  for (int i = 0; i < 64; ++i) {
    const glm::dvec3 y = m * x;
    lambda = glm::length(y);
    if (!(lambda > 0.0)) return 0.0;
    x = y / lambda;
  }
  const double norm = std::sqrt(lambda) * 1.01;
  if (!(scale > 0.0) || !std::isfinite(norm)) return 0.0;
  return 1.0 / (std::sqrt(3.0) * scale * norm);
}

}  // namespace

void checkVoxelClip(const Scene&, const ClipResources& res) {
  if (!res.gl.volume)
    throw std::invalid_argument("clip: voxel clipping needs a clip volume (resolveClipResources gave none)");
  const ClipVolume& v = *res.gl.volume;
  if (v.distance.size() != v.grid.voxelCount())
    throw std::invalid_argument("clip volume: expected " + std::to_string(v.grid.voxelCount()) + " distances, got " +
                                std::to_string(v.distance.size()));
}

void VoxelClip::bind(const Frame& f) {
  const auto& g = gl::fn();
  const ClipVolume& v = *f.clip.gl.volume;
  const bool binary = f.key.has(Feature::ClipVoxelBinary);
  if (!texture_ || uploadedId_ != f.clip.gl.id || binary_ != binary) {
    texture_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_3D, texture_.id());
    const glm::ivec3 d = v.grid.dims;
    const std::vector<float> mask = binary ? v.binary() : std::vector<float>{};
    g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, d.x, d.y, d.z, 0, GL_RED, GL_FLOAT,
                   binary ? mask.data() : v.distance.data());
    const GLint filter = binary ? GL_NEAREST : GL_LINEAR;
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
    g.glBindTexture(GL_TEXTURE_3D, 0);
    gl::checkGlError("uploading the clip volume (R32F 3D)");
    uploadedId_ = f.clip.gl.id;
    binary_ = binary;
  }
  bindTexture(unit::RayClipVolume, GL_TEXTURE_3D, texture_.id());
  const glm::mat4 w2t(v.worldToTexture());
  g.glUniformMatrix4fv(f.program.uniform("uClipWorldToTex"), 1, GL_FALSE, glm::value_ptr(w2t));
  const double scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(v.pose))));
  g.glUniform4f(f.program.uniform("uClipVoxel"), float(1.0 / v.grid.dims.x), float(1.0 / v.grid.dims.y),
                float(1.0 / v.grid.dims.z), float(scale));
  g.glUniform1i(f.program.uniform("uClipCut"), clipModeCode(f.scene.clip.mode));
  if (f.fastPaths && !binary) g.glUniform1f(f.program.uniform("uClipSafeStep"), float(safeStepFactor(v.pose)));
}

std::unique_ptr<RayPart> makeVoxelClip() { return std::make_unique<VoxelClip>(); }

}  // namespace incise::ray
