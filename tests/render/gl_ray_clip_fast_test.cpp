// Clipping pays only for what remains (issue 13, session 5): the ray caster's variants for one
// clip interval (clip-one-interval: a half-space, a convex probe), for a plane alone
// (clip-half-space), one convex shape marched by the nest, and the ray-depth impregnation layer lit once per interval
// (INCISE_CLIP_PLANAR_LAYER) change nothing but time: every pixel as the programs without
// them draw it (their INCISE_NO_* switches, RayRenderer::setDiagnosticDefines), and as the
// renderer without its fast paths. No timings are asserted (bench_table1 --ab-defines has them).
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "render/clip/clip_resources.h"
#include "render/common/feature_key.h"
#include "render/ray/ray_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

void lit(Scene& s, ClipSurfaceModel model) {
  s.shading.enabled = true;
  s.shading.lights = {Light{}, test::sideLight()};
  s.shading.precomputedGradients = true;
  s.shading.clipSurface = model;
}

Scene analyticScene(const VolumeData& data, const ClipShape& shape, ClipMode mode) {
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = mode;
  ClipObject o;
  o.shape = shape;
  s.clip.objects = {o};
  return s;
}

// Draws `s` with the levers and without (`offDefines`), and without the fast paths: the same pixels.
// The fast paths are compared on the R32F path (setNativeTextures(false) on both sides): with native
// textures their packed 16-bit gradients are not the unpacked RGBA16F ones (both within the reference
// bounds, GlRayProduct.*).
void expectSamePixels(const char* name, const Scene& s, const VolumeData& data, const std::string& offDefines) {
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer on, off, fast32, slow;
  off.setDiagnosticDefines(offDefines);
  fast32.setNativeTextures(false);
  slow.setNativeTextures(false);
  slow.setFastPaths(false);
  RenderReport onReport;
  const ImageRGBA a = on.render(s, data, clip, &onReport);
  const ImageRGBA b = off.render(s, data, clip);
  const ImageRGBA c = slow.render(s, data, clip);
  const double diffOff = test::maxRgbDifference(a, b),
               diffSlow = test::maxRgbDifference(fast32.render(s, data, clip), c);
  std::printf("[ measure  ] %s (%s): max difference without the levers %.3g, without the fast paths %.3g\n", name,
              onReport.variant.c_str(), diffOff, diffSlow);
  EXPECT_EQ(diffOff, 0.0) << name;
  EXPECT_EQ(diffSlow, 0.0) << name;
  EXPECT_EQ(onReport.nonFinitePixels, 0) << name;
  EXPECT_EQ(onReport.intervalOverflowPixels, 0) << name;
  ImageRGBA black = a;
  std::fill(black.rgba.begin(), black.rgba.end(), 0.0f);
  EXPECT_GT(test::maxRgbDifference(a, black), 0.05) << name;  // something is drawn
}

TEST(GlRayClipFast, OneIntervalVariantsFollowTheScene) {
  const VolumeData data = test::phantomData("segmentation", 32);
  const glm::dvec3 c = data.grid.centre();
  const ClipShape plane = ClipShape::halfSpace(c, glm::dvec3(0.0, 0.0, 1.0));
  const ClipShape ball = ClipShape::sphere(c, 10.0);
  auto key = [&](const ClipShape& shape, ClipMode mode) {
    return RayRenderer::variantFor(analyticScene(data, shape, mode));
  };
  // A plane leaves one interval cut or probed, and compiles only its own code.
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    EXPECT_TRUE(key(plane, mode).has(Feature::ClipOneInterval));
    EXPECT_TRUE(key(plane, mode).has(Feature::ClipHalfSpace));
  }
  // A convex probe leaves one; a convex cut two (the sphere's near and far side).
  EXPECT_TRUE(key(ball, ClipMode::Probe).has(Feature::ClipOneInterval));
  EXPECT_FALSE(key(ball, ClipMode::Probe).has(Feature::ClipHalfSpace));
  EXPECT_FALSE(key(ball, ClipMode::Cut).has(Feature::ClipOneInterval));
  EXPECT_TRUE(key(ball, ClipMode::Cut).has(Feature::ClipOneShape));
  EXPECT_NE(variantDefines(key(plane, ClipMode::Cut)).find("#define MAX_INTERVALS 1\n"), std::string::npos);
  EXPECT_NE(variantDefines(key(ball, ClipMode::Cut)).find("#define MAX_INTERVALS 2\n"), std::string::npos);
  // The exploded view also draws the other side: two intervals again, the plane's code alone still.
  Scene exploded = analyticScene(data, ball, ClipMode::Probe);
  exploded.clip.explodeOffsetMm = glm::dvec3(5.0, 0.0, 0.0);
  EXPECT_FALSE(RayRenderer::variantFor(exploded).has(Feature::ClipOneInterval));
  exploded.clip.objects[0].shape = plane;
  EXPECT_FALSE(RayRenderer::variantFor(exploded).has(Feature::ClipOneInterval));
  EXPECT_TRUE(RayRenderer::variantFor(exploded).has(Feature::ClipHalfSpace));
  Scene faded = analyticScene(data, plane, ClipMode::Cut);
  faded.clip.fadeWidthMm = 4.0;
  EXPECT_FALSE(RayRenderer::variantFor(faded).has(Feature::ClipOneInterval));
  // Two shapes, a torus: the span algebra, as before.
  Scene two = analyticScene(data, plane, ClipMode::Probe);
  two.clip.objects.push_back(two.clip.objects[0]);
  EXPECT_FALSE(RayRenderer::variantFor(two).has(Feature::ClipOneShape));
  EXPECT_FALSE(RayRenderer::variantFor(two).has(Feature::ClipOneInterval));
  EXPECT_FALSE(key(ClipShape::torus(c, 8.0, 3.0), ClipMode::Probe).has(Feature::ClipOneInterval));
}

TEST(GlRayClipFast, OneIntervalAndPlaneOnlyLeaveEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  const glm::dvec3 c = data.grid.centre();
  const glm::dvec3 n = glm::normalize(glm::dvec3(1.0, 0.3, 0.2));
  const std::string off =
      "#define INCISE_NO_ONE_INTERVAL 1\n#define INCISE_NO_HALF_SPACE_ONLY 1\n#define INCISE_NO_ONE_SHAPE_NEST 1\n";
  {
    const Scene s = analyticScene(data, ClipShape::halfSpace(c, n), ClipMode::Cut);
    expectSamePixels("half-space cut", s, data, off);
  }
  {
    Scene s = analyticScene(data, ClipShape::halfSpace(c + 5.0 * n, -n), ClipMode::Probe);
    lit(s, ClipSurfaceModel::Skin);
    expectSamePixels("half-space probe, lit, skin", s, data, off);
  }
  {
    Scene s = analyticScene(data, ClipShape::halfSpace(c, n), ClipMode::Cut);
    s.camera.projection = Projection::Orthographic;
    lit(s, ClipSurfaceModel::Surface);
    expectSamePixels("half-space cut, orthographic, lit, surface", s, data, off);
  }
  {
    // A posed plane (rotation, scale 1.7, translation): its span's clipped ends are the ray's exactly.
    Scene s = analyticScene(data, ClipShape::halfSpace(glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0)), ClipMode::Cut);
    glm::dmat4 t = glm::translate(glm::dmat4(1.0), c) * glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(0.3, 1.0, 0.2)) *
                   glm::scale(glm::dmat4(1.0), glm::dvec3(1.7));
    s.clip.objects[0].transform = t;
    lit(s, ClipSurfaceModel::Impregnation);
    expectSamePixels("posed half-space cut, lit, impregnation", s, data, off);
  }
  {
    Scene s = analyticScene(data, ClipShape::sphere(c + glm::dvec3(8, -6, 4), 24.0), ClipMode::Probe);
    lit(s, ClipSurfaceModel::Surface);
    SegmentStyle liver;
    liver.label = 2;
    liver.colour = glm::dvec3(0.9, 0.2, 0.2);
    s.segments = {liver};
    expectSamePixels("sphere probe, lit, surface, tagged", s, data, off);
  }
  {
    const Scene s = analyticScene(data, ClipShape::box(c, glm::dvec3(20.0, 25.0, 15.0)), ClipMode::Probe);
    expectSamePixels("box probe", s, data, off);
  }
  {
    Scene s = analyticScene(data, ClipShape::cylinder(c, 18.0, 22.0), ClipMode::Probe);
    lit(s, ClipSurfaceModel::Impregnation);
    expectSamePixels("cylinder probe, lit, impregnation", s, data, off);
  }
  {
    Scene s = analyticScene(data, ClipShape::sphere(c + glm::dvec3(20, -20, 10), 30.0), ClipMode::Cut);
    lit(s, ClipSurfaceModel::Skin);
    expectSamePixels("sphere cut (two intervals), lit, skin", s, data, off);
  }
}

// Ray-depth with the impregnation layer, lit once per interval: the same arithmetic as lighting
// each sample of the layer, for each weight function, cut and probe, two lights.
TEST(GlRayClipFast, PlanarImpregnationLayerLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe})
    for (WeightFunction wf : {WeightFunction::Step, WeightFunction::Linear, WeightFunction::Smooth}) {
      Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 48);
      s.clip.technique = ClipTechnique::RayDepth;
      s.clip.mode = mode;
      ClipObject o;
      o.shape = mode == ClipMode::Cut ? ClipShape::sphere(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.7 * r)
                                      : ClipShape::box(data.grid.centre(), glm::dvec3(0.6, 0.45, 0.7) * r);
      s.clip.objects = {o};
      lit(s, ClipSurfaceModel::Impregnation);
      s.shading.weight = wf;
      s.shading.layerThicknessMm = 3.0;
      const std::string name = std::string("ray-depth impregnation, ") + (mode == ClipMode::Cut ? "cut" : "probe") +
                               ", weight " + std::to_string(int(wf));
      expectSamePixels(name.c_str(), s, data, "#define INCISE_NO_PLANAR_LAYER 1\n");
      // The layer is there: without it the image differs.
      Scene none = s;
      none.shading.clipSurface = ClipSurfaceModel::None;
      RayRenderer gl;
      const ClipResources clip = resolveClipResources(s, data);
      EXPECT_GT(test::maxRgbDifference(gl.render(s, data, clip), gl.render(none, data, clip)), 0.01) << name;
    }
}

}  // namespace
}  // namespace incise
