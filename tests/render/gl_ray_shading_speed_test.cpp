// The lit samples' speed levers of the GL ray caster (issue 13; docs/performance.md, "Lit
// samples (session 5)"): each one is switched off by a #define in the program
// (RayRenderer::setDiagnosticDefines, bench_table1 --ab-defines) and asserted here against the
// CPU reference with the bounds GlRayShading already holds the ray caster to, and against the
// renderer with the lever off. No timings are asserted (bench/ has them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "render/clip/clip_resources.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

// `off`: the lever's #define (empty: every lever on, as the renderer draws by default).
ImageRGBA renderLit(const Scene& scene, const VolumeData& data, const std::string& off,
                    RenderReport* report = nullptr) {
  RayRenderer r;
  if (!off.empty()) r.setDiagnosticDefines("#define " + off + " 1\n");
  return r.render(scene, data, resolveClipResources(scene, data), report);
}

ImageRGBA reference(const Scene& scene, const VolumeData& data) {
  ReferenceOptions opt;
  opt.stepMm = scene.render.stepMm;
  opt.earlyTermination = scene.render.earlyTermination;
  return ReferenceRenderer(opt).render(scene, data, nullptr, resolveClipResources(scene, data).exact);
}

// GlRayShading's lit fig9 phantom: a sphere cut with the surface model, a headlight and a
// coloured side light (the second light takes the per-sample path of ray/shade_phong.glsl).
Scene litScene(const VolumeData& data, double shininess, bool precomputed) {
  Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 64);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Cut;
  ClipObject o;
  o.shape = ClipShape::sphere(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.9 * r);
  s.clip.objects = {o};
  s.shading.enabled = true;
  Light side;
  side.headlight = false;
  side.direction = glm::normalize(glm::dvec3(-0.3, 0.8, -0.5));
  side.colour = glm::dvec3(0.6, 0.5, 0.4);
  s.shading.lights = {Light{}, side};
  s.shading.clipSurface = ClipSurfaceModel::Surface;
  s.shading.markClipSurface = true;
  s.shading.specular = 0.6;  // twice the default: the highlight weighs more in the image
  s.shading.shininess = shininess;
  s.shading.precomputedGradients = precomputed;
  return s;
}

// Integer shininess is raised by squaring instead of pow() (common/optical_model.glsl's
// specularPower, in every GL path; INCISE_NO_SPEC_SQUARING: pow).
// With on-the-fly gradients the ray caster stays within GlRayShading's bounds for the
// reference (RMSE 2e-5, max 5e-3; EveryClipSurfaceModelMatchesTheReference), with precomputed
// ones within its packed-gradient bounds (0.02, 0.25), and it moves no pixel by more than
// 1e-5 against pow() (measured 4e-7); a non-integer shininess keeps pow(): every pixel as it was.
TEST(GlRayShadingSpeed, SpecularBySquaringStaysWithinTheReferenceBounds) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  for (double shininess : {32.0, 1.0, 7.0, 100.0, 1024.0})
    for (bool precomputed : {false, true}) {
      const Scene s = litScene(data, shininess, precomputed);
      const std::string name =
          "gl-ray-spec-squaring-" + std::to_string(int(shininess)) + (precomputed ? "-precomputed" : "-on-the-fly");
      RenderReport report;
      const ImageRGBA on = renderLit(s, data, "", &report);
      const ImageRGBA off = renderLit(s, data, "INCISE_NO_SPEC_SQUARING");
      const ImageRGBA expected = reference(s, data);
      const auto err = test::compareImages(on, expected);
      const auto errOff = test::compareImages(off, expected);
      const double rmseTol = precomputed ? 0.02 : 2e-5, maxTol = precomputed ? 0.25 : 5e-3;
      const bool failed = err.hasNonFinite || err.rmse >= rmseTol || err.maxError >= maxTol;
      const std::string what = test::reportImages(name, on, expected, err, failed);
      const double moved = test::maxRgbDifference(on, off);
      std::printf("[ measure  ] %s; pow(): RMSE %.3g max %.3g; squaring vs pow() max %.3g (variant %s)\n", what.c_str(),
                  errOff.rmse, errOff.maxError, moved, report.variant.c_str());
      EXPECT_FALSE(err.hasNonFinite) << what;
      EXPECT_EQ(report.nonFinitePixels, 0) << name;
      EXPECT_LT(err.rmse, rmseTol) << what;
      EXPECT_LT(err.maxError, maxTol) << what;
      EXPECT_LT(moved, 1e-5) << name;
    }
  for (double shininess : {20.5, 1.5}) {
    const Scene s = litScene(data, shininess, true);
    EXPECT_EQ(test::maxRgbDifference(renderLit(s, data, ""), renderLit(s, data, "INCISE_NO_SPEC_SQUARING")), 0.0)
        << "shininess " << shininess;
  }
}

}  // namespace
}  // namespace incise
