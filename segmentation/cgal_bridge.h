#pragma once
// Internal: the CGAL half of mesh_repair and mesh_distance. cgal_bridge.cpp is the only
// file that sees CGAL types; this header speaks only the project's types.
#include <cstddef>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "io/triangle_mesh.h"

namespace incise::cgal {

struct RepairStats {
  size_t pointsMerged = 0;      // duplicate points merged by the soup repair
  size_t polygonsRemoved = 0;   // degenerate or duplicate polygons removed from the soup
  size_t pointsDuplicated = 0;  // points split to make non-manifold vertices/edges manifold
  size_t degenerateFacesRemoved = 0;
  bool degenerateRemovalComplete = true;
  bool closed = false;
  size_t selfIntersections = 0;  // pairs of intersecting faces (when searched)
  bool selfIntersectionsSearched = false;
  bool orientedToBoundVolume = false;          // orient_to_bound_a_volume applied (closed, no self-intersection)
  bool reversed = false;                       // whole mesh reversed to make the volume positive
  size_t edgesStitched = 0;                    // pairs of coincident border edges stitched together (fillHoles)
  size_t holesFilled = 0, trianglesAdded = 0;  // holes closed by triangulation (fillHoles)
  size_t holesLeft = 0;                        // holes not closed: longer than the bound or not triangulable
  size_t largestHoleLeft = 0;                  // edges around the largest hole left
};

struct RepairSettings {
  bool searchSelfIntersections = true;
  bool fillHoles = false;       // stitch coincident borders, then triangulate each hole
  size_t maxHoleEdges = 10000;  // holes with more edges are left (and reported)
};

// Polygon-soup repair, manifold conversion, degenerate-face removal and orientation by
// CGAL Polygon Mesh Processing.
TriangleMesh repairMesh(const TriangleMesh& in, const RepairSettings& settings, RepairStats& stats);

// An AABB tree over a triangle soup (degenerate triangles left out): distances and line
// crossings. Queries are const and may run on several threads at once.
class MeshQuery {
 public:
  explicit MeshQuery(const TriangleMesh& mesh);
  ~MeshQuery();
  MeshQuery(const MeshQuery&) = delete;
  MeshQuery& operator=(const MeshQuery&) = delete;

  double squaredDistance(const glm::dvec3& p) const;
  // Parameters t (sorted) where the line o + t d crosses the mesh. Returns false when the
  // line is degenerate for parity (it lies in a face plane or passes within `eps` of an
  // edge or vertex, giving coincident hits): the caller perturbs it and tries again.
  bool lineCrossings(const glm::dvec3& o, const glm::dvec3& d, double eps, std::vector<double>& t) const;
  size_t triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace incise::cgal
