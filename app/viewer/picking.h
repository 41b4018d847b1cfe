#pragma once
// Picking in the 3D view: the first point along a pixel's ray where the accumulated
// opacity crosses a threshold, with the renderer's transfer function, step scheme
// (render/ray_integration.h), segment styles (ghosted segments are thinner, cut-away ones
// invisible) and clip objects (a cut skips the inside, a probe keeps only it). GL-free, so
// the same answer is available to tests and to the window.
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "render/reference/reference_renderer.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::viewer {

struct PickResult {
  glm::dvec3 point{0.0};  // world mm
  double t = 0.0;         // along the ray
  int label = 0;          // label map value there (0: none / background)
  std::string name;       // label table name ("" without one)
};

struct PickOptions {
  double threshold = 0.5;  // accumulated opacity
  double stepMm = 0.0;     // 0: the scene's render step
};

// `clip`: the scene's clip geometry (exactClipGeometry or ClipResources::exact), or empty
// to ignore clipping. Returns nothing when the ray leaves the volume below the threshold.
std::optional<PickResult> pickRay(const Scene& scene, const VolumeData& data, const ClipGeometry& clip,
                                  const glm::dvec3& origin, const glm::dvec3& dir, PickOptions options = {});
// The ray through pixel (px, py) of a width x height view of scene.camera.
std::optional<PickResult> pickPixel(const Scene& scene, const VolumeData& data, const ClipGeometry& clip, double px,
                                    double py, int width, int height, PickOptions options = {});

}  // namespace incise::viewer
