#include "io/volume.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/error.h"
#include "io/large_buffer.h"

namespace incise {

const char* scalarTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return "uint8";
    case ScalarType::Int16:
      return "int16";
    case ScalarType::UInt16:
      return "uint16";
    case ScalarType::Int32:
      return "int32";
    case ScalarType::Float32:
      return "float32";
  }
  return "?";
}

size_t scalarTypeSize(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16:
      return 2;
    case ScalarType::Int32:
    case ScalarType::Float32:
      return 4;
  }
  return 0;
}

Volume::Volume(Grid grid, VoxelBuffer voxels, double slope, double intercept)
    : grid_(grid), voxels_(std::move(voxels)), slope_(slope), intercept_(intercept) {
  const size_t n = std::visit([](const auto& v) { return v.size(); }, voxels_);
  INCISE_CHECK(n == grid_.voxelCount(), "voxel buffer size does not match the grid");
}

Volume Volume::fromFloats(Grid grid, std::vector<float> values) { return Volume(grid, VoxelBuffer(std::move(values))); }

ScalarType Volume::scalarType() const { return ScalarType(voxels_.index()); }

double Volume::value(size_t linear) const {
  return std::visit([&](const auto& v) { return double(v[linear]); }, voxels_) * slope_ + intercept_;
}

ValueRange Volume::range() const {
  if (!rangeValid_) {
    std::visit(
        [&](const auto& v) {
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          for (auto x : v) {
            const double d = double(x);
            if (!std::isfinite(d)) continue;
            lo = std::min(lo, d);
            hi = std::max(hi, d);
          }
          if (lo > hi) lo = hi = 0.0;
          double a = lo * slope_ + intercept_, b = hi * slope_ + intercept_;
          range_ = {std::min(a, b), std::max(a, b)};
        },
        voxels_);
    rangeValid_ = true;
  }
  return range_;
}

std::vector<float> Volume::physicalFloats() const {
  std::vector<float> out = largeVector<float>(grid_.voxelCount());
  std::visit(
      [&](const auto& v) {
        for (size_t i = 0; i < v.size(); ++i) out[i] = float(double(v[i]) * slope_ + intercept_);
      },
      voxels_);
  return out;
}

void Volume::checkFinite(const std::string& file) const {
  if (const auto* f = std::get_if<std::vector<float>>(&voxels_)) {
    for (size_t i = 0; i < f->size(); ++i)
      if (!std::isfinite((*f)[i]))
        throw InputError(file, "voxel data", "voxel " + std::to_string(i) + " is NaN or Inf; expected finite values");
  }
  if (!std::isfinite(slope_) || !std::isfinite(intercept_) || slope_ == 0.0)
    throw InputError(file, "rescale", "expected a finite, non-zero slope and finite intercept");
}

}  // namespace incise
