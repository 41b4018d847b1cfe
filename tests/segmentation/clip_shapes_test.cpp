// Procedural clip shapes: meshes closed and outward, SDF consistent with the exact ray
// intervals, the torus's edge-on ray.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "segmentation/clip_shapes.h"

namespace incise {
namespace {

std::vector<ClipShape> allShapes() {
  const glm::dmat3 rot(glm::dvec3(0.8, 0.6, 0), glm::dvec3(-0.48, 0.64, 0.6), glm::dvec3(0.36, -0.48, 0.8));
  return {ClipShape::sphere({1, 2, 3}, 12.0), ClipShape::box({-2, 1, 0}, {8, 5, 11}, rot),
          ClipShape::cylinder({0, -1, 2}, 7.0, 10.0, rot),
          ClipShape::halfSpace({0, 0, 1}, glm::normalize(glm::dvec3(0.2, -0.3, 1.0))),
          ClipShape::torus({1, 0, -1}, 12.0, 4.0, rot)};
}

TEST(ClipShapes, MeshesAreClosedAndOutward) {
  for (const auto& s : allShapes()) {
    const TriangleMesh m = s.mesh(48, 100.0);
    const MeshReport r = analyzeMesh(m);
    EXPECT_TRUE(r.closed()) << shapeKindName(s.kind) << ": " << r.describe();
    EXPECT_TRUE(r.consistentlyOriented()) << shapeKindName(s.kind);
    EXPECT_GT(r.signedVolume, 0.0) << shapeKindName(s.kind);
    // Vertices lie on the surface (within the half-space box's far faces excepted).
    if (s.kind != ShapeKind::HalfSpace) {
      double worst = 0.0;
      for (const auto& v : m.vertices) worst = std::max(worst, std::abs(s.sdf(v)));
      EXPECT_LT(worst, 1e-6) << shapeKindName(s.kind);
    }
  }
}

TEST(ClipShapes, SdfAgreesWithIntersectIntervals) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& s : allShapes()) {
    size_t hits = 0;
    for (int n = 0; n < 300; ++n) {
      const glm::dvec3 o = s.centre + 40.0 * glm::dvec3(u(rng), u(rng), u(rng));
      const glm::dvec3 target = s.centre + 6.0 * glm::dvec3(u(rng), u(rng), u(rng));
      const glm::dvec3 d = glm::normalize(target - o);
      const auto iv = s.intersect(o, d, 0.0, 120.0);
      hits += iv.empty() ? 0 : 1;
      for (size_t i = 0; i < iv.size(); ++i) {
        ASSERT_LE(iv[i].t0, iv[i].t1);
        if (i) {
          ASSERT_LT(iv[i - 1].t1, iv[i].t0);
        }
        const double mid = 0.5 * (iv[i].t0 + iv[i].t1);
        EXPECT_LE(s.sdf(o + mid * d), 1e-6) << shapeKindName(s.kind);
        if (iv[i].t0 > 1e-9) {
          EXPECT_NEAR(s.sdf(o + iv[i].t0 * d), 0.0, 1e-5) << shapeKindName(s.kind);
        }
        if (iv[i].t1 < 120.0 - 1e-9) {
          EXPECT_NEAR(s.sdf(o + iv[i].t1 * d), 0.0, 1e-5) << shapeKindName(s.kind);
        }
      }
      // Between and around the intervals the ray is outside.
      const auto gaps = intervalComplement(iv, 0.0, 120.0);
      for (const auto& g : gaps) {
        if (g.t1 - g.t0 < 1e-6) continue;
        EXPECT_GE(s.sdf(o + 0.5 * (g.t0 + g.t1) * d), -1e-6) << shapeKindName(s.kind);
      }
    }
    EXPECT_GT(hits, 50u) << shapeKindName(s.kind);
  }
}

TEST(ClipShapes, GradientIsTheOutwardNormal) {
  const ClipShape s = ClipShape::sphere({1, 2, 3}, 12.0);
  const glm::dvec3 p = s.centre + glm::dvec3(0, 0, 15);
  const glm::dvec3 g = s.gradient(p);
  EXPECT_NEAR(g.z, 1.0, 1e-6);
  EXPECT_NEAR(glm::length(g), 1.0, 1e-6);
}

TEST(ClipShapes, TorusEdgeOnRayGivesTwoIntervals) {
  const ClipShape t = ClipShape::torus({0, 0, 0}, 12.0, 4.0);  // axis along z
  const auto iv = t.intersect({-30, 0, 0}, {1, 0, 0}, 0.0, 100.0);
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_NEAR(iv[0].t0, 30.0 - 16.0, 1e-6);
  EXPECT_NEAR(iv[0].t1, 30.0 - 8.0, 1e-6);
  EXPECT_NEAR(iv[1].t0, 30.0 + 8.0, 1e-6);
  EXPECT_NEAR(iv[1].t1, 30.0 + 16.0, 1e-6);
  // Along the axis, through the hole: no interval.
  EXPECT_TRUE(t.intersect({0, 0, -30}, {0, 0, 1}, 0.0, 100.0).empty());
}

TEST(ClipShapes, IntervalAlgebra) {
  const std::vector<ClipInterval> a = {{0, 2}, {5, 7}}, b = {{1, 6}};
  const auto u = intervalUnion(a, b);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_DOUBLE_EQ(u[0].t0, 0);
  EXPECT_DOUBLE_EQ(u[0].t1, 7);
  const auto x = intervalIntersection(a, b);
  ASSERT_EQ(x.size(), 2u);
  EXPECT_DOUBLE_EQ(x[0].t0, 1);
  EXPECT_DOUBLE_EQ(x[1].t1, 6);
}

}  // namespace
}  // namespace incise
