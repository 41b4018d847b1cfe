// Mesh files: every format round-trips a closed tetrahedron; bad meshes are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "io/error.h"
#include "io/load.h"
#include "tests/support/io_test_util.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

TriangleMesh tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};  // outward
  return m;
}

TEST(Mesh, EveryFormatRoundTrips) {
  const auto dir = test::scratchDir();
  const TriangleMesh t = tetrahedron();
  for (const char* name : {"t.stl", "t.obj", "t.off", "t.ply", "t.vtp"}) {
    SCOPED_TRACE(name);
    saveMesh(dir / name, t);
    const TriangleMesh back = loadMesh(dir / name);
    const MeshReport r = analyzeMesh(back);
    EXPECT_EQ(r.vertices, 4u);
    EXPECT_EQ(r.triangles, 4u);
    EXPECT_TRUE(r.closed());
    EXPECT_TRUE(r.consistentlyOriented());
    EXPECT_NEAR(r.signedVolume, 1000.0 / 6.0, 1e-3);
  }
}

TEST(Mesh, AsciiStlLegacyVtkAndTransformAreRead) {
  const auto dir = test::scratchDir();
  std::string stl = "solid t\n";
  const TriangleMesh t = tetrahedron();
  for (const auto& tri : t.triangles) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (uint32_t v : tri)
      stl += "   vertex " + std::to_string(t.vertices[v].x) + " " + std::to_string(t.vertices[v].y) + " " +
             std::to_string(t.vertices[v].z) + "\n";
    stl += "  endloop\n endfacet\n";
  }
  test::writeText(dir / "ascii.stl", stl + "endsolid t\n");
  EXPECT_TRUE(analyzeMesh(loadMesh(dir / "ascii.stl")).closed());
  test::writeText(
      dir / "legacy.vtk",
      "# vtk DataFile Version 3.0\ntet\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n0 0 0 10 0 0 0 10 0 0 0 10\n"
      "POLYGONS 4 16\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  EXPECT_NEAR(analyzeMesh(loadMesh(dir / "legacy.vtk")).signedVolume, 1000.0 / 6.0, 1e-6);
  glm::dmat4 shift(1.0);
  shift[3] = glm::dvec4(5, 0, 0, 1);
  const TriangleMesh moved = loadMesh(dir / "legacy.vtk", shift);
  EXPECT_DOUBLE_EQ(moved.vertices[1].x, 15.0);
}

TEST(Mesh, BadMeshesAreRefusedWithFileAndProblem) {
  const auto dir = test::scratchDir();
  auto expectError = [&](const std::string& name, const std::string& text, const std::string& what) {
    test::writeText(dir / name, text);
    try {
      loadMesh(dir / name);
      ADD_FAILURE() << name << " loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  expectError("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "NaN");
  expectError("empty.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no triangles");
  expectError("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "out of range");
  expectError("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "out of range");
  expectError("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "truncated");
  std::vector<uint8_t> stl(84, 0);
  stl[80] = 10;  // claims 10 triangles, holds none
  test::writeBytes(dir / "truncated.stl", stl);
  EXPECT_THROW(loadMesh(dir / "truncated.stl"), InputError);
  expectError("garbage.ply", "this is not a ply file\n", "");
  EXPECT_THROW(loadMesh(dir / "missing.stl"), InputError);
}

TEST(MeshRealData, BunnySpotAndBrainHaveTheirStatedTopology) {
  if (!test::hasSharedData("meshes")) GTEST_SKIP() << "no shared data";
  const MeshReport bunny = analyzeMesh(loadMesh(test::sharedData("meshes/stanford-bunny-npm/bunny_from_npm.obj")));
  EXPECT_EQ(bunny.vertices, 1839u);
  EXPECT_EQ(bunny.triangles, 3674u);
  EXPECT_TRUE(bunny.closed());
  EXPECT_GT(bunny.signedVolume, 0.0);
  const MeshReport spot = analyzeMesh(loadMesh(test::sharedData("meshes/spot/spot_triangulated.obj")));
  EXPECT_EQ(spot.triangles, 5856u);
  EXPECT_TRUE(spot.closed());
  EXPECT_EQ(spot.components, 1u);
  const MeshReport brain = analyzeMesh(loadMesh(test::sharedData("meshes/niivue-simplify-brain/simplify_brain.obj")));
  EXPECT_EQ(brain.components, 4u);
  EXPECT_EQ(brain.nonManifoldEdges, 64u);
  EXPECT_FALSE(brain.manifold());
}

}  // namespace
}  // namespace incise
