// Shading (paper 5.1-5.5) and volume tagging in the ray caster against the CPU reference:
// the optical model of render/optical_model.h mirrored in common/optical_model.glsl, each clip
// surface model on a lit clipped phantom, the dx convergence sequence in GL, the engine
// data set with the surface model (Fig. 6), and the segmentation phantom with styles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "io/load.h"
#include "render/clip/clip_resources.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

struct Compared : test::ImageError {
  ImageRGBA actual;
};

Compared compareWithReference(const std::string& name, const Scene& scene, const VolumeData& data, double rmseTol,
                              double maxTol) {
  auto ctx = test::makeTestContext();
  const ClipResources clip = resolveClipResources(scene, data);
  RayRenderer gl;
  RenderReport report;
  const ImageRGBA actual = gl.render(scene, data, clip, &report);
  ReferenceOptions opt;
  opt.stepMm = scene.render.stepMm;
  opt.earlyTermination = scene.render.earlyTermination;
  const ImageRGBA expected = ReferenceRenderer(opt).render(scene, data, nullptr, clip.exact);
  const auto err = test::compareImages(actual, expected);
  const bool failed = err.hasNonFinite || err.rmse >= rmseTol || err.maxError >= maxTol;
  const std::string what = test::reportImages(name, actual, expected, err, failed);
  test::keepArtifact(name, actual);
  std::printf("[ measure  ] %s (variant %s, frame %.1f ms)\n", what.c_str(), report.variant.c_str(), report.frameMs);
  EXPECT_FALSE(err.hasNonFinite) << what;
  EXPECT_EQ(report.nonFinitePixels, 0) << name;
  EXPECT_LT(err.rmse, rmseTol) << what;
  EXPECT_LT(err.maxError, maxTol) << what;
  Compared c;
  static_cast<test::ImageError&>(c) = err;
  c.actual = actual;
  return c;
}

Scene litScene(const VolumeData& data, const std::string& clip, ClipSurfaceModel model, bool precomputed) {
  Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 64);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  const glm::dvec3 c = data.grid.centre();
  s.clip.technique = ClipTechnique::Analytic;
  ClipObject o;
  if (clip == "sphere-cut") {
    s.clip.mode = ClipMode::Cut;
    o.shape = ClipShape::sphere(c + glm::dvec3(0.3, -0.3, 0.3) * r, 0.9 * r);
  } else {
    s.clip.mode = ClipMode::Probe;
    const double a = 0.5;
    const glm::dmat3 rot(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
    o.shape = ClipShape::box(c + glm::dvec3(0.1, 0.0, -0.1) * r, glm::dvec3(0.6, 0.45, 0.7) * r, rot);
  }
  s.clip.objects = {o};
  s.shading.enabled = true;
  Light head;
  Light side;
  side.headlight = false;
  side.direction = glm::normalize(glm::dvec3(-0.3, 0.8, -0.5));
  side.colour = glm::dvec3(0.6, 0.5, 0.4);
  s.shading.lights = {head, side};
  s.shading.clipSurface = model;
  s.shading.weight = WeightFunction::Linear;
  s.shading.layerThicknessMm = 3.0;
  s.shading.precomputedGradients = precomputed;
  return s;
}

// On-the-fly gradients are the reference's central differences: float vs double only.
// Measured on llvmpipe: RMSE <= 4e-6, max <= 6e-4 over the cases.
TEST(GlRayShading, EveryClipSurfaceModelMatchesTheReference) {
  const VolumeData data = test::phantomData("fig9", 64);
  for (const std::string clip : {"sphere-cut", "box-probe"})
    for (auto model :
         {ClipSurfaceModel::None, ClipSurfaceModel::Skin, ClipSurfaceModel::Impregnation, ClipSurfaceModel::Surface}) {
      Scene s = litScene(data, clip, model, false);
      s.shading.markClipSurface = model == ClipSurfaceModel::Surface;
      compareWithReference(std::string("gl-ray-lit-") + clip + "-" + enumName(model), s, data, 2e-5, 5e-3);
    }
}

// Precomputed gradients are interpolated at the sample, not differentiated there: a real,
// bounded difference from the reference (measured RMSE 6.4e-4, max 0.062 on fig9's shells).
TEST(GlRayShading, PrecomputedGradientsAreCloseToTheReference) {
  const VolumeData data = test::phantomData("fig9", 64);
  const Scene s = litScene(data, "sphere-cut", ClipSurfaceModel::Surface, true);
  EXPECT_TRUE(RayRenderer::variantFor(s).has(Feature::GradientTexture));
  compareWithReference("gl-ray-lit-precomputed-gradients", s, data, 0.02, 0.25);
}

TEST(GlRayShading, UnshadedVariantsFetchNoGradient) {
  const VolumeData data = test::phantomData("fig9", 8);
  Scene s = litScene(data, "sphere-cut", ClipSurfaceModel::Surface, false);
  s.shading.enabled = false;
  const auto plain = RayRenderer::sources(RayRenderer::variantFor(s));
  for (const char* code :
       {"common/gradient_central.glsl", "common/gradient_texture.glsl", "uGradient", "common/optical_model.glsl",
        "blinnPhong", "ShadingParams", "common/clip_surface_layer.glsl"})
    EXPECT_EQ(plain.fragment.find(code), std::string::npos) << code;
  s.shading.enabled = true;
  const auto lit = RayRenderer::sources(RayRenderer::variantFor(s));
  for (const char* code : {"common/gradient_central.glsl", "blinnPhong", "common/clip_surface_layer.glsl"})
    EXPECT_NE(lit.fragment.find(code), std::string::npos) << code;
}

// A flat block: zero gradient everywhere inside, so the confidence is 0 there.
TEST(GlRayShading, ZeroGradientGivesNoNaN) {
  auto ctx = test::makeTestContext();
  Grid g;
  g.dims = glm::ivec3(12);
  g.spacing = glm::dvec3(3.0);
  const VolumeData data = VolumeData::fromVolume(Volume::fromFloats(g, std::vector<float>(g.voxelCount(), 0.5f)));
  Scene s = test::phantomScene(data, "grayscale", Projection::Perspective, 1.0, 32);
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = false;
  compareWithReference("gl-ray-lit-flat", s, data, 2e-5, 1e-3);
  s.shading.precomputedGradients = true;
  compareWithReference("gl-ray-lit-flat-precomputed", s, data, 2e-5, 1e-3);
}

// The reference's optical_model_test LitScene in GL: a lit ramp cut by a sphere.
struct LitRamp {
  VolumeData data;
  Scene scene;
  explicit LitRamp(ClipSurfaceModel model) {
    Grid g;
    g.dims = glm::ivec3(24);
    g.spacing = glm::dvec3(2.0);
    g.origin = -g.toWorld(glm::dvec3(11.5));
    std::vector<float> v(g.voxelCount());
    for (int k = 0; k < 24; ++k)
      for (int j = 0; j < 24; ++j)
        for (int i = 0; i < 24; ++i) v[g.linearIndex(i, j, k)] = 0.3f + 0.4f * float(i) / 23.0f;
    data = VolumeData::fromVolume(Volume::fromFloats(g, v));
    scene.tf.window = 1.0;
    scene.tf.level = 0.5;
    scene.tf.points = {{0.0, {0.9, 0.6, 0.3}, 0.15}, {1.0, {0.3, 0.6, 0.9}, 0.15}};
    scene.render.width = scene.render.height = 20;
    scene.render.earlyTermination = 0.0;
    scene.camera = Camera::framing(g.centre(), g.diagonal(), 30, 20);
    scene.clip.technique = ClipTechnique::Analytic;
    scene.clip.mode = ClipMode::Cut;
    ClipObject s;
    s.shape = ClipShape::sphere(glm::dvec3(-10, -10, 8), 16.0);
    scene.clip.objects = {s};
    scene.shading.enabled = true;
    scene.shading.lights = {Light{}};
    scene.shading.clipSurface = model;
    scene.shading.weight = WeightFunction::Linear;
    scene.shading.layerThicknessMm = 3.0;
    scene.shading.precomputedGradients = false;
  }
  ImageRGBA render(RayRenderer& gl, double dx) {
    scene.render.stepMm = dx;
    return gl.render(scene, data);
  }
};

double maxDiff(const ImageRGBA& a, const ImageRGBA& b) { return test::compareImages(a, b).maxError; }

TEST(GlRayShading, ImpregnationAndSurfaceConvergeAsDxShrinks) {
  auto ctx = test::makeTestContext();
  RayRenderer gl;
  for (auto model : {ClipSurfaceModel::Impregnation, ClipSurfaceModel::Surface}) {
    LitRamp s(model);
    const double dx = 2.0;
    const ImageRGBA i1 = s.render(gl, dx), i2 = s.render(gl, dx / 2), i4 = s.render(gl, dx / 4),
                    i8 = s.render(gl, dx / 8);
    const double d1 = maxDiff(i1, i2), d2 = maxDiff(i2, i4), d3 = maxDiff(i4, i8);
    std::printf("[ measure  ] GL %s: max differences %g %g %g\n", enumName(model), d1, d2, d3);
    EXPECT_LT(d2, 0.75 * d1) << enumName(model);
    EXPECT_LT(d3, 0.75 * d2) << enumName(model);
    EXPECT_LT(d3, 0.01) << enumName(model);
  }
}

TEST(GlRayShading, SkinContributionVanishesAsDxShrinks) {
  auto ctx = test::makeTestContext();
  RayRenderer gl;
  LitRamp skin(ClipSurfaceModel::Skin), none(ClipSurfaceModel::None), surface(ClipSurfaceModel::Surface);
  double prev = 1e9;
  for (double dx : {2.0, 1.0, 0.5, 0.25}) {
    const double contribution = maxDiff(skin.render(gl, dx), none.render(gl, dx));
    std::printf("[ measure  ] GL skin contribution at dx %g: %g\n", dx, contribution);
    EXPECT_LT(contribution, 0.7 * prev) << "dx " << dx;
    prev = contribution;
  }
  EXPECT_LT(prev, 0.02);
  EXPECT_GT(maxDiff(surface.render(gl, 0.25), none.render(gl, 0.25)), 0.05);
}

// Paper Fig. 6: the engine cut by a sphere, the cut face drawn with the surface model.
TEST(GlRayShading, EngineWithASphericalCutAndTheSurfaceModel) {
  const std::string rel = "opensciviz-engine-bonsai/engine.nii.gz";
  if (!test::hasSharedData(rel)) GTEST_SKIP() << "../shared/data/" << rel << " is absent";
  auto ctx = test::makeTestContext();
  const VolumeData data = VolumeData::fromVolume(loadVolume(test::sharedData(rel)));
  Scene s;
  s.tf.window = data.range.max - data.range.min;
  s.tf.level = data.range.min + 0.5 * s.tf.window;
  s.tf.points = {{0.0, {0.0, 0.0, 0.0}, 0.0},
                 {0.35, {0.2, 0.3, 0.8}, 0.0},
                 {0.45, {0.3, 0.5, 0.9}, 0.08},
                 {0.7, {0.9, 0.8, 0.6}, 0.3},
                 {1.0, {1.0, 1.0, 1.0}, 0.5}};
  s.render.width = s.render.height = 96;
  s.render.stepMm = 1.0;
  s.render.background = glm::dvec3(0.1);
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 30.0, 25.0);
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Cut;
  ClipObject sphere;
  const Camera::Frame f = s.camera.frame();
  sphere.shape =
      ClipShape::sphere(data.grid.centre() - 0.25 * data.grid.diagonal() * f.forward, 0.35 * data.grid.diagonal());
  s.clip.objects = {sphere};
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.clipSurface = ClipSurfaceModel::Surface;
  s.shading.layerThicknessMm = 1.0;
  s.shading.precomputedGradients = false;
  compareWithReference("gl-ray-engine-fig6", s, data, 5e-5, 5e-3);
}

// Volume tagging on the segmentation phantom: liver (2) recoloured with its own tf,
// kidney (3) clipped, body (1) ghosted. The nearest label decides at every sample.
TEST(GlRayTagging, StylesMatchTheReference) {
  const VolumeData data = test::phantomData("segmentation", 48);
  ASSERT_TRUE(data.labels.has_value());
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
  SegmentStyle liver, kidney, body;
  liver.label = 2;
  liver.colour = glm::dvec3(0.9, 0.3, 0.2);
  liver.tf = TransferFunction::preset("ct-bone");
  kidney.label = 3;
  kidney.visibility = SegmentVisibility::Clipped;
  body.label = 1;
  body.visibility = SegmentVisibility::Ghosted;
  body.ghostOpacity = 0.2;
  s.segments = {liver, kidney, body};
  EXPECT_TRUE(RayRenderer::variantFor(s, &data).has(Feature::Tagging));
  compareWithReference("gl-ray-tagging", s, data, 2e-5, 2e-3);
  s.shading.enabled = true;  // with shading and a clip
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = false;
  const ImageRGBA litUnclipped = compareWithReference("gl-ray-tagging-lit", s, data, 2e-5, 2e-3).actual;
  // The clip: an analytic sphere cutting into the liver from the camera's side, with the
  // surface model, so tagging, shading and clipping meet in one ray.
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Cut;
  ClipObject sphere;
  sphere.shape = ClipShape::sphere(glm::dvec3(-10, -30, 30), 40.0);
  s.clip.objects = {sphere};
  s.shading.clipSurface = ClipSurfaceModel::Surface;
  EXPECT_TRUE(RayRenderer::variantFor(s, &data).has(Feature::Tagging));
  EXPECT_TRUE(RayRenderer::variantFor(s, &data).has(Feature::Clip));
  const ImageRGBA litClipped = compareWithReference("gl-ray-tagging-lit-clipped", s, data, 2e-5, 2e-3).actual;
  // A clip that draws nothing would pass the comparison only where the reference ignores
  // it too: the clip must change the image (measured RMSE 0.033 between the two). Before
  // this clip was added the reference lit the surface layer with the unstyled transfer
  // function (RMSE 0.0099 to GL, issue 11's "tagging + surface" row).
  const double change = test::compareImages(litClipped, litUnclipped).rmse;
  std::printf("[ measure  ] tagging lit: change by the clip RMSE %.4f\n", change);
  EXPECT_GT(change, 0.02);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST(GlRayTagging, SmoothSegmentBoundariesMatchTheReference) {
  VolumeData data = test::phantomData("segmentation", 48);
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
  SegmentStyle liver, body;
  liver.label = 2;
  liver.colour = glm::dvec3(0.9, 0.3, 0.2);
  body.label = 1;
  body.visibility = SegmentVisibility::Ghosted;
  body.ghostOpacity = 0.1;
  s.segments = {liver, body};
  s.smoothSegmentBoundaries = true;
  data.computeSegmentDistances({2, 1});
  EXPECT_TRUE(RayRenderer::variantFor(s, &data).has(Feature::SmoothSegments));
  compareWithReference("gl-ray-tagging-smooth", s, data, 2e-5, 2e-3);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST(GlRayShading, GradientOpacityModulationMatchesTheReference) {
  // Levoy's modulation: homogeneous organs fade, their boundaries stay.
  const VolumeData data = test::phantomData("segmentation", 48);
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.gradientOpacityModulation = true;
  s.shading.gradientOpacityScaleMm = 20.0;
  EXPECT_TRUE(RayRenderer::variantFor(s, &data).has(Feature::GradientOpacity));
  s.shading.precomputedGradients = false;
  compareWithReference("gl-ray-gradient-opacity", s, data, 2e-5, 2e-3);
  // It changes the image (against the unmodulated render).
  ReferenceRenderer ref;
  const ImageRGBA modulated = ref.render(s, data);
  s.shading.gradientOpacityModulation = false;
  const ImageRGBA plain = ref.render(s, data);
  EXPECT_GT(test::compareImages(modulated, plain, 0.05).fractionOver, 0.05);
}

}  // namespace
}  // namespace incise
