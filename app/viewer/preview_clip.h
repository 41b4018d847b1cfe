#pragma once
// The drag preview's clip meshes (GL-free, built on the viewer's worker thread): depth
// peeling costs a pass over every triangle of the clip meshes per layer whatever the image
// size, so a preview frame that has to peel again (the camera or a clip object moved) peels
// a simplified copy instead; full quality always peels the exact meshes.
//
// simplifyClosedMesh clusters the vertices in a grid of cubic cells (Rossignac and Borrel)
// and maps every triangle to its cells' representatives (the mean of the vertices in the
// cell). As a sum of oriented triangles the result is the image of the mesh's cycle under a
// simplicial map, so it is a cycle too: degenerate triangles vanish and a triangle and its
// reverse cancel, and every edge keeps as many triangles on one side as on the other. The
// winding count that depth clipping uses (docs/conventions.md) stays well defined and
// equals the exact mesh's away from the surface (farther than about one cell); only
// features thinner than a cell change. No triangle is dropped for any other reason.
#include <cstddef>
#include <optional>

#include "io/triangle_mesh.h"
#include "render/clip/clip_resources.h"

namespace incise::viewer {

// Clusters in cells of `cellMm` (> 0).
TriangleMesh clusterMesh(const TriangleMesh& mesh, double cellMm);

struct SimplifiedMesh {
  TriangleMesh mesh;
  double cellMm = 0.0;  // the cell size used (0: the mesh was small enough already)
};
// At most about `maxTriangles` triangles: the cell grows from an estimate (surface area
// over the target) until the count fits. A mesh already below it is returned as it is.
SimplifiedMesh simplifyClosedMesh(const TriangleMesh& mesh, size_t maxTriangles);

// The preview copy of `exact` (ray-depth clip meshes only; empty optional otherwise or
// when no mesh is above `maxTriangles`): the same poses and volume, the meshes simplified,
// a new geometry id (renderers keep both uploaded).
struct PreviewClip {
  ClipResources resources;
  size_t exactTriangles = 0, previewTriangles = 0;
};
std::optional<PreviewClip> makePreviewClip(const ClipResources& exact, size_t maxTriangles);

// The preview's triangle budget: about a sixth of the TotalSegmentator colon (13276), where
// a 64x64 peel costs a few ms on llvmpipe (bench/bench_viewer.cpp).
constexpr size_t kPreviewClipTriangles = 2000;

}  // namespace incise::viewer
