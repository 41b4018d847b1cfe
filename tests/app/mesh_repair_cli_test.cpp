// `incise mesh --repair MESH --out FILE` as a user runs it: an open, inward box is closed and
// turned outward (the report says what changed, the written file is closed); a tube whose
// rims are longer than the hole filler takes, and a flat sheet, are refused with the reason
// and nothing is written.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/load.h"
#include "tests/support/cli_support.h"

namespace incise {
namespace {

struct Obj {
  std::vector<glm::dvec3> v;
  std::vector<std::array<int, 3>> f;
  void write(const std::filesystem::path& path) const {
    std::ofstream out(path);
    out.precision(17);
    for (const auto& p : v) out << "v " << p.x << " " << p.y << " " << p.z << "\n";
    for (const auto& t : f) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
};

// A 10 mm cube without its top face (z = 10), every triangle facing inward.
Obj openInwardBox() {
  Obj o;
  for (int i = 0; i < 8; ++i) o.v.push_back({(i & 1) * 10.0, ((i >> 1) & 1) * 10.0, ((i >> 2) & 1) * 10.0});
  // Outward quads (counter-clockwise seen from outside), top face (4 5 7 6) left out.
  const int quads[5][4] = {{0, 2, 3, 1}, {0, 1, 5, 4}, {1, 3, 7, 5}, {3, 2, 6, 7}, {2, 0, 4, 6}};
  for (const auto& q : quads) {
    o.f.push_back({q[0], q[2], q[1]});  // reversed: inward
    o.f.push_back({q[0], q[3], q[2]});
  }
  return o;
}

// An open tube of `n` segments (radius 20 mm, 30 mm long): two holes of n edges each.
Obj openTube(int n) {
  Obj o;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      o.v.push_back({20.0 * std::cos(a), 20.0 * std::sin(a), 30.0 * z});
    }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    o.f.push_back({i, j, n + j});
    o.f.push_back({i, n + j, n + i});
  }
  return o;
}

TEST(MeshRepairCli, OpenInwardBoxIsClosedAndTurnedOutward) {
  const auto dir = test::scratchDir("mesh-repair-box");
  openInwardBox().write(dir / "box.obj");
  const auto r =
      test::runIncise("mesh --repair " + (dir / "box.obj").string() + " --out " + (dir / "closed.stl").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find((dir / "box.obj").string() +
                          ": before: 8 vertices, 10 triangles, 1 component(s), open, manifold, oriented inward; "
                          "boundary edges 4"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("repaired: 1 hole filled with 2 triangles, orientation made consistent and outward. "
                          "closed 2-manifold, outward, 1 component, volume 1000 mm^3"),
            std::string::npos)
      << r.output;
  const MeshReport after = analyzeMesh(loadMesh(dir / "closed.stl"));
  EXPECT_TRUE(after.closed());
  EXPECT_TRUE(after.manifold());
  EXPECT_TRUE(after.consistentlyOriented());
  EXPECT_EQ(after.triangles, 12u);
  EXPECT_NEAR(after.signedVolume, 1000.0, 1e-6);
}

TEST(MeshRepairCli, HolesLargerThanTheFillerTakesAreRefused) {
  const auto dir = test::scratchDir("mesh-repair-tube");
  openTube(10001).write(dir / "tube.obj");
  const auto out = dir / "tube-closed.stl";
  const auto r = test::runIncise("mesh --repair " + (dir / "tube.obj").string() + " --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("incise mesh: " + (dir / "tube.obj").string() +
                          ": not usable for depth-based clipping: 20002 boundary edges"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("; 2 holes could not be closed (largest 10001 edges). Use voxel clipping (a signed "
                          "distance volume of the segment) instead."),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(MeshRepairCli, FlatSheetEnclosesNothingAndIsRefused) {
  const auto dir = test::scratchDir("mesh-repair-sheet");
  Obj sheet;
  sheet.v = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}};
  sheet.f = {{0, 1, 2}, {0, 2, 3}};
  sheet.write(dir / "sheet.obj");
  const auto out = dir / "sheet-closed.stl";
  const auto r = test::runIncise("mesh --repair " + (dir / "sheet.obj").string() + " --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("incise mesh: " + (dir / "sheet.obj").string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("enclosed volume 0 mm^3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Use voxel clipping"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace incise
