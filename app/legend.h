#pragma once
// The legend of a render (`--legend FILE.png`): one row per segment, a swatch of the colour
// it is drawn with and "label  name" (names from the label table), on white.
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "io/image_write.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::app {

struct LegendEntry {
  int label = 0;
  std::string name;
  glm::dvec3 colour{0.8};
};

// The styled segments (their colour; ghosted and clipped ones say so), or, when the scene
// styles none, every segment present in the label map with its table colour. Empty without labels.
// A segment a clip of segments alone removes says so: " (cut away)" (--cut-labels) or
// " (clipped away)" (not among --probe-labels).
std::vector<LegendEntry> legendEntries(const Scene& scene, const VolumeData& data);
// `--legend` on a scene that styles no segment: the legend's colours are the label table's,
// so the segments present that a clip of segments does not remove are styled (shown, their
// table colour) and the image is drawn in them; with more of them than a renderer styles
// (kMaxSegmentStyles) the scene is left as it is and a note says the colours differ.
void styleSegmentsForLegend(Scene& scene, const VolumeData& data, std::vector<std::string>& notes);
ImageRGBA legendImage(const std::vector<LegendEntry>& entries, int pixelHeight = 16);

}  // namespace incise::app
