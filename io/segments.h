#pragma once
// Segmentations whose segments may overlap (3D Slicer's multi-layer .seg.nrrd, DICOM SEG)
// flattened into one LabelMap: one label per voxel, the later segment winning where two
// overlap, and every overlap reported as a note (how many voxels, which segments).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "io/load.h"

namespace incise {

struct SegmentLabel {
  int32_t label = 0;  // the value the segment gets in the label map (> 0)
  LabelInfo info;
};

// Fills lm.labels (lm.grid must be set) and lm.table. `covers(s, v)` says whether segment s
// holds voxel v (linear index of lm.grid).
void flattenSegments(LabelMap& lm, const std::vector<SegmentLabel>& segments,
                     const std::function<bool(size_t segment, size_t voxel)>& covers, const std::string& file,
                     const LoadOptions& options);

}  // namespace incise
