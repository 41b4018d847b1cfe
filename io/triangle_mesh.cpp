#include "io/triangle_mesh.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace incise {

double TriangleMesh::signedVolume() const {
  double v = 0.0;
  for (const auto& t : triangles) v += glm::dot(vertices[t[0]], glm::cross(vertices[t[1]], vertices[t[2]]));
  return v / 6.0;
}

double TriangleMesh::surfaceArea() const {
  double a = 0.0;
  for (const auto& t : triangles)
    a += 0.5 * glm::length(glm::cross(vertices[t[1]] - vertices[t[0]], vertices[t[2]] - vertices[t[0]]));
  return a;
}

void TriangleMesh::bounds(glm::dvec3& lo, glm::dvec3& hi) const {
  lo = glm::dvec3(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const auto& p : vertices) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
}

void TriangleMesh::transform(const glm::dmat4& m) {
  for (auto& p : vertices) p = glm::dvec3(m * glm::dvec4(p, 1.0));
  if (glm::determinant(glm::dmat3(m)) < 0.0)
    for (auto& t : triangles) std::swap(t[1], t[2]);  // keep outward orientation
}

namespace {
struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
};
}  // namespace

MeshReport analyzeMesh(const TriangleMesh& mesh) {
  MeshReport r;
  r.vertices = mesh.vertices.size();
  r.triangles = mesh.triangles.size();
  // Directed edge counts keyed by the undirected edge.
  struct EdgeUse {
    int forward = 0, backward = 0;
  };
  std::unordered_map<uint64_t, EdgeUse> edges;
  edges.reserve(mesh.triangles.size() * 2);
  UnionFind uf(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 n =
        glm::cross(mesh.vertices[t[1]] - mesh.vertices[t[0]], mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    if (glm::dot(n, n) <= 0.0 || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++r.degenerateTriangles;
    for (int e = 0; e < 3; ++e) {
      uint32_t a = t[e], b = t[(e + 1) % 3];
      uf.unite(a, b);
      const bool fwd = a < b;
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto& u = edges[key];
      (fwd ? u.forward : u.backward)++;
    }
  }
  for (const auto& [key, u] : edges) {
    const int total = u.forward + u.backward;
    if (total == 1)
      ++r.boundaryEdges;
    else if (total > 2)
      ++r.nonManifoldEdges;
    else if (u.forward != 1)
      ++r.inconsistentEdges;
  }
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  std::vector<char> seenRoot(mesh.vertices.size(), 0);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v]) continue;
    const uint32_t root = uf.find(uint32_t(v));
    if (!seenRoot[root]) {
      seenRoot[root] = 1;
      ++r.components;
    }
  }
  r.signedVolume = mesh.signedVolume();
  return r;
}

std::string MeshReport::describe() const {
  std::ostringstream s;
  s << vertices << " vertices, " << triangles << " triangles, " << components << " component(s), "
    << (closed() ? "closed" : "open") << ", " << (manifold() ? "manifold" : "non-manifold") << ", "
    << (consistentlyOriented() ? (signedVolume > 0 ? "oriented outward" : "oriented inward")
                               : "inconsistently oriented")
    << "; boundary edges " << boundaryEdges << ", non-manifold edges " << nonManifoldEdges << ", degenerate triangles "
    << degenerateTriangles << ", enclosed volume " << signedVolume << " mm^3";
  return s.str();
}

}  // namespace incise
