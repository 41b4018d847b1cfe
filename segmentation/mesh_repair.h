#pragma once
// Check and repair of clip meshes for depth-based clipping (CGAL Polygon Mesh
// Processing, in cgal_bridge.cpp): merge duplicate vertices, drop degenerate and
// duplicate triangles, split non-manifold vertices and edges, orient consistently and
// outward (nested shells bound their solid), report self-intersections.
//
// Depth-based clipping needs a closed, 2-manifold, consistently outward mesh. A mesh that
// is still open or non-manifold after repair is refused for it, with the counts and a
// suggestion to use voxel clipping (a signed distance volume) instead. With fillHoles the
// repair also stitches borders and closes holes (`incise mesh --repair`), so only a mesh
// that cannot be closed is refused.
#include <string>

#include "io/triangle_mesh.h"

namespace incise {

struct RepairOptions {
  bool searchSelfIntersections = true;  // O(n log n), seconds for ~1M triangles
  // `incise mesh --repair`: also stitch coincident borders and close holes (CGAL
  // triangulate_hole, minimal area) of at most maxHoleEdges edges.
  bool fillHoles = false;
  size_t maxHoleEdges = 10000;
};

struct RepairReport {
  MeshReport before, after;  // edge-counting facts (io/triangle_mesh.h)
  size_t verticesMerged = 0, trianglesRemoved = 0, verticesSplit = 0, degenerateRemoved = 0;
  size_t edgesStitched = 0, holesFilled = 0, trianglesAdded = 0, holesLeft = 0, largestHoleLeft = 0;
  size_t selfIntersections = 0;  // intersecting face pairs after repair
  bool selfIntersectionsSearched = false;
  bool reoriented = false;  // orientation changed to face outward
  bool usableForDepthClipping = false;
  std::string message;  // one paragraph: what was done, what is wrong, what to do
};

struct RepairedMesh {
  TriangleMesh mesh;
  RepairReport report;
};

RepairedMesh repairMesh(const TriangleMesh& mesh, const RepairOptions& options = {});

}  // namespace incise
