// Bricking (issue 13): a volume beyond the 3D texture limit is uploaded in bricks and drawn
// brick by brick (render/common/bricks.h, shaders/ray/bricks.glsl). The limit is forced down
// (RayRenderer::setMax3DTextureSize) so that the 64^3 segmentation phantom becomes 3^3 bricks
// (limit 32: cores 28, 28, 8) and 4^3 uneven ones (limit 24: cores 20, 20, 20, 4); each scene
// is compared with the same scene unbricked (float rounding: the same steps at the same t,
// samples read from textures holding the same values) and, for some, with the CPU reference
// within the unbricked tests' bounds. A volume beyond llvmpipe's real limit is drawn too, and
// the slice renderer refuses it with a message naming the size and the limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "render/clip/clip_resources.h"
#include "render/common/bricks.h"
#include "render/gl/gl_functions.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "render/reference/same_representation.h"
#include "render/slice/slice_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

// Bricked against unbricked: float rounding (texture coordinates computed per brick, the
// accumulated colour carried through an RGBA32F image between draws). Measured on llvmpipe
// (Mesa 22.3) over the scenes below: printed per scene.
constexpr double kBrickRmse = 1e-5;
constexpr double kBrickMax = 2e-3;

TEST(Bricks, LayoutOwnsEveryVoxelOnceAndFitsTheLimit) {
  for (const int limit : {32, 24, 7}) {
    const glm::ivec3 dims(64, 50, 9);
    const BrickLayout l = BrickLayout::make(dims, limit);
    EXPECT_TRUE(l.bricked()) << limit;
    std::vector<int> owners(size_t(dims.x) * dims.y * dims.z, 0);
    for (const Brick& b : l.bricks) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(b.size[k], limit) << "limit " << limit;
        // The margin the samples of the core read (two voxels, clamped to the volume).
        EXPECT_EQ(b.origin[k], std::max(0, b.coreLo[k] - (l.count[k] > 1 ? kBrickMargin : 0)));
        EXPECT_EQ(b.origin[k] + b.size[k], std::min(dims[k], b.coreHi[k] + (l.count[k] > 1 ? kBrickMargin : 0)));
      }
      for (int z = b.coreLo.z; z < b.coreHi.z; ++z)
        for (int y = b.coreLo.y; y < b.coreHi.y; ++y)
          for (int x = b.coreLo.x; x < b.coreHi.x; ++x) {
            ++owners[(size_t(z) * dims.y + y) * dims.x + x];
            EXPECT_EQ(l.owner(glm::dvec3(x + 0.5, y + 0.5, z + 0.5)), b.index);
          }
    }
    EXPECT_EQ(*std::min_element(owners.begin(), owners.end()), 1);
    EXPECT_EQ(*std::max_element(owners.begin(), owners.end()), 1);
  }
  const BrickLayout l32 = BrickLayout::make({64, 64, 64}, 32);
  EXPECT_EQ(l32.count, glm::ivec3(3));
  EXPECT_EQ(l32.core, glm::ivec3(28));
  EXPECT_EQ(l32.bricks.back().size, glm::ivec3(10));  // core 8 + margin 2
  EXPECT_FALSE(BrickLayout::make({64, 64, 64}, 64).bricked());
  EXPECT_THROW(BrickLayout::make({64, 64, 64}, 4), std::invalid_argument);
}

// Along random rays (from eyes inside, outside and on the faces; and parallel rays) the bricks
// a ray passes through come in visibility order.
TEST(Bricks, VisibilityOrderIsFrontToBackAlongEveryRay) {
  const BrickLayout l = BrickLayout::make({64, 40, 30}, 24);  // 4 x 2 x 2, uneven
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-40.0, 100.0), dir(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const bool ortho = trial % 2 == 1;
    glm::dvec3 eye(u(rng), u(rng), u(rng));
    if (trial % 7 == 0) eye.x = 28.0;  // on a brick boundary
    const glm::dvec3 forward = glm::normalize(glm::dvec3(dir(rng), dir(rng), dir(rng)));
    const std::vector<int> order = l.visibilityOrder(eye, forward, ortho);
    std::vector<int> rank(order.size());
    for (size_t i = 0; i < order.size(); ++i) rank[size_t(order[i])] = int(i);
    for (int r = 0; r < 20; ++r) {
      const glm::dvec3 d = ortho ? forward : glm::normalize(glm::dvec3(dir(rng), dir(rng), dir(rng)));
      const glm::dvec3 o = ortho ? eye + 30.0 * glm::dvec3(dir(rng), dir(rng), dir(rng)) : eye;
      int last = -1;
      for (double t = 0.0; t < 300.0; t += 0.05) {
        const glm::dvec3 x = o + t * d;
        if (x.x < 0 || x.y < 0 || x.z < 0 || x.x >= 64 || x.y >= 40 || x.z >= 30) continue;
        const glm::ivec3 b = l.owner(x);
        const int index = (b.z * l.count.y + b.y) * l.count.x + b.x;
        ASSERT_GE(rank[size_t(index)], last) << "trial " << trial << (ortho ? " orthographic" : " perspective");
        last = rank[size_t(index)];
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10000);
}

struct SceneCase {
  const char* name;
  void (*apply)(Scene&, const VolumeData&);
  bool reference;  // also against the CPU reference (same bounds as unbricked)
};

void lit(Scene& s, bool precomputed) {
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = precomputed;
}

ClipObject sphereObject(const VolumeData& d, double r) {
  ClipObject o;
  o.shape = ClipShape::sphere(d.grid.centre() + glm::dvec3(12, -10, 8), r);
  return o;
}

const SceneCase kCases[] = {
    {"plain", [](Scene&, const VolumeData&) {}, true},
    {"plain, orthographic", [](Scene& s, const VolumeData&) { s.camera.projection = Projection::Orthographic; }, false},
    {"lit, precomputed gradients", [](Scene& s, const VolumeData&) { lit(s, true); }, true},
    {"lit on the fly, gradient opacity",
     [](Scene& s, const VolumeData&) {
       lit(s, false);
       s.shading.gradientOpacityModulation = true;
       s.shading.gradientOpacityScaleMm = 20.0;
     },
     true},
    {"tagged: a segment transfer function, a ghost, a clipped label",
     [](Scene& s, const VolumeData&) {
       SegmentStyle bone;
       bone.label = 2;
       bone.tf = TransferFunction::preset("ct-bone");
       SegmentStyle ghost;
       ghost.label = 3;
       ghost.visibility = SegmentVisibility::Ghosted;
       SegmentStyle gone;
       gone.label = 4;
       gone.visibility = SegmentVisibility::Clipped;
       s.segments = {bone, ghost, gone};
     },
     true},
    {"analytic sphere cut, lit, surface model",
     [](Scene& s, const VolumeData& d) {
       lit(s, false);
       s.shading.clipSurface = ClipSurfaceModel::Surface;
       s.clip.technique = ClipTechnique::Analytic;
       s.clip.objects = {sphereObject(d, 26.0)};
     },
     true},
    {"ray-depth sphere mesh cut, lit, impregnation",
     [](Scene& s, const VolumeData& d) {
       lit(s, true);
       s.shading.clipSurface = ClipSurfaceModel::Impregnation;
       s.clip.technique = ClipTechnique::RayDepth;
       s.clip.objects = {sphereObject(d, 26.0)};
     },
     false},
    {"voxel distance, segment probe (clip grid 3 voxels), skin",
     [](Scene& s, const VolumeData& d) {
       lit(s, false);
       s.shading.clipSurface = ClipSurfaceModel::Skin;
       s.clip.technique = ClipTechnique::VoxelDistance;
       s.clip.mode = ClipMode::Probe;
       ClipObject o;
       o.labels = {3};
       o.sdfSpacingMm = 3.0 * d.grid.spacing.x;  // 22^3: one clip texture under both limits
       s.clip.objects = {o};
     },
     false},
};

TEST(GlRayBricks, ForcedBricksMatchTheUnbrickedImage) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  // One renderer per limit for all scenes (programs are compiled once per variant).
  RayRenderer whole, bricked32, bricked24;
  bricked32.setMax3DTextureSize(32);
  bricked24.setMax3DTextureSize(24);
  for (const SceneCase& c : kCases) {
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    c.apply(s, data);
    const ClipResources clip = resolveClipResources(s, data);
    RenderReport wholeReport;
    const ImageRGBA expected = whole.render(s, data, clip, &wholeReport);
    EXPECT_EQ(whole.brickCount(), 1) << c.name;
    for (const int limit : {32, 24}) {
      RayRenderer& bricked = limit == 32 ? bricked32 : bricked24;
      RenderReport report;
      const ImageRGBA actual = bricked.render(s, data, clip, &report);
      const BrickLayout layout = BrickLayout::make(data.grid.dims, limit);
      EXPECT_EQ(bricked.brickCount(), int(layout.bricks.size())) << c.name;
      EXPECT_EQ(bricked.max3DTextureSize(), limit);
      const test::ImageError err = test::compareImages(actual, expected);
      const std::string name = std::string("gl-ray-bricks-") + std::to_string(limit) + "-" + c.name;
      const bool failed = err.hasNonFinite || err.rmse > kBrickRmse || err.maxError > kBrickMax;
      const std::string what = test::reportImages(name, actual, expected, err, failed);
      std::printf("[ measure  ] %s, limit %d (%zu bricks): bricked vs unbricked %s, max %.3g; frame %.1f ms vs %.1f\n",
                  c.name, limit, layout.bricks.size(), what.c_str(), test::maxRgbDifference(actual, expected),
                  report.frameMs, wholeReport.frameMs);
      EXPECT_FALSE(err.hasNonFinite) << c.name;
      EXPECT_EQ(report.nonFinitePixels, 0) << c.name;
      EXPECT_LE(err.rmse, kBrickRmse) << c.name << " limit " << limit << ": " << what;
      EXPECT_LE(err.maxError, kBrickMax) << c.name << " limit " << limit << ": " << what;
      EXPECT_EQ(report.intervalOverflowPixels, wholeReport.intervalOverflowPixels) << c.name;
      EXPECT_EQ(report.variant, wholeReport.variant) << c.name;
    }
    ImageRGBA black = expected;
    std::fill(black.rgba.begin(), black.rgba.end(), 0.0f);
    EXPECT_GT(test::maxRgbDifference(expected, black), 0.05) << c.name;  // something is drawn
  }
}

// The CPU reference judges the bricked image with the bounds it judges the unbricked one by
// (GlVsReference: RMSE 1e-5, max 1e-3; lit scenes, tagging: the shading tests' 5e-5, 5e-3),
// and the bricked error is the unbricked one up to float rounding.
TEST(GlRayBricks, ForcedBricksMatchTheReferenceAsTheUnbrickedImageDoes) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  for (const SceneCase& c : kCases) {
    if (!c.reference) continue;
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    c.apply(s, data);
    const ClipResources clip = resolveClipResources(s, data);
    ReferenceOptions opt;
    opt.stepMm = s.render.stepMm;
    opt.earlyTermination = s.render.earlyTermination;
    const ImageRGBA expected = ReferenceRenderer(opt).render(s, data, nullptr, clip.exact);
    RayRenderer whole, bricked;
    bricked.setMax3DTextureSize(24);
    const test::ImageError ew = test::compareImages(whole.render(s, data, clip), expected);
    const ImageRGBA actual = bricked.render(s, data, clip);
    const test::ImageError eb = test::compareImages(actual, expected);
    const bool plain = !s.shading.enabled && s.segments.empty();
    const double rmseBound = plain ? 1e-5 : 5e-5, maxBound = plain ? 1e-3 : 5e-3;
    const std::string name = std::string("gl-ray-bricks-reference-") + c.name;
    const std::string what =
        test::reportImages(name, actual, expected, eb, eb.rmse >= rmseBound || eb.maxError >= maxBound);
    std::printf("[ measure  ] %s: against the reference bricked %s; unbricked RMSE %.3g, max %.3g\n", c.name,
                what.c_str(), ew.rmse, ew.maxError);
    EXPECT_LT(eb.rmse, rmseBound) << c.name << ": " << what;
    EXPECT_LT(eb.maxError, maxBound) << c.name << ": " << what;
    EXPECT_LE(std::abs(eb.rmse - ew.rmse), kBrickRmse) << c.name;
  }
}

// The report's texture bytes are every brick's textures, margins included: volume (R32F),
// labels (R32I) and gradients (RGBA32F) on the bricks' voxels, and the one occupancy grid (the
// R32F path, setNativeTextures(false)); native textures (the default for this int16 phantom) too.
TEST(GlRayBricks, TextureMemoryCountsEveryBrick) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 32);
  lit(s, true);
  SegmentStyle bone;
  bone.label = 2;
  s.segments = {bone};
  const uint64_t occupancy = 8 * 8 * 8;  // one R8 texel per 8^3 voxels
  RayRenderer whole;
  whole.setNativeTextures(false);
  RenderReport wholeReport;
  whole.render(s, data, &wholeReport);
  EXPECT_EQ(wholeReport.textureBytes, data.grid.voxelCount() * (4 + 4 + 16) + occupancy);
  for (const int limit : {32, 24}) {
    RayRenderer bricked;
    bricked.setMax3DTextureSize(limit);
    bricked.setNativeTextures(false);
    RenderReport report;
    bricked.render(s, data, &report);
    const BrickLayout layout = BrickLayout::make(data.grid.dims, limit);
    const uint64_t voxels = layout.voxels();
    std::printf("[ measure  ] limit %d: %zu bricks hold %llu voxels for %zu (%.3fx), %llu texture bytes\n", limit,
                layout.bricks.size(), (unsigned long long)voxels, data.grid.voxelCount(),
                double(voxels) / double(data.grid.voxelCount()), (unsigned long long)report.textureBytes);
    EXPECT_GT(voxels, data.grid.voxelCount());
    EXPECT_EQ(report.textureBytes, voxels * (4 + 4 + 16) + occupancy) << limit;
    EXPECT_EQ(report.volumeFormat, "R32F");
  }
  // Native textures (R16_SNORM, R8I, RGBA16F) on bricks too.
  RayRenderer native;  // the default
  native.setMax3DTextureSize(24);
  RenderReport report;
  native.render(s, data, &report);
  EXPECT_EQ(report.textureBytes, BrickLayout::make(data.grid.dims, 24).voxels() * (2 + 1 + 8) + occupancy);
  EXPECT_EQ(report.volumeFormat, "R16_SNORM");
}

// Progressive tiles over bricks give render()'s image bit for bit; a renderer switching
// between limits re-uploads and draws the same image.
TEST(GlRayBricks, TilesAndLimitChangesGiveTheSameImage) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 48);
  lit(s, false);
  RayRenderer r;
  r.setMax3DTextureSize(24);
  const ImageRGBA full = r.render(s, data);
  const ClipResources none;
  r.beginFrame(s, data, none);
  ImageRGBA tiled = full;
  for (int y = 0; y < 48; y += 20)
    for (int x = 0; x < 48; x += 20) {
      const ImageRGBA t = r.castTile(x, y, 20, 20);
      for (int j = 0; j < t.height; ++j)
        for (int i = 0; i < t.width; ++i)
          for (int c = 0; c < 4; ++c)
            tiled.rgba[(size_t(y + j) * 48 + size_t(x + i)) * 4 + size_t(c)] =
                t.rgba[(size_t(j) * size_t(t.width) + size_t(i)) * 4 + size_t(c)];
    }
  r.endFrame();
  EXPECT_EQ(test::maxRgbDifference(tiled, full), 0.0);
  r.setMax3DTextureSize(0);  // the driver's limit: one texture again
  const ImageRGBA whole = r.render(s, data);
  EXPECT_EQ(r.brickCount(), 1);
  EXPECT_LE(test::compareImages(whole, full).rmse, kBrickRmse);
  EXPECT_EQ(gl::fn().glGetError(), GLenum(GL_NO_ERROR));
}

// The experiment INCISE_BRICK_KEEP_INTERVALS (shaders/ray/bricks.glsl): voxel clipping over
// bricks walking each ray's clip volume once, in the start draw, and keeping the intervals
// between the brick draws, gives bit for bit the image of walking it again in every brick's
// draw (the default), with the same interval-overflow count, drawn whole and in tiles.
TEST(GlRayBricks, VoxelClipIntervalsKeptBetweenTheDrawsGiveTheSameImage) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  struct Case {
    const char* name;
    ClipTechnique technique;
    ClipMode mode;
    ClipSurfaceModel model;
  };
  const Case cases[] = {
      {"voxel distance, segment probe, skin", ClipTechnique::VoxelDistance, ClipMode::Probe, ClipSurfaceModel::Skin},
      {"voxel distance, segment cut, surface", ClipTechnique::VoxelDistance, ClipMode::Cut, ClipSurfaceModel::Surface},
      {"voxel distance, segment cut, impregnation", ClipTechnique::VoxelDistance, ClipMode::Cut,
       ClipSurfaceModel::Impregnation},
      {"voxel binary, segment probe, surface", ClipTechnique::VoxelBinary, ClipMode::Probe, ClipSurfaceModel::Surface},
  };
  RayRenderer kept, walked, whole;
  kept.setMax3DTextureSize(24);
  kept.setDiagnosticDefines("#define INCISE_BRICK_KEEP_INTERVALS 1\n");
  walked.setMax3DTextureSize(24);
  for (const Case& c : cases) {
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 48);
    lit(s, false);
    s.shading.clipSurface = c.model;
    s.clip.technique = c.technique;
    s.clip.mode = c.mode;
    ClipObject o;
    o.labels = {c.mode == ClipMode::Cut ? 1 : 3};
    o.sdfSpacingMm = 3.0 * data.grid.spacing.x;
    s.clip.objects = {o};
    const ClipResources clip = resolveClipResources(s, data);
    RenderReport keptReport, walkedReport;
    const ImageRGBA a = kept.render(s, data, clip, &keptReport);
    const ImageRGBA b = walked.render(s, data, clip, &walkedReport);
    EXPECT_EQ(kept.brickCount(), 64) << c.name;
    const double diff = test::maxRgbDifference(a, b);
    const test::ImageError e = test::compareImages(a, whole.render(s, data, clip));
    std::printf("[ measure  ] %s: kept against walked per brick max difference %.3g; against unbricked RMSE %.2e\n",
                c.name, diff, e.rmse);
    EXPECT_EQ(diff, 0.0) << c.name;
    EXPECT_EQ(keptReport.intervalOverflowPixels, walkedReport.intervalOverflowPixels) << c.name;
    EXPECT_EQ(keptReport.nonFinitePixels, 0) << c.name;
    EXPECT_LE(e.rmse, kBrickRmse) << c.name;
    EXPECT_LE(e.maxError, kBrickMax) << c.name;
    kept.beginFrame(s, data, clip);
    ImageRGBA tiled = a;
    for (int y = 0; y < 48; y += 20)
      for (int x = 0; x < 48; x += 20) {
        const ImageRGBA t = kept.castTile(x, y, 20, 20);
        for (int j = 0; j < t.height; ++j)
          for (int i = 0; i < t.width; ++i)
            for (int k = 0; k < 4; ++k)
              tiled.rgba[(size_t(y + j) * 48 + size_t(x + i)) * 4 + size_t(k)] =
                  t.rgba[(size_t(j) * size_t(t.width) + size_t(i)) * 4 + size_t(k)];
      }
    kept.endFrame();
    EXPECT_EQ(test::maxRgbDifference(tiled, a), 0.0) << c.name << ", in tiles";
  }
  EXPECT_EQ(gl::fn().glGetError(), GLenum(GL_NO_ERROR));
}

// A volume longer than the driver's own GL_MAX_3D_TEXTURE_SIZE (no forced limit): the ray
// caster draws it in bricks, within the reference bounds of the unbricked renderer; the slice
// renderer refuses it, naming the size and the limit; the ray caster refuses what it does
// not draw in bricks (smooth segment boundaries), and a clip volume beyond the limit.
TEST(GlRayBricks, BeyondTheDriversLimit) {
  auto ctx = test::makeTestContext();
  GLint limit = 0;
  gl::fn().glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &limit);
  ASSERT_GT(limit, 0);
  std::printf("[ measure  ] GL_MAX_3D_TEXTURE_SIZE %d\n", limit);
  // Air with two slabs of tissue across x, one in each brick; rays run along x through both.
  VolumeData data;
  data.grid.dims = {limit + 37, 6, 5};
  data.grid.spacing = glm::dvec3(1.0);
  data.values.resize(data.grid.voxelCount());
  for (int k = 0; k < data.grid.dims.z; ++k)
    for (int j = 0; j < data.grid.dims.y; ++j)
      for (int i = 0; i < data.grid.dims.x; ++i) {
        float v = -1000.0f;
        if (i >= 500 && i < 520) v = float(40.0 + 15.0 * j);
        if (i >= limit + 10 && i < limit + 30) v = float(150.0 + 20.0 * k);
        data.values[data.grid.linearIndex(i, j, k)] = v;
      }
  Scene s;
  s.tf = TransferFunction::preset("ct-soft-tissue");
  s.render.width = 24;
  s.render.height = 24;
  s.render.stepMm = 1.0;
  for (const double azimuth : {0.0, 90.0, -90.0, 180.0}) {
    s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), azimuth, 0.0);
    if (std::abs(s.camera.frame().forward.x) > 0.99) break;
  }
  ASSERT_GT(std::abs(s.camera.frame().forward.x), 0.99);
  s.camera.projection = Projection::Orthographic;
  s.camera.orthoHeight = 9.0;
  s.cameraSet = true;
  RayRenderer gl;
  RenderReport report;
  const ImageRGBA actual = gl.render(s, data, &report);
  EXPECT_EQ(gl.brickCount(), 2);
  EXPECT_EQ(report.nonFinitePixels, 0);
  ReferenceOptions opt;
  opt.stepMm = s.render.stepMm;
  opt.earlyTermination = s.render.earlyTermination;
  const ImageRGBA expected = ReferenceRenderer(opt).render(s, data);
  const test::ImageError err = test::compareImages(actual, expected);
  const std::string what =
      test::reportImages("gl-ray-bricks-driver-limit", actual, expected, err, err.rmse >= 1e-5 || err.maxError >= 1e-3);
  std::printf("[ measure  ] %dx6x5 in %d bricks against the reference: %s\n", limit + 37, gl.brickCount(),
              what.c_str());
  // Both slabs show: without the second brick's slab the image differs.
  VolumeData front = data;
  for (int k = 0; k < data.grid.dims.z; ++k)
    for (int j = 0; j < data.grid.dims.y; ++j)
      for (int i = limit; i < data.grid.dims.x; ++i) front.values[data.grid.linearIndex(i, j, k)] = -1000.0f;
  EXPECT_GT(test::maxRgbDifference(actual, ReferenceRenderer(opt).render(s, front)), 0.01);
  EXPECT_LT(err.rmse, 1e-5) << what;
  EXPECT_LT(err.maxError, 1e-3) << what;
  ImageRGBA black = actual;
  std::fill(black.rgba.begin(), black.rgba.end(), 0.0f);
  EXPECT_GT(test::maxRgbDifference(actual, black), 0.05);  // something is drawn

  const std::string size = "volume: " + std::to_string(limit + 37) + "x6x5 voxels exceed the GL 3D texture limit of " +
                           std::to_string(limit) + " per axis (GL_MAX_3D_TEXTURE_SIZE)";
  SliceRenderer slice;
  try {
    slice.render(s, data, GlClipGeometry{});
    ADD_FAILURE() << "the slice renderer drew a volume beyond the texture limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), size +
                                         "; the slice renderer draws the volume as one 3D texture "
                                         "(render.renderer: ray draws it in bricks)");
  }
  EXPECT_EQ(gl::fn().glGetError(), GLenum(GL_NO_ERROR));
}

TEST(GlRayBricks, RefusesWhatItDoesNotDrawInBricks) {
  auto ctx = test::makeTestContext();
  VolumeData data = test::phantomData("segmentation", 64);
  data.computeSegmentDistances({2});
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 32);
  SegmentStyle bone;
  bone.label = 2;
  s.segments = {bone};
  s.smoothSegmentBoundaries = true;
  RayRenderer r;
  r.setMax3DTextureSize(32);
  const std::string size =
      "volume: 64x64x64 voxels exceed the GL 3D texture limit of 32 per axis "
      "(GL_MAX_3D_TEXTURE_SIZE)";
  try {
    r.render(s, data);
    ADD_FAILURE() << "smooth boundaries drawn in bricks";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), size +
                                         "; the ray caster draws it in bricks, but not with "
                                         "smooth_segment_boundaries (their distance textures are one "
                                         "texture each): turn smooth_segment_boundaries off");
  }
  // A clip volume on the volume's grid beyond the limit.
  Scene v = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 32);
  v.clip.technique = ClipTechnique::VoxelBinary;
  ClipObject o;
  o.labels = {3};
  v.clip.objects = {o};
  try {
    r.render(v, data);
    ADD_FAILURE() << "a clip volume beyond the limit drawn";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "clip volume: 64x64x64 voxels exceed the GL 3D texture limit of 32 per axis (GL_MAX_3D_TEXTURE_SIZE); "
              "the clip volume is one texture: give the clip objects a coarser clip grid "
              "(clip.objects[].sdf_spacing_mm)");
  }
  // ... and with a coarser clip grid it draws.
  v.clip.objects[0].sdfSpacingMm = 2.0 * data.grid.spacing.x;
  RenderReport report;
  r.render(v, data, &report);
  EXPECT_EQ(report.nonFinitePixels, 0);
  EXPECT_GT(r.brickCount(), 1);
  EXPECT_EQ(gl::fn().glGetError(), GLenum(GL_NO_ERROR));
}

}  // namespace
}  // namespace incise
