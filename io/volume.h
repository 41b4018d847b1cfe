#pragma once
// A scalar volume on a Grid. The stored scalar type is kept as read; physical values
// (HU for CT) are  stored * rescaleSlope + rescaleIntercept.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "io/grid.h"

namespace incise {

enum class ScalarType { UInt8, Int16, UInt16, Int32, Float32 };
const char* scalarTypeName(ScalarType t);
size_t scalarTypeSize(ScalarType t);

using VoxelBuffer = std::variant<std::vector<uint8_t>, std::vector<int16_t>, std::vector<uint16_t>,
                                 std::vector<int32_t>, std::vector<float>>;

struct ValueRange {
  double min = 0.0, max = 0.0;
};

class Volume {
 public:
  Volume() = default;
  Volume(Grid grid, VoxelBuffer voxels, double slope = 1.0, double intercept = 0.0);
  // A float volume from physical values.
  static Volume fromFloats(Grid grid, std::vector<float> values);

  const Grid& grid() const { return grid_; }
  Grid& grid() { return grid_; }
  ScalarType scalarType() const;
  const VoxelBuffer& voxels() const { return voxels_; }
  double rescaleSlope() const { return slope_; }
  double rescaleIntercept() const { return intercept_; }
  std::string unit;        // "HU", "" when unknown
  std::string unitSource;  // why the unit is known ("DICOM Modality CT", "the value range ...")

  double value(size_t linear) const;  // physical
  double value(int i, int j, int k) const { return value(grid_.linearIndex(i, j, k)); }
  // Physical value range over all voxels (computed once, cached).
  ValueRange range() const;
  // Physical values as 32-bit floats (what the renderers upload and sample).
  std::vector<float> physicalFloats() const;
  // Throws InputError naming `file` if a voxel is NaN/Inf.
  void checkFinite(const std::string& file) const;

 private:
  Grid grid_;
  VoxelBuffer voxels_;
  double slope_ = 1.0, intercept_ = 0.0;
  mutable bool rangeValid_ = false;
  mutable ValueRange range_;
};

}  // namespace incise
