#include "app/viewer/view_math.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace incise::viewer {

Camera fitCamera(Camera c, const Grid& grid, double aspect, double margin) {
  const Camera::Frame f = c.frame();
  const double ty = std::tan(c.fovYDeg * std::numbers::pi / 360.0), tx = ty * aspect;
  double dist = 1.0, halfH = 1.0;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 idx((corner & 1) ? grid.dims.x - 0.5 : -0.5, (corner & 2) ? grid.dims.y - 0.5 : -0.5,
                         (corner & 4) ? grid.dims.z - 0.5 : -0.5);
    const glm::dvec3 q = grid.toWorld(idx) - c.target;
    const double x = std::abs(glm::dot(q, f.right)) * margin, y = std::abs(glm::dot(q, f.up)) * margin;
    const double z = glm::dot(q, f.forward);  // farther from the eye when > 0
    dist = std::max({dist, x / tx - z, y / ty - z});
    halfH = std::max({halfH, y, x / aspect});
  }
  c.distance = dist;
  c.orthoHeight = 2.0 * halfH;
  const double diag = grid.diagonal();
  c.nearMm = std::max(1.0, dist - diag);
  c.farMm = dist + diag;
  return c;
}

bool projectToPixel(const Camera& c, const glm::dvec3& p, int width, int height, glm::dvec2& pixel) {
  const Camera::Frame f = c.frame();
  const glm::dvec3 q = p - f.eye;
  const double z = glm::dot(q, f.forward);
  if (c.projection == Projection::Perspective && z <= 1e-6) return false;
  const double aspect = double(width) / height;
  double nx, ny;
  if (c.projection == Projection::Perspective) {
    const double t = std::tan(c.fovYDeg * std::numbers::pi / 360.0);
    nx = glm::dot(q, f.right) / (z * t * aspect);
    ny = glm::dot(q, f.up) / (z * t);
  } else {
    nx = glm::dot(q, f.right) / (0.5 * c.orthoHeight * aspect);
    ny = glm::dot(q, f.up) / (0.5 * c.orthoHeight);
  }
  // Inverse of Camera::ray: nx = 2 (px + 0.5) / w - 1.
  pixel = {(nx + 1.0) * 0.5 * width - 0.5, (1.0 - ny) * 0.5 * height - 0.5};
  return true;
}

double caseStepMm(const Grid& grid, double defaultStepMm) {
  const double half = 0.5 * std::min({grid.spacing.x, grid.spacing.y, grid.spacing.z});
  return std::max(defaultStepMm, half);
}

}  // namespace incise::viewer
