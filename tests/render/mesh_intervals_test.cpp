// Exact mesh intervals (the judge for depth-based clipping) against analytic shapes.
#include <gtest/gtest.h>

#include <random>

#include "render/reference/mesh_intervals.h"

namespace incise {
namespace {

void expectSameIntervals(const std::vector<ClipInterval>& a, const std::vector<ClipInterval>& b, double tol,
                         const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].t0, b[i].t0, tol) << what << " interval " << i;
    EXPECT_NEAR(a[i].t1, b[i].t1, tol) << what << " interval " << i;
  }
}

TEST(MeshIntervals, BoxMeshMatchesAnalyticBoxIncludingEdgesAndCorners) {
  const ClipShape box = ClipShape::box(glm::dvec3(1, 2, 3), glm::dvec3(10, 5, 7));
  const MeshIntervals mi(box.mesh());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const glm::dvec3 o = glm::dvec3(u(rng), u(rng), u(rng)) * 40.0;
    const glm::dvec3 d = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    expectSameIntervals(mi.intervals(o, d, -100, 100), box.intersect(o, d, -100, 100), 1e-9, "random ray");
  }
  // Rays exactly through an edge and through a corner (the hits shared by triangles).
  const glm::dvec3 corner = box.centre + glm::dvec3(10, 5, 7);
  const glm::dvec3 d = glm::normalize(glm::dvec3(-1, -1, -1) * glm::dvec3(10, 5, 7));
  expectSameIntervals(mi.intervals(corner - 50.0 * d, d, 0, 200), box.intersect(corner - 50.0 * d, d, 0, 200), 1e-9,
                      "through a corner");
  const glm::dvec3 faceDiag = box.centre + glm::dvec3(-30, 0, 0);  // through the centre of a face's diagonal
  expectSameIntervals(mi.intervals(faceDiag, glm::dvec3(1, 0, 0), 0, 100),
                      box.intersect(faceDiag, glm::dvec3(1, 0, 0), 0, 100), 1e-9, "through a face diagonal");
}

TEST(MeshIntervals, TorusSeenEdgeOnHasTwoIntervalsAndFourLayers) {
  const ClipShape torus = ClipShape::torus(glm::dvec3(0.0), 30.0, 8.0);
  const MeshIntervals mi(torus.mesh(128));
  const glm::dvec3 o(0, -200, 0), d(0, 1, 0);  // in the torus plane through its hole
  EXPECT_EQ(mi.hits(o, d).size(), 4u);
  const auto a = torus.intersect(o, d, 0, 400);
  ASSERT_EQ(a.size(), 2u);
  expectSameIntervals(mi.intervals(o, d, 0, 400), a, 0.05, "edge-on torus (tessellation error)");
}

TEST(MeshIntervals, CameraInsideStartsInside) {
  const ClipShape sphere = ClipShape::sphere(glm::dvec3(0.0), 20.0);
  const MeshIntervals mi(sphere.mesh(96));
  const auto iv = mi.intervals(glm::dvec3(0.0), glm::dvec3(0, 0, 1), 0.0, 100.0);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_DOUBLE_EQ(iv[0].t0, 0.0);
  EXPECT_NEAR(iv[0].t1, 20.0, 1e-9);  // a pole vertex lies exactly on the z axis
}

TEST(MeshIntervals, OverlappingAndNestedComponentsUseTheWindingNumber) {
  // Two overlapping boxes as one mesh: the union; a box nested in another: the outer box
  // (alternation alone would wrongly carve the inner box out).
  TriangleMesh m = ClipShape::box(glm::dvec3(0), glm::dvec3(10)).mesh();
  const TriangleMesh b = ClipShape::box(glm::dvec3(15, 0, 0), glm::dvec3(10)).mesh();
  const TriangleMesh inner = ClipShape::box(glm::dvec3(0), glm::dvec3(3)).mesh();
  for (const TriangleMesh* add : {&b, &inner}) {
    const uint32_t base = uint32_t(m.vertices.size());
    m.vertices.insert(m.vertices.end(), add->vertices.begin(), add->vertices.end());
    for (auto t : add->triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  const MeshIntervals mi(m);
  const auto iv = mi.intervals(glm::dvec3(-50, 0.5, 0.5), glm::dvec3(1, 0, 0), 0, 200);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_NEAR(iv[0].t0, 40.0, 1e-9);
  EXPECT_NEAR(iv[0].t1, 75.0, 1e-9);
}

}  // namespace
}  // namespace incise
