// `incise mesh --repair` (RepairOptions::fillHoles): holes closed with CGAL's hole filling,
// what changed reported, and only what cannot be closed refused.
#include <gtest/gtest.h>

#include <set>

#include "io/load.h"
#include "segmentation/mesh_repair.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

const char* kBunny = "meshes/stanford-bunny-npm/bunny_from_npm.obj";
const char* kBrain = "meshes/niivue-simplify-brain/simplify_brain.obj";

// The bunny with the triangles around `centres` removed: one hole per centre (far apart).
TriangleMesh punched(const TriangleMesh& closed, const std::vector<uint32_t>& centres) {
  TriangleMesh m = closed;
  std::set<uint32_t> gone(centres.begin(), centres.end());
  m.triangles.erase(
      std::remove_if(m.triangles.begin(), m.triangles.end(),
                     [&](const auto& t) { return gone.count(t[0]) || gone.count(t[1]) || gone.count(t[2]); }),
      m.triangles.end());
  return m;
}

TEST(MeshRepair, HolesInTheBunnyAreFilledAndReported) {
  if (!test::hasSharedData(kBunny)) GTEST_SKIP() << "no shared data";
  const TriangleMesh bunny = loadMesh(test::sharedData(kBunny));
  const double volume = bunny.signedVolume();
  const TriangleMesh open = punched(bunny, {10, 700, 1500});
  const MeshReport before = analyzeMesh(open);
  ASSERT_GT(before.boundaryEdges, 10u);
  EXPECT_FALSE(repairMesh(open).report.usableForDepthClipping);  // without --repair: refused

  RepairOptions options;
  options.fillHoles = true;
  const RepairedMesh r = repairMesh(open, options);
  EXPECT_TRUE(r.report.usableForDepthClipping) << r.report.message;
  EXPECT_EQ(r.report.holesFilled, 3u);
  EXPECT_EQ(r.report.holesLeft, 0u);
  EXPECT_EQ(r.report.after.boundaryEdges, 0u);
  EXPECT_EQ(r.report.after.triangles, open.triangles.size() + r.report.trianglesAdded);
  EXPECT_NEAR(r.mesh.signedVolume(), volume, 0.01 * volume);
  EXPECT_NE(r.report.message.find("3 holes filled with " + std::to_string(r.report.trianglesAdded) + " triangles"),
            std::string::npos)
      << r.report.message;
}

TEST(MeshRepair, InsideOutBunnyWithAHoleIsClosedAndTurnedOutward) {
  if (!test::hasSharedData(kBunny)) GTEST_SKIP() << "no shared data";
  TriangleMesh m = punched(loadMesh(test::sharedData(kBunny)), {42});
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  RepairOptions options;
  options.fillHoles = true;
  const RepairedMesh r = repairMesh(m, options);
  EXPECT_TRUE(r.report.usableForDepthClipping) << r.report.message;
  EXPECT_TRUE(r.report.reoriented);
  EXPECT_GT(r.mesh.signedVolume(), 0.0);
}

TEST(MeshRepair, AHoleLargerThanTheBoundIsLeftAndRefusedWithItsSize) {
  if (!test::hasSharedData(kBunny)) GTEST_SKIP() << "no shared data";
  const TriangleMesh open = punched(loadMesh(test::sharedData(kBunny)), {10});
  RepairOptions options;
  options.fillHoles = true;
  options.maxHoleEdges = 3;
  const RepairedMesh r = repairMesh(open, options);
  EXPECT_FALSE(r.report.usableForDepthClipping);
  EXPECT_EQ(r.report.holesLeft, 1u);
  EXPECT_NE(r.report.message.find("1 hole could not be closed (largest " + std::to_string(r.report.largestHoleLeft) +
                                  " edges)"),
            std::string::npos)
      << r.report.message;
}

TEST(MeshRepair, NonManifoldNiivueBrain) {
  if (!test::hasSharedData(kBrain)) GTEST_SKIP() << "no shared data";
  const TriangleMesh brain = loadMesh(test::sharedData(kBrain));
  const MeshReport before = analyzeMesh(brain);
  EXPECT_EQ(before.nonManifoldEdges, 64u);
  EXPECT_FALSE(repairMesh(brain).report.usableForDepthClipping);
  RepairOptions options;
  options.fillHoles = true;
  const RepairedMesh r = repairMesh(brain, options);
  // Split at its non-manifold edges it has borders; stitched and filled it closes. It still
  // crosses itself (a simplified surface), which is a warning, not a refusal.
  EXPECT_TRUE(r.report.usableForDepthClipping) << r.report.message;
  EXPECT_GT(r.report.verticesSplit, 0u);
  EXPECT_GT(r.report.holesFilled, 0u);
  EXPECT_EQ(r.report.holesLeft, 0u);
  EXPECT_TRUE(r.report.after.closed());
  EXPECT_TRUE(r.report.after.consistentlyOriented());
  EXPECT_GT(r.report.selfIntersections, 0u);
  EXPECT_NE(r.report.message.find("self-intersecting face pairs"), std::string::npos) << r.report.message;
  // An adult brain in MNI space: about a litre.
  EXPECT_GT(r.mesh.signedVolume(), 0.8e6);
  EXPECT_LT(r.mesh.signedVolume(), 1.8e6);
}

}  // namespace
}  // namespace incise
