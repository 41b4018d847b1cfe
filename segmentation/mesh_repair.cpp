#include "segmentation/mesh_repair.h"

#include <sstream>

#include "segmentation/cgal_bridge.h"

namespace incise {

RepairedMesh repairMesh(const TriangleMesh& mesh, const RepairOptions& options) {
  RepairedMesh out;
  RepairReport& r = out.report;
  r.before = analyzeMesh(mesh);
  if (mesh.triangles.empty()) {
    r.after = r.before;
    r.message = "empty mesh (no triangles): nothing to clip with";
    return out;
  }
  cgal::RepairStats s;
  cgal::RepairSettings settings;
  settings.searchSelfIntersections = options.searchSelfIntersections;
  settings.fillHoles = options.fillHoles;
  settings.maxHoleEdges = options.maxHoleEdges;
  out.mesh = cgal::repairMesh(mesh, settings, s);
  r.after = analyzeMesh(out.mesh);
  r.verticesMerged = s.pointsMerged;
  r.trianglesRemoved = s.polygonsRemoved;
  r.verticesSplit = s.pointsDuplicated;
  r.degenerateRemoved = s.degenerateFacesRemoved;
  r.selfIntersections = s.selfIntersections;
  r.selfIntersectionsSearched = s.selfIntersectionsSearched;
  r.edgesStitched = s.edgesStitched;
  r.holesFilled = s.holesFilled;
  r.trianglesAdded = s.trianglesAdded;
  r.holesLeft = s.holesLeft;
  r.largestHoleLeft = s.largestHoleLeft;
  r.reoriented = s.reversed || r.before.inconsistentEdges > 0 || (s.orientedToBoundVolume && r.before.signedVolume < 0);

  const MeshReport& a = r.after;
  r.usableForDepthClipping =
      a.triangles > 0 && a.closed() && a.consistentlyOriented() && a.degenerateTriangles == 0 && a.signedVolume > 0.0;
  std::ostringstream m;
  bool any = false;
  auto did = [&](size_t n, const char* what) {
    if (n == 0) return;
    m << (any ? ", " : "repaired: ") << n << " " << what;
    any = true;
  };
  did(r.verticesMerged, "duplicate vertices merged");
  did(r.trianglesRemoved, "degenerate/duplicate triangles removed");
  did(r.verticesSplit, "vertices split at non-manifold places");
  did(r.degenerateRemoved, "degenerate faces collapsed");
  did(r.edgesStitched, "border edge pairs stitched");
  if (r.holesFilled > 0) {
    m << (any ? ", " : "repaired: ") << r.holesFilled << " hole" << (r.holesFilled == 1 ? "" : "s") << " filled with "
      << r.trianglesAdded << " triangles";
    any = true;
  }
  if (r.reoriented) {
    m << (any ? ", " : "repaired: ") << "orientation made consistent and outward";
    any = true;
  }
  if (any) m << ". ";
  if (r.usableForDepthClipping) {
    m << "closed 2-manifold, outward, " << a.components << " component" << (a.components == 1 ? "" : "s") << ", volume "
      << a.signedVolume << " mm^3";
    if (r.selfIntersections > 0)
      m << "; warning: " << r.selfIntersections
        << " self-intersecting face pairs (depth clipping may show artifacts where the surface crosses itself)";
  } else {
    m << "not usable for depth-based clipping: " << a.boundaryEdges << " boundary edges, " << a.nonManifoldEdges
      << " non-manifold edges, " << a.inconsistentEdges << " inconsistently oriented edges, " << a.degenerateTriangles
      << " degenerate triangles, " << a.components << " components remain after repair";
    if (!(a.signedVolume > 0.0)) m << ", enclosed volume " << a.signedVolume << " mm^3";
    if (r.holesLeft > 0)
      m << "; " << r.holesLeft << " hole" << (r.holesLeft == 1 ? "" : "s") << " could not be closed (largest "
        << r.largestHoleLeft << " edges)";
    m << ". Use voxel clipping (a signed distance volume of the segment) instead.";
  }
  r.message = m.str();
  return out;
}

}  // namespace incise
