// The ray caster's speed levers (issue 13) change nothing but time and memory: empty-space
// skipping leaves every pixel as it was; native-type textures (R16_SNORM for int16 HU, R16
// for uint8) stay within the reference tolerances of the R32F path and need at most 4 bytes
// a voxel for a lit, tagged int16 CT with on-the-fly gradients; and a whole-body CT of
// 512 x 512 x 1000 int16 voxels renders lit and segment-clipped (the R32F path needed 20 B
// a voxel lit, 24 tagged, and ran out of memory). No timings are asserted (bench/ has them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "io/load.h"
#include "render/clip/clip_resources.h"
#include "render/common/bricks.h"
#include "render/common/volume_textures.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

ImageRGBA renderWith(bool skip, const Scene& scene, const VolumeData& data, RenderReport* report = nullptr) {
  RayRenderer r;
  r.setEmptySpaceSkipping(skip);
  const ClipResources clip = resolveClipResources(scene, data);
  return r.render(scene, data, clip, report);
}

// The segmentation phantom (int16 HU: air around a body) leaves most bricks empty under
// the soft-tissue transfer function; each scene mixes in a feature that reads the volume.
TEST(GlRaySpeed, EmptySpaceSkippingLeavesEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  struct Variant {
    const char* name;
    void (*apply)(Scene&, const VolumeData&);
  };
  const Variant variants[] = {
      {"plain", [](Scene&, const VolumeData&) {}},
      {"lit, on the fly",
       [](Scene& s, const VolumeData&) {
         s.shading.enabled = true;
         s.shading.lights = {Light{}};
         s.shading.precomputedGradients = false;
       }},
      {"lit, sphere cut, surface model",
       [](Scene& s, const VolumeData& d) {
         s.shading.enabled = true;
         s.shading.lights = {Light{}};
         s.shading.clipSurface = ClipSurfaceModel::Surface;
         s.clip.technique = ClipTechnique::Analytic;
         ClipObject o;
         o.shape = ClipShape::sphere(d.grid.centre() + glm::dvec3(20, -20, 10), 30.0);
         s.clip.objects = {o};
       }},
      {"tagging with a segment transfer function",
       [](Scene& s, const VolumeData&) {
         SegmentStyle st;
         st.label = 2;
         st.tf = TransferFunction::preset("ct-bone");
         SegmentStyle ghost;
         ghost.label = 3;
         ghost.visibility = SegmentVisibility::Ghosted;
         s.segments = {st, ghost};
       }},
  };
  for (const Variant& v : variants) {
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    v.apply(s, data);
    RenderReport on;
    const ImageRGBA skipped = renderWith(true, s, data, &on);
    const ImageRGBA full = renderWith(false, s, data);
    const double diff = test::maxRgbDifference(skipped, full);
    std::printf("[ measure  ] %s: max difference with / without skipping %.3g\n", v.name, diff);
    EXPECT_EQ(diff, 0.0) << v.name;
    EXPECT_EQ(on.nonFinitePixels, 0) << v.name;
  }
}

// The real int16 CT, lit with on-the-fly gradients and tagged: R16_SNORM volume, R8I labels,
// within the reference tolerance of the shading tests, at most 4 bytes a voxel.
TEST(GlRaySpeed, NativeInt16TexturesMatchTheReferenceInFourBytesAVoxel) {
  auto ctx = test::makeTestContext();
  const std::string dir = std::string(INCISE_SHARED_DATA) + "/totalsegmentator-ct-mr-examples/ct/";
  LoadOptions lo;
  lo.progress = false;
  const Volume v = loadVolume(dir + "example_ct_sm.nii.gz", lo);
  ASSERT_EQ(v.scalarType(), ScalarType::Int16);
  const VolumeData data = VolumeData::fromVolume(v, loadLabelMap(dir + "example_seg.nii.gz", lo));
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.5, 48);
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = false;
  SegmentStyle liver;
  liver.label = 5;
  liver.colour = glm::dvec3(0.8, 0.3, 0.2);
  s.segments = {liver};
  RayRenderer gl;
  // Native textures: the default for integer data (setNativeTextures(false) would be the R32F path).
  RenderReport report;
  const ImageRGBA actual = gl.render(s, data, &report);
  ReferenceOptions opt;
  opt.stepMm = s.render.stepMm;
  opt.earlyTermination = s.render.earlyTermination;
  const ImageRGBA expected = ReferenceRenderer(opt).render(s, data);
  const auto err = test::compareImages(actual, expected);
  const std::string what = test::reportImages("gl-ray-native-int16", actual, expected, err, err.rmse >= 5e-5);
  std::printf("[ measure  ] %s (volume %s, %.2f B/voxel)\n", what.c_str(), report.volumeFormat.c_str(),
              double(report.textureBytes) / double(data.grid.voxelCount()));
  EXPECT_EQ(report.volumeFormat, "R16_SNORM");
  EXPECT_LE(double(report.textureBytes), 4.0 * double(data.grid.voxelCount()));
  EXPECT_FALSE(err.hasNonFinite);
  // The shading tests' bounds for the R32F path (gl_ray_shading_test.cpp).
  EXPECT_LT(err.rmse, 5e-5) << what;
  EXPECT_LT(err.maxError, 5e-3) << what;
}

// A 512 x 512 x 1000 int16 CT (air, an elliptic body, lungs, spine, a liver segment),
// lit (on-the-fly gradients) and clipped to the liver segment (voxel-binary probe, 4 mm
// clip grid), at 48 x 48: renders without a GL error, finite, the clip changes the image,
// in <= 4 B/voxel.
TEST(GlRaySpeed, WholeBodyCtRendersLitAndSegmentClipped) {
  auto ctx = test::makeTestContext();
  Grid g;
  g.dims = glm::ivec3(512, 512, 1000);
  g.spacing = glm::dvec3(0.8, 0.8, 1.0);
  g.origin = -0.5 * glm::dvec3(g.dims - 1) * g.spacing;
  std::vector<int16_t> hu(g.voxelCount());
  LabelMap labels;
  labels.grid = g;
  labels.labels.assign(g.voxelCount(), 0);
  auto fill = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < g.dims.y; ++j)
        for (int i = 0; i < g.dims.x; ++i) {
          const glm::dvec3 q = 2.0 * glm::dvec3(i, j, k) / glm::dvec3(g.dims - 1) - 1.0;  // [-1, 1]
          const size_t li = g.linearIndex(i, j, k);
          int16_t v = -1000;
          if (q.x * q.x / 0.81 + q.y * q.y / 0.49 < 1.0) {
            v = int16_t(40 + 20 * ((i / 7 + j / 5 + k / 3) % 3));
            if (q.z > 0.0 &&
                (std::abs(q.x) - 0.4) * (std::abs(q.x) - 0.4) / 0.06 + (q.y + 0.05) * (q.y + 0.05) / 0.12 < 1.0)
              v = -800;
            if (q.x * q.x + (q.y - 0.45) * (q.y - 0.45) < 0.012) v = 700;
            const glm::dvec3 h = q - glm::dvec3(-0.35, -0.05, -0.2);
            if (glm::dot(h, h) < 0.09) {
              v = 60;
              labels.labels[li] = 3;
            }
          }
          hu[li] = v;
        }
  };
  std::thread other(fill, 0, g.dims.z / 2);
  fill(g.dims.z / 2, g.dims.z);
  other.join();
  const VolumeData data = VolumeData::fromVolume(Volume(g, std::move(hu)), std::move(labels));
  Scene s;
  s.tf = TransferFunction::preset("ct-soft-tissue");
  s.render.width = s.render.height = 48;
  s.render.stepMm = 1.0;
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 30.0, 20.0);
  s.cameraSet = true;
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = false;
  RayRenderer gl;
  RenderReport plain;
  const ImageRGBA uncut = gl.render(s, data, &plain);
  s.clip.technique = ClipTechnique::VoxelBinary;
  s.clip.mode = ClipMode::Probe;  // the liver alone (cut, it would hide behind opaque tissue)
  ClipObject liver;
  liver.labels = {3};
  liver.sdfSpacingMm = 4.0;
  s.clip.objects = {liver};
  RenderReport cut;
  const ImageRGBA image = gl.render(s, data, &cut);
  const double diff = test::maxRgbDifference(image, uncut);
  std::printf(
      "[ measure  ] 512x512x1000 int16, lit: volume %s, %.2f B/voxel, frame %.0f ms uncut, %.0f ms cut; "
      "the clip changes pixels by up to %.3f\n",
      cut.volumeFormat.c_str(), double(cut.textureBytes) / double(g.voxelCount()), plain.frameMs, cut.frameMs, diff);
  EXPECT_EQ(cut.volumeFormat, "R16_SNORM");
  EXPECT_LE(double(cut.textureBytes), 4.0 * double(g.voxelCount()));
  EXPECT_EQ(plain.nonFinitePixels, 0);
  EXPECT_EQ(cut.nonFinitePixels, 0);
  EXPECT_GT(diff, 0.05);  // the body is clipped away around the liver

  // Lit with precomputed gradients (the scene default): the gradient texture alone would take
  // 2 GiB (RGBA16F), beyond what one llvmpipe texture holds (kMaxTextureBytes), so the ray
  // caster draws the volume in bricks; the image is the on-the-fly one up to the gradient
  // scheme (central differences of voxels, interpolated, against those of interpolated samples),
  // unclipped.
  s.shading.precomputedGradients = true;
  s.clip = ClipSettings{};
  RenderReport pre;
  const ImageRGBA precomputed = gl.render(s, data, &pre);
  const auto err = test::compareImages(precomputed, uncut);
  std::printf(
      "[ measure  ] precomputed gradients: %d bricks, %.2f B/voxel, frame %.0f ms; against on the fly RMSE %.4f\n",
      gl.brickCount(), double(pre.textureBytes) / double(g.voxelCount()), pre.frameMs, err.rmse);
  EXPECT_GT(gl.brickCount(), 1);
  EXPECT_EQ(pre.nonFinitePixels, 0);
  EXPECT_FALSE(err.hasNonFinite);
  EXPECT_LT(err.rmse, 5e-3);  // measured 4e-4
}

// The byte limit of one 3D texture lowers the brick limit only where a texture would exceed it.
TEST(GlRaySpeed, BricksKeepEveryTextureWithinTheByteLimit) {
  const glm::ivec3 ct(512, 512, 1000);
  EXPECT_EQ(textureLimitForBytes(ct, 2048, 2), 2048);  // the int16 volume: 0.49 GiB, one texture
  EXPECT_EQ(textureLimitForBytes(ct, 2048, 0), 2048);  // no byte limit
  for (int bytes : {8, 16}) {
    const int limit = textureLimitForBytes(ct, 2048, bytes);
    const BrickLayout layout = BrickLayout::make(ct, limit);
    EXPECT_TRUE(layout.bricked()) << bytes;
    for (const Brick& b : layout.bricks) EXPECT_LE(uint64_t(b.voxels()) * uint64_t(bytes), kMaxTextureBytes) << bytes;
    // Not needlessly small: the next larger limit would exceed the byte limit.
    const Brick& big = BrickLayout::make(ct, limit + 1).bricks.front();
    EXPECT_GT(uint64_t(big.voxels()) * uint64_t(bytes), kMaxTextureBytes / 2) << bytes;
  }
  EXPECT_EQ(textureLimitForBytes(glm::ivec3(300, 300, 300), 256, 16), 256);  // the axis limit already bricks it
}

// The fast paths (RayRenderer::setFastPaths) against the renderer without them, scene by
// scene: the packed value + gradient texture of precomputed shading (on the R32F path,
// setNativeTextures(false) on both sides: RGBA32F, the same values; with native textures the packed
// 16-bit gradients are not the unpacked RGBA16F ones, both within the reference bounds,
// GlRayProduct.*), the per-ray light constants, one and two lights, and voxel distance clipping
// stepping by its distance field (the same probes decide every crossing): every pixel as it was.
TEST(GlRaySpeed, FastPathsLeaveEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 64);
  struct Variant {
    const char* name;
    void (*apply)(Scene&, const VolumeData&);
  };
  static void (*const litStatic)(Scene&) = [](Scene& s) {
    s.shading.enabled = true;
    s.shading.lights = {Light{}};
    s.shading.precomputedGradients = true;
  };
  const Variant variants[] = {
      {"lit, precomputed gradients", [](Scene& s, const VolumeData&) { litStatic(s); }},
      {"lit, precomputed, two lights, gradient opacity",
       [](Scene& s, const VolumeData&) {
         litStatic(s);
         Light side;
         side.headlight = false;
         side.direction = glm::normalize(glm::dvec3(1.0, -0.5, -0.3));
         side.colour = glm::dvec3(0.6, 0.5, 0.4);
         s.shading.lights.push_back(side);
         s.shading.gradientOpacityModulation = true;
         s.shading.gradientOpacityScaleMm = 20.0;
       }},
      {"lit on the fly, skin on a sphere cut",
       [](Scene& s, const VolumeData& d) {
         litStatic(s);
         s.shading.precomputedGradients = false;
         s.shading.clipSurface = ClipSurfaceModel::Skin;
         s.clip.technique = ClipTechnique::Analytic;
         ClipObject o;
         o.shape = ClipShape::sphere(d.grid.centre() + glm::dvec3(20, -20, 10), 30.0);
         s.clip.objects = {o};
       }},
      {"voxel distance, sphere cut",
       [](Scene& s, const VolumeData& d) {
         s.clip.technique = ClipTechnique::VoxelDistance;
         ClipObject o;
         o.shape = ClipShape::sphere(d.grid.centre() + glm::dvec3(10, -10, 5), 25.0);
         s.clip.objects = {o};
       }},
      {"voxel distance, segment probe, lit, impregnation",
       [](Scene& s, const VolumeData&) {
         litStatic(s);
         s.shading.clipSurface = ClipSurfaceModel::Impregnation;
         s.clip.technique = ClipTechnique::VoxelDistance;
         s.clip.mode = ClipMode::Probe;
         ClipObject o;
         o.labels = {3};
         s.clip.objects = {o};
       }},
      // Voxel-binary walks the clip voxels (issue 11); a tagged surface layer takes its style behind the surface.
      {"voxel binary, segment probe",
       [](Scene& s, const VolumeData&) {
         s.clip.technique = ClipTechnique::VoxelBinary;
         s.clip.mode = ClipMode::Probe;
         ClipObject o;
         o.labels = {2, 3};
         s.clip.objects = {o};
       }},
      {"voxel distance, segment cut, lit, surface, tagged",
       [](Scene& s, const VolumeData&) {
         litStatic(s);
         s.shading.clipSurface = ClipSurfaceModel::Surface;
         s.clip.technique = ClipTechnique::VoxelDistance;
         ClipObject o;
         o.labels = {2};
         s.clip.objects = {o};
         SegmentStyle kidney;
         kidney.label = 3;
         kidney.colour = glm::dvec3(0.2, 0.4, 0.9);
         s.segments = {kidney};
       }},
      // One convex shape: a variant without the span algebra (clip-one-shape).
      {"analytic half-space cut",
       [](Scene& s, const VolumeData& d) {
         s.clip.technique = ClipTechnique::Analytic;
         ClipObject o;
         o.shape = ClipShape::halfSpace(d.grid.centre(), glm::normalize(glm::dvec3(1.0, 0.3, 0.2)));
         s.clip.objects = {o};
       }},
      {"analytic box probe, lit, surface, tagged",
       [](Scene& s, const VolumeData& d) {
         litStatic(s);
         s.shading.clipSurface = ClipSurfaceModel::Surface;
         s.clip.technique = ClipTechnique::Analytic;
         s.clip.mode = ClipMode::Probe;
         ClipObject o;
         o.shape = ClipShape::box(d.grid.centre(), glm::dvec3(20.0, 25.0, 15.0));
         s.clip.objects = {o};
         SegmentStyle liver;
         liver.label = 2;
         liver.colour = glm::dvec3(0.9, 0.2, 0.2);
         s.segments = {liver};
       }},
  };
  for (const Variant& v : variants) {
    Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
    v.apply(s, data);
    const ClipResources clip = resolveClipResources(s, data);
    RayRenderer fast, before;
    fast.setNativeTextures(false);
    before.setNativeTextures(false);
    before.setFastPaths(false);
    RenderReport onReport, offReport;
    const ImageRGBA on = fast.render(s, data, clip, &onReport);
    const ImageRGBA off = before.render(s, data, clip, &offReport);
    const double diff = test::maxRgbDifference(on, off);
    std::printf("[ measure  ] %s: max difference with / without the fast paths %.3g\n", v.name, diff);
    EXPECT_EQ(diff, 0.0) << v.name;
    EXPECT_EQ(onReport.nonFinitePixels, 0) << v.name;
    ImageRGBA black = on;
    std::fill(black.rgba.begin(), black.rgba.end(), 0.0f);
    EXPECT_GT(test::maxRgbDifference(on, black), 0.05) << v.name;  // something is drawn
  }
}

// Packed gradients in 16-bit normalized channels (native textures: int16 HU -> RGBA16_SNORM,
// uint8-range data -> RGBA16), lit with precomputed gradients: within the reference bounds of
// the R32F path, and the texture says what it holds.
TEST(GlRaySpeed, PackedNativeGradientsMatchTheReference) {
  auto ctx = test::makeTestContext();
  for (const char* tfName : {"ct-soft-tissue", "ct-bone"}) {
    const VolumeData data = test::phantomData("segmentation", 48);
    Scene s = test::phantomScene(data, tfName, Projection::Perspective, 1.0, 48);
    s.shading.enabled = true;
    s.shading.lights = {Light{}};
    s.shading.precomputedGradients = true;
    RayRenderer gl;
    gl.setNativeTextures(true);
    RenderReport report;
    const ImageRGBA actual = gl.render(s, data, &report);
    RayRenderer r32;
    r32.setNativeTextures(false);
    r32.setFastPaths(false);
    const ImageRGBA unpacked = r32.render(s, data);  // R32F volume + RGBA32F gradients
    const auto err = test::compareImages(actual, unpacked);
    const std::string what =
        test::reportImages(std::string("gl-ray-packed-native-") + tfName, actual, unpacked, err, err.rmse >= 5e-5);
    std::printf("[ measure  ] %s (volume %s, %.2f B/voxel)\n", what.c_str(), report.volumeFormat.c_str(),
                double(report.textureBytes) / double(data.grid.voxelCount()));
    EXPECT_EQ(report.volumeFormat, "R16_SNORM");
    EXPECT_FALSE(err.hasNonFinite);
    EXPECT_LT(err.rmse, 5e-5) << what;
    EXPECT_LT(err.maxError, 5e-3) << what;
  }
}

}  // namespace
}  // namespace incise
