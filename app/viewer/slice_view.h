#pragma once
// The 2D slice pane's image (GL-free): one axial, coronal or sagittal slice of the volume
// through the transfer function's window/level in grey, the label map's colours over it,
// and the outline of every clip object where it cuts the slice.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::viewer {

enum class SliceAxis { Axial, Coronal, Sagittal };
const char* sliceAxisName(SliceAxis a);

struct SliceImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // row 0 at the top
  double pixelWidthMm = 1.0, pixelHeightMm = 1.0;
};

struct SliceOptions {
  double labelOpacity = 0.35;
  int highlightLabel = 0;  // drawn brighter
  int activeObject = 0;    // its outline in yellow, the others in cyan
};

// Number of slices along `axis` and the image for slice `index` (clamped).
int sliceCount(const VolumeData& data, SliceAxis axis);
SliceImage renderSlice(const Scene& scene, const VolumeData& data, SliceAxis axis, int index,
                       const SliceOptions& options = {});
// Continuous voxel index of pixel (col, row) of slice `index`: radiological axial
// (patient's left on the image right, anterior up), coronal (left on the right) and
// sagittal (anterior on the left) with superior up; index axes stored against those
// directions (RAS NIfTI) are read backwards.
glm::dvec3 sliceToIndex(const VolumeData& data, SliceAxis axis, int index, double col, double row);
// Whether world point p is inside clip object `o` (shapes exactly, segments by label at
// the unposed point; mesh files are not evaluated and count as outside).
bool insideClipObject(const ClipObject& o, const VolumeData& data, const glm::dvec3& p);

}  // namespace incise::viewer
