// Fading (clip.fade_width_mm) and exploded views (clip.explode_offset_mm) in the ray caster,
// and the impregnation layer with clip meshes (ray-depth), against the CPU reference with
// the exact clip geometry of resolveClipResources (clip.exact) at the same step and early
// termination. Each clip kind the ray caster fades or explodes with (analytic shapes, the
// voxel-distance and voxel-binary clip volumes), unshaded and shaded. Tolerances per test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "render/reference/same_representation.h"
#include "render/clip/clip_resources.h"
#include "render/common/feature_key.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

const char* techName(ClipTechnique t) { return clipTechniqueName(t); }

// The fig9 phantom cut by a sphere near the corner the camera sees (the cut opens its opaque
// shell), with the given technique; shaded: a headlight and a side light.
Scene effectScene(const VolumeData& data, ClipTechnique t, bool shaded, int size = 64) {
  Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, size);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  s.clip.technique = t;
  s.clip.mode = ClipMode::Cut;
  ClipObject o;
  o.shape = ClipShape::sphere(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.7 * r);
  o.sdfSpacingMm = 1.0;
  s.clip.objects = {o};
  if (shaded) {
    s.shading.enabled = true;
    Light head, side;
    side.headlight = false;
    side.direction = glm::normalize(glm::dvec3(-0.3, 0.8, -0.5));
    side.colour = glm::dvec3(0.6, 0.5, 0.4);
    s.shading.lights = {head, side};
    s.shading.precomputedGradients = false;
  }
  return s;
}

struct Measured {
  test::ImageError err;
  RenderReport report;
  ImageRGBA image;
};

Measured againstReference(const std::string& name, const Scene& scene, const VolumeData& data,
                          const ClipResources& clip, double rmseTol, double maxTol) {
  RayRenderer gl;
  Measured m;
  m.image = gl.render(scene, data, clip, &m.report);
  ReferenceOptions opt;
  opt.stepMm = scene.render.stepMm;
  opt.earlyTermination = scene.render.earlyTermination;
  const ImageRGBA expected = ReferenceRenderer(opt).render(scene, data, nullptr, clip.exact);
  m.err = test::compareImages(m.image, expected);
  const bool failed = m.err.hasNonFinite || m.err.rmse >= rmseTol || m.err.maxError >= maxTol;
  const std::string what = test::reportImages(name, m.image, expected, m.err, failed);
  test::keepArtifact(name, m.image);
  std::printf("[ measure  ] %s: %s (variant %s, frame %.1f ms)\n", name.c_str(), what.c_str(), m.report.variant.c_str(),
              m.report.frameMs);
  EXPECT_FALSE(m.err.hasNonFinite) << what;
  EXPECT_EQ(m.report.nonFinitePixels, 0) << name;
  EXPECT_EQ(m.report.intervalOverflowPixels, 0) << name;
  EXPECT_LT(m.err.rmse, rmseTol) << name << ": " << what;
  EXPECT_LT(m.err.maxError, maxTol) << name << ": " << what;
  return m;
}

// Analytic shapes: the same closed-form geometry and distance in float and double: only
// rounding remains. The voxel-distance clip volume (1 mm spacing) against the exact sphere:
// trilinear distance and the bisected boundary, as GlRayVoxel's tolerances at 1-2 mm.
double rmseTolFor(ClipTechnique t) { return t == ClipTechnique::Analytic ? 1e-4 : 4e-3; }
double maxTolFor(ClipTechnique t) { return t == ClipTechnique::Analytic ? 0.01 : 0.12; }

TEST(GlRayEffects, FadeMatchesTheReference) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  for (ClipTechnique t : {ClipTechnique::Analytic, ClipTechnique::VoxelDistance})
    for (bool shaded : {false, true})
      for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
        Scene s = effectScene(data, t, shaded);
        s.clip.mode = mode;
        s.clip.fadeWidthMm = 6.0;
        const std::string name = std::string("gl-ray-fade-") + techName(t) + (shaded ? "-shaded" : "-unshaded") +
                                 (mode == ClipMode::Cut ? "-cut" : "-probe");
        const Measured m = againstReference(name, s, data, resolveClipResources(s, data), rmseTolFor(t), maxTolFor(t));
        EXPECT_NE(m.report.variant.find("clip-fade"), std::string::npos) << m.report.variant;
      }
}

TEST(GlRayEffects, FadeIsVisibleAndTendsToTheHardClip) {
  // The fade changes the image against the hard clip, and a fade of 0.01 mm is the hard clip.
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  RayRenderer gl;
  Scene s = effectScene(data, ClipTechnique::Analytic, false);
  const ImageRGBA hard = gl.render(s, data);
  s.clip.fadeWidthMm = 8.0;
  const ImageRGBA wide = gl.render(s, data);
  s.clip.fadeWidthMm = 0.01;
  const ImageRGBA narrow = gl.render(s, data);
  const double dWide = test::compareImages(wide, hard).rmse, dNarrow = test::compareImages(narrow, hard).rmse;
  std::printf("[ measure  ] fade 8 mm vs hard clip RMSE %.4f, fade 0.01 mm vs hard clip RMSE %.6f\n", dWide, dNarrow);
  // Measured at dx 0.5: 0.0081 and 0.0022. The narrow fade steps through the surface where the
  // hard clip ends its steps on it: what remains is the step's discretization, not the fade.
  EXPECT_GT(dWide, 0.005);
  EXPECT_LT(dNarrow, 0.5 * dWide);
}

TEST(GlRayEffects, ExplodedViewMatchesTheReference) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  RayRenderer gl;
  for (ClipTechnique t : {ClipTechnique::Analytic, ClipTechnique::VoxelDistance, ClipTechnique::VoxelBinary})
    for (bool shaded : {false, true}) {
      Scene s = effectScene(data, t, shaded, 32);
      // Fig. 11b: the cut-away sphere beside the rest, the camera pulled back to see both.
      s.camera = Camera::framing(data.grid.centre() + glm::dvec3(15, 0, 0), 2.0 * data.grid.diagonal(), 35.0, 25.0);
      s.clip.explodeOffsetMm = glm::dvec3(30, -10, 10);
      const std::string name = std::string("gl-ray-explode-") + techName(t) + (shaded ? "-shaded" : "-unshaded");
      // A binary mask's staircase (1 mm cells) against the exact sphere: as GlRayVoxel's binary
      // bound (measured RMSE 0.0058, max 0.39 at a silhouette pixel).
      const double rmseTol = t == ClipTechnique::VoxelBinary ? 0.02 : rmseTolFor(t);
      const double maxTol = t == ClipTechnique::VoxelBinary ? 0.45 : maxTolFor(t);
      const Measured m = againstReference(name, s, data, resolveClipResources(s, data), rmseTol, maxTol);
      EXPECT_NE(m.report.variant.find("clip-explode"), std::string::npos) << m.report.variant;
      // The displaced part is really there: the unexploded cut differs.
      Scene unexploded = s;
      unexploded.clip.explodeOffsetMm = glm::dvec3(0.0);
      EXPECT_GT(test::compareImages(m.image, gl.render(unexploded, data)).fractionOver, 0.02) << name;
    }
}

TEST(GlRayEffects, FadedExplodedProbeMatchesTheReference) {
  // Both at once, probing: the kept sphere faded, the rest displaced and faded the other way.
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  Scene s = effectScene(data, ClipTechnique::Analytic, true, 40);
  s.camera = Camera::framing(data.grid.centre() + glm::dvec3(15, 0, 0), 2.0 * data.grid.diagonal(), 35.0, 25.0);
  s.clip.mode = ClipMode::Probe;
  s.clip.fadeWidthMm = 4.0;
  s.clip.explodeOffsetMm = glm::dvec3(-25, 10, 0);
  againstReference("gl-ray-fade-explode-probe", s, data, resolveClipResources(s, data), 1e-4, 0.01);
}

TEST(GlRayEffects, BinaryMaskFadesAsAHardClipAndSaysSo) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  Scene s = effectScene(data, ClipTechnique::VoxelBinary, false);
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer gl;
  RenderReport hardReport, fadeReport;
  const ImageRGBA hard = gl.render(s, data, clip, &hardReport);
  s.clip.fadeWidthMm = 6.0;
  const ImageRGBA faded = gl.render(s, data, clip, &fadeReport);
  EXPECT_EQ(test::compareImages(hard, faded).maxError, 0.0);
  ASSERT_FALSE(fadeReport.warnings.empty());
  EXPECT_NE(fadeReport.warnings.back().find("binary clip mask has no distance"), std::string::npos)
      << fadeReport.warnings.back();
}

TEST(GlRayEffects, RefusalsNameTheReason) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  RayRenderer gl;
  Scene s = effectScene(data, ClipTechnique::RayDepth, false, 16);
  s.clip.explodeOffsetMm = glm::dvec3(10, 0, 0);
  try {
    gl.render(s, data);
    ADD_FAILURE() << "ray-depth explode drew";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ray-depth clipping peels the clip meshes"), std::string::npos) << e.what();
  }
  s = effectScene(data, ClipTechnique::Analytic, true, 16);
  s.clip.fadeWidthMm = 2.0;
  s.shading.clipSurface = ClipSurfaceModel::Surface;
  try {
    gl.render(s, data);
    ADD_FAILURE() << "fade with a clip surface model drew";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "shading.clip_surface: fading and exploded views light the volume only; set the clip surface model to "
              "none");
  }
}

TEST(GlRayEffects, NoSceneTheSliceRendererFadesOrExplodesIsRefused) {
  // The slice renderer fades and explodes with the voxel techniques and clip surface model
  // none; the ray caster draws every such scene (the variants compile and draw).
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  RayRenderer gl;
  for (ClipTechnique t : {ClipTechnique::VoxelDistance, ClipTechnique::VoxelBinary})
    for (bool shaded : {false, true})
      for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe})
        for (int effect = 1; effect <= 3; ++effect) {
          Scene s = effectScene(data, t, shaded, 16);
          s.clip.mode = mode;
          if (effect & 1) s.clip.fadeWidthMm = 3.0;
          if (effect & 2) s.clip.explodeOffsetMm = glm::dvec3(5, 0, 0);
          EXPECT_NO_THROW(gl.render(s, data)) << techName(t) << " shaded " << shaded << " effect " << effect;
        }
}

// --- the impregnation layer with clip meshes (ray-depth) -----------------------------------

// The scene's clip objects tessellated, for GL and (explicitly) for the reference: both see
// the same mesh, whose geometry has no distance field, so the layer is measured along the ray.
ClipResources meshResources(const Scene& scene, const VolumeData& data) {
  ClipResources res = resolveClipResources(scene, data);
  res.exact = peeledMeshClipGeometry(scene, res);
  return res;
}

Scene meshImpregnationScene(const VolumeData& data, ClipMode mode) {
  Scene s = effectScene(data, ClipTechnique::RayDepth, true);
  s.clip.mode = mode;
  if (mode == ClipMode::Probe) {
    const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
    s.clip.objects[0].shape = ClipShape::box(data.grid.centre(), glm::dvec3(0.6, 0.45, 0.7) * r);
  }
  s.shading.clipSurface = ClipSurfaceModel::Impregnation;
  s.shading.weight = WeightFunction::Linear;
  s.shading.layerThicknessMm = 3.0;
  return s;
}

TEST(GlRayEffects, MeshImpregnationMatchesTheReference) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    const Scene s = meshImpregnationScene(data, mode);
    const ClipResources res = meshResources(s, data);
    const std::string name = std::string("gl-ray-depth-impregnation-") + (mode == ClipMode::Cut ? "cut" : "probe");
    // The same tessellated mesh: float window depth and pixel-centre coverage, as GlRayDepth.
    const Measured m = againstReference(name, s, data, res, 2e-4, 0.03);
    EXPECT_NE(m.report.variant.find("impregnation"), std::string::npos) << m.report.variant;
    for (const auto& w : m.report.warnings) EXPECT_EQ(w.find("impregnation"), std::string::npos) << w;
    // The layer is there: without it the image differs (measured max 0.027 for the probe; before
    // issue 15 the layer was empty and the difference 0).
    Scene none = s;
    none.shading.clipSurface = ClipSurfaceModel::None;
    RayRenderer gl;
    EXPECT_GT(test::compareImages(m.image, gl.render(none, data, res)).maxError, 0.01) << name;
  }
}

TEST(GlRayEffects, MeshImpregnationConvergesAsDxShrinks) {
  // GL at dx 2, 1, 0.5, 0.25 mm against the reference at 0.0625 mm: the error falls with dx.
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  Scene s = meshImpregnationScene(data, ClipMode::Cut);
  s.render.width = s.render.height = 48;
  const ClipResources res = meshResources(s, data);
  ReferenceOptions opt;
  opt.stepMm = 0.0625;
  opt.earlyTermination = s.render.earlyTermination;
  const ImageRGBA fine = ReferenceRenderer(opt).render(s, data, nullptr, res.exact);
  RayRenderer gl;
  double prev = 1e9;
  for (double dx : {2.0, 1.0, 0.5, 0.25}) {
    s.render.stepMm = dx;
    const auto e = test::compareImages(gl.render(s, data, res), fine);
    std::printf("[ measure  ] GL ray-depth impregnation at dx %g vs the reference at 0.0625: RMSE %.5f max %.4f\n", dx,
                e.rmse, e.maxError);
    EXPECT_LT(e.rmse, 0.8 * prev) << "dx " << dx;
    prev = e.rmse;
  }
  EXPECT_LT(prev, 0.01);  // measured RMSE 0.049, 0.011, 0.0057, 0.0022 at dx 2, 1, 0.5, 0.25
}

}  // namespace
}  // namespace incise
