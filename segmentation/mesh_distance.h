#pragma once
// Signed distance volume of a closed triangle mesh on a grid (voxel clipping against any
// mesh: the bunny, Spot, a segment's surface).
//
// Distance: exact point-triangle distance through a CGAL AABB tree, computed only in a
// narrow band around the surface (default 3 voxels of the largest spacing); outside the
// band |d| is clamped to the band width (SignedDistanceVolume::band).
// Sign: ray parity along every grid line (one line query per row of voxels, sorted
// crossings, inside where the count before the voxel is odd). A line through an edge or
// vertex, or lying in a face, is perturbed by up to 1e-3 voxel and shot again. A line that
// still crosses an odd number of times means the mesh does not bound a volume there; such
// a mesh is refused (MeshSignError) with the counts, never signed inconsistently.
// Both cores: lines and band voxels are split over threads.
#include <stdexcept>
#include <string>

#include "io/grid.h"
#include "io/triangle_mesh.h"
#include "segmentation/sdf_volume.h"

namespace incise {

struct MeshDistanceOptions {
  double bandVoxels = 3.0;  // <= 0: exact distances everywhere
  int threads = 0;
  int maxRetries = 8;  // perturbed shots per degenerate line
};

struct MeshDistanceReport {
  size_t triangles = 0;
  size_t bandVoxels = 0;  // voxels whose distance was computed exactly
  size_t lines = 0, retriedLines = 0, oddLines = 0;
  double bandMm = 0.0;
  std::string describe() const;
};

class MeshSignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

SignedDistanceVolume meshSignedDistance(const TriangleMesh& mesh, const Grid& grid,
                                        const MeshDistanceOptions& options = {}, MeshDistanceReport* report = nullptr);

// An axis-aligned grid with isotropic `spacingMm` covering the mesh's bounds plus `marginMm`.
Grid gridAroundMesh(const TriangleMesh& mesh, double spacingMm, double marginMm);

}  // namespace incise
