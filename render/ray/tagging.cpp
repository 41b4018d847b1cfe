// Volume tagging in the ray caster (paper sections 2 and 4, shaders/ray/classify_tagged.glsl):
// per styled segment of the label map a visibility and a material, in one pass. The block,
// the label map, the segments' transfer tables and distance fields are bound by the
// TaggingBlock both GL renderers share (render/common/tagging_block.h).
#include <stdexcept>
#include <string>

#include "render/common/tagging_block.h"
#include "render/ray/techniques.h"

namespace incise::ray {

namespace {

class TaggingPart final : public RayPart {
 public:
  void bind(const Frame& f) override { block_.bind(f.scene, f.data, f.key, f.program, f.textures); }

 private:
  TaggingBlock block_;
};

}  // namespace

void checkTagging(const Scene& scene, const ClipResources&) {
  if (scene.smoothSegmentBoundaries && int(scene.segments.size()) > kMaxSmoothSegments)
    throw std::invalid_argument("smooth_segment_boundaries: the GL ray caster places the boundaries of at most " +
                                std::to_string(kMaxSmoothSegments) + " styled segments, got " +
                                std::to_string(scene.segments.size()));
  if (int(scene.segments.size()) > kMaxSegmentStyles)
    throw std::invalid_argument("segments: the GL ray caster takes at most " + std::to_string(kMaxSegmentStyles) +
                                " styled labels, got " + std::to_string(scene.segments.size()));
}

std::unique_ptr<RayPart> makeTagging() { return std::make_unique<TaggingPart>(); }

}  // namespace incise::ray
