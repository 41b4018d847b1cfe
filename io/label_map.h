#pragma once
// Integer segment labels on a Grid; 0 is background.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "io/grid.h"

namespace incise {

struct LabelInfo {
  std::string name;
  std::array<uint8_t, 3> rgb{200, 200, 200};
};

struct LabelMap {
  Grid grid;
  std::vector<int32_t> labels;         // grid.voxelCount() entries
  std::map<int32_t, LabelInfo> table;  // names and colours, may be partial

  int32_t at(int i, int j, int k) const { return labels[grid.linearIndex(i, j, k)]; }
  // Voxel count per non-zero label present.
  std::map<int32_t, size_t> voxelCounts() const;
  std::string nameOf(int32_t label) const;
};

}  // namespace incise
