// Lit frames of the GL ray caster (issue 13, session 6; docs/performance.md, "Lit frames
// (session 6)"): the levers on the lit sample's cost, each switched off by a #define
// (RayRenderer::setDiagnosticDefines, bench_table1 --ab-defines) and asserted against the
// renderer with the lever off. No timings are asserted (bench/ has them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "io/load.h"
#include "render/clip/clip_resources.h"
#include "render/reference/reference_renderer.h"
#include "render/transfer_function.h"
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
  s.shading.lights = {Light{}, test::sideLight()};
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
      cases.push_back(
          {std::string(precomputed ? "precomputed" : "on the fly") + ", shininess " + std::to_string(shininess),
           litScene(data, precomputed, shininess, ClipSurfaceModel::None)});
  cases.push_back({"impregnation", litScene(data, true, 32.0, ClipSurfaceModel::Impregnation)});
  cases.push_back({"surface model", litScene(data, true, 32.0, ClipSurfaceModel::Surface)});
  cases.push_back({"skin", litScene(data, false, 32.0, ClipSurfaceModel::Skin)});
  Scene side = litScene(data, true, 32.0, ClipSurfaceModel::None);
  side.shading.lights = {test::sideLight()};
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

ImageRGBA reference(const Scene& scene, const VolumeData& data) {
  ReferenceOptions opt;
  opt.stepMm = scene.render.stepMm;
  opt.earlyTermination = scene.render.earlyTermination;
  return ReferenceRenderer(opt).render(scene, data, nullptr, resolveClipResources(scene, data).exact);
}

ImageRGBA renderPacked(const Scene& scene, const VolumeData& data, const std::string& defines, RenderReport* report) {
  RayRenderer r;
  r.setNativeTextures(true);
  if (!defines.empty()) r.setDiagnosticDefines(defines);
  return r.render(scene, data, resolveClipResources(scene, data), report);
}

// The bench's scene (bench/table1_scenes.cpp): default transfer function, 30 / 20 degree framing, lit.
Scene benchScene(const VolumeData& data, int size) {
  Scene s;
  s.tf = defaultTransferFunction(data.values, data.range.min, data.range.max, false);
  s.render.width = s.render.height = size;
  const glm::dvec3 sp = data.grid.spacing;
  s.render.stepMm = std::min({sp.x, sp.y, sp.z});
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 30.0, 20.0);
  s.cameraSet = true;
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = true;
  return s;
}

// The opt-in RGBA8 packed texture for 8-bit data (INCISE_PACKED_RGBA8, ray/gradient_packed.glsl):
// half the packed texture's bytes, and llvmpipe's 8-bit filtering moves the image. Measured
// against the reference at 128^2 (RMSE / max): engine 5.3e-3 / 0.085, bonsai 2.6e-3 / 0.084,
// fig9 quantized to 0..255 0.023 / 0.31, where RGBA16 gives 7.9e-5 / 3.6e-3, 4.7e-5 / 3.1e-3 and
// 4.3e-5 / 5.5e-3 (3.1e-4 / 8.6e-3 before session 7's zero-gradient encoding, render/ray/shading.cpp);
// RGBA8 is beyond the bounds of GlRayShading and GlRaySpeed (which is why it is not the
// default). Asserted: the texture is 8-bit, the image differs from RGBA16's (the choice is in
// effect) and stays within the error stated in docs/performance.md.
TEST(GlRayLit, EightBitPackedTextureStaysWithinItsStatedError) {
  auto ctx = test::makeTestContext();
  struct Set {
    std::string name;
    VolumeData data;
    double rmse, max;  // the stated error against the reference
  };
  std::vector<Set> sets;
  for (const char* rel : {"opensciviz-engine-bonsai/engine.nii.gz", "opensciviz-engine-bonsai/bonsai.nii.gz"})
    if (test::hasSharedData(rel))
      sets.push_back({rel, VolumeData::fromVolume(loadVolume(test::sharedData(rel))), 1e-2, 0.12});
  {
    Phantom p = makePhantom("fig9", 64);
    std::vector<float> v = p.volume.physicalFloats();
    for (float& x : v) x = std::round(x * 255.0f);
    sets.push_back(
        {"fig9 x 255", VolumeData::fromVolume(Volume::fromFloats(p.volume.grid(), std::move(v))), 0.04, 0.4});
  }
  for (size_t i = 0; i < sets.size(); ++i) {
    const auto& [name, data, rmseTol, maxTol] = sets[i];
    const Scene s = benchScene(data, 128);
    RenderReport r16, r8;
    const ImageRGBA a16 = renderPacked(s, data, "", &r16);
    const ImageRGBA a8 = renderPacked(s, data, "#define INCISE_PACKED_RGBA8 1\n", &r8);
    const ImageRGBA ref = reference(s, data);
    const auto e16 = test::compareImages(a16, ref), e8 = test::compareImages(a8, ref), d = test::compareImages(a8, a16);
    const std::string what = test::reportImages("gl-ray-packed-rgba8-" + std::to_string(i), a8, ref, e8,
                                                e8.rmse >= rmseTol || e8.maxError >= maxTol);
    std::printf("[ measure  ] %s (%s): RGBA8 %s; RGBA16 RMSE %.3g max %.3g; RGBA8 vs RGBA16 RMSE %.3g max %.3g\n",
                name.c_str(), r16.volumeFormat.c_str(), what.c_str(), e16.rmse, e16.maxError, d.rmse, d.maxError);
    EXPECT_EQ(r16.volumeFormat, "R16 (8-bit data)") << name;
    EXPECT_EQ(double(r16.textureBytes - r8.textureBytes), 4.0 * double(data.grid.voxelCount())) << name;
    EXPECT_GT(d.rmse, 1e-3) << name;
    EXPECT_FALSE(e8.hasNonFinite) << name;
    EXPECT_EQ(r8.nonFinitePixels, 0) << name;
    EXPECT_LT(e8.rmse, rmseTol) << what;
    EXPECT_LT(e8.maxError, maxTol) << what;
  }
}

}  // namespace
}  // namespace incise
