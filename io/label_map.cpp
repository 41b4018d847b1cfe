#include "io/label_map.h"

namespace incise {

std::map<int32_t, size_t> LabelMap::voxelCounts() const {
  std::map<int32_t, size_t> counts;
  for (int32_t l : labels)
    if (l != 0) ++counts[l];
  return counts;
}

std::string LabelMap::nameOf(int32_t label) const {
  auto it = table.find(label);
  if (it != table.end() && !it->second.name.empty()) return it->second.name;
  return "label " + std::to_string(label);
}

}  // namespace incise
