#pragma once
// Exact Euclidean distance transforms in linear time (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): three separable 1D passes of the
// lower envelope of parabolas, in mm with anisotropic spacing, multithreaded over lines.
//
// Signed distance of a binary segment (negative inside). The surface is placed between
// voxel centres: for a voxel outside, with q the nearest inside voxel centre at the mm
// offset v = p - q, d = |v| - h(v)/2 where h(v) = sqrt(sum_i (spacing_i * v_i / |v|)^2) is
// the voxel's extent along v (spacing/2 for a neighbour along an axis, so the surface is
// at the midpoint between an inside and an outside centre). Inside voxels use the nearest
// outside centre with the opposite sign. With only a binary segmentation the true surface
// is anywhere between the two centres, so the error near the surface is at most half a
// voxel along the crossing axis - the best a binary input allows.
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "io/label_map.h"
#include "segmentation/sdf_volume.h"

namespace incise {

// Squared EDT in place. On entry `f` is 0 at feature voxels and +infinity elsewhere (any
// finite value is a sampled function, as in FH); on exit it is the squared distance in mm^2
// to the nearest feature. `nearest`, when given, receives the linear index of that feature
// (-1 when there is none). Lines are split over `threads` (0: all cores).
void squaredDistanceTransform(std::vector<float>& f, glm::ivec3 dims, glm::dvec3 spacing,
                              std::vector<int32_t>* nearest = nullptr, int threads = 0);

// Signed distance of a mask (non-zero = inside) on `grid`. A mask with no inside (or no
// outside) voxel gives +grid.diagonal() (or -grid.diagonal()) everywhere.
SignedDistanceVolume signedDistanceFromMask(const std::vector<uint8_t>& inside, const Grid& grid, int threads = 0);

struct LabelDistanceOptions {
  // The grid the distances are computed on, independent of the label grid (the clip
  // texture can be coarser or finer than the data). Unset: `spacing` if > 0, else the
  // label grid itself.
  std::optional<Grid> target;
  double spacing = 0.0;  // isotropic mm: a grid over the label grid's extent (resampledGrid)
  int threads = 0;
};

// Signed distance of the union of `labels` in `labelMap`. On another grid the segment is
// first sampled there: a target voxel is inside where the trilinearly interpolated
// indicator of the label voxels exceeds 0.5, which keeps the surface between label voxel
// centres on finer grids; on coarser grids, structures thinner than a target voxel can
// vanish (the paper's resolution trade-off).
SignedDistanceVolume signedDistanceFromLabels(const LabelMap& labelMap, const std::vector<int32_t>& labels,
                                              const LabelDistanceOptions& options = {});

// A grid with the same direction and extent as `g` (the union of its voxel cells) and
// isotropic `spacingMm`; dims rounded up so the extent is covered, centred on g's extent.
Grid resampledGrid(const Grid& g, double spacingMm);

// The inside mask of `labels` sampled on `target` (see signedDistanceFromLabels).
std::vector<uint8_t> labelMaskOnGrid(const LabelMap& labelMap, const std::vector<int32_t>& labels, const Grid& target,
                                     int threads = 0);

}  // namespace incise
