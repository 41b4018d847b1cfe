#include "render/common/bricks.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace incise {

BrickLayout BrickLayout::make(glm::ivec3 dims, int limit, int margin) {
  BrickLayout l;
  l.dims = dims;
  l.limit = limit;
  l.margin = margin;
  for (int k = 0; k < 3; ++k) {
    if (dims[k] <= limit) {
      l.core[k] = std::max(1, dims[k]);
      l.count[k] = 1;
      continue;
    }
    const int core = limit - 2 * margin;
    if (core < 1)
      throw std::invalid_argument("3D texture limit " + std::to_string(limit) + ": bricks need more than " +
                                  std::to_string(2 * margin) + " voxels (a core and " + std::to_string(margin) +
                                  " voxels of margin each side)");
    l.core[k] = core;
    l.count[k] = (dims[k] + core - 1) / core;
  }
  for (int bz = 0; bz < l.count.z; ++bz)
    for (int by = 0; by < l.count.y; ++by)
      for (int bx = 0; bx < l.count.x; ++bx) {
        Brick b;
        b.index = {bx, by, bz};
        for (int k = 0; k < 3; ++k) {
          b.coreLo[k] = b.index[k] * l.core[k];
          b.coreHi[k] = std::min(dims[k], b.coreLo[k] + l.core[k]);
          const int m = l.count[k] > 1 ? margin : 0;
          b.origin[k] = std::max(0, b.coreLo[k] - m);
          b.size[k] = std::min(dims[k], b.coreHi[k] + m) - b.origin[k];
        }
        l.bricks.push_back(b);
      }
  return l;
}

size_t BrickLayout::voxels() const {
  size_t n = 0;
  for (const Brick& b : bricks) n += b.voxels();
  return n;
}

glm::ivec3 BrickLayout::owner(glm::dvec3 x) const {
  glm::ivec3 o;
  for (int k = 0; k < 3; ++k) o[k] = std::clamp(int(std::floor(x[k] / double(core[k]))), 0, count[k] - 1);
  return o;
}

std::vector<int> BrickLayout::visibilityOrder(glm::dvec3 eye, glm::dvec3 direction, bool orthographic) const {
  std::vector<long> key(bricks.size(), 0);
  glm::ivec3 e(0);
  for (int k = 0; k < 3; ++k) {
    const double c = std::floor(eye[k] / double(core[k]));
    e[k] = int(std::clamp(c, -1.0, double(count[k])));
  }
  for (size_t i = 0; i < bricks.size(); ++i) {
    const glm::ivec3 b = bricks[i].index;
    for (int k = 0; k < 3; ++k) {
      if (orthographic)
        key[i] += direction[k] > 0.0 ? b[k] : (direction[k] < 0.0 ? -b[k] : 0);
      else
        key[i] += std::abs(b[k] - e[k]);
    }
  }
  std::vector<int> order(bricks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&key](int a, int b) { return key[size_t(a)] < key[size_t(b)]; });
  return order;
}

}  // namespace incise
