#pragma once
// The only door to VTK (private to io/): everything here speaks project types.
// vtk_bridge.cpp is the one file that includes VTK headers.
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "io/triangle_mesh.h"
#include "io/volume.h"

namespace incise::vtkbridge {

// A NIfTI image as VTK's reader delivers it: voxels in VTK order (slices reversed
// relative to the file when qfac = -1; VTK's matrices account for that) and the
// maps from VTK index (i, j, k) to the file's RAS+ millimetres.
struct NiftiImage {
  glm::ivec3 dims{0};
  VoxelBuffer voxels;                                          // converted to the nearest Volume scalar type
  std::string fileType;                                        // "int32", "float64", ... as stored
  bool lossyConversion = false;                                // float64 / 64-bit ints narrowed
  std::optional<glm::dmat4> qformIndexToRas, sformIndexToRas;  // absent when the code is 0
  glm::dvec3 pixdim{1.0};
  double slope = 1.0, intercept = 0.0;
  int timePoints = 1;
  int components = 1;
};
NiftiImage readNifti(const std::string& path);

// Writes dims/voxels with `indexToRas` (columns = spacing * unit axis directions) as the
// sform (code 2, aligned) and, when it is a rotation, also as the qform.
void writeNifti(const std::string& path, const glm::ivec3& dims, const VoxelBuffer& voxels,
                const glm::dmat4& indexToRas, double slope, double intercept);

// PLY, legacy VTK and VTP polygon meshes (polygons are triangulated).
TriangleMesh readPolyMesh(const std::string& path);
void writePolyMesh(const std::string& path, const TriangleMesh& mesh);  // .ply or .vtp

}  // namespace incise::vtkbridge
