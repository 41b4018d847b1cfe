// Overlapping segments flattened into one label map (see segments.h).
#include "io/segments.h"

#include <map>

#include "io/load_support.h"

namespace incise {

void flattenSegments(LabelMap& lm, const std::vector<SegmentLabel>& segments,
                     const std::function<bool(size_t segment, size_t voxel)>& covers, const std::string& file,
                     const LoadOptions& options) {
  const size_t n = lm.grid.voxelCount();
  std::vector<int32_t> owner(n, -1);
  std::map<std::pair<size_t, size_t>, size_t> overlaps;
  for (size_t s = 0; s < segments.size(); ++s)
    for (size_t v = 0; v < n; ++v) {
      if (!covers(s, v)) continue;
      if (owner[v] >= 0) ++overlaps[{size_t(owner[v]), s}];
      owner[v] = int32_t(s);
    }
  lm.labels.assign(n, 0);
  for (size_t v = 0; v < n; ++v)
    if (owner[v] >= 0) lm.labels[v] = segments[size_t(owner[v])].label;
  for (const auto& s : segments) lm.table[s.label] = s.info;
  auto named = [&](size_t s) { return "'" + segments[s].info.name + "' (" + std::to_string(segments[s].label) + ")"; };
  for (const auto& [pair, count] : overlaps)
    addNote(options, file,
            "segments " + named(pair.first) + " and " + named(pair.second) + " overlap in " + std::to_string(count) +
                " voxels, labelled " + named(pair.second) + " there (the later segment wins)");
}

}  // namespace incise
