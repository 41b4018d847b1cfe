// Lit frames of the GL ray caster (issue 13, session 6; docs/performance.md, "Lit frames
// (session 6)"): the levers on the lit sample's cost, each switched off by a #define
// (RayRenderer::setDiagnosticDefines, bench_table1 --ab-defines) and asserted against the
// renderer with the lever off. No timings are asserted (bench/ has them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "render/clip/clip_resources.h"
#include "render/ray/ray_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

ImageRGBA renderWith(const Scene& scene, const VolumeData& data, const std::string& defines,
                     RenderReport* report = nullptr) {
  RayRenderer r;
  if (!defines.empty()) r.setDiagnosticDefines(defines);
  return r.render(scene, data, resolveClipResources(scene, data), report);
}

Light sideLight() {
  Light side;
  side.headlight = false;
  side.direction = glm::normalize(glm::dvec3(-0.3, 0.8, -0.5));
  side.colour = glm::dvec3(0.6, 0.5, 0.4);
  return side;
}

// fig9 lit by one light, a sphere cut away (the clip surface model `model`).
Scene litScene(const VolumeData& data, bool precomputed, double shininess, ClipSurfaceModel model) {
  Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 48);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Cut;
  ClipObject o;
  o.shape = ClipShape::sphere(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.9 * r);
  s.clip.objects = {o};
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.clipSurface = model;
  s.shading.layerThicknessMm = 3.0;
  s.shading.markClipSurface = model == ClipSurfaceModel::Surface;
  s.shading.specular = 0.6;  // twice the default: the highlight weighs more in the image
  s.shading.shininess = shininess;
  s.shading.precomputedGradients = precomputed;
  return s;
}

// The loop-free path is taken only where the scene has at most one light.
TEST(GlRayLit, OnlySeveralLightsCompileTheLightLoop) {
  const VolumeData data = test::phantomData("fig9", 8);
  Scene s = litScene(data, true, 32.0, ClipSurfaceModel::None);
  EXPECT_FALSE(RayRenderer::variantFor(s).has(Feature::ShadingLights));
  s.shading.lights = {};
  EXPECT_FALSE(RayRenderer::variantFor(s).has(Feature::ShadingLights));
  s.shading.lights = {Light{}, sideLight()};
  EXPECT_TRUE(RayRenderer::variantFor(s).has(Feature::ShadingLights));
  EXPECT_NE(RayRenderer::variantFor(s).name().find("lights"), std::string::npos);
  s.shading.enabled = false;
  EXPECT_FALSE(RayRenderer::variantFor(s).has(Feature::ShadingLights));
}

// One light without the light loop and with the specular squarings unrolled (ray/shade_phong.glsl,
// INCISE_FLAT_LIGHT): the same arithmetic in the same order, so every pixel as it was with the
// loop (INCISE_NO_FLAT_LIGHT), for integer and non-integer shininess, on-the-fly and precomputed
// gradients, each clip surface model, a coloured side light and no light at all.
TEST(GlRayLit, OneLightWithoutTheLoopLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  struct Case {
    std::string name;
    Scene scene;
  };
  std::vector<Case> cases;
  for (bool precomputed : {true, false})
    for (double shininess : {32.0, 1.0, 7.0, 1024.0, 20.5})
      cases.push_back({std::string(precomputed ? "precomputed" : "on the fly") + ", shininess " +
                           std::to_string(shininess),
                       litScene(data, precomputed, shininess, ClipSurfaceModel::None)});
  cases.push_back({"impregnation", litScene(data, true, 32.0, ClipSurfaceModel::Impregnation)});
  cases.push_back({"surface model", litScene(data, true, 32.0, ClipSurfaceModel::Surface)});
  cases.push_back({"skin", litScene(data, false, 32.0, ClipSurfaceModel::Skin)});
  Scene side = litScene(data, true, 32.0, ClipSurfaceModel::None);
  side.shading.lights = {sideLight()};
  cases.push_back({"one coloured side light", side});
  Scene dark = litScene(data, true, 32.0, ClipSurfaceModel::None);
  dark.shading.lights = {};
  cases.push_back({"no light", dark});
  for (const Case& c : cases) {
    RenderReport report;
    const ImageRGBA flat = renderWith(c.scene, data, "", &report);
    const ImageRGBA loop = renderWith(c.scene, data, "#define INCISE_NO_FLAT_LIGHT 1\n");
    const double diff = test::maxRgbDifference(flat, loop);
    std::printf("[ measure  ] %s: max difference without / with the light loop %.3g (variant %s)\n", c.name.c_str(),
                diff, report.variant.c_str());
    EXPECT_EQ(diff, 0.0) << c.name;
    EXPECT_EQ(report.nonFinitePixels, 0) << c.name;
    EXPECT_EQ(report.variant.find("lights"), std::string::npos) << c.name;
  }
}

}  // namespace
}  // namespace incise
