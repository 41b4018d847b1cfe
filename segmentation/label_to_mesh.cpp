#include "segmentation/label_to_mesh.h"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <set>
#include <sstream>
#include <stdexcept>

#include "segmentation/vtk_filters.h"

namespace incise {

std::string SegmentMeshReport::describe() const {
  std::ostringstream s;
  s << "label";
  if (labels.size() > 1) s << "s";
  for (size_t i = 0; i < labels.size(); ++i) s << (i ? "," : " ") << labels[i];
  if (empty()) {
    s << ": no voxels (empty segment), no mesh";
    return s.str();
  }
  s << ": " << voxels << " voxels in " << voxelComponents << " component" << (voxelComponents == 1 ? "" : "s") << ", "
    << trianglesExtracted << " triangles extracted, " << trianglesFinal << " kept; volume " << meshVolume
    << " mm^3 (voxels " << voxelVolume << " mm^3)";
  if (smoothingSkipped) s << "; too small to smooth, kept unsmoothed";
  return s.str();
}

std::vector<int32_t> parseLabelSet(const std::string& text) {
  std::vector<int32_t> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    long v = 0;
    try {
      v = std::stol(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || v <= 0 || v > INT32_MAX)
      throw std::invalid_argument("label '" + item + "' is not a positive integer (expected N or N,M,...)");
    if (std::find(out.begin(), out.end(), int32_t(v)) != out.end())
      throw std::invalid_argument("label " + item + " given twice");
    out.push_back(int32_t(v));
  }
  if (out.empty()) throw std::invalid_argument("no label given (expected N or N,M,...)");
  return out;
}

void requireLabelsPresent(const LabelMap& labels, const std::vector<int32_t>& labelSet) {
  const auto counts = labels.voxelCounts();
  for (int32_t l : labelSet)
    if (counts.count(l)) return;
  std::string present;
  for (const auto& entry : counts) {
    if (!present.empty()) present += ' ';
    present += std::to_string(entry.first);
  }
  std::string asked;
  for (int32_t l : labelSet) {
    if (!asked.empty()) asked += ',';
    asked += std::to_string(l);
  }
  throw std::invalid_argument("none of the labels asked for (" + asked +
                              ") has a voxel; labels present: " + (present.empty() ? std::string("none") : present));
}

size_t countComponents(const std::vector<uint8_t>& mask, glm::ivec3 dims) {
  std::vector<uint8_t> seen(mask.size(), 0);
  std::vector<size_t> stack;
  size_t count = 0;
  const size_t sx = 1, sy = size_t(dims.x), sz = size_t(dims.x) * size_t(dims.y);
  for (size_t start = 0; start < mask.size(); ++start) {
    if (!mask[start] || seen[start]) continue;
    ++count;
    seen[start] = 1;
    stack.push_back(start);
    while (!stack.empty()) {
      const size_t v = stack.back();
      stack.pop_back();
      const int i = int(v % sy), j = int((v / sy) % size_t(dims.y)), k = int(v / sz);
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj, c = k + dk;
            if (a < 0 || b < 0 || c < 0 || a >= dims.x || b >= dims.y || c >= dims.z) continue;
            const size_t n = size_t(a) * sx + size_t(b) * sy + size_t(c) * sz;
            if (mask[n] && !seen[n]) {
              seen[n] = 1;
              stack.push_back(n);
            }
          }
    }
  }
  return count;
}

TriangleMesh labelToMesh(const LabelMap& labels, const std::vector<int32_t>& labelSet, const MeshOptions& options,
                         SegmentMeshReport* report) {
  if (labelSet.empty()) throw std::invalid_argument("labelToMesh: no labels given");
  const Grid& g = labels.grid;
  if (labels.labels.size() != g.voxelCount())
    throw std::invalid_argument("labelToMesh: label map has " + std::to_string(labels.labels.size()) +
                                " voxels, its grid " + std::to_string(g.voxelCount()));
  SegmentMeshReport local;
  SegmentMeshReport& r = report ? *report : local;
  r = SegmentMeshReport{};
  r.labels = labelSet;
  const std::set<int32_t> wanted(labelSet.begin(), labelSet.end());

  // Bounding box of the segment.
  glm::ivec3 lo(g.dims), hi(-1);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        if (wanted.count(labels.labels[g.linearIndex(i, j, k)])) {
          lo = glm::min(lo, glm::ivec3(i, j, k));
          hi = glm::max(hi, glm::ivec3(i, j, k));
          ++r.voxels;
        }
  const double voxelMm3 = g.spacing.x * g.spacing.y * g.spacing.z;
  r.voxelVolume = double(r.voxels) * voxelMm3;
  if (r.voxels == 0) return {};

  // Crop and pad by one voxel on every side.
  const glm::ivec3 dims = hi - lo + 3;
  std::vector<uint8_t> mask(size_t(dims.x) * size_t(dims.y) * size_t(dims.z), 0);
  for (int k = lo.z; k <= hi.z; ++k)
    for (int j = lo.y; j <= hi.y; ++j)
      for (int i = lo.x; i <= hi.x; ++i)
        if (wanted.count(labels.labels[g.linearIndex(i, j, k)]))
          mask[(size_t(k - lo.z + 1) * dims.y + size_t(j - lo.y + 1)) * dims.x + size_t(i - lo.x + 1)] = 1;
  r.voxelComponents = countComponents(mask, dims);

  detail::VtkSurfaceStats stats;
  TriangleMesh mesh = detail::extractSmoothDecimate(mask, dims, g.spacing, options, stats);
  r.trianglesExtracted = stats.extracted;
  r.smoothingSkipped = stats.smoothingSkipped;

  // Padded voxel (0,0,0) is label voxel lo - 1; the mesh is in mm along the grid axes.
  const glm::dvec3 offset = g.spacing * glm::dvec3(lo - 1);
  for (auto& v : mesh.vertices) v = g.origin + g.direction * (offset + v);
  // Outward: a reflecting direction matrix turns the winding, and flying edges' own
  // winding is normalized by the sign of the enclosed volume (consistent over components,
  // so the inner wall of a shell stays facing its cavity).
  if (mesh.signedVolume() < 0.0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  r.trianglesFinal = mesh.triangleCount();
  r.meshVolume = mesh.signedVolume();
  return mesh;
}

}  // namespace incise
