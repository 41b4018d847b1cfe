// Segment meshes from label maps: closed, outward, in the patient frame, with the volume
// of their voxels; and the repair/refusal path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_repair.h"
#include "segmentation/phantoms.h"

namespace incise {
namespace {

TEST(LabelToMesh, PhantomSegmentsClosedOutwardWithVoxelVolume) {
  const Phantom p = makePhantom("segmentation", 80);  // 2 mm voxels
  const LabelMap& lm = *p.labels;
  for (const auto& seg : p.segments) {
    SegmentMeshReport rep;
    const TriangleMesh mesh = labelToMesh(lm, {seg.label}, MeshOptions{}, &rep);
    ASSERT_FALSE(rep.empty()) << seg.name;
    const RepairedMesh r = repairMesh(mesh);
    EXPECT_TRUE(r.report.usableForDepthClipping) << seg.name << ": " << r.report.message;
    EXPECT_TRUE(r.report.after.closed()) << seg.name;
    EXPECT_GT(r.report.after.signedVolume, 0.0) << seg.name;
    EXPECT_EQ(rep.voxelComponents, 1u) << seg.name;
    // The one-voxel nodule's surface cuts its corners: an octahedron through the face
    // centres, 1/6 of the voxel (measured 0.1667; a tolerance of 0.9 around 1 could not
    // fail); the 3 mm shell and the 6 mm bowel tube at 2 mm voxels lose more to smoothing
    // than a solid organ.
    const bool nodule = seg.name == "nodule";
    const double expected = nodule ? 1.0 / 6.0 : 1.0;
    const double tol = nodule ? 0.01 : seg.name == "capsule" || seg.name == "bowel" ? 0.10 : 0.03;
    std::printf("[ measure  ] %s: mesh / voxel volume %.4f\n", seg.name.c_str(), rep.meshVolume / rep.voxelVolume);
    EXPECT_NEAR(rep.meshVolume / rep.voxelVolume, expected, tol) << seg.name << ": " << rep.describe();
  }
}

TEST(LabelToMesh, ShellKeepsItsCavityFacingInward) {
  // The capsule is a spherical shell: two surfaces, the inner one facing the cavity, so
  // the enclosed volume is the shell's, not the ball's.
  const Phantom p = makePhantom("segmentation", 80);
  const TriangleMesh mesh = labelToMesh(*p.labels, {5});
  const MeshReport m = analyzeMesh(mesh);
  EXPECT_EQ(m.components, 2u);
  const double ball = 4.0 / 3.0 * M_PI * std::pow(14.0 + 1.5, 3);
  EXPECT_LT(m.signedVolume, 0.5 * ball);
}

TEST(LabelToMesh, ObliqueGridPlacesTheMeshInThePatientFrame) {
  const Phantom p = makePhantom("segmentation-oblique", 80);
  const auto& liver = p.segments[1];
  const TriangleMesh mesh = labelToMesh(*p.labels, {2});
  ASSERT_GT(mesh.vertexCount(), 100u);
  double worst = 0.0;
  for (const auto& v : mesh.vertices) worst = std::max(worst, std::abs(liver.sdf(v)));
  EXPECT_LT(worst, 1.0 * p.labels->grid.spacing.x);  // within a voxel of the analytic sphere
}

TEST(LabelToMesh, ReflectingDirectionMatrixStaysOutward) {
  Phantom p = makePhantom("segmentation", 40);
  LabelMap lm = *p.labels;
  lm.grid.direction = glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1));
  const TriangleMesh mesh = labelToMesh(lm, {2});
  const MeshReport m = analyzeMesh(mesh);
  EXPECT_TRUE(m.closed());
  EXPECT_TRUE(m.consistentlyOriented());
  EXPECT_GT(m.signedVolume, 0.0);
}

TEST(LabelToMesh, DecimationMeetsTheBudgetAndStaysClosed) {
  const Phantom p = makePhantom("segmentation", 80);
  MeshOptions o;
  o.maxTriangles = 2000;
  SegmentMeshReport rep;
  const TriangleMesh mesh = labelToMesh(*p.labels, {2}, o, &rep);
  EXPECT_GT(rep.trianglesExtracted, 4000u);
  EXPECT_LE(mesh.triangleCount(), 2100u);
  const RepairedMesh r = repairMesh(mesh);
  EXPECT_TRUE(r.report.usableForDepthClipping) << r.report.message;
  EXPECT_NEAR(rep.meshVolume / rep.voxelVolume, 1.0, 0.05);
}

TEST(LabelToMesh, UnionOfLabelsAndBorderSegmentsClose) {
  // Liver and body together: one object. A segment touching the volume border still closes.
  const Phantom p = makePhantom("segmentation", 40);
  LabelMap lm = *p.labels;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < lm.grid.dims.y; ++j)
      for (int i = 0; i < lm.grid.dims.x; ++i) lm.labels[lm.grid.linearIndex(i, j, k)] = 9;
  for (const std::vector<int32_t>& set : {std::vector<int32_t>{1, 2}, std::vector<int32_t>{9}}) {
    const TriangleMesh mesh = labelToMesh(lm, set);
    const RepairedMesh r = repairMesh(mesh);
    EXPECT_TRUE(r.report.usableForDepthClipping) << r.report.message;
  }
}

TEST(LabelToMesh, EmptyLabelAndManyComponents) {
  const Phantom p = makePhantom("segmentation", 40);
  SegmentMeshReport rep;
  const TriangleMesh none = labelToMesh(*p.labels, {99}, {}, &rep);
  EXPECT_TRUE(rep.empty());
  EXPECT_EQ(none.triangleCount(), 0u);
  EXPECT_NE(rep.describe().find("no voxels"), std::string::npos);
  const RepairedMesh r = repairMesh(none);
  EXPECT_FALSE(r.report.usableForDepthClipping);

  // A checkerboard of isolated voxels: many components, each closed.
  LabelMap lm;
  lm.grid.dims = glm::ivec3(12, 12, 6);
  lm.labels.assign(lm.grid.voxelCount(), 0);
  for (int k = 1; k < 5; k += 2)
    for (int j = 1; j < 11; j += 2)
      for (int i = 1; i < 11; i += 2) lm.labels[lm.grid.linearIndex(i, j, k)] = 3;
  const TriangleMesh dots = labelToMesh(lm, {3}, {}, &rep);
  EXPECT_EQ(rep.voxelComponents, 50u);
  const RepairedMesh d = repairMesh(dots);
  EXPECT_EQ(d.report.after.components, 50u);
  EXPECT_TRUE(d.report.usableForDepthClipping) << d.report.message;
}

TEST(MeshRepair, RefusesAnOpenMeshAndSaysWhy) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}};  // a tetrahedron missing one face
  const RepairedMesh r = repairMesh(m);
  EXPECT_FALSE(r.report.usableForDepthClipping);
  EXPECT_EQ(r.report.after.boundaryEdges, 3u);
  EXPECT_NE(r.report.message.find("not usable for depth-based clipping"), std::string::npos);
  EXPECT_NE(r.report.message.find("voxel clipping"), std::string::npos);
}

TEST(MeshRepair, FixesOrientationDuplicatesAndDegenerates) {
  TriangleMesh m;
  // A tetrahedron, inward, with one face's vertices duplicated and a zero-area triangle.
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {4, 3, 5}, {0, 0, 1}};
  const RepairedMesh r = repairMesh(m);
  EXPECT_TRUE(r.report.usableForDepthClipping) << r.report.message;
  EXPECT_EQ(r.mesh.triangleCount(), 4u);
  EXPECT_NEAR(r.report.after.signedVolume, 1.0 / 6.0, 1e-12);
  EXPECT_TRUE(r.report.reoriented);
}

}  // namespace
}  // namespace incise
