#pragma once
// A float 3D texture on its own grid as GL samples it, in double (the same-representation
// references of both renderers): texture coordinate tc, texel space tc * dims - 0.5,
// GL_CLAMP_TO_EDGE; linear (trilinear) or nearest.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace incise {

inline size_t texelIndex(const glm::ivec3& dims, int i, int j, int k) {
  return size_t(i) + size_t(dims.x) * (size_t(j) + size_t(dims.y) * size_t(k));
}

// GL_LINEAR with GL_CLAMP_TO_EDGE.
inline double sampleLinear(const glm::ivec3& dims, const std::vector<float>& v, const glm::dvec3& tc) {
  int i0[3], i1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(tc[a] * dims[a] - 0.5, 0.0, double(dims[a] - 1));
    const double fl = std::floor(c);
    i0[a] = int(fl);
    i1[a] = std::min(i0[a] + 1, dims[a] - 1);
    f[a] = c - fl;
  }
  auto s = [&](int i, int j, int k) { return double(v[texelIndex(dims, i, j, k)]); };
  const double c00 = s(i0[0], i0[1], i0[2]) * (1 - f[0]) + s(i1[0], i0[1], i0[2]) * f[0];
  const double c10 = s(i0[0], i1[1], i0[2]) * (1 - f[0]) + s(i1[0], i1[1], i0[2]) * f[0];
  const double c01 = s(i0[0], i0[1], i1[2]) * (1 - f[0]) + s(i1[0], i0[1], i1[2]) * f[0];
  const double c11 = s(i0[0], i1[1], i1[2]) * (1 - f[0]) + s(i1[0], i1[1], i1[2]) * f[0];
  return (c00 * (1 - f[1]) + c10 * f[1]) * (1 - f[2]) + (c01 * (1 - f[1]) + c11 * f[1]) * f[2];
}

// The texel GL_NEAREST reads.
inline glm::ivec3 nearestTexel(const glm::ivec3& dims, const glm::dvec3& tc) {
  glm::ivec3 i;
  for (int a = 0; a < 3; ++a) i[a] = std::clamp(int(std::floor(tc[a] * dims[a])), 0, dims[a] - 1);
  return i;
}

struct GridTexture {
  glm::ivec3 dims{0};
  std::vector<float> v;

  size_t at(int i, int j, int k) const { return texelIndex(dims, i, j, k); }
  double linear(const glm::dvec3& tc) const { return sampleLinear(dims, v, tc); }
  double nearest(const glm::dvec3& tc) const {
    const glm::ivec3 i = nearestTexel(dims, tc);
    return double(v[at(i.x, i.y, i.z)]);
  }
};

}  // namespace incise
