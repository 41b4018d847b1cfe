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
  glm::vec3 insideLo_{0.0f}, insideHi_{0.0f};  // the clip bounds (clipInsideBounds)
};

}  // namespace

// The clip bounds of shaders/ray/clip_voxel.glsl, in clip texture coordinates ((index + 0.5) /
// dims): a box outside which every read of the clip volume is outside (distance >= 0, mask 0).
// The voxels inside (distance < 0, the mask's 1) span [lo, hi] in index space. The mask's voxel
// i covers texture coordinates [i, i + 1) / dims (nearest): one voxel of margin each side for
// float rounding. A trilinear sample is inside only in a cell with an inside corner, (lo - 1,
// hi + 1) in index space: one more voxel of margin. A side where the inside voxels touch the
// grid's edge is unbounded (GL_CLAMP_TO_EDGE repeats the edge voxel). No inside voxel: a point
// far outside the grid, which no ray of the volume meets.
void clipInsideBounds(const ClipVolume& v, bool binary, glm::vec3& lo, glm::vec3& hi) {
  const glm::ivec3 dims = v.grid.dims;
  glm::ivec3 a(dims), b(-1);
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j) {
      const float* row = &v.distance[v.grid.linearIndex(0, j, k)];
      for (int i = 0; i < dims.x; ++i)
        if (row[i] < 0.0f) {
          a = glm::min(a, glm::ivec3(i, j, k));
          b = glm::max(b, glm::ivec3(i, j, k));
        }
    }
  if (b.x < 0) {
    lo = hi = glm::vec3(-1.0e4f);
    return;
  }
  for (int k = 0; k < 3; ++k) {
    const double d = dims[k];
    lo[k] = a[k] == 0 ? -1.0e30f : float(binary ? (a[k] - 1.0) / d : (a[k] - 1.5) / d);
    hi[k] = b[k] == dims[k] - 1 ? 1.0e30f : float(binary ? (b[k] + 2.0) / d : (b[k] + 2.5) / d);
  }
}

namespace {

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
    clipInsideBounds(v, binary, insideLo_, insideHi_);
  }
  bindTexture(unit::RayClipVolume, GL_TEXTURE_3D, texture_.id());
  const glm::mat4 w2t(v.worldToTexture());
  g.glUniformMatrix4fv(f.program.uniform("uClipWorldToTex"), 1, GL_FALSE, glm::value_ptr(w2t));
  const double scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(v.pose))));
  g.glUniform4f(f.program.uniform("uClipVoxel"), float(1.0 / v.grid.dims.x), float(1.0 / v.grid.dims.y),
                float(1.0 / v.grid.dims.z), float(scale));
  g.glUniform1i(f.program.uniform("uClipCut"), clipModeCode(f.scene.clip.mode));
  // Absent (-1, ignored by GL) in a program built with INCISE_NO_CLIP_BOUNDS.
  g.glUniform3fv(f.program.uniform("uClipInsideLo"), 1, glm::value_ptr(insideLo_));
  g.glUniform3fv(f.program.uniform("uClipInsideHi"), 1, glm::value_ptr(insideHi_));
  if (f.fastPaths && !binary) g.glUniform1f(f.program.uniform("uClipSafeStep"), float(safeStepFactor(v.pose)));
}

std::unique_ptr<RayPart> makeVoxelClip() { return std::make_unique<VoxelClip>(); }

}  // namespace incise::ray
