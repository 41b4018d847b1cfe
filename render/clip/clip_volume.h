#pragma once
// A voxelized clip object for volumetric clipping (paper section 4): signed distance (mm,
// < 0 inside) on its own grid, chosen independently of the data's. The binary form is the
// same grid thresholded at the voxel centres (inside = 1), sampled nearest.
#include <functional>
#include <vector>

#include "io/grid.h"
#include "render/scene.h"

namespace incise {

struct ClipVolume {
  Grid grid;
  std::vector<float> distance;  // signed mm, x fastest
  glm::dmat4 pose{1.0};         // object -> world, applied through texture coordinates
  std::vector<float> binary() const;
  // World -> clip texture coordinates ((index + 0.5) / dims), including the pose.
  glm::dmat4 worldToTexture() const;
};

// Samples a signed distance function (world mm -> mm) on an axis-aligned grid covering
// `bounds` with `spacingMm`, on both cores; throws std::invalid_argument for a grid of
// more than 512^3 voxels.
ClipVolume voxelizeFunction(const Grid& bounds, double spacingMm, const std::function<double(const glm::dvec3&)>& sdf);

// Voxelizes the procedural shapes of `clip` (combined by union = min / intersection =
// max of their exact distances) on a grid covering `bounds` with `spacingMm`.
ClipVolume voxelizeShapes(const ClipSettings& clip, const Grid& bounds, double spacingMm);

}  // namespace incise
