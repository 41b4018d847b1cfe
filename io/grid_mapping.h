#pragma once
// Relations between two grids in the same patient frame: an exact voxel-to-voxel
// correspondence (a signed axis permutation plus an integer shift), the anatomical
// orientation code of a grid, and the overlap of two grids' extents.
#include <array>
#include <optional>
#include <string>

#include "io/grid.h"

namespace incise {

// to_index[b] = offset[b] + sign[b] * from_index[axis[b]] for every voxel centre.
struct IndexMapping {
  std::array<int, 3> axis{0, 1, 2}, sign{1, 1, 1}, offset{0, 0, 0};
  bool identity() const;
  bool sameExtent = false;  // every voxel of `from` lands on one of `to` and vice versa
};
// Present when every voxel centre of `from` coincides (within `tolMm`) with a voxel
// centre of `to`'s lattice: equal spacings, axes parallel or anti-parallel.
std::optional<IndexMapping> findIndexMapping(const Grid& from, const Grid& to, double tolMm = 0.01);

// Letters toward which the i, j, k axes point in LPS terms ("LPS", "RAS", "LAI"...);
// "oblique (closest LPS)" when an axis is more than about 1 degree off the patient axes.
std::string orientationCode(const Grid& grid);

// Fraction of `target`'s voxel centres that fall inside `source`'s extent (0 = disjoint).
double overlapFraction(const Grid& source, const Grid& target);

}  // namespace incise
