#include "render/volume_data.h"

#include <stdexcept>

#include "segmentation/distance_transform.h"

#include <algorithm>
#include <cmath>

namespace incise {

VolumeData VolumeData::fromVolume(const Volume& v, std::optional<LabelMap> labels) {
  VolumeData d;
  d.grid = v.grid();
  d.values = v.physicalFloats();
  d.range = v.range();
  d.labels = std::move(labels);
  return d;
}

double VolumeData::sample(const glm::dvec3& p) const { return sampleArray(values, p); }

void VolumeData::computeSegmentDistances(const std::vector<int>& labelList) {
  if (!labels) throw std::invalid_argument("smooth segment boundaries need a label map");
  distanceLabels.clear();
  segmentDistance.clear();
  LabelDistanceOptions opt;
  opt.target = grid;
  for (int l : labelList) {
    distanceLabels.push_back(l);
    segmentDistance.push_back(signedDistanceFromLabels(*labels, {l}, opt).distance);
  }
}

int VolumeData::smoothLabelAt(const glm::dvec3& p) const {
  int best = -1;
  double bestD = 0.0;
  for (size_t i = 0; i < distanceLabels.size(); ++i) {
    const double d = sampleArray(segmentDistance[i], p);
    if (d < bestD) {
      bestD = d;
      best = int(i);
    }
  }
  if (best >= 0) return distanceLabels[size_t(best)];
  const int nearest = labelAt(p);
  for (int l : distanceLabels)
    if (l == nearest) return 0;
  return nearest;
}

double VolumeData::sampleArray(const std::vector<float>& values, const glm::dvec3& p) const {
  const glm::ivec3 n = grid.dims;
  double c[3];
  int i0[3], i1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(p[a], 0.0, double(n[a] - 1));
    const double fl = std::floor(c[a]);
    i0[a] = int(fl);
    i1[a] = std::min(i0[a] + 1, n[a] - 1);
    f[a] = c[a] - fl;
  }
  auto v = [&](int i, int j, int k) { return double(values[grid.linearIndex(i, j, k)]); };
  const double c00 = v(i0[0], i0[1], i0[2]) * (1 - f[0]) + v(i1[0], i0[1], i0[2]) * f[0];
  const double c10 = v(i0[0], i1[1], i0[2]) * (1 - f[0]) + v(i1[0], i1[1], i0[2]) * f[0];
  const double c01 = v(i0[0], i0[1], i1[2]) * (1 - f[0]) + v(i1[0], i0[1], i1[2]) * f[0];
  const double c11 = v(i0[0], i1[1], i1[2]) * (1 - f[0]) + v(i1[0], i1[1], i1[2]) * f[0];
  const double c0 = c00 * (1 - f[1]) + c10 * f[1];
  const double c1 = c01 * (1 - f[1]) + c11 * f[1];
  return c0 * (1 - f[2]) + c1 * f[2];
}

int VolumeData::labelAt(const glm::dvec3& p) const {
  if (!labels) return 0;
  const glm::ivec3 n = grid.dims;
  // Round half up, as texelFetch(ivec3(floor(index + 0.5))) does on the GPU.
  const int i = std::clamp(int(std::floor(p.x + 0.5)), 0, n.x - 1);
  const int j = std::clamp(int(std::floor(p.y + 0.5)), 0, n.y - 1);
  const int k = std::clamp(int(std::floor(p.z + 0.5)), 0, n.z - 1);
  return labels->labels[grid.linearIndex(i, j, k)];
}

glm::dvec3 VolumeData::gradient(const glm::dvec3& p) const {
  glm::dvec3 gi;
  for (int a = 0; a < 3; ++a) {
    glm::dvec3 e(0.0);
    e[a] = 1.0;
    gi[a] = 0.5 * (sample(p + e) - sample(p - e));
  }
  // Index-space derivative -> world: d/dworld = direction * (d/dindex / spacing).
  return grid.direction * (gi / grid.spacing);
}

}  // namespace incise
