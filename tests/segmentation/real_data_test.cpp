// Every segment of the real TotalSegmentator CT and MR label maps: closed and outward
// after repair (or refused with counts), the one-voxel label 13 included.
#include <gtest/gtest.h>

#include <cstdio>

#include "io/load.h"
#include "segmentation/distance_transform.h"
#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_repair.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

void checkEverySegment(const std::string& rel) {
  if (!test::hasSharedData(rel)) GTEST_SKIP() << "no shared data " << rel;
  const LabelMap lm = loadLabelMap(test::sharedData(rel));
  const auto counts = lm.voxelCounts();
  ASSERT_GT(counts.size(), 10u);
  size_t usable = 0;
  double worstVolume = 0.0;
  for (const auto& [label, voxels] : counts) {
    SegmentMeshReport rep;
    const TriangleMesh mesh = labelToMesh(lm, {label}, MeshOptions{}, &rep);
    ASSERT_EQ(rep.voxels, voxels);
    ASSERT_GT(mesh.triangleCount(), 0u) << label;
    const RepairedMesh r = repairMesh(mesh);
    EXPECT_TRUE(r.report.usableForDepthClipping)
        << rel << " label " << label << " (" << lm.nameOf(label) << "): " << r.report.message;
    EXPECT_TRUE(r.report.after.closed()) << label;
    EXPECT_GT(r.report.after.signedVolume, 0.0) << label;
    usable += r.report.usableForDepthClipping;
    // Smoothing thins slender structures (ribs, cartilage at 3 mm voxels) by more than a
    // few percent; bulky organs keep their voxel volume.
    if (voxels >= 10000) {
      const double ratio = rep.meshVolume / rep.voxelVolume;
      worstVolume = std::max(worstVolume, std::abs(ratio - 1.0));
      EXPECT_NEAR(ratio, 1.0, 0.05) << rel << " label " << label << ": " << rep.describe();
    }
  }
  std::printf("%s: %zu of %zu segments closed and outward; worst volume deviation %.1f%% (segments >= 10000 voxels)\n",
              rel.c_str(), usable, counts.size(), 100.0 * worstVolume);
}

TEST(RealData, TotalSegmentatorCtEverySegment) {
  checkEverySegment("totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz");
}

TEST(RealData, TotalSegmentatorMrEverySegment) {
  checkEverySegment("totalsegmentator-ct-mr-examples/mr/example_seg_mr.nii.gz");
}

TEST(RealData, OneVoxelLabel13) {
  const std::string rel = "totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz";
  if (!test::hasSharedData(rel)) GTEST_SKIP() << "no shared data " << rel;
  const LabelMap lm = loadLabelMap(test::sharedData(rel));
  ASSERT_EQ(lm.voxelCounts().at(13), 1u);
  SegmentMeshReport rep;
  const TriangleMesh mesh = labelToMesh(lm, {13}, MeshOptions{}, &rep);
  EXPECT_EQ(rep.voxelComponents, 1u);
  const RepairedMesh r = repairMesh(mesh);
  EXPECT_TRUE(r.report.after.closed()) << r.report.message;
  const SignedDistanceVolume sdf = signedDistanceFromLabels(lm, {13});
  size_t insideCount = 0;
  for (float d : sdf.distance) insideCount += d < 0.0f;
  EXPECT_EQ(insideCount, 1u);
  // Half a voxel from its centre to its faces (3 mm voxels).
  float lo, hi;
  sdf.range(lo, hi);
  EXPECT_NEAR(lo, -1.5f, 1e-4);
}

}  // namespace
}  // namespace incise
