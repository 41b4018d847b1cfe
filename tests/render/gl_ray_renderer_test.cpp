// The GL ray caster against the CPU reference (the judge) on the phantom catalogue,
// plus scenes with closed-form answers. Tolerances are stated per test; they were set
// from measured errors with a modest margin (see docs/gl.md), never to hide a bug.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

struct Case {
  std::string name;
  std::string phantom;
  int size;
  std::string tf;
  double stepMm;
  Projection projection;
  std::string clip;  // "none", "sphere-cut", "box-probe", "union-cut", "intersection-probe"
};

void addClip(Scene& s, const Case& c, const VolumeData& data) {
  if (c.clip == "none") return;
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);  // half the cube's edge
  const glm::dvec3 centre = data.grid.centre();
  const double a = 0.5;  // a rotation that keeps the box oblique to the rays and the grid
  const glm::dmat3 rot(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  s.clip.technique = ClipTechnique::Analytic;
  auto add = [&](ClipShape shape) {
    ClipObject o;
    o.shape = shape;
    s.clip.objects.push_back(o);
  };
  if (c.clip == "sphere-cut") {
    s.clip.mode = ClipMode::Cut;
    add(ClipShape::sphere(centre + glm::dvec3(0.3, -0.3, 0.3) * r, 0.9 * r));  // opens three faces
  } else if (c.clip == "box-probe") {
    s.clip.mode = ClipMode::Probe;
    add(ClipShape::box(centre + glm::dvec3(0.1, 0.0, -0.1) * r, glm::dvec3(0.6, 0.45, 0.7) * r, rot));
  } else if (c.clip == "union-cut") {
    s.clip.mode = ClipMode::Cut;
    s.clip.combine = ClipCombine::Union;
    add(ClipShape::sphere(centre + glm::dvec3(0.4, -0.4, 0.4) * r, 0.5 * r));
    add(ClipShape::cylinder(centre + glm::dvec3(-0.3, 0.0, 0.0) * r, 0.3 * r, 0.8 * r, rot));
    add(ClipShape::halfSpace(centre + glm::dvec3(0.0, 0.0, 0.7) * r, glm::dvec3(0.2, -0.3, 1.0)));
  } else if (c.clip == "intersection-probe") {
    s.clip.mode = ClipMode::Probe;
    s.clip.combine = ClipCombine::Intersection;
    add(ClipShape::box(centre, glm::dvec3(0.8) * r, rot));
    add(ClipShape::sphere(centre + glm::dvec3(0.2, -0.2, 0.2) * r, 0.9 * r));
    add(ClipShape::halfSpace(centre, glm::dvec3(1.0, -1.0, 0.3)));
  }
}

class GlVsReference : public ::testing::TestWithParam<Case> {};

// Same dx and early termination for both: the remaining difference is float vs double
// arithmetic, llvmpipe's texture filtering and the 4096-entry table. Measured on llvmpipe
// (Mesa 22.3): RMSE <= 1.3e-6, max <= 1.6e-4 over these cases; a GPU with 8-bit filter
// weights would need looser bounds.
constexpr double kRmseTolerance = 1e-5;
constexpr double kMaxTolerance = 1e-3;

TEST_P(GlVsReference, MatchesTheCpuReference) {
  const Case& c = GetParam();
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData(c.phantom, c.size);
  Scene scene = test::phantomScene(data, c.tf, c.projection, c.stepMm);
  addClip(scene, c, data);

  RayRenderer gl;
  RenderReport report;
  const ImageRGBA actual = gl.render(scene, data, &report);
  ReferenceOptions opt;
  opt.stepMm = scene.render.stepMm;
  opt.earlyTermination = scene.render.earlyTermination;
  const ImageRGBA expected = ReferenceRenderer(opt).render(scene, data);

  const auto err = test::compareImages(actual, expected);
  const bool failed = err.hasNonFinite || err.rmse >= kRmseTolerance || err.maxError >= kMaxTolerance;
  const std::string what = test::reportImages("gl-ray-" + c.name, actual, expected, err, failed);
  test::keepArtifact("gl-ray-" + c.name, actual);
  RecordProperty("rmse", std::to_string(err.rmse));
  RecordProperty("max", std::to_string(err.maxError));
  std::printf("[ measure  ] %s  frame %.1f ms, setup %.1f ms (%s)\n", what.c_str(), report.frameMs, report.setupMs,
              report.device.c_str());
  EXPECT_FALSE(err.hasNonFinite) << what;
  EXPECT_EQ(report.nonFinitePixels, 0);
  EXPECT_LT(err.rmse, kRmseTolerance) << what;
  EXPECT_LT(err.maxError, kMaxTolerance) << what;
  EXPECT_EQ(report.backend, "gl-ray");
  EXPECT_EQ(report.variant, RayRenderer::variantFor(scene).name());
  // The device is the context's own GL_RENDERER string, whatever the driver (llvmpipe here,
  // a GPU's name on a device machine): not a name the test assumes.
  EXPECT_FALSE(report.device.empty());
  EXPECT_EQ(report.device, ctx->renderer());
  EXPECT_GT(report.frameMs, 0.0);
}

std::vector<Case> cases() {
  std::vector<Case> v;
  for (auto proj : {Projection::Perspective, Projection::Orthographic}) {
    const std::string p = proj == Projection::Perspective ? "persp" : "ortho";
    for (const std::string clip : {"none", "sphere-cut", "box-probe"}) {
      v.push_back({"fig9-" + clip + "-" + p, "fig9", 64, "fig9", 0.5, proj, clip});
      v.push_back({"segmentation-" + clip + "-" + p, "segmentation", 48, "ct-soft-tissue", 1.0, proj, clip});
    }
  }
  v.push_back({"fig9-union-cut-persp", "fig9", 64, "fig9", 0.5, Projection::Perspective, "union-cut"});
  v.push_back(
      {"fig9-intersection-probe-ortho", "fig9", 64, "fig9", 0.5, Projection::Orthographic, "intersection-probe"});
  return v;
}

INSTANTIATE_TEST_SUITE_P(Phantoms, GlVsReference, ::testing::ValuesIn(cases()), [](const auto& p) {
  std::string n = p.param.name;
  for (auto& ch : n)
    if (ch == '-') ch = '_';
  return n;
});

// The reference at its default (dx / 4, no early termination): the GL image at the
// production dx is within the discretization error of the finer integration.
TEST(GlRayRenderer, CloseToTheFineReference) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene scene = test::phantomScene(data, "fig9", Projection::Perspective, 0.5);
  addClip(scene, {"", "", 0, "", 0, Projection::Perspective, "sphere-cut"}, data);
  RayRenderer gl;
  const ImageRGBA actual = gl.render(scene, data);
  const ImageRGBA expected = ReferenceRenderer().render(scene, data);
  const auto err = test::compareImages(actual, expected);
  // Measured: RMSE 0.0039, max 0.027 (midpoint sampling of the 1-voxel shell at dx vs dx/4).
  const bool failed = err.rmse >= 0.006 || err.maxError >= 0.04;
  const std::string what = test::reportImages("gl-ray-fine-reference", actual, expected, err, failed);
  std::printf("[ measure  ] %s\n", what.c_str());
  EXPECT_LT(err.rmse, 0.006) << what;
  EXPECT_LT(err.maxError, 0.04) << what;
}

// A homogeneous block: transmittance exp(-tau L) in closed form, and opacity correction
// makes the image independent of dx.
VolumeData homogeneousBlock() {
  Grid g;
  g.dims = glm::ivec3(16);
  g.spacing = glm::dvec3(4.0);  // a 64 mm cube around the origin
  g.origin = glm::dvec3(-30.0);
  return VolumeData::fromVolume(Volume::fromFloats(g, std::vector<float>(g.voxelCount(), 0.5f)));
}

TEST(GlRayRenderer, OpacityCorrectionMakesTheImageIndependentOfDx) {
  auto ctx = test::makeTestContext();
  const VolumeData data = homogeneousBlock();
  Scene scene = test::phantomScene(data, "grayscale", Projection::Perspective, 1.0, 64);
  scene.render.earlyTermination = 0.0;
  scene.render.background = glm::dvec3(0.0);
  RayRenderer gl;
  const ImageRGBA coarse = gl.render(scene, data);
  scene.render.stepMm = 0.5;
  const ImageRGBA fine = gl.render(scene, data);
  scene.render.stepMm = 0.37;  // not a divisor of the path lengths: shortened last steps
  const ImageRGBA odd = gl.render(scene, data);
  const auto e1 = test::compareImages(fine, coarse), e2 = test::compareImages(odd, coarse);
  std::printf("[ measure  ] dx 0.5 vs 1: max %.2g; dx 0.37 vs 1: max %.2g\n", e1.maxError, e2.maxError);
  EXPECT_LT(e1.maxError, 2e-4) << test::reportImages("gl-ray-dx-invariance", fine, coarse, e1, e1.maxError >= 2e-4);
  EXPECT_LT(e2.maxError, 2e-4) << test::reportImages("gl-ray-dx-odd", odd, coarse, e2, e2.maxError >= 2e-4);
  EXPECT_GT(coarse.at(32, 32)[0], 0.2f) << "the block should be visible";
}

TEST(GlRayRenderer, ConstantSlabHasClosedFormTransmittance) {
  auto ctx = test::makeTestContext();
  const VolumeData data = homogeneousBlock();  // extent [-32, 32] mm on each axis
  Scene scene;
  scene.tf = TransferFunction::preset("grayscale");  // value 0.5: colour 0.5, opacity 0.05 per mm
  scene.render.width = scene.render.height = 9;
  scene.render.stepMm = 0.7;
  scene.render.earlyTermination = 0.0;
  scene.render.background = glm::dvec3(0.2, 0.4, 0.6);
  scene.camera.projection = Projection::Orthographic;
  scene.camera.orthoHeight = 9.0;  // one mm per pixel, centre pixel on the axis
  scene.camera.distance = 100.0;
  RayRenderer gl;
  const ImageRGBA img = gl.render(scene, data);
  const double tau = -std::log(1.0 - 0.05), T = std::exp(-tau * 64.0);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(img.at(4, 4)[k], 0.5 * (1.0 - T) + T * scene.render.background[k], 2e-4) << "channel " << k;
}

TEST(GlRayRenderer, RejectsWhatItCannotRender) {
  auto ctx = test::makeTestContext();
  const VolumeData data = homogeneousBlock();
  Scene scene = test::phantomScene(data, "grayscale", Projection::Perspective, 1.0, 8);
  RayRenderer gl;
  ClipObject mesh;
  mesh.meshPath = "organ.stl";
  scene.clip.technique = ClipTechnique::Analytic;
  scene.clip.objects = {mesh};
  EXPECT_THROW(gl.render(scene, data, ClipResources{}), std::invalid_argument);  // analytic needs shapes
  ClipObject sphere;
  sphere.shape = ClipShape::sphere(glm::dvec3(0.0), 5.0);
  scene.clip.objects = {sphere};
  scene.clip.technique = ClipTechnique::Multipass;  // a slice technique
  EXPECT_THROW(gl.render(scene, data), std::invalid_argument);
  scene.clip.technique = ClipTechnique::RayDepth;
  EXPECT_THROW(gl.render(scene, data, ClipResources{}), std::invalid_argument);  // no meshes resolved
  scene.clip.technique = ClipTechnique::VoxelDistance;
  EXPECT_THROW(gl.render(scene, data, ClipResources{}), std::invalid_argument);  // no clip volume
  scene.clip.technique = ClipTechnique::Analytic;
  scene.clip.objects.assign(kMaxClipShapes + 1, sphere);
  EXPECT_THROW(gl.render(scene, data), std::invalid_argument);
  scene.clip.objects.assign(1, sphere);
  scene.clip.objects[0].transform = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, 2.0, 1.0));  // not a similarity
  EXPECT_THROW(gl.render(scene, data, ClipResources{}), std::invalid_argument);
  scene.clip.objects[0].transform = glm::dmat4(1.0);
  scene.shading.enabled = true;
  scene.segments = {SegmentStyle{}};  // no label map: tagging is dropped, with a warning
  RenderReport report;
  EXPECT_NO_THROW(gl.render(scene, data, &report));
  EXPECT_FALSE(report.warnings.empty());
  EXPECT_FALSE(RayRenderer::variantFor(scene, &data).has(Feature::Tagging));
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

// Frame times for the report (not part of the default run: seconds on llvmpipe):
//   build-gl/tests/render/incise_render_gl_tests --gtest_also_run_disabled_tests
//     --gtest_filter='*DISABLED_FrameTimes*'
TEST(GlRayRenderer, DISABLED_FrameTimes) {
  auto ctx = test::makeTestContext();
  const VolumeData fig9 = test::phantomData("fig9", 128);
  RayRenderer gl;
  for (int size : {256, 512})
    for (bool clip : {false, true}) {
      Scene s = defaultScene();  // fig9 128^3, sphere cut, dx 0.5 mm
      s.render.width = s.render.height = size;
      if (!clip) s.clip.objects.clear();
      RenderReport r;
      gl.render(s, fig9, &r);
      double best = 1e30;
      for (int i = 0; i < 3; ++i) {
        gl.render(s, fig9, &r);
        best = std::min(best, r.frameMs);
      }
      std::printf("[ measure  ] fig9 128^3 %dx%d %-14s dx 0.5: frame %.1f ms (best of 3), variant %s\n", size, size,
                  clip ? "sphere cut" : "no clip", best, r.variant.c_str());
    }
}

}  // namespace
}  // namespace incise
