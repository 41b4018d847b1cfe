// Signed distance of meshes: analytic shapes, a segment's own mesh against its label
// EDT, the bunny and Spot against independent inside tests, the dirty brain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "io/load.h"
#include "tests/support/mesh_test_util.h"
#include "segmentation/clip_shapes.h"
#include "segmentation/distance_transform.h"
#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_distance.h"
#include "segmentation/phantoms.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

TEST(MeshDistance, SphereMeshAgainstAnalytic) {
  const ClipShape s = ClipShape::sphere({1.3, -0.7, 2.1}, 20.0);
  const TriangleMesh mesh = s.mesh(128);
  const Grid g = gridAroundMesh(mesh, 1.5, 8.0);
  MeshDistanceReport rep;
  const SignedDistanceVolume sdf = meshSignedDistance(mesh, g, {}, &rep);
  EXPECT_NEAR(sdf.band, 4.5, 1e-12);
  EXPECT_GT(rep.bandVoxels, 1000u);
  size_t signErrors = 0;
  double worst = 0.0;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const double t = s.sdf(g.toWorld(glm::dvec3(i, j, k))), d = sdf.at(i, j, k);
        if (std::abs(t) > 0.05 && (d < 0) != (t < 0)) ++signErrors;
        if (std::abs(t) < sdf.band - 0.1)
          worst = std::max(worst, std::abs(d - t));
        else
          EXPECT_NEAR(std::abs(d), std::min(std::abs(t), sdf.band), 0.1);
      }
  EXPECT_EQ(signErrors, 0u);
  EXPECT_LT(worst, 0.05);  // the tessellation's chord error only
}

TEST(MeshDistance, LabelEdtAgreesWithItsExtractedMesh) {
  const Phantom p = makePhantom("segmentation", 80);  // 2 mm
  for (int32_t label : {2, 4}) {                      // liver, bowel (torus)
    const TriangleMesh mesh = labelToMesh(*p.labels, {label});
    const SignedDistanceVolume edt = signedDistanceFromLabels(*p.labels, {label});
    MeshDistanceOptions o;
    o.bandVoxels = 3.0;
    const SignedDistanceVolume fromMesh = meshSignedDistance(mesh, p.labels->grid, o);
    const Grid& g = edt.grid;
    double worst = 0.0, sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < edt.distance.size(); ++i) {
      if (std::abs(edt.distance[i]) > 2.0 * g.spacing.x) continue;
      const double e = std::abs(edt.distance[i] - fromMesh.distance[i]);
      worst = std::max(worst, e);
      sum += e;
      ++n;
    }
    ASSERT_GT(n, 100u);
    EXPECT_LT(worst, 1.0 * g.spacing.x) << label;  // both within half a voxel of the truth
    EXPECT_LT(sum / n, 0.25 * g.spacing.x) << label;
  }
}

void checkRealMesh(const std::string& relative, double spacingFraction) {
  if (!test::hasSharedData(relative)) GTEST_SKIP() << "no shared data " << relative;
  const TriangleMesh mesh = loadMesh(test::sharedData(relative));
  ASSERT_TRUE(analyzeMesh(mesh).closed());
  glm::dvec3 lo, hi;
  mesh.bounds(lo, hi);
  const double size = glm::length(hi - lo);
  const Grid g = gridAroundMesh(mesh, spacingFraction * size, 0.05 * size);
  const SignedDistanceVolume sdf = meshSignedDistance(mesh, g);
  // Far points: the grid corners.
  for (int c = 0; c < 8; ++c) {
    const glm::ivec3 idx((c & 1) ? g.dims.x - 1 : 0, (c & 2) ? g.dims.y - 1 : 0, (c & 4) ? g.dims.z - 1 : 0);
    EXPECT_GT(sdf.at(idx.x, idx.y, idx.z), 0.0f);
  }
  const auto inside = test::interiorPoint(mesh);
  ASSERT_TRUE(inside.has_value());
  EXPECT_LT(sdf.sample(*inside), 0.0) << relative;
  // Voxel centres against the winding number, away from the surface.
  std::mt19937 rng(3);
  size_t checked = 0, wrong = 0;
  for (int n = 0; n < 400; ++n) {
    const glm::ivec3 idx(rng() % g.dims.x, rng() % g.dims.y, rng() % g.dims.z);
    const float d = sdf.at(idx.x, idx.y, idx.z);
    if (std::abs(d) < 0.5 * g.spacing.x) continue;
    const double w = test::windingNumber(mesh, g.toWorld(glm::dvec3(idx)));
    ++checked;
    if ((d < 0) != (w > 0.5)) ++wrong;
  }
  EXPECT_GT(checked, 300u);
  EXPECT_EQ(wrong, 0u) << relative;
}

TEST(MeshDistance, BunnySigns) { checkRealMesh("meshes/stanford-bunny-npm/bunny_from_npm.obj", 1.0 / 60); }
TEST(MeshDistance, SpotSigns) { checkRealMesh("meshes/spot/spot_triangulated.obj", 1.0 / 60); }

TEST(MeshDistance, DirtyBrainIsSignedConsistentlyOrRefused) {
  const std::string rel = "meshes/niivue-simplify-brain/simplify_brain.obj";
  if (!test::hasSharedData(rel)) GTEST_SKIP() << "no shared data " << rel;
  const TriangleMesh mesh = loadMesh(test::sharedData(rel));
  const MeshReport m = analyzeMesh(mesh);
  EXPECT_GT(m.nonManifoldEdges, 0u);
  const Grid g = gridAroundMesh(mesh, 3.0, 6.0);
  std::printf("brain: %s\n", m.describe().c_str());
  try {
    const SignedDistanceVolume sdf = meshSignedDistance(mesh, g);
    std::mt19937 rng(5);
    size_t wrong = 0, checked = 0;
    for (int n = 0; n < 200; ++n) {
      const glm::ivec3 idx(rng() % g.dims.x, rng() % g.dims.y, rng() % g.dims.z);
      const float d = sdf.at(idx.x, idx.y, idx.z);
      if (std::abs(d) < 1.5) continue;
      const double w = test::windingNumber(mesh, g.toWorld(glm::dvec3(idx)));
      if (std::abs(std::abs(w) - 0.5) < 0.3) continue;  // winding itself undecided
      ++checked;
      if ((d < 0) != (std::abs(w) > 0.5)) ++wrong;
    }
    EXPECT_EQ(wrong, 0u) << "of " << checked;
    EXPECT_GT(sdf.at(0, 0, 0), 0.0f);
    std::printf("brain signed: %zu voxel centres agree with the winding number\n", checked);
  } catch (const MeshSignError& e) {
    const std::string why = e.what();
    std::printf("brain refused: %s\n", why.c_str());
    EXPECT_NE(why.find("odd number of times"), std::string::npos) << why;
    EXPECT_NE(why.find("non-manifold edges"), std::string::npos) << why;
  }
}

TEST(MeshDistance, OpenMeshIsRefusedWithAReason) {
  TriangleMesh m = ClipShape::sphere({0, 0, 0}, 10.0).mesh(32);
  m.triangles.resize(m.triangles.size() / 2);  // a hemisphere bowl
  const Grid g = gridAroundMesh(m, 1.0, 3.0);
  try {
    (void)meshSignedDistance(m, g);
    FAIL() << "an open bowl was signed";
  } catch (const MeshSignError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary edges"), std::string::npos);
  }
}

TEST(MeshDistance, FullBandIsExactEverywhere) {
  const ClipShape b = ClipShape::box({0, 0, 0}, {5, 6, 7});
  const TriangleMesh mesh = b.mesh();
  const Grid g = gridAroundMesh(mesh, 1.0, 10.0);
  MeshDistanceOptions o;
  o.bandVoxels = 0;
  const SignedDistanceVolume sdf = meshSignedDistance(mesh, g, o);
  EXPECT_TRUE(std::isinf(sdf.band));
  for (int k = 0; k < g.dims.z; k += 3)
    for (int j = 0; j < g.dims.y; j += 3)
      for (int i = 0; i < g.dims.x; i += 3) ASSERT_NEAR(sdf.at(i, j, k), b.sdf(g.toWorld(glm::dvec3(i, j, k))), 1e-4);
}

}  // namespace
}  // namespace incise
