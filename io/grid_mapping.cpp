#include "io/grid_mapping.h"

#include <algorithm>
#include <cmath>

namespace incise {

bool IndexMapping::identity() const {
  return axis == std::array<int, 3>{0, 1, 2} && sign == std::array<int, 3>{1, 1, 1} &&
         offset == std::array<int, 3>{0, 0, 0};
}

std::optional<IndexMapping> findIndexMapping(const Grid& from, const Grid& to, double tolMm) {
  IndexMapping m;
  std::array<bool, 3> used{false, false, false};
  for (int a = 0; a < 3; ++a) {
    // One step along from's axis a, expressed in to's index units.
    const glm::dvec3 step = (glm::transpose(to.direction) * (from.direction[a] * from.spacing[a])) / to.spacing;
    int best = 0;
    for (int b = 1; b < 3; ++b)
      if (std::abs(step[b]) > std::abs(step[best])) best = b;
    const int sign = step[best] > 0 ? 1 : -1;
    for (int b = 0; b < 3; ++b) {
      const double expected = b == best ? sign : 0.0;
      // Over the whole axis the accumulated error must stay within tolerance.
      if (std::abs(step[b] - expected) * to.spacing[b] * std::max(1, from.dims[a] - 1) > tolMm) return std::nullopt;
    }
    if (used[size_t(best)]) return std::nullopt;
    used[size_t(best)] = true;
    m.axis[size_t(best)] = a;
    m.sign[size_t(best)] = sign;
  }
  const glm::dvec3 o = to.toIndex(from.origin);
  for (int b = 0; b < 3; ++b) {
    const double r = std::round(o[b]);
    if (std::abs(o[b] - r) * to.spacing[b] > tolMm) return std::nullopt;
    m.offset[size_t(b)] = int(r);
  }
  m.sameExtent = true;
  for (int b = 0; b < 3; ++b) {
    const int n = from.dims[m.axis[size_t(b)]];
    const int lo = std::min(m.offset[size_t(b)], m.offset[size_t(b)] + m.sign[size_t(b)] * (n - 1));
    if (n != to.dims[b] || lo != 0) m.sameExtent = false;
  }
  return m;
}

std::string orientationCode(const Grid& grid) {
  static const char pos[3] = {'L', 'P', 'S'}, neg[3] = {'R', 'A', 'I'};
  std::string code;
  bool oblique = false;
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 d = grid.direction[c];
    int best = 0;
    for (int r = 1; r < 3; ++r)
      if (std::abs(d[r]) > std::abs(d[best])) best = r;
    oblique = oblique || std::abs(d[best]) < 0.9998;  // ~1.1 degrees
    code += d[best] >= 0 ? pos[best] : neg[best];
  }
  return oblique ? "oblique (closest " + code + ")" : code;
}

double overlapFraction(const Grid& source, const Grid& target) {
  // Sampled on a coarse lattice of target voxels: exact enough to tell disjoint from shared.
  const glm::ivec3 step = glm::max(glm::ivec3(1), target.dims / 32);
  size_t inside = 0, total = 0;
  for (int k = 0; k < target.dims.z; k += step.z)
    for (int j = 0; j < target.dims.y; j += step.y)
      for (int i = 0; i < target.dims.x; i += step.x) {
        const glm::dvec3 idx = source.toIndex(target.toWorld(glm::dvec3(i, j, k)));
        ++total;
        bool in = true;
        for (int a = 0; a < 3; ++a) in = in && idx[a] >= -0.5 && idx[a] <= source.dims[a] - 0.5;
        inside += in;
      }
  return total ? double(inside) / double(total) : 0.0;
}

}  // namespace incise
