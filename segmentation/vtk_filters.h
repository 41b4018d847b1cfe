#pragma once
// Internal: the VTK half of label_to_mesh (vtk_filters.cpp is the only file that sees VTK
// types). The mask is a padded binary image; the mesh comes back in mm with the image's
// voxel (0,0,0) at the origin and its axes along x, y, z (no direction matrix yet).
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "io/triangle_mesh.h"
#include "segmentation/label_to_mesh.h"

namespace incise::detail {

struct VtkSurfaceStats {
  size_t extracted = 0;
  bool smoothingSkipped = false;  // smoothing would have collapsed a tiny segment
};

TriangleMesh extractSmoothDecimate(const std::vector<uint8_t>& mask, glm::ivec3 dims, glm::dvec3 spacing,
                                   const MeshOptions& options, VtkSurfaceStats& stats);

}  // namespace incise::detail
