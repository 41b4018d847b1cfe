// Voxel distance clipping's levers of session 6. Late normals (shaders/ray/clip_voxel.glsl): where a
// clip-surface model reads the clip surface's normal (skin, the surface model), the walk computes
// it after its loop, once per interval that starts on the surface, instead of inside the loop at
// the crossing. The same point and the same float: the renderer with INCISE_NO_LATE_NORMALS
// (through RayRenderer::setDiagnosticDefines, as bench_table1 --ab-defines does) draws the same
// image bit for bit, over a cut and a probe, a posed union of two objects, orthographic and a
// clip object cut by the grid's corner (the exploded and faded views light the volume only). And
// the normals matter in these scenes: the same scene without a clip-surface model differs (the
// skin is one step deep: 0.5-17% of the pixels here), so wrong or missing late normals would show.
// The nest (shaders/ray/raycast.frag): voxel distance's intervals marched by the nest instead of
// the flat loop, INCISE_NO_VOXEL_NEST, the same steps at the same t: every pixel as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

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

void lit(Scene& s, ClipSurfaceModel model) {
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = true;
  s.shading.clipSurface = model;
}

struct Case {
  const char* name;
  void (*apply)(Scene&, const VolumeData&);
};

const Case kCases[] = {
    {"skin, sphere cut",
     [](Scene& s, const VolumeData& d) {
       lit(s, ClipSurfaceModel::Skin);
       s.clip.objects = {test::sphereObject(test::towardsEye(s, d, 0.15), 0.25 * d.grid.diagonal())};
     }},
    {"surface, segment cut",
     [](Scene& s, const VolumeData&) {
       lit(s, ClipSurfaceModel::Surface);
       s.clip.objects = {test::segmentObject({1})};
     }},
    {"skin, segment probe",
     [](Scene& s, const VolumeData&) {
       lit(s, ClipSurfaceModel::Skin);
       s.clip.mode = ClipMode::Probe;
       s.clip.objects = {test::segmentObject({3})};
     }},
    {"surface, posed box and sphere",
     [](Scene& s, const VolumeData& d) {
       lit(s, ClipSurfaceModel::Surface);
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
    {"skin, sphere through the grid's corner, orthographic",
     [](Scene& s, const VolumeData& d) {
       lit(s, ClipSurfaceModel::Skin);
       s.camera.projection = Projection::Orthographic;
       s.clip.objects = {test::sphereObject(d.grid.toWorld(glm::dvec3(0.0)), 0.4 * d.grid.diagonal())};
     }},
};

ImageRGBA renderWith(const std::string& defines, const Scene& s, const VolumeData& data, const ClipResources& clip,
                     RenderReport* report) {
  RayRenderer r;
  r.setDiagnosticDefines(defines);
  return r.render(s, data, clip, report);
}

TEST(GlRayVoxelWalk, LateNormalsLeaveEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  for (const Case& c : kCases) {
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    s.clip.technique = ClipTechnique::VoxelDistance;
    c.apply(s, data);
    const ClipResources clip = resolveClipResources(s, data);
    RenderReport lateReport, inLoopReport;
    const ImageRGBA late = renderWith("", s, data, clip, &lateReport);
    const ImageRGBA inLoop = renderWith("#define INCISE_NO_LATE_NORMALS 1\n", s, data, clip, &inLoopReport);
    EXPECT_EQ(lateReport.nonFinitePixels, 0) << c.name;
    const double diff = test::maxRgbDifference(late, inLoop);
    std::printf("[ measure  ] %s: max difference late normals / in the loop %.3g\n", c.name, diff);
    EXPECT_EQ(diff, 0.0) << c.name;
    EXPECT_EQ(lateReport.intervalOverflowPixels, inLoopReport.intervalOverflowPixels) << c.name;

    Scene plain = s;  // the same clip, lit, without a clip-surface model: the normals are unused
    plain.shading.clipSurface = ClipSurfaceModel::None;
    const double changed = changedFraction(late, renderWith("", plain, data, clip, nullptr));
    std::printf("[ measure  ] %s: %.1f%% of the pixels changed by the clip-surface model\n", c.name, 100.0 * changed);
    EXPECT_GT(changed, 0.002) << c.name << ": the clip-surface model (and so its normal) shows in the image";
  }
}

// The march of voxel distance's intervals by raycast.frag's nest instead of its flat loop (the
// same steps at the same t): every pixel as it was, unlit and lit with each clip-surface model,
// a torus cut (up to four intervals a ray), posed, orthographic.
TEST(GlRayVoxelWalk, NestLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  struct Nest {
    const char* name;
    void (*apply)(Scene&, const VolumeData&);
  };
  const Nest cases[] = {
      {"torus cut",
       [](Scene& s, const VolumeData& d) {
         ClipObject o;
         o.shape = ClipShape::torus(d.grid.centre(), 0.2 * d.grid.diagonal(), 0.08 * d.grid.diagonal());
         s.clip.objects = {o};
       }},
      {"sphere cut, lit",
       [](Scene& s, const VolumeData& d) {
         lit(s, ClipSurfaceModel::None);
         s.clip.objects = {test::sphereObject(test::towardsEye(s, d, 0.15), 0.25 * d.grid.diagonal())};
       }},
      {"segment probe, impregnation",
       [](Scene& s, const VolumeData&) {
         lit(s, ClipSurfaceModel::Impregnation);
         s.clip.mode = ClipMode::Probe;
         s.clip.objects = {test::segmentObject({3})};
       }},
      {"segment cut, surface",
       [](Scene& s, const VolumeData&) {
         lit(s, ClipSurfaceModel::Surface);
         s.clip.objects = {test::segmentObject({1})};
       }},
      {"sphere through the grid's corner, skin, orthographic",
       [](Scene& s, const VolumeData& d) {
         lit(s, ClipSurfaceModel::Skin);
         s.camera.projection = Projection::Orthographic;
         s.clip.objects = {test::sphereObject(d.grid.toWorld(glm::dvec3(0.0)), 0.4 * d.grid.diagonal())};
       }},
  };
  for (const Nest& c : cases) {
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    s.clip.technique = ClipTechnique::VoxelDistance;
    c.apply(s, data);
    const ClipResources clip = resolveClipResources(s, data);
    RenderReport nestReport, flatReport;
    const ImageRGBA nest = renderWith("", s, data, clip, &nestReport);
    const ImageRGBA flat = renderWith("#define INCISE_NO_VOXEL_NEST 1\n", s, data, clip, &flatReport);
    EXPECT_EQ(nestReport.nonFinitePixels, 0) << c.name;
    const double diff = test::maxRgbDifference(nest, flat);
    std::printf("[ measure  ] %s: max difference nest / flat loop %.3g\n", c.name, diff);
    EXPECT_EQ(diff, 0.0) << c.name;
    EXPECT_EQ(nestReport.intervalOverflowPixels, flatReport.intervalOverflowPixels) << c.name;
    Scene unclipped = s;
    unclipped.clip = ClipSettings{};
    EXPECT_GT(changedFraction(nest, renderWith("", unclipped, data, ClipResources{}, nullptr)), 0.02)
        << c.name << ": the clip changes the image";
  }
}

}  // namespace
}  // namespace incise
