#pragma once
// Closed, outward-oriented surface meshes of segments, for depth-based clipping.
//
// Pipeline per segment (or union of labels as one object): crop to the segment's bounding
// box, pad by one voxel so segments touching the volume border still close, discrete
// flying edges, volume-preserving windowed-sinc smoothing, quadric decimation to a
// triangle budget, then the grid's origin and direction matrix place it in mm in the
// patient frame (LPS). Orientation: counter-clockwise seen from outside; a direction
// matrix with determinant -1 is compensated by reversing the triangles.
#include <cstdint>
#include <string>
#include <vector>

#include "io/label_map.h"
#include "io/triangle_mesh.h"

namespace incise {

struct MeshOptions {
  bool smooth = true;
  // Smoothing strength in [0, 1]: windowed-sinc pass band 10^(-4 * strength) (0.5: 0.01),
  // the mapping 3D Slicer uses; 0 leaves the voxel staircase nearly untouched.
  double smoothing = 0.5;
  int smoothingIterations = 20;
  size_t maxTriangles = 0;  // decimate to at most this many triangles; 0: no decimation
};

struct SegmentMeshReport {
  std::vector<int32_t> labels;
  size_t voxels = 0;           // voxels of the segment
  size_t voxelComponents = 0;  // "5" or "2,3,7" -> labels (each > 0, no duplicates); throws std::invalid_argument.
  std::vector<int32_t> parseLabelSet(const std::string& text);
  // Throws std::invalid_argument naming the labels present when none of `labelSet` has a voxel.
  void requireLabelsPresent(const LabelMap& labels, const std::vector<int32_t>& labelSet);

  // 26-connected components of those voxels
  size_t trianglesExtracted = 0, trianglesFinal = 0;
  bool smoothingSkipped = false;  // a tiny segment kept unsmoothed (smoothing would collapse it)
  double voxelVolume = 0.0;       // voxels * voxel volume, mm^3
  double meshVolume = 0.0;        // signed volume of the final mesh, mm^3
  bool empty() const { return voxels == 0; }
  std::string describe() const;
};

// Throws std::invalid_argument for an empty label list or a label map whose size does
// not match its grid. An empty segment gives an empty mesh (report.empty()).
TriangleMesh labelToMesh(const LabelMap& labels, const std::vector<int32_t>& labelSet, const MeshOptions& options = {},
                         SegmentMeshReport* report = nullptr);

// "5" or "2,3,7" -> labels (each > 0, no duplicates); throws std::invalid_argument.
std::vector<int32_t> parseLabelSet(const std::string& text);
// Throws std::invalid_argument naming the labels present when none of `labelSet` has a voxel.
void requireLabelsPresent(const LabelMap& labels, const std::vector<int32_t>& labelSet);

// 26-connected components of a binary mask (used for reporting).
size_t countComponents(const std::vector<uint8_t>& mask, glm::ivec3 dims);

}  // namespace incise
