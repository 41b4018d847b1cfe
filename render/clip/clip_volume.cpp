#include "render/clip/clip_volume.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace incise {

std::vector<float> ClipVolume::binary() const {
  std::vector<float> b(distance.size());
  for (size_t i = 0; i < b.size(); ++i) b[i] = distance[i] < 0.0f ? 1.0f : 0.0f;
  return b;
}

glm::dmat4 ClipVolume::worldToTexture() const {
  glm::dmat4 indexToTex(1.0);
  for (int a = 0; a < 3; ++a) {
    indexToTex[a][a] = 1.0 / grid.dims[a];
    indexToTex[3][a] = 0.5 / grid.dims[a];
  }
  return indexToTex * grid.worldToIndex() * glm::inverse(pose);
}

ClipVolume voxelizeFunction(const Grid& bounds, double spacingMm, const std::function<double(const glm::dvec3&)>& sdf) {
  if (!(spacingMm > 0.0)) throw std::invalid_argument("clip: voxel spacing must be > 0 mm");
  // An axis-aligned grid over the bounds' world box, one voxel of margin.
  glm::dvec3 lo(1e300), hi(-1e300);
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 idx((c & 1) ? bounds.dims.x - 0.5 : -0.5, (c & 2) ? bounds.dims.y - 0.5 : -0.5,
                         (c & 4) ? bounds.dims.z - 0.5 : -0.5);
    const glm::dvec3 w = bounds.toWorld(idx);
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  ClipVolume v;
  v.grid.spacing = glm::dvec3(spacingMm);
  v.grid.dims = glm::ivec3(glm::ceil((hi - lo) / spacingMm)) + 2;
  const double voxels = double(v.grid.dims.x) * v.grid.dims.y * v.grid.dims.z;
  if (voxels > 512.0 * 512.0 * 512.0)
    throw std::invalid_argument("clip: a clip volume of " + std::to_string(size_t(voxels)) +
                                " voxels is too large; choose a coarser sdf_spacing_mm");
  v.grid.origin = lo - 0.5 * spacingMm;
  v.distance.resize(v.grid.voxelCount());
  auto work = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < v.grid.dims.y; ++j)
        for (int i = 0; i < v.grid.dims.x; ++i)
          v.distance[v.grid.linearIndex(i, j, k)] = float(sdf(v.grid.toWorld(glm::dvec3(i, j, k))));
  };
  const int nz = v.grid.dims.z, half = nz / 2;
  std::thread t(work, 0, half);
  work(half, nz);
  t.join();
  return v;
}

ClipVolume voxelizeShapes(const ClipSettings& clip, const Grid& bounds, double spacingMm) {
  std::vector<ClipShape> shapes;
  for (const auto& o : clip.objects)
    if (o.shape) shapes.push_back(*o.shape);
  if (shapes.empty()) throw std::invalid_argument("clip: voxel clipping here needs procedural clip shapes");
  const bool uni = clip.combine == ClipCombine::Union;
  return voxelizeFunction(bounds, spacingMm, [&](const glm::dvec3& p) {
    double d = shapes[0].sdf(p);
    for (size_t s = 1; s < shapes.size(); ++s) d = uni ? std::min(d, shapes[s].sdf(p)) : std::max(d, shapes[s].sdf(p));
    return d;
  });
}

}  // namespace incise
