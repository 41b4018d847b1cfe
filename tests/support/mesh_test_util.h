#pragma once
// Independent inside tests for the mesh-distance tests (brute force, no CGAL): the
// generalized winding number (van Oosterom-Strackee solid angles) and an interior point
// found by ray parity.
#include <cmath>
#include <optional>
#include <vector>

#include "io/triangle_mesh.h"

namespace incise::test {

inline double windingNumber(const TriangleMesh& m, const glm::dvec3& p) {
  double sum = 0.0;
  for (const auto& t : m.triangles) {
    const glm::dvec3 a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p, c = m.vertices[t[2]] - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * M_PI);
}

// Möller-Trumbore crossings of the line o + t d with every triangle, sorted.
inline std::vector<double> crossings(const TriangleMesh& m, const glm::dvec3& o, const glm::dvec3& d) {
  std::vector<double> ts;
  for (const auto& t : m.triangles) {
    const glm::dvec3 v0 = m.vertices[t[0]], e1 = m.vertices[t[1]] - v0, e2 = m.vertices[t[2]] - v0;
    const glm::dvec3 pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-14) continue;
    const glm::dvec3 tv = o - v0;
    const double u = glm::dot(tv, pv) / det;
    if (u < 0 || u > 1) continue;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(d, qv) / det;
    if (v < 0 || u + v > 1) continue;
    ts.push_back(glm::dot(e2, qv) / det);
  }
  std::sort(ts.begin(), ts.end());
  return ts;
}

// The midpoint of the widest first inside span along a vertical line through the bounding
// box centre (shifted slightly so it misses vertices): a point known to be inside.
inline std::optional<glm::dvec3> interiorPoint(const TriangleMesh& m) {
  glm::dvec3 lo, hi;
  m.bounds(lo, hi);
  const glm::dvec3 c = 0.5 * (lo + hi) + 1e-4 * (hi - lo);
  for (double dx : {0.0, 0.1, -0.1, 0.2, -0.2}) {
    const glm::dvec3 o(c.x + dx * (hi.x - lo.x), c.y, lo.z - 1.0);
    const std::vector<double> ts = crossings(m, o, {0, 0, 1});
    if (ts.size() >= 2 && ts.size() % 2 == 0) return o + glm::dvec3(0, 0, 0.5 * (ts[0] + ts[1]));
  }
  return std::nullopt;
}

}  // namespace incise::test
