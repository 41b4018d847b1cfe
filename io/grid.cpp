#include "io/grid.h"

#include <cmath>
#include <sstream>

#include "io/error.h"

namespace incise {

glm::dmat4 Grid::indexToWorld() const {
  glm::dmat3 m = direction;
  for (int c = 0; c < 3; ++c) m[c] *= spacing[c];
  glm::dmat4 r(m);
  r[3] = glm::dvec4(origin, 1.0);
  return r;
}

glm::dmat4 Grid::worldToIndex() const { return glm::inverse(indexToWorld()); }

glm::dvec3 Grid::toWorld(const glm::dvec3& index) const { return origin + direction * (spacing * index); }

glm::dvec3 Grid::toIndex(const glm::dvec3& world) const {
  // direction is orthonormal: its inverse is its transpose.
  return (glm::transpose(direction) * (world - origin)) / spacing;
}

glm::dvec3 Grid::centre() const { return toWorld((glm::dvec3(dims) - 1.0) * 0.5); }

double Grid::diagonal() const { return glm::length(glm::dvec3(dims) * spacing); }

bool Grid::sameAs(const Grid& o, double tol) const {
  if (dims != o.dims) return false;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(spacing[a] - o.spacing[a]) > tol) return false;
    if (std::abs(origin[a] - o.origin[a]) > tol * 10) return false;
    for (int b = 0; b < 3; ++b)
      if (std::abs(direction[a][b] - o.direction[a][b]) > tol) return false;
  }
  return true;
}

void Grid::validate(const std::string& file) const {
  for (int a = 0; a < 3; ++a) {
    if (dims[a] <= 0)
      throw InputError(file, "dimensions",
                       "expected positive sizes, got " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
                           std::to_string(dims.z));
    if (!std::isfinite(spacing[a]) || spacing[a] <= 0.0)
      throw InputError(
          file, "spacing",
          "expected finite spacing > 0 mm, got " + std::to_string(spacing[a]) + " on axis " + std::to_string(a));
    if (!std::isfinite(origin[a])) throw InputError(file, "origin", "expected a finite origin");
  }
  const glm::dmat3 g = glm::transpose(direction) * direction;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (!std::isfinite(g[a][b]) || std::abs(g[a][b] - (a == b ? 1.0 : 0.0)) > 1e-3)
        throw InputError(file, "direction", "expected orthonormal direction cosines");
}

std::string Grid::describe() const {
  std::ostringstream s;
  s << dims.x << "x" << dims.y << "x" << dims.z << " voxels, spacing " << spacing.x << " x " << spacing.y << " x "
    << spacing.z << " mm, origin (" << origin.x << ", " << origin.y << ", " << origin.z << ") mm LPS, direction [";
  for (int c = 0; c < 3; ++c) {
    s << (c ? "; " : "") << direction[c].x << " " << direction[c].y << " " << direction[c].z;
  }
  s << "]";
  return s.str();
}

void checkFailed(const char* expr, const char* file, int line, const std::string& msg) {
  throw std::logic_error(std::string("internal check failed: ") + expr + " at " + file + ":" + std::to_string(line) +
                         ": " + msg);
}

}  // namespace incise
