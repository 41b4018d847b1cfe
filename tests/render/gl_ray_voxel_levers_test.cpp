// The voxel clipping levers of session 5 (shaders/ray/clip_voxel.glsl, render/ray/voxel_clip.cpp):
// the clip bounds (the walks start at the box of the inside voxels and stop past it) and the
// flat bisection (probes and bisection steps in one loop) each leave every pixel as it was:
// the renderer with the lever switched off (INCISE_NO_CLIP_BOUNDS, INCISE_NO_FLAT_BISECTION
// through RayRenderer::setDiagnosticDefines, as bench_table1 --ab-defines does) draws the same
// image bit for bit, over binary and distance clipping, cut and probe, lit with each clip
// surface model, posed, orthographic, a clip object cut by the grid's edge and the exploded
// view (the inverted walk). False position (INCISE_NO_FALSE_POSITION: the bisection) changes
// the image on purpose, within 1e-3 of the bisection's. And the bounds do what they are for:
// fewer clip texture reads (the INCISE_COUNT_STEPS diagnostics).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "render/clip/clip_resources.h"
#include "render/ray/ray_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

// The fraction of pixels that differ by more than 1e-3 in a colour channel.
double changedFraction(const ImageRGBA& a, const ImageRGBA& b) {
  size_t n = 0;
  for (size_t p = 0; p * 4 < a.rgba.size(); ++p)
    for (int c = 0; c < 3; ++c)
      if (std::abs(a.rgba[p * 4 + c] - b.rgba[p * 4 + c]) > 1e-3f) {
        ++n;
        break;
      }
  return double(n) / double(a.rgba.size() / 4);
}

struct Case {
  const char* name;
  void (*apply)(Scene&, const VolumeData&);
};

void lit(Scene& s) {
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = true;
}

const Case kCases[] = {
    {"distance, sphere cut",
     [](Scene& s, const VolumeData& d) {
       s.clip.technique = ClipTechnique::VoxelDistance;
       s.clip.objects = {test::sphereObject(test::towardsEye(s, d, 0.15), 0.25 * d.grid.diagonal())};
     }},
    {"distance, segment probe, lit, impregnation",
     [](Scene& s, const VolumeData&) {
       lit(s);
       s.shading.clipSurface = ClipSurfaceModel::Impregnation;
       s.clip.technique = ClipTechnique::VoxelDistance;
       s.clip.mode = ClipMode::Probe;
       s.clip.objects = {test::segmentObject({3})};
     }},
    {"distance, segment cut, lit, surface",
     [](Scene& s, const VolumeData&) {
       lit(s);
       s.shading.clipSurface = ClipSurfaceModel::Surface;
       s.clip.technique = ClipTechnique::VoxelDistance;
       s.clip.objects = {test::segmentObject({1})};
     }},
    {"distance, posed box and sphere, skin",
     [](Scene& s, const VolumeData& d) {
       lit(s);
       s.shading.clipSurface = ClipSurfaceModel::Skin;
       s.clip.technique = ClipTechnique::VoxelDistance;
       ClipObject box;
       const double a = 0.6;
       const double q = 0.1 * d.grid.diagonal();
       box.shape = ClipShape::box(test::towardsEye(s, d, 0.2) + glm::dvec3(-q, 0.5 * q, 0),
                                  glm::dvec3(1.2 * q, 0.9 * q, 1.4 * q),
                                  glm::dmat3(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1));
       box.sdfSpacingMm = 2.0;
       s.clip.objects = {box, test::sphereObject(test::towardsEye(s, d, 0.25) + glm::dvec3(q, 0.5 * q, -0.5 * q), q)};
       s.clip.combine = ClipCombine::Union;
     }},
    {"distance, sphere through the grid's corner (unbounded sides), orthographic",
     [](Scene& s, const VolumeData& d) {
       s.camera.projection = Projection::Orthographic;
       s.clip.technique = ClipTechnique::VoxelDistance;
       s.clip.objects = {test::sphereObject(d.grid.toWorld(glm::dvec3(0.0)), 0.4 * d.grid.diagonal())};
     }},
    {"distance, exploded view",
     [](Scene& s, const VolumeData& d) {
       s.clip.technique = ClipTechnique::VoxelDistance;
       s.clip.objects = {test::sphereObject(test::towardsEye(s, d, 0.15), 0.2 * d.grid.diagonal())};
       s.clip.explodeOffsetMm = glm::dvec3(25, -10, 10);
     }},
    {"binary, segment probe",
     [](Scene& s, const VolumeData&) {
       s.clip.technique = ClipTechnique::VoxelBinary;
       s.clip.mode = ClipMode::Probe;
       s.clip.objects = {test::segmentObject({2, 3})};
     }},
    {"binary, sphere cut, lit, surface",
     [](Scene& s, const VolumeData& d) {
       lit(s);
       s.shading.clipSurface = ClipSurfaceModel::Surface;
       s.clip.technique = ClipTechnique::VoxelBinary;
       s.clip.objects = {test::sphereObject(test::towardsEye(s, d, 0.2), 0.2 * d.grid.diagonal())};
     }},
    {"binary, sphere through the grid's corner, probe, orthographic",
     [](Scene& s, const VolumeData& d) {
       s.camera.projection = Projection::Orthographic;
       s.clip.technique = ClipTechnique::VoxelBinary;
       s.clip.mode = ClipMode::Probe;
       s.clip.objects = {test::sphereObject(d.grid.toWorld(glm::dvec3(63.0)), 0.4 * d.grid.diagonal())};
     }},
};

ImageRGBA renderWith(const std::string& defines, const Scene& s, const VolumeData& data, const ClipResources& clip,
                     RenderReport* report) {
  RayRenderer r;
  r.setDiagnosticDefines(defines);
  return r.render(s, data, clip, report);
}

TEST(GlRayVoxelLevers, EachLeverLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  // False position places crossings differently (FalsePositionMovesNoPixelFarFromTheBisections),
  // so the flat loop is compared with the nest on the bisection in both renderers; the clip
  // bounds with either.
  const std::string bisection = "#define INCISE_NO_FALSE_POSITION 1\n";
  const std::pair<std::string, std::string> pairs[] = {
      {"", "#define INCISE_NO_CLIP_BOUNDS 1\n"},
      {bisection, bisection + "#define INCISE_NO_CLIP_BOUNDS 1\n"},
      {bisection, bisection + "#define INCISE_NO_FLAT_BISECTION 1\n"},
      {bisection, bisection + "#define INCISE_NO_CLIP_BOUNDS 1\n#define INCISE_NO_FLAT_BISECTION 1\n"}};
  for (const Case& c : kCases) {
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    c.apply(s, data);
    const ClipResources clip = resolveClipResources(s, data);
    RenderReport onReport;
    const ImageRGBA on = renderWith("", s, data, clip, &onReport);
    EXPECT_EQ(onReport.nonFinitePixels, 0) << c.name;
    Scene unclipped = s;
    unclipped.clip = ClipSettings{};
    const double changed = changedFraction(on, renderWith("", unclipped, data, ClipResources{}, nullptr));
    std::printf("[ measure  ] %s: %.1f%% of the pixels changed by the clip\n", c.name, 100.0 * changed);
    EXPECT_GT(changed, 0.02) << c.name << ": the clip changes the image";
    for (const auto& [with, without] : pairs) {
      RenderReport withReport, offReport;
      const ImageRGBA after = renderWith(with, s, data, clip, &withReport);
      const ImageRGBA before = renderWith(without, s, data, clip, &offReport);
      const double diff = test::maxRgbDifference(after, before);
      std::printf("[ measure  ] %s: max difference with / without the lever(s) %.3g\n", c.name, diff);
      EXPECT_EQ(diff, 0.0) << c.name << ": " << with << " against " << without;
      EXPECT_EQ(withReport.intervalOverflowPixels, offReport.intervalOverflowPixels) << c.name;
    }
  }
}

// The clip texture reads per pixel (INCISE_COUNT_STEPS: the pixel's alpha) over the image.
double clipReadsPerPixel(const std::string& defines, const Scene& s, const VolumeData& data,
                         const ClipResources& clip) {
  const ImageRGBA counts = renderWith("#define INCISE_COUNT_STEPS 1\n" + defines, s, data, clip, nullptr);
  double sum = 0.0;
  for (size_t i = 3; i < counts.rgba.size(); i += 4) sum += counts.rgba[i];
  return sum / double(counts.rgba.size() / 4);
}

// False position against the 16 bisection steps it replaces, on the same brackets: crossings
// placed to h / 4096 instead of h / 2^17 move the first sample of an interval by at most that.
TEST(GlRayVoxelLevers, FalsePositionMovesNoPixelFarFromTheBisections) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  double worst = 0.0, worstRmse = 0.0;
  for (const Case& c : kCases) {
    if (std::string(c.name).rfind("distance", 0) != 0) continue;  // voxel-binary has no bisection
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    c.apply(s, data);
    const ClipResources clip = resolveClipResources(s, data);
    RenderReport fpReport, biReport;
    const ImageRGBA fp = renderWith("", s, data, clip, &fpReport);
    const ImageRGBA bi = renderWith("#define INCISE_NO_FALSE_POSITION 1\n", s, data, clip, &biReport);
    const test::ImageError e = test::compareImages(fp, bi);
    std::printf("[ measure  ] %s: false position against bisection RMSE %.2e, max %.2e\n", c.name, e.rmse, e.maxError);
    worst = std::max(worst, e.maxError);
    worstRmse = std::max(worstRmse, e.rmse);
    EXPECT_EQ(fpReport.nonFinitePixels, 0) << c.name;
    EXPECT_EQ(fpReport.intervalOverflowPixels, biReport.intervalOverflowPixels) << c.name;
  }
  EXPECT_LE(worstRmse, 1e-5);
  EXPECT_LE(worst, 1e-3);
}

TEST(GlRayVoxelLevers, ClipBoundsReadLessOfTheClipVolume) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  for (ClipTechnique t : {ClipTechnique::VoxelBinary, ClipTechnique::VoxelDistance}) {
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    s.clip.technique = t;
    s.clip.mode = ClipMode::Probe;
    s.clip.objects = {
        test::sphereObject(data.grid.centre() + glm::dvec3(10, -10, 5), 12.0)};  // a small part of the volume
    const ClipResources clip = resolveClipResources(s, data);
    const double bounded = clipReadsPerPixel("", s, data, clip);
    const double whole = clipReadsPerPixel("#define INCISE_NO_CLIP_BOUNDS 1\n", s, data, clip);
    std::printf("[ measure  ] %s: clip reads per pixel %.2f with the clip bounds, %.2f without\n",
                t == ClipTechnique::VoxelBinary ? "binary" : "distance", bounded, whole);
    EXPECT_GT(whole, 0.0);
    EXPECT_LT(bounded, 0.5 * whole);
  }
}

}  // namespace
}  // namespace incise
