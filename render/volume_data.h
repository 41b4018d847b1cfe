#pragma once
// The data a render reads, loaded once from a Scene's VolumeSource: the volume as
// physical floats (what both renderers sample), its grid and an optional label map.
#include <cstddef>
#include <optional>
#include <vector>

#include "io/label_map.h"
#include "io/volume.h"

namespace incise {

struct VolumeData {
  Grid grid;
  std::vector<float> values;  // physical values, x fastest
  ValueRange range;
  std::optional<LabelMap> labels;  // on `grid`

  static VolumeData fromVolume(const Volume& v, std::optional<LabelMap> labels = std::nullopt);
  // Trilinear sample at a continuous index position; clamped to the edge voxels
  // (the same as a GL_CLAMP_TO_EDGE texture at (index + 0.5) / dims).
  double sample(const glm::dvec3& index) const;
  // Nearest label at a continuous index position (0 without a label map).
  int labelAt(const glm::dvec3& index) const;
  // Smooth segment boundaries: signed distances (mm, < 0 inside) of chosen segments on
  // `grid`, from the label map's EDT (computeSegmentDistances). A sample belongs to the
  // segment whose trilinear distance is most negative; where none is negative, to its
  // nearest label unless that is one of these segments (then to the background).
  std::vector<int> distanceLabels;
  std::vector<std::vector<float>> segmentDistance;
  int smoothLabelAt(const glm::dvec3& index) const;
  // Fills distanceLabels / segmentDistance for `labels` (needs the label map).
  void computeSegmentDistances(const std::vector<int>& labels);
  // Trilinear sample of one of `values`-shaped arrays (clamped to the edge voxels).
  double sampleArray(const std::vector<float>& a, const glm::dvec3& index) const;
  // Central-difference gradient in world units (value per mm) at an index position.
  glm::dvec3 gradient(const glm::dvec3& index) const;
  // gradient() at the voxel centre (i, j, k), the same value without its six trilinear
  // samples: at an integer index a clamped trilinear sample is the voxel itself (finite
  // values, Volume::checkFinite), so the differences are of the axis neighbours, clamped
  // at the faces. What the precomputed gradient textures hold, per voxel in a few ns.
  glm::dvec3 voxelGradient(int i, int j, int k) const {
    const glm::ivec3 n = grid.dims;
    const float* c = values.data() + grid.linearIndex(i, j, k);
    const ptrdiff_t sy = n.x, sz = ptrdiff_t(n.x) * n.y;
    const glm::dvec3 gi(0.5 * (double(c[i + 1 < n.x ? 1 : 0]) - double(c[i > 0 ? -1 : 0])),
                        0.5 * (double(c[j + 1 < n.y ? sy : 0]) - double(c[j > 0 ? -sy : 0])),
                        0.5 * (double(c[k + 1 < n.z ? sz : 0]) - double(c[k > 0 ? -sz : 0])));
    return grid.direction * (gi / grid.spacing);
  }
};

}  // namespace incise
