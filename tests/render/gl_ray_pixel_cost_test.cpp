// What a pixel costs before and around its samples (issue 13, session 6): the ray caster's
// levers on the per-pixel work leave every pixel as it was. The volume's screen footprint
// (RayRenderer: only the pixels whose rays can meet the volume are cast, the rest cleared to
// the background) against the renderer with INCISE_NO_FOOTPRINT, through perspective,
// orthographic, rolled and inside-the-volume cameras, tiles, clip variants and the counting
// diagnostics; ray-depth marched by the nest (INCISE_NO_DEPTH_NEST: the flat loop) and the
// impregnation layer's steps marched apart from the rest of the interval (INCISE_NO_LAYER_SPLIT),
// against the programs without them and the renderer without its fast paths, cut and probe,
// union and intersection of several meshes, the near plane inside a mesh, grazing and thick
// layers. No timings are asserted (bench_table1 --ab-defines has them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "render/clip/clip_resources.h"
#include "render/ray/ray_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

// Pixels that differ from the background (the volume's image) and pixels that show it.
void countPixels(const ImageRGBA& img, const glm::dvec3& bg, long& shown, long& background) {
  shown = background = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* p = img.at(x, y);
      if (p[0] == float(bg.r) && p[1] == float(bg.g) && p[2] == float(bg.b))
        ++background;
      else
        ++shown;
    }
}

// A solid box: every voxel 200 HU (opaque-ish under ct-soft-tissue), so every ray that meets
// the volume's box shows it, up to its edges: a footprint one pixel short would show.
VolumeData solidBox() {
  Grid g;
  g.dims = glm::ivec3(40, 30, 20);
  g.spacing = glm::dvec3(1.0, 1.5, 2.0);
  g.origin = glm::dvec3(-12.0, 7.0, 3.0);
  return VolumeData::fromVolume(Volume(g, std::vector<int16_t>(g.voxelCount(), int16_t(200))));
}

Scene boxScene(const VolumeData& data, Projection projection) {
  Scene s = test::phantomScene(data, "ct-soft-tissue", projection, 1.0, 64);
  s.render.width = 72;
  s.render.height = 56;
  s.render.background = glm::dvec3(0.2, 0.3, 0.4);
  s.camera = Camera::framing(data.grid.centre(), 1.6 * data.grid.diagonal(), 35.0, 25.0);
  s.camera.projection = projection;
  s.camera.orthoHeight = 1.4 * data.grid.diagonal();
  return s;
}

const char* kNoFootprint = "#define INCISE_NO_FOOTPRINT 1\n";

// Renders `s` with the footprint and without: the same pixels; returns the footprint image.
ImageRGBA expectFootprintExact(const char* name, const Scene& s, const VolumeData& data,
                               const std::string& defines = "") {
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer on, off;
  on.setDiagnosticDefines(defines);
  off.setDiagnosticDefines(defines + kNoFootprint);
  RenderReport report;
  const ImageRGBA a = on.render(s, data, clip, &report);
  const ImageRGBA b = off.render(s, data, clip);
  const double diff = test::maxDifference4(a, b);
  std::printf("[ measure  ] %s (%s): max difference without the footprint %.3g\n", name, report.variant.c_str(), diff);
  EXPECT_EQ(diff, 0.0) << name;
  EXPECT_EQ(report.nonFinitePixels, 0) << name;
  return a;
}

TEST(GlRayPixelCost, FootprintLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = solidBox();
  struct Case {
    const char* name;
    Projection projection;
    void (*apply)(Scene&, const VolumeData&);
    bool shows, leavesBackground;  // expected: pixels showing the volume, pixels of background
  };
  const Case cases[] = {
      {"perspective", Projection::Perspective, [](Scene&, const VolumeData&) {}, true, true},
      {"orthographic", Projection::Orthographic, [](Scene&, const VolumeData&) {}, true, true},
      {"perspective, rolled 30 degrees", Projection::Perspective,
       [](Scene& s, const VolumeData&) { s.camera.rollDeg = 30.0; }, true, true},
      {"perspective, off centre (the box leaves the image)", Projection::Perspective,
       [](Scene& s, const VolumeData& d) { s.camera.target = d.grid.centre() + glm::dvec3(25.0, 0.0, 18.0); }, true,
       true},
      {"orthographic, off centre", Projection::Orthographic,
       [](Scene& s, const VolumeData& d) { s.camera.target = d.grid.centre() + glm::dvec3(-25.0, 10.0, -15.0); }, true,
       true},
      {"perspective, the eye inside the volume", Projection::Perspective,
       [](Scene& s, const VolumeData&) {
         s.camera.distance = 3.0;
         s.camera.nearMm = 1.0;
       },
       true, false},
      {"perspective, the eye beside the box, the near plane cutting it", Projection::Perspective,
       [](Scene& s, const VolumeData& d) {
         s.camera.distance = 0.55 * d.grid.diagonal();
         s.camera.nearMm = 6.0;
       },
       true, false},
      {"perspective, the volume behind the eye", Projection::Perspective,
       [](Scene& s, const VolumeData& d) {
         s.camera.target = d.grid.centre() + glm::dvec3(0.0, -300.0, 0.0);
         s.camera.azimuthDeg = 180.0;
         s.camera.elevationDeg = 0.0;
         s.camera.distance = 100.0;
       },
       false, true},
  };
  for (const Case& c : cases) {
    Scene s = boxScene(data, c.projection);
    c.apply(s, data);
    const ImageRGBA img = expectFootprintExact(c.name, s, data);
    long shown = 0, background = 0;
    countPixels(img, s.render.background, shown, background);
    std::printf("[ measure  ] %s: %ld pixels show the volume, %ld the background\n", c.name, shown, background);
    if (c.shows) {
      EXPECT_GT(shown, 0) << c.name;
    }
    if (c.leavesBackground) {
      EXPECT_GT(background, 0) << c.name;
    }
  }
}

// The clip variants, lit, the surface model, and the counting diagnostics (0 outside).
TEST(GlRayPixelCost, FootprintLeavesClipVariantsAndCountsAsTheyWere) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  for (const char* what : {"half-space", "ray-depth cut, impregnation", "ray-depth probe, surface", "voxel probe"}) {
    Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 64);
    s.render.width = 64;
    s.render.height = 40;
    s.camera = Camera::framing(data.grid.centre(), 1.5 * data.grid.diagonal(), 35.0, 25.0);
    s.render.background = glm::dvec3(0.5, 0.1, 0.3);
    ClipObject o;
    const std::string w = what;
    if (w == "half-space") {
      s.clip.technique = ClipTechnique::Analytic;
      o.shape = ClipShape::halfSpace(data.grid.centre(), glm::normalize(glm::dvec3(1.0, 0.2, -0.3)));
    } else if (w == "voxel probe") {
      s.clip.technique = ClipTechnique::VoxelDistance;
      s.clip.mode = ClipMode::Probe;
      o.shape = ClipShape::sphere(data.grid.centre(), 0.8 * r);
    } else {
      s.clip.technique = ClipTechnique::RayDepth;
      s.clip.mode = w.find("probe") != std::string::npos ? ClipMode::Probe : ClipMode::Cut;
      o.shape = ClipShape::sphere(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.7 * r);
      s.shading.enabled = true;
      s.shading.lights = {Light{}};
      s.shading.clipSurface =
          s.clip.mode == ClipMode::Probe ? ClipSurfaceModel::Surface : ClipSurfaceModel::Impregnation;
    }
    s.clip.objects = {o};
    expectFootprintExact(what, s, data);
    expectFootprintExact((w + ", counting").c_str(), s, data, "#define INCISE_COUNT_STEPS 1\n");
  }
}

// Tiles (the viewer's progressive frames): a tile beside the volume is all background, one
// across its edge is cut at the footprint, and each equals that part of the whole frame.
TEST(GlRayPixelCost, FootprintLeavesTilesAsTheWholeFrame) {
  auto ctx = test::makeTestContext();
  const VolumeData data = solidBox();
  Scene s = boxScene(data, Projection::Perspective);
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer off;
  off.setDiagnosticDefines(kNoFootprint);
  const ImageRGBA whole = off.render(s, data, clip);
  RayRenderer on;
  on.beginFrame(s, data, clip);
  const int tiles[][4] = {{0, 0, 9, 7}, {0, 0, 36, 28}, {30, 20, 25, 30}, {50, 0, 22, 56}, {0, 40, 72, 16}};
  for (const auto& t : tiles) {
    const ImageRGBA tile = on.castTile(t[0], t[1], t[2], t[3]);
    ImageRGBA expected;
    expected.width = t[2];
    expected.height = t[3];
    for (int y = 0; y < t[3]; ++y)
      for (int x = 0; x < t[2]; ++x) {
        const float* p = whole.at(t[0] + x, t[1] + y);
        expected.rgba.insert(expected.rgba.end(), p, p + 4);
      }
    const double diff = test::maxDifference4(tile, expected);
    std::printf("[ measure  ] tile %d,%d %dx%d: max difference against the whole frame without the footprint %.3g\n",
                t[0], t[1], t[2], t[3], diff);
    EXPECT_EQ(diff, 0.0) << t[0] << "," << t[1];
  }
  on.endFrame(nullptr);
}

// Ray-depth scenes: `lit` 0 unlit, 1 volume shading, 2 impregnation, 3 surface model.
Scene depthScene(const VolumeData& data, ClipMode mode, ClipCombine combine, int objects, int lit) {
  Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 48);
  s.clip.technique = ClipTechnique::RayDepth;
  s.clip.mode = mode;
  s.clip.combine = combine;
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  const glm::dvec3 c = data.grid.centre();
  s.clip.objects.clear();
  const glm::dvec3 offsets[] = {{0.3, -0.3, 0.3}, {-0.25, 0.2, -0.1}, {0.0, 0.35, -0.3}};
  for (int k = 0; k < objects; ++k) {
    ClipObject o;
    if (k == 1)
      o.shape = ClipShape::box(c + offsets[k] * r, glm::dvec3(0.5, 0.35, 0.6) * r);
    else
      o.shape = ClipShape::sphere(c + offsets[k] * r, (0.7 - 0.15 * k) * r);
    s.clip.objects.push_back(o);
  }
  if (lit > 0) {
    s.shading.enabled = true;
    s.shading.lights = {Light{}, test::sideLight()};
    s.shading.precomputedGradients = true;
    s.shading.clipSurface = lit == 2   ? ClipSurfaceModel::Impregnation
                            : lit == 3 ? ClipSurfaceModel::Surface
                                       : ClipSurfaceModel::None;
    s.shading.layerThicknessMm = 3.0;
  }
  return s;
}

// `s` drawn by the default renderer, by the one with `offDefines`, and without the fast paths (both
// on the R32F path, setNativeTextures(false): with native textures the fast paths' packed 16-bit
// gradients are not the unpacked RGBA16F ones; both within the reference bounds, GlRayProduct.*).
void expectDepthExact(const std::string& name, const Scene& s, const VolumeData& data, const std::string& offDefines) {
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer on, off, fast32, slow;
  off.setDiagnosticDefines(offDefines);
  fast32.setNativeTextures(false);
  slow.setNativeTextures(false);
  slow.setFastPaths(false);
  RenderReport report;
  const ImageRGBA a = on.render(s, data, clip, &report);
  const double diffOff = test::maxDifference4(a, off.render(s, data, clip));
  const double diffSlow = test::maxDifference4(fast32.render(s, data, clip), slow.render(s, data, clip));
  std::printf("[ measure  ] %s (%s, %d layers): max difference without the lever %.3g, without the fast paths %.3g\n",
              name.c_str(), report.variant.c_str(), report.peelLayers, diffOff, diffSlow);
  EXPECT_EQ(diffOff, 0.0) << name;
  EXPECT_EQ(diffSlow, 0.0) << name;
  EXPECT_EQ(report.intervalOverflowPixels, 0) << name;
}

TEST(GlRayPixelCost, DepthNestLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  const char* off = "#define INCISE_NO_DEPTH_NEST 1\n";
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe})
    for (int lit : {0, 1, 3}) {
      const std::string m = mode == ClipMode::Cut ? "cut" : "probe";
      const std::string l = lit == 0 ? "unlit" : lit == 1 ? "lit" : "surface model";
      expectDepthExact("ray-depth " + m + ", one sphere, " + l, depthScene(data, mode, ClipCombine::Union, 1, lit),
                       data, off);
    }
  expectDepthExact("ray-depth cut, union of three", depthScene(data, ClipMode::Cut, ClipCombine::Union, 3, 1), data,
                   off);
  expectDepthExact("ray-depth probe, intersection of two",
                   depthScene(data, ClipMode::Probe, ClipCombine::Intersection, 2, 0), data, off);
  Scene nearInside = depthScene(data, ClipMode::Cut, ClipCombine::Union, 2, 1);
  nearInside.camera.distance = 0.45 * data.grid.diagonal();  // the near plane inside the volume and the sphere
  nearInside.camera.nearMm = 0.25 * data.grid.diagonal();
  expectDepthExact("ray-depth cut, the near plane inside a mesh", nearInside, data, off);
}

TEST(GlRayPixelCost, ImpregnationLayerStepsApartLeaveEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  const char* off = "#define INCISE_NO_LAYER_SPLIT 1\n";
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe})
    for (WeightFunction wf : {WeightFunction::Step, WeightFunction::Linear, WeightFunction::Smooth}) {
      Scene s = depthScene(data, mode, ClipCombine::Union, 1, 2);
      s.shading.weight = wf;
      expectDepthExact(std::string("impregnation ") + (mode == ClipMode::Cut ? "cut" : "probe") + ", weight " +
                           std::to_string(int(wf)),
                       s, data, off);
    }
  // Thin and thick layers (a fraction of a step; most of the ray), steps of 1 mm, two meshes,
  // the near plane inside one, orthographic (rays parallel: grazing faces at the silhouette).
  for (double thickness : {0.2, 1.0, 25.0}) {
    Scene s = depthScene(data, ClipMode::Cut, ClipCombine::Union, 2, 2);
    s.shading.layerThicknessMm = thickness;
    s.render.stepMm = 1.0;
    expectDepthExact("impregnation, two meshes, thickness " + std::to_string(thickness), s, data, off);
  }
  Scene nearInside = depthScene(data, ClipMode::Probe, ClipCombine::Union, 1, 2);
  nearInside.camera.distance = 0.45 * data.grid.diagonal();
  nearInside.camera.nearMm = 0.25 * data.grid.diagonal();
  expectDepthExact("impregnation probe, the near plane inside the mesh", nearInside, data, off);
  Scene ortho = depthScene(data, ClipMode::Cut, ClipCombine::Intersection, 2, 2);
  ortho.camera.projection = Projection::Orthographic;
  ortho.camera.orthoHeight = 1.1 * data.grid.diagonal();
  expectDepthExact("impregnation, orthographic, intersection of two", ortho, data, off);
  // The layer is there: without the impregnation model the image differs.
  Scene s = depthScene(data, ClipMode::Cut, ClipCombine::Union, 1, 2);
  Scene none = s;
  none.shading.clipSurface = ClipSurfaceModel::None;
  RayRenderer gl;
  const ClipResources clip = resolveClipResources(s, data);
  EXPECT_GT(test::maxRgbDifference(gl.render(s, data, clip), gl.render(none, data, clip)), 0.01);
}

// A ray-depth probe is cast only over its meshes' footprint (inside the volume's): small and
// off-centre meshes, one reaching out of the volume, posed (rotated, scaled), two meshes far
// apart (union and intersection), the eye inside a mesh, lit with the surface model.
TEST(GlRayPixelCost, DepthProbeFootprintLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = solidBox();
  const glm::dvec3 c = data.grid.centre();
  struct Case {
    const char* name;
    std::vector<ClipObject> objects;
    ClipCombine combine;
    void (*apply)(Scene&, const VolumeData&);
  };
  auto sphere = [](glm::dvec3 centre, double r) {
    ClipObject o;
    o.shape = ClipShape::sphere(centre, r);
    return o;
  };
  ClipObject posed;
  posed.shape = ClipShape::box(glm::dvec3(0.0), glm::dvec3(4.0, 2.0, 3.0));
  posed.transform = glm::translate(glm::dmat4(1.0), c + glm::dvec3(6.0, -4.0, 2.0)) *
                    glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1.0, 2.0, 0.5))) *
                    glm::scale(glm::dmat4(1.0), glm::dvec3(1.4));
  ClipObject aligned;  // its bounding box is itself: the footprint is tight at its corners
  aligned.shape = ClipShape::box(c + glm::dvec3(-4.0, 3.0, 2.0), glm::dvec3(7.0, 5.0, 4.0));
  const Case cases[] = {
      {"an axis-aligned box", {aligned}, ClipCombine::Union, nullptr},
      {"a small sphere off centre", {sphere(c + glm::dvec3(8.0, 5.0, -4.0), 6.0)}, ClipCombine::Union, nullptr},
      {"a sphere reaching out of the volume",
       {sphere(c + glm::dvec3(-18.0, 0.0, 12.0), 12.0)},
       ClipCombine::Union,
       nullptr},
      {"a posed box", {posed}, ClipCombine::Union, nullptr},
      {"two spheres far apart, union",
       {sphere(c + glm::dvec3(-12.0, -10.0, -5.0), 5.0), sphere(c + glm::dvec3(12.0, 10.0, 6.0), 4.0)},
       ClipCombine::Union,
       nullptr},
      {"two overlapping spheres, intersection",
       {sphere(c + glm::dvec3(-3.0, 0.0, 0.0), 7.0), sphere(c + glm::dvec3(3.0, 2.0, 0.0), 7.0)},
       ClipCombine::Intersection,
       nullptr},
      {"the eye inside the sphere",
       {sphere(c, 14.0)},
       ClipCombine::Union,
       [](Scene& s, const VolumeData&) {
         s.camera.distance = 4.0;
         s.camera.nearMm = 1.0;
       }},
      {"lit, surface model, orthographic",
       {sphere(c + glm::dvec3(5.0, -3.0, 2.0), 8.0)},
       ClipCombine::Union,
       [](Scene& s, const VolumeData&) {
         s.camera.projection = Projection::Orthographic;
         s.shading.enabled = true;
         s.shading.lights = {Light{}};
         s.shading.clipSurface = ClipSurfaceModel::Surface;
       }},
  };
  for (const Case& k : cases) {
    Scene s = boxScene(data, Projection::Perspective);
    s.clip.technique = ClipTechnique::RayDepth;
    s.clip.mode = ClipMode::Probe;
    s.clip.combine = k.combine;
    s.clip.objects = k.objects;
    if (k.apply) k.apply(s, data);
    const ImageRGBA img = expectFootprintExact(k.name, s, data);
    long shown = 0, background = 0;
    countPixels(img, s.render.background, shown, background);
    std::printf("[ measure  ] %s: %ld pixels show the probe, %ld the background\n", k.name, shown, background);
    EXPECT_GT(shown, 0) << k.name;
  }
}

// One half-space is cast only over the visible side's part of the volume (the box cut by the
// plane): cut and probe, oblique and posed planes, a plane missing the volume (all or nothing
// visible), orthographic, the eye inside the volume, lit with the surface model.
TEST(GlRayPixelCost, HalfSpaceFootprintLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = solidBox();
  const glm::dvec3 c = data.grid.centre();
  struct Case {
    const char* name;
    glm::dvec3 point, normal;
    ClipMode mode;
    void (*apply)(Scene&, const VolumeData&);
  };
  const Case cases[] = {
      {"cut through the centre", c, {1.0, 0.0, 0.0}, ClipMode::Cut, nullptr},
      {"probe through the centre", c, {1.0, 0.0, 0.0}, ClipMode::Probe, nullptr},
      {"oblique cut off centre", c + glm::dvec3(5.0, -3.0, 2.0), {0.6, -0.5, 0.62}, ClipMode::Cut, nullptr},
      {"oblique probe, a corner left", c + glm::dvec3(14.0, 16.0, 15.0), {0.5, 0.6, 0.62}, ClipMode::Probe, nullptr},
      {"a plane beyond the volume, cut (nothing left)",
       c + glm::dvec3(0.0, 0.0, -60.0),
       {0.0, 0.0, -1.0},
       ClipMode::Cut,
       nullptr},
      {"a plane beyond the volume, probe (everything left)",
       c + glm::dvec3(0.0, 0.0, -60.0),
       {0.0, 0.0, -1.0},
       ClipMode::Probe,
       nullptr},
      {"posed cut (rotated and moved by the object's transform)",
       glm::dvec3(0.0),
       {0.0, 0.0, 1.0},
       ClipMode::Cut,
       [](Scene& s, const VolumeData& d) {
         s.clip.objects.front().transform =
             glm::translate(glm::dmat4(1.0), d.grid.centre() + glm::dvec3(3.0, 0.0, 0.0)) *
             glm::rotate(glm::dmat4(1.0), 1.1, glm::normalize(glm::dvec3(1.0, 1.0, 0.2)));
       }},
      {"orthographic cut",
       c + glm::dvec3(-4.0, 2.0, 0.0),
       {-0.7, 0.2, 0.3},
       ClipMode::Cut,
       [](Scene& s, const VolumeData&) { s.camera.projection = Projection::Orthographic; }},
      {"the eye inside the volume",
       c + glm::dvec3(2.0, 0.0, 0.0),
       {0.3, 0.9, 0.1},
       ClipMode::Cut,
       [](Scene& s, const VolumeData&) {
         s.camera.distance = 4.0;
         s.camera.nearMm = 1.0;
       }},
      {"lit, surface model",
       c + glm::dvec3(1.0, 1.0, 1.0),
       {0.2, -0.9, 0.4},
       ClipMode::Cut,
       [](Scene& s, const VolumeData&) {
         s.shading.enabled = true;
         s.shading.lights = {Light{}};
         s.shading.clipSurface = ClipSurfaceModel::Surface;
       }},
  };
  for (const Case& k : cases) {
    Scene s = boxScene(data, Projection::Perspective);
    s.clip.technique = ClipTechnique::Analytic;
    s.clip.mode = k.mode;
    ClipObject o;
    o.shape = ClipShape::halfSpace(k.point, glm::normalize(k.normal));
    s.clip.objects = {o};
    if (k.apply) k.apply(s, data);
    const ImageRGBA img = expectFootprintExact(k.name, s, data);
    long shown = 0, background = 0;
    countPixels(img, s.render.background, shown, background);
    std::printf("[ measure  ] %s: %ld pixels show the volume, %ld the background\n", k.name, shown, background);
  }
}

}  // namespace
}  // namespace incise
