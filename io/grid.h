#pragma once
// A regular 3D sampling grid placed in the patient frame.
//
// Patient frame: DICOM LPS, in millimetres (x to the patient's Left, y to Posterior,
// z to Superior). NIfTI's RAS is converted at the reader, nowhere else.
// Voxel (i,j,k) has its centre at  world = origin + direction * diag(spacing) * (i,j,k).
// The columns of `direction` are the unit world directions of the i, j, k axes.
// The grid's extent is the union of voxel cells: index in [-0.5, dim-0.5] per axis.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

namespace incise {

struct Grid {
  glm::ivec3 dims{0};
  glm::dvec3 spacing{1.0};    // mm, all > 0
  glm::dvec3 origin{0.0};     // world position of voxel (0,0,0) centre
  glm::dmat3 direction{1.0};  // orthonormal columns (i, j, k axis directions)

  size_t voxelCount() const { return size_t(dims.x) * size_t(dims.y) * size_t(dims.z); }
  size_t linearIndex(int i, int j, int k) const {
    return (size_t(k) * size_t(dims.y) + size_t(j)) * size_t(dims.x) + size_t(i);
  }
  // Index space (continuous, voxel centres at integers) <-> world (mm).
  glm::dmat4 indexToWorld() const;
  glm::dmat4 worldToIndex() const;
  glm::dvec3 toWorld(const glm::dvec3& index) const;
  glm::dvec3 toIndex(const glm::dvec3& world) const;
  // World-space centre of the grid's extent and its diagonal length.
  glm::dvec3 centre() const;
  double diagonal() const;
  // Same sampling (dims, spacing, origin, direction) within tolerance (mm / unitless).
  bool sameAs(const Grid& other, double tol = 1e-4) const;
  // Checks dims > 0, spacing finite and > 0, direction orthonormal; throws InputError.
  void validate(const std::string& file) const;
  std::string describe() const;
};

}  // namespace incise
