#pragma once
// What every render reports besides its image: timings, peel layers used, warnings.
#include <string>
#include <vector>

namespace incise {

struct RenderReport {
  std::string backend;              // "cpu-reference", "gl-ray", "gl-slice"
  std::string device;               // GL renderer string or "cpu"
  std::string technique;            // clip technique name
  std::string variant;              // shader variant key (GL)
  double setupMs = 0.0;             // uploads, program builds (first frame)
  double frameMs = 0.0;             // the render itself (GL: glFinish + CPU clock)
  int peelLayers = 0;               // depth layers found (depth clipping)
  long capHitPixels = 0;            // pixels with more layers than the cap
  long intervalOverflowPixels = 0;  // ray caster: pixels with more visible clip intervals than it keeps
  long nonFinitePixels = 0;
  unsigned long long textureBytes = 0;  // GPU: the volume-sized 3D textures held (ray caster)
  std::string volumeFormat;             // GPU: the volume texture's format ("R16_SNORM", ...)
  std::vector<std::string> notes;       // what the render did that the user should know
  std::vector<std::string> warnings;    // what may make the image wrong
  std::string toJson() const;
};

}  // namespace incise
