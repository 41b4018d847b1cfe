#pragma once
// Bricking (issue 13): a volume with a dimension beyond the driver's 3D texture limit
// (GL_MAX_3D_TEXTURE_SIZE) is cut into bricks that each fit. GL-free: the layout and the
// visibility order; render/common/volume_textures.* uploads the bricks, the ray caster
// (render/ray/ray_renderer.cpp, shaders/ray/bricks.glsl) draws them.
//
// Cell space: x = texture coordinate * dims, the volume is [0, dims] (voxel i covers
// [i, i + 1), its centre at i + 0.5). Along each axis the volume is cut into cores of
// `core` voxels (the last one shorter: the remainder); a sample at x belongs to brick
// clamp(floor(x / core), 0, count - 1), so every sample has exactly one owner. A brick's
// textures hold its core and `margin` voxels around it (clamped to the volume): what a
// sample it owns reads. Trilinear filtering reads one voxel beyond the core, central
// differences of trilinear samples (on-the-fly gradients) two, so kBrickMargin is 2. At
// the volume's faces the brick ends with the volume and clamp-to-edge repeats the edge
// voxel, as it does for one texture.
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace incise {

inline constexpr int kBrickMargin = 2;

struct Brick {
  glm::ivec3 index{0};              // position in the grid of bricks
  glm::ivec3 coreLo{0}, coreHi{0};  // the voxels it owns: [coreLo, coreHi)
  glm::ivec3 origin{0}, size{0};    // the voxels its textures hold: [origin, origin + size)
  size_t voxels() const { return size_t(size.x) * size_t(size.y) * size_t(size.z); }
};

struct BrickLayout {
  glm::ivec3 dims{0};   // the volume
  glm::ivec3 core{0};   // core voxels per brick along each axis (dims where one brick spans it)
  glm::ivec3 count{1};  // bricks along each axis
  int limit = 0;        // the texture limit the layout was made for
  int margin = 0;
  std::vector<Brick> bricks;  // x fastest, then y, then z

  // One brick when every dimension fits `limit`; else cores of limit - 2 margin voxels along
  // the axes that do not fit (the last one the remainder). Throws std::invalid_argument when
  // `limit` leaves no core (limit <= 2 margin).
  static BrickLayout make(glm::ivec3 dims, int limit, int margin = kBrickMargin);
  bool bricked() const { return bricks.size() > 1; }
  // Voxels held by all the bricks' textures (cores and margins).
  size_t voxels() const;
  // The brick owning a sample at cell-space x (as shaders/ray/bricks.glsl computes it).
  glm::ivec3 owner(glm::dvec3 x) const;
  // Bricks front to back for rays from `eye` (cell space; perspective) or along `direction`
  // (cell space; orthographic): along every ray the bricks it crosses come in this order.
  // Perspective: by the sum over the axes of |i - e| (e: the eye's brick index, clamped to
  // [-1, count]), which grows at every brick a ray from the eye crosses; orthographic: by the
  // sum of sign(direction) x i.
  std::vector<int> visibilityOrder(glm::dvec3 eye, glm::dvec3 direction, bool orthographic) const;
};

}  // namespace incise
