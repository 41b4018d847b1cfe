#pragma once
// An indexed triangle mesh in mm in the patient frame (LPS).
// Outward orientation: counter-clockwise seen from outside (right-hand normal points out).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace incise {

struct TriangleMesh {
  std::vector<glm::dvec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;

  size_t vertexCount() const { return vertices.size(); }
  size_t triangleCount() const { return triangles.size(); }
  // Signed volume by the divergence theorem (positive when outward-oriented and closed).
  double signedVolume() const;
  double surfaceArea() const;
  void bounds(glm::dvec3& lo, glm::dvec3& hi) const;
  void transform(const glm::dmat4& m);
};

// Topology facts about a mesh (computed by edge counting, no third-party code).
struct MeshReport {
  size_t vertices = 0, triangles = 0;
  size_t boundaryEdges = 0;      // edges used by exactly one triangle
  size_t nonManifoldEdges = 0;   // edges used by more than two triangles
  size_t inconsistentEdges = 0;  // manifold edges traversed the same way by both triangles
  size_t degenerateTriangles = 0;
  size_t components = 0;
  bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0; }
  bool manifold() const { return nonManifoldEdges == 0; }
  bool consistentlyOriented() const { return inconsistentEdges == 0; }
  double signedVolume = 0.0;  // > 0: outward
  std::string describe() const;
};
MeshReport analyzeMesh(const TriangleMesh& mesh);

}  // namespace incise
