#include "app/viewer/preview_clip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace incise::viewer {

TriangleMesh clusterMesh(const TriangleMesh& mesh, double cellMm) {
  if (!(cellMm > 0.0)) throw std::invalid_argument("clusterMesh: the cell size must be > 0 mm");
  TriangleMesh out;
  if (mesh.vertices.empty()) return out;
  glm::dvec3 lo, hi;
  mesh.bounds(lo, hi);
  const glm::ivec3 n = glm::ivec3(glm::floor((hi - lo) / cellMm)) + 1;
  // Cell of each vertex -> representative (mean of the cell's vertices).
  std::unordered_map<long long, uint32_t> cellIndex;
  std::vector<uint32_t> remap(mesh.vertices.size());
  std::vector<glm::dvec3> sum;
  std::vector<int> count;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const glm::ivec3 c = glm::clamp(glm::ivec3(glm::floor((mesh.vertices[i] - lo) / cellMm)), glm::ivec3(0), n - 1);
    const long long key = (static_cast<long long>(c.z) * n.y + c.y) * n.x + c.x;
    auto [it, added] = cellIndex.emplace(key, uint32_t(sum.size()));
    if (added) {
      sum.emplace_back(0.0);
      count.push_back(0);
    }
    remap[i] = it->second;
    sum[it->second] += mesh.vertices[i];
    ++count[it->second];
  }
  // Oriented triangles summed as a chain: sorted vertex triple -> signed multiplicity.
  std::map<std::array<uint32_t, 3>, int> chain;
  for (const auto& t : mesh.triangles) {
    std::array<uint32_t, 3> v{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // degenerate: zero in the chain
    // Sort, tracking the permutation's parity (each swap flips the orientation).
    int sign = 1;
    if (v[0] > v[1]) std::swap(v[0], v[1]), sign = -sign;
    if (v[1] > v[2]) std::swap(v[1], v[2]), sign = -sign;
    if (v[0] > v[1]) std::swap(v[0], v[1]), sign = -sign;
    chain[v] += sign;
  }
  // Only the representatives a triangle uses, renumbered in order.
  std::vector<int64_t> used(sum.size(), -1);
  auto vertex = [&](uint32_t r) {
    if (used[r] < 0) {
      used[r] = int64_t(out.vertices.size());
      out.vertices.push_back(sum[r] / double(count[r]));
    }
    return uint32_t(used[r]);
  };
  for (const auto& [v, k] : chain) {
    for (int copy = 0; copy < std::abs(k); ++copy) {
      const uint32_t a = vertex(v[0]), b = vertex(v[1]), c = vertex(v[2]);
      if (k > 0)
        out.triangles.push_back({a, b, c});
      else
        out.triangles.push_back({a, c, b});
    }
  }
  return out;
}

SimplifiedMesh simplifyClosedMesh(const TriangleMesh& mesh, size_t maxTriangles) {
  SimplifiedMesh s;
  if (mesh.triangles.size() <= maxTriangles || maxTriangles == 0) {
    s.mesh = mesh;
    return s;
  }
  // A closed surface clustered in cells of c has about area / c^2 vertices and twice as
  // many triangles.
  double cell = std::sqrt(2.0 * mesh.surfaceArea() / double(maxTriangles));
  if (!(cell > 0.0)) {
    glm::dvec3 lo, hi;
    mesh.bounds(lo, hi);
    cell = std::max(1e-3, glm::length(hi - lo) / 64.0);
  }
  for (int round = 0; round < 40; ++round) {
    s.mesh = clusterMesh(mesh, cell);
    s.cellMm = cell;
    if (s.mesh.triangles.size() <= maxTriangles) break;
    cell *= 1.2;
  }
  return s;
}

std::optional<PreviewClip> makePreviewClip(const ClipResources& exact, size_t maxTriangles) {
  const auto& meshes = exact.gl.meshes;
  if (meshes.empty() || exact.gl.volume) return std::nullopt;
  PreviewClip p;
  bool any = false;
  for (const auto& m : meshes) {
    p.exactTriangles += m.triangles.size();
    any = any || m.triangles.size() > maxTriangles;
  }
  if (!any) return std::nullopt;
  p.resources.gl.poses = exact.gl.poses;
  // Each mesh gets its share of the budget by its size.
  for (const auto& m : meshes) {
    const size_t share =
        std::max<size_t>(64, size_t(double(maxTriangles) * double(m.triangles.size()) / double(p.exactTriangles)));
    p.resources.gl.meshes.push_back(simplifyClosedMesh(m, share).mesh);
    p.previewTriangles += p.resources.gl.meshes.back().triangles.size();
  }
  p.resources.exact = exact.exact;
  return p;
}

}  // namespace incise::viewer
