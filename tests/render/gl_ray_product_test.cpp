// The product renders as the bench does (issue 13, session 7). RayRenderer's default textures are
// native-type for every volume whose values are all integers (R16_SNORM for int16 HU, R16 for
// uint8-range data) and R32F for float data, bit for bit the R32F path there; setNativeTextures(false)
// is the R32F path (bench_table1 --ab-native). And the screen footprint of bounded probes: an
// analytic probe of spheres, boxes, cylinders and tori (union and intersection, with and without
// a half-space) and a voxel probe (the clip volume's inside bounds, unbounded where the inside
// reaches the clip grid's edge) are cast only over their rectangles, every pixel as it was
// (against INCISE_NO_FOOTPRINT), and fewer pixels cast than the volume's footprint. No timings are
// asserted (bench_table1 --ab-defines INCISE_NO_FOOTPRINT has them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "render/clip/clip_resources.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

// ---- the product's textures ---------------------------------------------------------------

ImageRGBA reference(const Scene& s, const VolumeData& data) {
  ReferenceOptions opt;
  opt.stepMm = s.render.stepMm;
  opt.earlyTermination = s.render.earlyTermination;
  return ReferenceRenderer(opt).render(s, data);
}

// The phantom with every value moved off the integers: float data.
VolumeData offIntegers(VolumeData data) {
  for (float& v : data.values) v += 0.25f;
  return data;
}

// The phantom's values shifted past 32767 (unsigned 16-bit data, R16).
VolumeData unsigned16(VolumeData data) {
  for (float& v : data.values) v += 34000.0f;
  return data;
}

// The phantom's values mapped into 0..255 (uint8-range data, as the engine and the bonsai).
VolumeData eightBit(VolumeData data) {
  for (float& v : data.values) v = std::round(std::clamp((v + 1000.0f) / 8.0f, 0.0f, 255.0f));
  return data;
}

TEST(GlRayProduct, DefaultTexturesAreNativeForIntegerDataAndR32FForFloatData) {
  auto ctx = test::makeTestContext();
  const VolumeData hu = test::phantomData("segmentation", 48);
  struct Case {
    const char* name;
    VolumeData data;
    const char* tf;
    std::string format;  // the default's volume format
  };
  const Case cases[] = {
      {"int16 HU", hu, "ct-soft-tissue", "R16_SNORM"},
      {"uint8 range", eightBit(hu), "", "R16 (8-bit data)"},
      {"float", offIntegers(hu), "ct-soft-tissue", "R32F"},
      {"uint16 past 32767", unsigned16(hu), "", "R16"},
  };
  for (const Case& c : cases) {
    for (bool lit : {false, true}) {
      Scene s = test::phantomScene(c.data, c.tf[0] ? c.tf : "ct-soft-tissue", Projection::Perspective, 1.0, 48);
      if (c.format == "R16") {  // the soft-tissue window moved with the values
        s.tf.level += 34000.0;
      } else if (!c.tf[0]) {  // the uint8 data: the soft-tissue window mapped like the values
        s.tf.window /= 8.0;
        s.tf.level = (s.tf.level + 1000.0) / 8.0;
      }
      if (lit) {
        s.shading.enabled = true;
        s.shading.lights = {Light{}};
        s.shading.precomputedGradients = true;
      }
      const std::string name = std::string(c.name) + (lit ? ", lit (precomputed gradients)" : ", plain");
      RayRenderer product, r32;
      r32.setNativeTextures(false);
      RenderReport report, r32Report;
      const ImageRGBA a = product.render(s, c.data, &report);
      const ImageRGBA b = r32.render(s, c.data, &r32Report);
      const auto err = test::compareImages(a, reference(s, c.data));
      const auto errR32 = test::compareImages(b, reference(s, c.data));
      std::printf(
          "[ measure  ] %s: default %s (%.2f B/voxel), RMSE %.3g max %.3g against the reference; R32F path "
          "RMSE %.3g max %.3g; max difference default / R32F %.3g\n",
          name.c_str(), report.volumeFormat.c_str(), double(report.textureBytes) / double(c.data.grid.voxelCount()),
          err.rmse, err.maxError, errR32.rmse, errR32.maxError, test::maxRgbDifference(a, b));
      EXPECT_EQ(report.volumeFormat, c.format) << name;
      EXPECT_EQ(r32Report.volumeFormat, "R32F") << name;
      EXPECT_FALSE(err.hasNonFinite) << name;
      if (c.format == "R32F") {
        EXPECT_EQ(test::maxRgbDifference(a, b), 0.0) << name;  // float data: the R32F path, bit for bit
        EXPECT_EQ(report.textureBytes, r32Report.textureBytes) << name;
      } else {
        EXPECT_LT(report.textureBytes, r32Report.textureBytes) << name;
      }
      // The reference bounds of the R32F path: gl_ray_renderer_test.cpp (plain), gl_ray_shading_test.cpp (lit).
      EXPECT_LT(err.rmse, lit ? 5e-5 : 1e-5) << name;
      EXPECT_LT(err.maxError, lit ? 5e-3 : 1e-3) << name;
    }
  }
}

// ---- probe footprints ---------------------------------------------------------------------

// A solid box: every voxel 200 HU, so every ray that meets the visible region shows it, up to
// its edges: a footprint one pixel short would show.
VolumeData solidBox() {
  Grid g;
  g.dims = glm::ivec3(40, 30, 20);
  g.spacing = glm::dvec3(1.0, 1.5, 2.0);
  g.origin = glm::dvec3(-12.0, 7.0, 3.0);
  return VolumeData::fromVolume(Volume(g, std::vector<int16_t>(g.voxelCount(), int16_t(200))));
}

Scene boxScene(const VolumeData& data) {
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
  s.render.width = 72;
  s.render.height = 56;
  s.render.background = glm::dvec3(0.2, 0.3, 0.4);
  s.camera = Camera::framing(data.grid.centre(), 1.6 * data.grid.diagonal(), 35.0, 25.0);
  s.camera.orthoHeight = 1.4 * data.grid.diagonal();
  return s;
}

const char* kNoFootprint = "#define INCISE_NO_FOOTPRINT 1\n";

struct Footprint {
  ImageRGBA image;
  long cast = 0, castWithout = 0, castUnclipped = 0;
};

// The renderers a test draws with (kept across its scenes: each program is compiled once).
struct Renderers {
  explicit Renderers(const std::string& defines = "") {
    on.setDiagnosticDefines(defines);
    off.setDiagnosticDefines(defines + kNoFootprint);
    unclipped.setDiagnosticDefines(defines);
  }
  RayRenderer on, off, unclipped;
};

// Renders `s` with the footprint, without it, and unclipped with it (the volume's footprint):
// every pixel the same with and without; returns the image and the pixels cast.
Footprint expectFootprintExact(Renderers& r, const std::string& name, const Scene& s, const VolumeData& data) {
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer &on = r.on, &off = r.off, &unclipped = r.unclipped;
  RenderReport report;
  Footprint f;
  f.image = on.render(s, data, clip, &report);
  f.cast = on.castPixels();
  const ImageRGBA b = off.render(s, data, clip);
  f.castWithout = off.castPixels();
  Scene none = s;
  none.clip = ClipSettings{};
  unclipped.render(none, data, ClipResources{});
  f.castUnclipped = unclipped.castPixels();
  const double diff = test::maxDifference4(f.image, b);
  std::printf(
      "[ measure  ] %s (%s): max difference without the footprint %.3g; pixels cast %ld (volume's "
      "footprint %ld, without %ld), %ld show the volume\n",
      name.c_str(), report.variant.c_str(), diff, f.cast, f.castUnclipped, f.castWithout,
      test::shownPixels(f.image, s.render.background));
  EXPECT_EQ(diff, 0.0) << name;
  EXPECT_EQ(report.nonFinitePixels, 0) << name;
  EXPECT_EQ(f.castWithout, long(s.render.width) * s.render.height) << name;
  return f;
}

ClipObject shapeObject(const ClipShape& shape, const glm::dmat4& transform = glm::dmat4(1.0)) {
  ClipObject o;
  o.shape = shape;
  o.transform = transform;
  return o;
}

// Bounded analytic probes are cast over their shapes' rectangles only.
TEST(GlRayProduct, AnalyticProbeFootprintLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  Renderers renderers, counting("#define INCISE_COUNT_STEPS 1\n");
  const VolumeData data = solidBox();
  const glm::dvec3 c = data.grid.centre();
  const glm::dmat4 posed = glm::translate(glm::dmat4(1.0), c + glm::dvec3(5.0, -4.0, 2.0)) *
                           glm::rotate(glm::dmat4(1.0), 0.8, glm::normalize(glm::dvec3(1.0, 2.0, 0.5))) *
                           glm::scale(glm::dmat4(1.0), glm::dvec3(1.3));
  struct Case {
    const char* name;
    std::vector<ClipObject> objects;
    ClipCombine combine;
    void (*apply)(Scene&);
    bool narrower;  // fewer pixels cast than the volume's footprint
  };
  const Case
      cases[] =
          {
              {"a sphere off centre",
               {shapeObject(ClipShape::sphere(c + glm::dvec3(8.0, 5.0, -4.0), 6.0))},
               ClipCombine::Union,
               nullptr,
               true},
              {"an axis-aligned box (tight at its corners)",
               {shapeObject(ClipShape::box(c + glm::dvec3(-4.0, 3.0, 2.0), glm::dvec3(7.0, 5.0, 4.0)))},
               ClipCombine::Union,
               nullptr,
               true},
              {"a posed cylinder",
               {shapeObject(ClipShape::cylinder(glm::dvec3(0.0), 4.0, 6.0), posed)},
               ClipCombine::Union,
               nullptr,
               true},
              {"a posed torus",
               {shapeObject(ClipShape::torus(glm::dvec3(0.0), 6.0, 2.0), posed)},
               ClipCombine::Union,
               nullptr,
               true},
              {"a sphere reaching out of the volume",
               {shapeObject(ClipShape::sphere(c + glm::dvec3(-18.0, 0.0, 12.0), 12.0))},
               ClipCombine::Union,
               nullptr,
               true},
              {"two spheres far apart, union",
               {shapeObject(ClipShape::sphere(c + glm::dvec3(-12.0, -10.0, -5.0), 4.0)),
                shapeObject(ClipShape::sphere(c + glm::dvec3(12.0, 10.0, 6.0), 4.0))},
               ClipCombine::Union,
               nullptr,
               true},
              {"a box and a sphere overlapping, intersection",
               {shapeObject(ClipShape::box(c + glm::dvec3(-3.0, 0.0, 0.0), glm::dvec3(8.0, 6.0, 5.0))),
                shapeObject(ClipShape::sphere(c + glm::dvec3(4.0, 2.0, 0.0), 7.0))},
               ClipCombine::Intersection,
               nullptr,
               true},
              {"a sphere and a half-space, intersection",
               {shapeObject(ClipShape::sphere(c, 9.0)),
                shapeObject(ClipShape::halfSpace(c, glm::dvec3(0.6, 0.0, 0.8)))},
               ClipCombine::Intersection,
               nullptr,
               true},
              {"a sphere and a half-space, union (unbounded: the volume's footprint)",
               {shapeObject(ClipShape::sphere(c, 5.0)),
                shapeObject(ClipShape::halfSpace(c + glm::dvec3(0.0, 0.0, 8.0), glm::dvec3(0.0, 0.0, -1.0)))},
               ClipCombine::Union,
               nullptr,
               false},
              {"two spheres apart, intersection (nothing left)",
               {shapeObject(ClipShape::sphere(c + glm::dvec3(-12.0, 0.0, 0.0), 4.0)),
                shapeObject(ClipShape::sphere(c + glm::dvec3(12.0, 0.0, 0.0), 4.0))},
               ClipCombine::Intersection,
               nullptr,
               true},
              {"a sphere beyond the volume (nothing left)",
               {shapeObject(ClipShape::sphere(c + glm::dvec3(0.0, 0.0, 80.0), 5.0))},
               ClipCombine::Union,
               nullptr,
               true},
              {"the eye inside the sphere",
               {shapeObject(ClipShape::sphere(c, 14.0))},
               ClipCombine::Union,
               [](Scene& s) {
                 s.camera.distance = 4.0;
                 s.camera.nearMm = 1.0;
               },
               false},
              {"orthographic, rolled, lit, surface model",
               {shapeObject(ClipShape::sphere(c + glm::dvec3(5.0, -3.0, 2.0), 8.0))},
               ClipCombine::Union,
               [](Scene& s) {
                 s.camera.projection = Projection::Orthographic;
                 s.camera.rollDeg = 30.0;
                 s.shading.enabled = true;
                 s.shading.lights = {Light{}};
                 s.shading.clipSurface = ClipSurfaceModel::Surface;
               },
               true},
              {"lit, impregnation, a posed box",
               {shapeObject(ClipShape::box(glm::dvec3(0.0), glm::dvec3(5.0, 3.0, 4.0)), posed)},
               ClipCombine::Union,
               [](Scene& s) {
                 s.shading.enabled = true;
                 s.shading.lights = {Light{}, test::sideLight()};
                 s.shading.clipSurface = ClipSurfaceModel::Impregnation;
                 s.shading.layerThicknessMm = 2.0;
               },
               true},
          };
  for (const Case& k : cases) {
    Scene s = boxScene(data);
    s.clip.technique = ClipTechnique::Analytic;
    s.clip.mode = ClipMode::Probe;
    s.clip.combine = k.combine;
    s.clip.objects = k.objects;
    if (k.apply) k.apply(s);
    const Footprint f = expectFootprintExact(renderers, k.name, s, data);
    if (k.narrower) {
      EXPECT_LT(f.cast, f.castUnclipped) << k.name;
    } else {
      EXPECT_EQ(f.cast, f.castUnclipped) << k.name;
    }
  }
  // The counting diagnostics (0 outside the footprint): a sphere, and a sphere and a box's union.
  for (int n : {1, 2}) {
    Scene s = boxScene(data);
    s.clip.technique = ClipTechnique::Analytic;
    s.clip.mode = ClipMode::Probe;
    s.clip.objects = {shapeObject(ClipShape::sphere(c + glm::dvec3(-8.0, -5.0, -3.0), 5.0))};
    if (n == 2)
      s.clip.objects.push_back(shapeObject(ClipShape::box(c + glm::dvec3(8.0, 6.0, 3.0), glm::dvec3(4.0, 3.0, 2.0))));
    expectFootprintExact(counting, n == 1 ? "a sphere, counting" : "a sphere and a box, counting", s, data);
  }
}

// Voxel probes are cast over the clip volume's inside bounds only (within the volume's box).
TEST(GlRayProduct, VoxelProbeFootprintLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  Renderers renderers, counting("#define INCISE_COUNT_STEPS 1\n"),
      countingNoBounds("#define INCISE_COUNT_STEPS 1\n#define INCISE_NO_CLIP_BOUNDS 1\n");
  const VolumeData box = solidBox();
  const glm::dvec3 c = box.grid.centre();
  struct Case {
    const char* name;
    ClipTechnique technique;
    ClipObject object;
    void (*apply)(Scene&);
    bool narrower;
  };
  ClipObject moved = shapeObject(ClipShape::sphere(c, 6.0));
  moved.transform = glm::translate(glm::dmat4(1.0), glm::dvec3(6.0, -5.0, 3.0)) * glm::translate(glm::dmat4(1.0), c) *
                    glm::rotate(glm::dmat4(1.0), 0.6, glm::normalize(glm::dvec3(0.3, 1.0, 0.4))) *
                    glm::translate(glm::dmat4(1.0), -c);
  const Case cases[] = {
      {"distance, a sphere off centre", ClipTechnique::VoxelDistance,
       shapeObject(ClipShape::sphere(c + glm::dvec3(8.0, 5.0, -4.0), 6.0)), nullptr, true},
      {"binary, a sphere off centre", ClipTechnique::VoxelBinary,
       shapeObject(ClipShape::sphere(c + glm::dvec3(8.0, 5.0, -4.0), 6.0)), nullptr, true},
      {"distance, a box reaching out of the volume (the inside at the grid's edge)", ClipTechnique::VoxelDistance,
       shapeObject(ClipShape::box(c + glm::dvec3(-18.0, 0.0, 12.0), glm::dvec3(10.0, 6.0, 8.0))), nullptr, true},
      {"binary, a box reaching out of the volume", ClipTechnique::VoxelBinary,
       shapeObject(ClipShape::box(c + glm::dvec3(-18.0, 0.0, 12.0), glm::dvec3(10.0, 6.0, 8.0))), nullptr, true},
      {"distance, a moved and rotated clip volume", ClipTechnique::VoxelDistance, moved, nullptr, true},
      {"distance, orthographic, rolled, lit, impregnation", ClipTechnique::VoxelDistance,
       shapeObject(ClipShape::sphere(c + glm::dvec3(-5.0, 3.0, 2.0), 8.0)),
       [](Scene& s) {
         s.camera.projection = Projection::Orthographic;
         s.camera.rollDeg = -25.0;
         s.shading.enabled = true;
         s.shading.lights = {Light{}};
         s.shading.clipSurface = ClipSurfaceModel::Impregnation;
         s.shading.layerThicknessMm = 2.0;
       },
       true},
      {"distance, the eye inside the sphere", ClipTechnique::VoxelDistance, shapeObject(ClipShape::sphere(c, 14.0)),
       [](Scene& s) {
         s.camera.distance = 4.0;
         s.camera.nearMm = 1.0;
       },
       false},
      {"distance, lit, surface model", ClipTechnique::VoxelDistance,
       shapeObject(ClipShape::cylinder(c + glm::dvec3(3.0, 0.0, -2.0), 5.0, 7.0,
                                      glm::dmat3(glm::rotate(glm::dmat4(1.0), 1.2, glm::dvec3(0.0, 1.0, 0.0))))),
       [](Scene& s) {
         s.shading.enabled = true;
         s.shading.lights = {Light{}};
         s.shading.clipSurface = ClipSurfaceModel::Surface;
       },
       true},
  };
  for (const Case& k : cases) {
    Scene s = boxScene(box);
    s.clip.technique = k.technique;
    s.clip.mode = ClipMode::Probe;
    s.clip.objects = {k.object};
    if (k.apply) k.apply(s);
    const Footprint f = expectFootprintExact(renderers, k.name, s, box);
    if (k.narrower) {
      EXPECT_LT(f.cast, f.castUnclipped) << k.name;
    } else {
      EXPECT_EQ(f.cast, f.castUnclipped) << k.name;
    }
    EXPECT_GT(test::shownPixels(f.image, s.render.background), 0) << k.name;
    if (k.technique == ClipTechnique::VoxelDistance && !k.apply) {
      expectFootprintExact(counting, std::string(k.name) + ", counting", s, box);
      expectFootprintExact(countingNoBounds, std::string(k.name) + ", counting without the clip bounds", s, box);
    }
  }
  // Segments of a label map (the segmentation phantom: a kidney, the spine), binary and distance.
  const VolumeData seg = test::phantomData("segmentation", 48);
  for (ClipTechnique t : {ClipTechnique::VoxelBinary, ClipTechnique::VoxelDistance}) {
    for (const std::vector<int>& labels : {std::vector<int>{3}, std::vector<int>{2, 3}}) {
      Scene s = test::phantomScene(seg, "ct-soft-tissue", Projection::Perspective, 1.0, 56);
      s.render.background = glm::dvec3(0.2, 0.3, 0.4);
      s.clip.technique = t;
      s.clip.mode = ClipMode::Probe;
      s.clip.objects = {test::segmentObject(labels)};
      if (t == ClipTechnique::VoxelDistance) {
        s.shading.enabled = true;
        s.shading.lights = {Light{}};
        s.shading.clipSurface = ClipSurfaceModel::Impregnation;
      }
      const std::string name = std::string(t == ClipTechnique::VoxelBinary ? "binary" : "distance, lit") +
                               ", segment probe of " + std::to_string(labels.size()) + " label(s)";
      const Footprint f = expectFootprintExact(renderers, name, s, seg);
      EXPECT_LT(f.cast, f.castUnclipped) << name;
      EXPECT_GT(test::shownPixels(f.image, s.render.background), 0) << name;
    }
  }
}

// Tiles of a progressive frame with a probe: each equals that part of the whole frame without
// the footprint, a tile beside the probe is cast over no pixel.
TEST(GlRayProduct, ProbeFootprintLeavesTilesAsTheWholeFrame) {
  auto ctx = test::makeTestContext();
  const VolumeData data = solidBox();
  for (ClipTechnique t : {ClipTechnique::Analytic, ClipTechnique::VoxelDistance}) {
    Scene s = boxScene(data);
    s.clip.technique = t;
    s.clip.mode = ClipMode::Probe;
    s.clip.objects = {shapeObject(ClipShape::sphere(data.grid.centre() + glm::dvec3(8.0, 5.0, -4.0), 6.0))};
    const ClipResources clip = resolveClipResources(s, data);
    RayRenderer off;
    off.setDiagnosticDefines(kNoFootprint);
    const ImageRGBA whole = off.render(s, data, clip);
    RayRenderer on;
    const int tiles[][4] = {{0, 0, 9, 7}, {0, 0, 36, 28}, {30, 20, 25, 30}, {50, 0, 22, 56}, {0, 40, 72, 16}};
    for (const auto& tr : tiles) {
      on.beginFrame(s, data, clip);
      const ImageRGBA tile = on.castTile(tr[0], tr[1], tr[2], tr[3]);
      ImageRGBA expected;
      expected.width = tr[2];
      expected.height = tr[3];
      for (int y = 0; y < tr[3]; ++y)
        for (int x = 0; x < tr[2]; ++x) {
          const float* p = whole.at(tr[0] + x, tr[1] + y);
          expected.rgba.insert(expected.rgba.end(), p, p + 4);
        }
      const double diff = test::maxDifference4(tile, expected);
      std::printf(
          "[ measure  ] %s tile %d,%d %dx%d: max difference against the whole frame without the footprint "
          "%.3g, %ld pixels cast\n",
          t == ClipTechnique::Analytic ? "analytic" : "voxel", tr[0], tr[1], tr[2], tr[3], diff, on.castPixels());
      EXPECT_EQ(diff, 0.0) << tr[0] << "," << tr[1];
      EXPECT_LE(on.castPixels(), long(tr[2]) * tr[3]) << tr[0] << "," << tr[1];
      on.endFrame(nullptr);
    }
  }
}

}  // namespace
}  // namespace incise
