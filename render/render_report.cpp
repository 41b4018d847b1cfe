#include "render/render_report.h"

#include <nlohmann/json.hpp>

namespace incise {

std::string RenderReport::toJson() const {
  nlohmann::json j;
  j["backend"] = backend;
  j["device"] = device;
  j["technique"] = technique;
  j["variant"] = variant;
  j["setup_ms"] = setupMs;
  j["frame_ms"] = frameMs;
  j["peel_layers"] = peelLayers;
  j["cap_hit_pixels"] = capHitPixels;
  j["interval_overflow_pixels"] = intervalOverflowPixels;
  j["non_finite_pixels"] = nonFinitePixels;
  if (textureBytes > 0) j["texture_bytes"] = textureBytes;
  if (!volumeFormat.empty()) j["volume_format"] = volumeFormat;
  j["notes"] = notes;
  j["warnings"] = warnings;
  return j.dump(2);
}

}  // namespace incise
