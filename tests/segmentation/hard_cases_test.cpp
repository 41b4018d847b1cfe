// Hard cases of issue 11 for meshes and distance fields: degenerate and non-manifold clip
// meshes, a one-voxel segment and a segment thinner than a voxel, the distance-field
// gradient at the medial axis. Each test says what could go wrong and why it does not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "io/label_map.h"
#include "io/triangle_mesh.h"
#include "segmentation/clip_shapes.h"
#include "segmentation/distance_transform.h"
#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_repair.h"
#include "tests/support/mesh_test_util.h"

namespace incise {
namespace {

// A closed box plus zero-area triangles (a repeated vertex, three collinear vertices) and
// duplicated vertices: degenerate triangles have no normal and no winding contribution,
// and duplicated vertices make every edge look like a border. Repair removes the
// degenerate triangles, merges the duplicates and gives back the closed box with its
// volume; nothing in the report is NaN.
TEST(SegmentationHardCases, DegenerateTrianglesAndDuplicateVerticesAreRepaired) {
  const TriangleMesh box = ClipShape::box(glm::dvec3(1, 2, 3), glm::dvec3(5, 4, 3)).mesh(4);
  TriangleMesh dirty;
  // Every triangle with its own three vertices (a "triangle soup", as STL files are).
  for (const auto& t : box.triangles) {
    const uint32_t b = uint32_t(dirty.vertices.size());
    for (int k = 0; k < 3; ++k) dirty.vertices.push_back(box.vertices[t[k]]);
    dirty.triangles.push_back({b, b + 1, b + 2});
  }
  const uint32_t v = uint32_t(dirty.vertices.size());
  dirty.vertices.push_back(glm::dvec3(1, 2, 6));  // on the box's top face
  dirty.vertices.push_back(glm::dvec3(2, 3, 6));
  dirty.vertices.push_back(glm::dvec3(3, 4, 6));  // collinear with the two above
  dirty.triangles.push_back({v, v + 1, v + 2});
  dirty.triangles.push_back({v, v, v + 1});
  const MeshReport before = analyzeMesh(dirty);
  EXPECT_FALSE(before.closed());
  EXPECT_GE(before.degenerateTriangles, 2u);
  const RepairedMesh r = repairMesh(dirty);
  EXPECT_TRUE(r.report.usableForDepthClipping) << r.report.message;
  EXPECT_TRUE(r.report.after.closed()) << r.report.after.describe();
  EXPECT_EQ(r.report.after.degenerateTriangles, 0u);
  EXPECT_GE(r.report.degenerateRemoved + r.report.trianglesRemoved, 2u);
  EXPECT_EQ(r.mesh.triangles.size(), box.triangles.size());
  EXPECT_NEAR(r.mesh.signedVolume(), 10.0 * 8.0 * 6.0, 1e-9);
  EXPECT_TRUE(std::isfinite(r.report.after.signedVolume));
}

// Two closed cubes sharing one edge: that edge has four triangles (non-manifold), so
// "inside" across it is ambiguous for a depth technique. Repair splits the shared edge's
// vertices into two manifold components and keeps both cubes' volume, or refuses with a
// message that names the non-manifold edges; it never hands a non-manifold mesh on as
// usable.
TEST(SegmentationHardCases, NonManifoldEdgeIsSplitOrRefusedNeverPassedOn) {
  TriangleMesh two = ClipShape::box(glm::dvec3(0, 0, 0), glm::dvec3(1)).mesh(4);
  TriangleMesh other = ClipShape::box(glm::dvec3(2, 2, 0), glm::dvec3(1)).mesh(4);  // shares the edge x = y = 1
  const uint32_t base = uint32_t(two.vertices.size());
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto t : other.triangles) two.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  RepairOptions merged;
  merged.searchSelfIntersections = false;
  const RepairedMesh r = repairMesh(two, merged);
  std::printf("[ measure  ] two cubes sharing an edge: %s\n", r.report.message.c_str());
  if (r.report.usableForDepthClipping) {
    EXPECT_TRUE(r.report.after.manifold()) << r.report.message;
    EXPECT_TRUE(r.report.after.closed()) << r.report.message;
    EXPECT_NEAR(r.mesh.signedVolume(), 16.0, 1e-9);
  } else {
    EXPECT_FALSE(r.report.message.empty());
  }
  // Either way the exact winding number is 1 inside each cube, 0 outside, and near the
  // shared edge (where a parity test would be confused) neither NaN nor 2.
  EXPECT_NEAR(test::windingNumber(two, glm::dvec3(0.9, 0.9, 0.0)), 1.0, 1e-9);
  EXPECT_NEAR(test::windingNumber(two, glm::dvec3(1.1, 1.1, 0.0)), 1.0, 1e-9);
  EXPECT_NEAR(test::windingNumber(two, glm::dvec3(1.1, 0.9, 0.0)), 0.0, 1e-9);
}

LabelMap emptyLabels(glm::ivec3 dims, glm::dvec3 spacing) {
  LabelMap lm;
  lm.grid.dims = dims;
  lm.grid.spacing = spacing;
  lm.labels.assign(lm.grid.voxelCount(), 0);
  return lm;
}

// One labelled voxel: marching cubes at the 0.5 level of the voxel indicator gives an
// octahedron through the six face centres, 1/6 of the voxel. It must be closed, outward and non-empty, not lost for
// being small.
TEST(SegmentationHardCases, OneVoxelSegmentGivesAClosedOctahedron) {
  LabelMap lm = emptyLabels(glm::ivec3(9), glm::dvec3(2.0));
  lm.labels[lm.grid.linearIndex(4, 4, 4)] = 7;
  SegmentMeshReport rep;
  const TriangleMesh m = labelToMesh(lm, {7}, MeshOptions{}, &rep);
  const MeshReport a = analyzeMesh(m);
  EXPECT_TRUE(a.closed()) << a.describe();
  EXPECT_GT(a.signedVolume, 0.0);
  const double voxel = 8.0;
  std::printf("[ measure  ] one voxel: mesh volume %.4f of the voxel's\n", a.signedVolume / voxel);
  EXPECT_NEAR(a.signedVolume / voxel, 1.0 / 6.0, 0.01);  // measured 0.1667
  // Its centre is the voxel's centre.
  glm::dvec3 lo, hi;
  m.bounds(lo, hi);
  const glm::dvec3 c = 0.5 * (lo + hi), want = lm.grid.toWorld(glm::dvec3(4, 4, 4));
  EXPECT_LT(glm::length(c - want), 1e-6);
}

// A segment one voxel thick (a plane of voxels) on a grid, and the signed distance of it
// on a grid twice as coarse: the segment is thinner than the target voxel. On the label
// grid the EDT must put every segment voxel inside (d < 0) and its neighbours outside at
// one voxel; on the coarser grid it may vanish (the paper's resolution trade-off), but the
// distances stay finite and the mesh of the plane is closed.
TEST(SegmentationHardCases, SegmentThinnerThanAVoxelStaysFiniteAndClosed) {
  LabelMap lm = emptyLabels(glm::ivec3(16), glm::dvec3(1.0));
  for (int j = 2; j < 14; ++j)
    for (int i = 2; i < 14; ++i) lm.labels[lm.grid.linearIndex(i, j, 8)] = 3;
  const SignedDistanceVolume d = signedDistanceFromLabels(lm, {3});
  for (int j = 2; j < 14; ++j)
    for (int i = 2; i < 14; ++i) {
      EXPECT_LT(d.at(i, j, 8), 0.0f) << i << "," << j;
      EXPECT_GT(d.at(i, j, 7), 0.0f);
      EXPECT_GT(d.at(i, j, 9), 0.0f);
    }
  LabelDistanceOptions coarse;
  coarse.spacing = 2.0;
  const SignedDistanceVolume dc = signedDistanceFromLabels(lm, {3}, coarse);
  for (float v : dc.distance) ASSERT_TRUE(std::isfinite(v));
  const TriangleMesh m = labelToMesh(lm, {3});
  const MeshReport a = analyzeMesh(m);
  EXPECT_TRUE(a.closed()) << a.describe();
  EXPECT_GT(a.signedVolume, 0.0);
}

// The gradient of a distance field has a ridge on the medial axis (the mid plane of a
// slab, the centre of a ball): central differences across it cancel, so the gradient is
// zero or points either way, and a normalised normal would be NaN. The field's normal()
// is zero or unit length there, never NaN; and one voxel off the axis it is the face's
// outward normal, as the clip-surface models need.
TEST(SegmentationHardCases, DistanceGradientAtTheMedialAxisIsFinite) {
  Grid g;
  g.dims = glm::ivec3(16);
  g.spacing = glm::dvec3(1.0);
  std::vector<uint8_t> slab(g.voxelCount(), 0);
  for (int k = 0; k < 16; ++k)
    for (int j = 5; j < 12; ++j)  // 7 voxels thick in y: the medial plane is j = 8
      for (int i = 0; i < 16; ++i) slab[g.linearIndex(i, j, k)] = 1;
  const SignedDistanceVolume d = signedDistanceFromMask(slab, g);
  for (int j = 0; j < 16; ++j) {
    const glm::dvec3 p = g.toWorld(glm::dvec3(7.5, j, 7.5));
    const glm::dvec3 grad = d.gradient(p), n = d.normal(p);
    ASSERT_TRUE(std::isfinite(grad.x) && std::isfinite(grad.y) && std::isfinite(grad.z)) << j;
    ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)) << j;
    const double len = glm::length(n);
    EXPECT_TRUE(len == 0.0 || std::abs(len - 1.0) < 1e-9) << "j " << j << ": |n| = " << len;
  }
  EXPECT_EQ(glm::length(d.gradient(g.toWorld(glm::dvec3(7.5, 8, 7.5)))), 0.0) << "the medial plane";
  EXPECT_GT(d.normal(g.toWorld(glm::dvec3(7.5, 10, 7.5))).y, 0.99);
  EXPECT_LT(d.normal(g.toWorld(glm::dvec3(7.5, 6, 7.5))).y, -0.99);
}

}  // namespace
}  // namespace incise
