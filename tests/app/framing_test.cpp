// Camera framing (issues 14 and 15): the default and the partial camera frame the volume
// so its projected bounds fill 90% of the image's binding side; a camera that sees no
// voxel of the volume is a warning on stderr and in the report.
#include <gtest/gtest.h>

#include <fstream>

#include "app/framing.h"
#include "io/image_write.h"
#include "io/load.h"
#include "segmentation/phantoms.h"
#include "tests/support/cli_support.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

namespace fs = std::filesystem;
using test::runIncise;

// NDC extents of `points` seen by `c` for `aspect`.
void ndcExtents(const Camera& c, const std::vector<glm::dvec3>& points, double aspect, glm::dvec2& lo, glm::dvec2& hi) {
  const glm::dmat4 m = c.projectionMatrix(aspect) * c.view();
  lo = glm::dvec2(1e300);
  hi = glm::dvec2(-1e300);
  for (const auto& p : points) {
    const glm::dvec4 q = m * glm::dvec4(p, 1.0);
    ASSERT_GT(q.w, 0.0);
    const glm::dvec2 n(q.x / q.w, q.y / q.w);
    lo = glm::min(lo, n);
    hi = glm::max(hi, n);
    EXPECT_GE(q.z / q.w, -1.0);  // between near and far
    EXPECT_LE(q.z / q.w, 1.0);
  }
}

// The far plane bounds no ray (docs/conventions.md): a volume wholly beyond it is still drawn by
// both renderers and the reference, so the camera sees it (no "sees nothing" warning). The check
// stopped rays at the far plane and dropped corners beyond it.
TEST(Framing, AVolumeBeyondTheFarPlaneIsSeen) {
  Grid g;
  g.dims = {32, 32, 32};
  g.spacing = {2.0, 2.0, 2.0};
  Camera c = Camera::framing(g.centre(), g.diagonal(), 30.0, 20.0);
  EXPECT_TRUE(cameraSeesVolume(c, g, 40, 40));
  c.farMm = c.nearMm + 1.0;  // in front of the volume
  EXPECT_TRUE(cameraSeesVolume(c, g, 40, 40));
  // The volume 2 diagonals behind the eye: nothing to see, whatever the far plane.
  c.target = g.centre() + (2.0 * g.diagonal() + c.distance) * c.frame().forward;
  c.farMm = 1e6;
  EXPECT_FALSE(cameraSeesVolume(c, g, 40, 40));
}

TEST(Framing, FitFillsNinetyPercentOfTheBindingSideExactly) {
  Grid g;  // anisotropic, oblique, far from the origin
  g.dims = {120, 80, 40};
  g.spacing = {0.8, 1.1, 2.5};
  g.origin = {-30.0, 70.0, 540.0};
  const double a = 0.3;
  g.direction = glm::dmat3(glm::dvec3(std::cos(a), std::sin(a), 0), glm::dvec3(-std::sin(a), std::cos(a), 0),
                           glm::dvec3(0, 0, 1));
  const auto corners = gridCorners(g);
  for (Projection proj : {Projection::Perspective, Projection::Orthographic})
    for (double aspect : {1.0, 16.0 / 9.0, 0.5})
      for (glm::dvec2 angles : {glm::dvec2(0, 0), glm::dvec2(30, 20), glm::dvec2(-120, 60), glm::dvec2(90, -85)}) {
        SCOPED_TRACE(std::string(enumName(proj)) + " aspect " + std::to_string(aspect) + " az " +
                     std::to_string(angles.x) + " el " + std::to_string(angles.y));
        Camera c;
        c.projection = proj;
        c.azimuthDeg = angles.x;
        c.elevationDeg = angles.y;
        c.fit(corners, aspect, 0.9);
        glm::dvec2 lo, hi;
        ndcExtents(c, corners, aspect, lo, hi);
        // Inside the 90% frame on both axes, touching it on the binding one.
        EXPECT_GE(lo.x, -0.9 - 1e-9);
        EXPECT_LE(hi.x, 0.9 + 1e-9);
        EXPECT_GE(lo.y, -0.9 - 1e-9);
        EXPECT_LE(hi.y, 0.9 + 1e-9);
        EXPECT_NEAR(std::max(hi.x - lo.x, hi.y - lo.y), 1.8, 1e-6);
      }
}

// A constant, fairly opaque transfer function: every voxel of the grid is seen, so the
// silhouette is the grid's projected box.
fs::path writeOpaqueTf(const fs::path& d) {
  const fs::path p = d / "opaque-tf.json";
  std::ofstream(p) << R"({"window": 100000, "level": 0, "points": [[0, 0.9, 0.8, 0.7, 0.3], [1, 0.9, 0.8, 0.7, 0.3]]})";
  return p;
}

// Bounding box (pixels) of what differs from the top-left pixel (the background).
glm::ivec4 contentBox(const ImageRGBA& img) {
  glm::ivec4 b(img.width, img.height, -1, -1);
  const float* bg = img.at(0, 0);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* p = img.at(x, y);
      if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 0.02f)
        b = glm::ivec4(std::min(b.x, x), std::min(b.y, y), std::max(b.z, x), std::max(b.w, y));
    }
  return b;
}

double fillOfShorterSide(const ImageRGBA& img) {
  const glm::ivec4 b = contentBox(img);
  if (b.z < 0) return 0.0;
  return std::max(double(b.z - b.x + 1) / img.width, double(b.w - b.y + 1) / img.height);
}

// The segmentation phantom moved to z = 540 mm (as a CT of the abdomen sits in its scanner frame).
fs::path writeFarVolume(const fs::path& d) {
  Phantom ph = makePhantom("segmentation", 32);
  ph.volume.grid().origin += glm::dvec3(0.0, 0.0, 540.0);
  const fs::path p = d / "far.nii.gz";
  saveNifti(p, ph.volume);
  return p;
}

TEST(Framing, TheDefaultCameraFillsTheImageWithTheVolume) {
  const fs::path d = test::scratchDir("framing-default");
  const fs::path vol = writeFarVolume(d);
  const auto r = runIncise("render " + vol.string() + " --tf " + writeOpaqueTf(d).string() +
                           " --size 96x64 --step 1 --out " + (d / "a.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const ImageRGBA img = readPng(d / "a.png");
  const double fill = fillOfShorterSide(img);
  std::printf("default framing: the volume fills %.3f of the binding side\n", fill);
  EXPECT_GE(fill, 0.8);
  EXPECT_LE(fill, 0.95);
  EXPECT_EQ(r.output.find("sees no voxel"), std::string::npos) << r.output;
}

TEST(Framing, APartialCameraFramesTheVolumeForTheFieldsLeftOut) {
  const fs::path d = test::scratchDir("framing-partial");
  const fs::path vol = writeFarVolume(d);
  std::ofstream(d / "scene.json") << R"({"volume": {"path": "far.nii.gz"},
    "camera": {"azimuth": 40, "elevation": 15},
    "transfer_function": {"window": 100000, "level": 0, "points": [[0, 0.9, 0.8, 0.7, 0.3], [1, 0.9, 0.8, 0.7, 0.3]]},
    "render": {"width": 64, "height": 64, "step_mm": 1}})";
  const auto r = runIncise("render --scene " + (d / "scene.json").string() + " --out " + (d / "a.png").string() +
                           " --save-scene " + (d / "used.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("camera: target, distance, near/far not given; set to frame the volume"), std::string::npos)
      << r.output;
  const ImageRGBA img = readPng(d / "a.png");
  EXPECT_GE(fillOfShorterSide(img), 0.8);
  // The angles given are kept.
  std::ifstream in(d / "used.json");
  const std::string used((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(used.find("\"azimuth\": 40.0"), std::string::npos) << used;
  EXPECT_NE(used.find("\"elevation\": 15.0"), std::string::npos) << used;
}

TEST(Framing, ACameraThatSeesNoVoxelIsAWarning) {
  const fs::path d = test::scratchDir("framing-away");
  const fs::path vol = writeFarVolume(d);
  std::ofstream(d / "scene.json") << R"({"volume": {"path": "far.nii.gz"},
    "camera": {"azimuth": 0, "elevation": 0, "target": [0, 0, 0], "distance": 400},
    "render": {"width": 32, "height": 32, "step_mm": 2}})";
  const auto r = runIncise("render --scene " + (d / "scene.json").string() + " --out " + (d / "a.png").string() +
                           " --report " + (d / "report.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string warning =
      "incise render: warning: the camera sees no voxel of the volume: it looks at (0, 0, 0) mm from 400 mm "
      "(azimuth 0, elevation 0), the volume's centre is (-2.5, -2.5, 537.5) mm; leave camera.target and "
      "camera.distance out of the scene file (or use --camera AZ,EL) to frame the volume";
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
  std::ifstream in(d / "report.json");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("the camera sees no voxel of the volume"), std::string::npos) << report;
  // Looking at it: no warning.
  const auto ok =
      runIncise("render " + vol.string() + " --size 32x32 --step 2 --camera 180,0 --out " + (d / "b.png").string());
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(ok.output.find("sees no voxel"), std::string::npos) << ok.output;
}

// The issue's case: the TotalSegmentator CT filled a band of the image; framed on what the
// transfer function shows, the body fills 90% of the binding side (the grid's box: 70%).
TEST(Framing, TheTotalSegmentatorCtFillsTheImage) {
  const std::string ct = "totalsegmentator-ct-mr-examples/ct/example_ct_sm.nii.gz";
  if (!test::hasSharedData(ct)) GTEST_SKIP() << "no TotalSegmentator data";
  const fs::path d = test::scratchDir("framing-ct");
  double fill[2];
  const char* modes[] = {"content", "volume"};
  for (int i = 0; i < 2; ++i) {
    const fs::path p = d / (std::string(modes[i]) + ".png");
    const auto r =
        runIncise("render " + test::sharedData(ct) + " --tf ct-soft-tissue --size 128x128 --step 2 --frame " +
                  modes[i] + " --out " + p.string());
    ASSERT_EQ(r.code, 0) << r.output;
    fill[i] = fillOfShorterSide(readPng(p));
  }
  std::printf("TotalSegmentator CT: the body fills %.2f of the binding side framed on its content, %.2f on the grid\n",
              fill[0], fill[1]);
  EXPECT_GE(fill[0], 0.85);
  EXPECT_LE(fill[0], 0.95);
  EXPECT_GT(fill[0], fill[1]);
}

TEST(Framing, CameraOptionWithADistanceKeepsIt) {
  const fs::path d = test::scratchDir("framing-distance");
  const auto r = runIncise("render --phantom fig9 --phantom-size 32 --size 32x32 --step 2 --camera 10,20,321 --out " +
                           (d / "a.png").string() + " --save-scene " + (d / "a.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(d / "a.json");
  const std::string used((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(used.find("\"distance\": 321.0"), std::string::npos) << used;
}

}  // namespace
}  // namespace incise
