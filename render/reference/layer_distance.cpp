#include "render/reference/layer_distance.h"

#include <cmath>

namespace incise {

std::optional<LayerSample> layerDistanceAlongRay(const ClipInterval& visible, const glm::dvec3& d, double t) {
  if (!visible.startsOnSurface()) return std::nullopt;
  const glm::dvec3 n = glm::normalize(visible.n0);
  return LayerSample{std::abs((t - visible.t0) * glm::dot(d, n)), n};
}

}  // namespace incise
