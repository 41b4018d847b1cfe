// The label-map distance transform against brute force and against analytic distances.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <cstdio>
#include <random>

#include "segmentation/clip_shapes.h"
#include "segmentation/distance_transform.h"
#include "segmentation/phantoms.h"

namespace incise {
namespace {

Grid makeGrid(glm::ivec3 dims, glm::dvec3 spacing, glm::dvec3 origin = glm::dvec3(0.0)) {
  Grid g;
  g.dims = dims;
  g.spacing = spacing;
  g.origin = origin;
  return g;
}

// Max |error| near the surface (|true| < nearMm) and sign agreement with the mask everywhere.
struct Comparison {
  double maxNear = 0.0, maxFar = 0.0, maxEdge = 0.0;  // maxEdge: near edges and corners
  size_t signErrors = 0, nearCount = 0;
};

template <class Sdf, class Edge>
Comparison compareToAnalytic(const SignedDistanceVolume& sdf, const std::vector<uint8_t>& mask, Sdf truth,
                             double nearMm, Edge nearEdge) {
  Comparison c;
  const Grid& g = sdf.grid;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const size_t li = g.linearIndex(i, j, k);
        const glm::dvec3 w = g.toWorld(glm::dvec3(i, j, k));
        const double t = truth(w);
        const double d = sdf.distance[li];
        if ((d < 0.0) != (mask[li] != 0)) ++c.signErrors;
        const double e = std::abs(d - t);
        if (nearEdge(w)) {
          c.maxEdge = std::max(c.maxEdge, e);
        } else if (std::abs(t) < nearMm) {
          c.maxNear = std::max(c.maxNear, e);
          ++c.nearCount;
        } else {
          c.maxFar = std::max(c.maxFar, e);
        }
      }
  return c;
}

TEST(DistanceTransform, MatchesBruteForceOnRandomFeatures) {
  const glm::ivec3 dims(13, 9, 7);
  const glm::dvec3 h(0.7, 1.1, 2.5);
  std::mt19937 rng(7);
  std::vector<float> f(size_t(dims.x) * dims.y * dims.z, std::numeric_limits<float>::infinity());
  std::vector<glm::ivec3> features;
  for (int n = 0; n < 12; ++n) {
    const glm::ivec3 p(rng() % dims.x, rng() % dims.y, rng() % dims.z);
    f[(size_t(p.z) * dims.y + p.y) * dims.x + p.x] = 0.0f;
    features.push_back(p);
  }
  std::vector<int32_t> nearest;
  for (int threads : {1, 2}) {
    std::vector<float> g = f;
    squaredDistanceTransform(g, dims, h, &nearest, threads);
    for (int k = 0; k < dims.z; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          double best = 1e30;
          for (auto q : features) {
            const glm::dvec3 v = glm::dvec3(glm::ivec3(i, j, k) - q) * h;
            best = std::min(best, glm::dot(v, v));
          }
          const size_t li = (size_t(k) * dims.y + j) * dims.x + i;
          ASSERT_NEAR(g[li], best, 1e-3 * (1 + best)) << i << "," << j << "," << k;
          const int32_t q = nearest[li];
          ASSERT_GE(q, 0);
          const glm::dvec3 v = glm::dvec3(i - q % dims.x, j - (q / dims.x) % dims.y, k - q / (dims.x * dims.y)) * h;
          EXPECT_NEAR(glm::dot(v, v), best, 1e-3 * (1 + best));
        }
  }
}

TEST(DistanceTransform, EmptyAndFullMasks) {
  const Grid g = makeGrid({6, 5, 4}, glm::dvec3(1.0));
  SignedDistanceVolume e = signedDistanceFromMask(std::vector<uint8_t>(g.voxelCount(), 0), g);
  SignedDistanceVolume f = signedDistanceFromMask(std::vector<uint8_t>(g.voxelCount(), 1), g);
  for (float d : e.distance) EXPECT_GT(d, 0.0f);
  for (float d : f.distance) EXPECT_LT(d, 0.0f);
}

TEST(DistanceTransform, OneVoxelSegment) {
  const Grid g = makeGrid({9, 9, 9}, glm::dvec3(2.0));
  std::vector<uint8_t> m(g.voxelCount(), 0);
  m[g.linearIndex(4, 4, 4)] = 1;
  const SignedDistanceVolume s = signedDistanceFromMask(m, g);
  EXPECT_FLOAT_EQ(s.at(4, 4, 4), -1.0f);  // half a voxel to the midpoint with a neighbour
  EXPECT_FLOAT_EQ(s.at(5, 4, 4), 1.0f);
  EXPECT_FLOAT_EQ(s.at(8, 4, 4), 7.0f);
  EXPECT_NEAR(s.sample(g.toWorld({4.5, 4, 4})), 0.0, 1e-6);  // the surface between centres
}

TEST(DistanceTransform, SphereAndBoxAgainstAnalytic) {
  const double h = 1.3;
  const Grid g = makeGrid({64, 64, 64}, glm::dvec3(h), glm::dvec3(-40.0));
  const std::vector<ClipShape> shapes = {
      ClipShape::sphere({1.37, -2.11, 0.53}, 23.4),
      ClipShape::box({0.43, 1.71, -0.87}, {18.31, 11.23, 21.77}),
      ClipShape::box({-0.3, 0.2, 0.6}, {15.0, 12.0, 19.0},
                     glm::dmat3(glm::dvec3(0.8, 0.6, 0), glm::dvec3(-0.6, 0.8, 0), glm::dvec3(0, 0, 1))),
  };
  for (const auto& shape : shapes) {
    std::vector<uint8_t> mask(g.voxelCount());
    for (int k = 0; k < 64; ++k)
      for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) mask[g.linearIndex(i, j, k)] = shape.sdf(g.toWorld(glm::dvec3(i, j, k))) < 0.0;
    const SignedDistanceVolume s = signedDistanceFromMask(mask, g, 2);
    // A box's edges and corners are ambiguous in a binary mask by up to half a voxel
    // diagonal (the corner can sit anywhere in the cell between the last inside and the
    // first outside centre, further on a rotated grid); they are checked separately.
    auto nearEdge = [&](const glm::dvec3& w) {
      if (shape.kind != ShapeKind::Box) return false;
      const glm::dvec3 l = glm::abs(shape.toLocal(w));
      int axes = 0;
      for (int a = 0; a < 3; ++a) axes += l[a] > shape.halfExtents[a] - 2.0 * h;
      return axes >= 2;
    };
    const Comparison c = compareToAnalytic(
        s, mask, [&](const glm::dvec3& p) { return shape.sdf(p); }, 2.0 * h, nearEdge);
    EXPECT_EQ(c.signErrors, 0u) << shapeKindName(shape.kind);
    EXPECT_GT(c.nearCount, 1000u);
    EXPECT_LT(c.maxNear, 0.5 * h) << shapeKindName(shape.kind);
    EXPECT_LT(c.maxFar, 0.5 * h) << shapeKindName(shape.kind);
    EXPECT_LT(c.maxEdge, 1.2 * h) << shapeKindName(shape.kind);
    std::printf("%s: max error near surface %.3f voxel, edges/corners %.3f, far %.3f\n", shapeKindName(shape.kind),
                c.maxNear / h, c.maxEdge / h, c.maxFar / h);
  }
}

TEST(DistanceTransform, AnisotropicPhantomLabels) {
  // 0.7 x 0.7 x 3 mm at the default size, coarser here to keep the test short.
  const Phantom p = makePhantom("segmentation-aniso", 60);
  const Grid& g = p.labels->grid;
  for (int32_t label : {2, 3}) {  // liver (sphere), kidney (box)
    const SignedDistanceVolume s = signedDistanceFromLabels(*p.labels, {label});
    std::vector<uint8_t> mask(g.voxelCount());
    for (size_t i = 0; i < mask.size(); ++i) mask[i] = p.labels->labels[i] == label;
    const auto& seg = p.segments[size_t(label - 1)];
    const Comparison c = compareToAnalytic(s, mask, seg.sdf, 2.0 * g.spacing.x, [&](const glm::dvec3& w) {
      return label == 3 && p.segments[2].sdf(w) > -2.0 * g.spacing.z &&
             glm::length(w - glm::dvec3(30, 20, -10)) > 20.0;  // kidney box corners
    });
    EXPECT_EQ(c.signErrors, 0u);
    // Half a voxel along the crossing axis: the largest spacing bounds it.
    EXPECT_LT(c.maxNear, 0.5 * g.spacing.z) << seg.name;
  }
}

TEST(DistanceTransform, TargetGridFinerAndCoarser) {
  const Phantom p = makePhantom("segmentation", 80);  // 2 mm
  const double hl = p.labels->grid.spacing.x;
  const auto& liver = p.segments[1];
  for (double target : {1.0, 3.0}) {
    LabelDistanceOptions o;
    o.spacing = target;
    const SignedDistanceVolume s = signedDistanceFromLabels(*p.labels, {2}, o);
    EXPECT_NEAR(s.grid.spacing.x, target, 1e-12);
    EXPECT_NEAR(glm::length(s.grid.centre() - p.labels->grid.centre()), 0.0, 1e-9);
    double maxNear = 0.0;
    size_t farSignErrors = 0;
    const Grid& g = s.grid;
    for (int k = 0; k < g.dims.z; ++k)
      for (int j = 0; j < g.dims.y; ++j)
        for (int i = 0; i < g.dims.x; ++i) {
          const glm::dvec3 w = g.toWorld(glm::dvec3(i, j, k));
          const double t = liver.sdf(w), d = s.at(i, j, k);
          if (std::abs(t) < 2 * hl)
            maxNear = std::max(maxNear, std::abs(d - t));
          else if ((d < 0) != (t < 0))
            ++farSignErrors;
        }
    EXPECT_EQ(farSignErrors, 0u) << target;
    // Label-grid and target-grid half voxels both contribute.
    EXPECT_LT(maxNear, 0.5 * hl + 0.5 * target) << target;
  }
}

}  // namespace
}  // namespace incise
