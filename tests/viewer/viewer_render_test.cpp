// What the viewer needs of the GL ray caster (OSMesa, no window): a full-quality frame cast
// in bands between input polls is the one-call image bit for bit, a new frame abandons an
// unfinished one, and shader variants are compiled ahead by prepare().
#include <gtest/gtest.h>

#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "render/clip/clip_resources.h"
#include "render/common/depth_layers.h"
#include "render/common/gpu_mesh.h"
#include "render/ray/ray_renderer.h"
#include "tests/support/gl_test_env.h"

namespace incise {
namespace {

// The segmentation phantom, the liver cut by ray-depth clipping (peeled meshes), lit with
// the skin model: every part a band must bind again.
Scene liverCut(const VolumeData& data) {
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
  s.render.height = 48;
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.clipSurface = ClipSurfaceModel::Skin;
  ClipObject o;
  o.labels = {2};
  s.clip.objects = {o};
  s.clip.technique = ClipTechnique::RayDepth;
  s.clip.mode = ClipMode::Cut;
  return s;
}

TEST(ViewerRender, BandsGiveTheOneCallImageBitForBit) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 48);
  const Scene s = liverCut(data);
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer r;
  RenderReport whole;
  const ImageRGBA one = r.render(s, data, clip, &whole);
  ASSERT_GT(whole.peelLayers, 0);

  r.beginFrame(s, data, clip);
  EXPECT_TRUE(r.frameInProgress());
  ImageRGBA stitched;
  stitched.width = one.width;
  stitched.height = one.height;
  stitched.rgba.assign(one.rgba.size(), -1.0f);
  // Uneven bands, the last one past the image's bottom (clamped).
  const int rows[] = {7, 1, 20, 13, 30};
  int row = 0;
  for (int n : rows) {
    const ImageRGBA band = r.castTile(0, row, one.width, n);
    const int expected = std::min(n, one.height - row);
    ASSERT_EQ(band.width, one.width);
    ASSERT_EQ(band.height, expected);
    std::copy(band.rgba.begin(), band.rgba.end(), stitched.rgba.begin() + ptrdiff_t(row) * one.width * 4);
    row += expected;
  }
  ASSERT_EQ(row, one.height);
  RenderReport banded;
  r.endFrame(&banded);
  EXPECT_FALSE(r.frameInProgress());
  EXPECT_EQ(stitched.rgba, one.rgba);
  EXPECT_EQ(banded.peelLayers, whole.peelLayers);
  EXPECT_EQ(banded.variant, whole.variant);

  // A rectangle inside the image: the same pixels as the whole image there.
  r.beginFrame(s, data, clip);
  const ImageRGBA tile = r.castTile(10, 5, 20, 9);
  ASSERT_EQ(tile.width, 20);
  ASSERT_EQ(tile.height, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 20; ++x)
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(tile.rgba[(size_t(y) * 20 + x) * 4 + c], one.rgba[(size_t(y + 5) * one.width + x + 10) * 4 + c])
            << x << "," << y;
  // Outside the image: empty.
  EXPECT_EQ(r.castTile(0, one.height, one.width, 4).height, 0);
}

TEST(ViewerRender, ANewFrameAbandonsTheUnfinishedOne) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 48);
  Scene s = liverCut(data);
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer r;
  EXPECT_THROW(r.castTile(0, 0, 4, 4), std::logic_error);
  r.beginFrame(s, data, clip);
  r.castTile(0, 0, s.render.width, 10);
  // The user moved the clip object: the frame is begun again with the new pose.
  Scene moved = s;
  moved.clip.objects[0].transform = glm::translate(glm::dmat4(1.0), glm::dvec3(6.0, 0.0, 0.0));
  ClipResources movedClip = clip;
  movedClip.gl.poses[0] = moved.clip.objects[0].transform;
  r.beginFrame(moved, data, movedClip);
  const ImageRGBA banded = r.castTile(0, 0, s.render.width, s.render.height);
  r.endFrame();
  RayRenderer fresh;
  EXPECT_EQ(banded.rgba, fresh.render(moved, data, movedClip).rgba);
  EXPECT_NE(banded.rgba, fresh.render(s, data, clip).rgba);  // the move shows
  try {
    r.endFrame();
    FAIL() << "endFrame without a frame";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "RayRenderer::endFrame: no frame begun (beginFrame)");
  }
}

TEST(ViewerRender, PrepareCompilesTheVariantsAheadOnce) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 48);
  const Scene s = liverCut(data);
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer r;
  Scene unlit = s, surface = s, voxel = s;
  unlit.shading.enabled = false;
  unlit.shading.clipSurface = ClipSurfaceModel::None;
  surface.shading.clipSurface = ClipSurfaceModel::Surface;
  voxel.clip.technique = ClipTechnique::VoxelDistance;  // no clip volume in `clip`: linked only
  EXPECT_FALSE(r.prepared(unlit, data));
  EXPECT_EQ(r.prepare({s, unlit, surface, voxel, unlit}, data, clip), 4);
  EXPECT_EQ(r.cachedPrograms(), 4);
  EXPECT_TRUE(r.prepared(s, data));
  EXPECT_TRUE(r.prepared(unlit, data));
  EXPECT_TRUE(r.prepared(surface, data));
  EXPECT_FALSE(r.prepared(voxel, data));  // not drawn yet
  EXPECT_EQ(r.prepare({s, unlit, surface}, data, clip), 0);
  // Switching to a prepared variant builds nothing new, and draws what a fresh renderer draws.
  RenderReport rep;
  const ImageRGBA img = r.render(surface, data, clip, &rep);
  EXPECT_EQ(r.cachedPrograms(), 4);
  RayRenderer fresh;
  EXPECT_EQ(img.rgba, fresh.render(surface, data, clip).rgba);
}

// The depth layers are reused while what they depend on stays (meshes, poses, camera, size,
// layer cap): a window / level drag, another transfer function, shading, clip-surface model
// or highlight casts without a peel, and gives the image a renderer without the cache (a
// fresh one, which peels) gives, bit for bit. A pose, camera or size change peels again.
TEST(ViewerRender, ThePeelIsReusedUnlessTheClipGeometryOrViewChanged) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 48);
  const Scene s = liverCut(data);
  ClipResources clip = resolveClipResources(s, data);
  RayRenderer r;
  long builds = DepthLayers::totalBuilds();
  r.render(s, data, clip);
  EXPECT_GT(DepthLayers::totalBuilds(), builds);
  auto expectReused = [&](const Scene& changed, const char* what) {
    const long before = DepthLayers::totalBuilds();
    RenderReport rep;
    const ImageRGBA cached = r.render(changed, data, clip, &rep);
    EXPECT_EQ(DepthLayers::totalBuilds(), before) << what << ": peeled again";
    EXPECT_GT(rep.peelLayers, 0) << what;
    RayRenderer fresh;
    RenderReport freshRep;
    const long freshBefore = DepthLayers::totalBuilds();
    const ImageRGBA uncached = fresh.render(changed, data, clip, &freshRep);
    EXPECT_GT(DepthLayers::totalBuilds(), freshBefore) << what;
    EXPECT_EQ(cached.rgba, uncached.rgba) << what;
    EXPECT_EQ(rep.peelLayers, freshRep.peelLayers) << what;
  };
  Scene wl = s;  // what a right drag does (app/viewer/viewer_app.cpp)
  for (int frame = 1; frame <= 3; ++frame) {
    wl.tf.window *= 1.05;
    wl.tf.level += 0.01 * wl.tf.window;
    expectReused(wl, "window / level");
  }
  Scene tf = s;
  tf.tf = TransferFunction::preset("ct-bone");
  expectReused(tf, "transfer function preset");
  Scene impregnation = s;
  impregnation.shading.clipSurface = ClipSurfaceModel::Impregnation;
  expectReused(impregnation, "clip-surface model");
  Scene unlit = s;
  unlit.shading.enabled = false;
  unlit.shading.clipSurface = ClipSurfaceModel::None;
  expectReused(unlit, "light off (the layers without normals would do)");
  Scene highlight = s;
  SegmentStyle st;
  st.label = 3;
  st.colour = glm::dvec3(1.0, 0.9, 0.3);
  highlight.segments = {st};
  expectReused(highlight, "highlight");

  // What the layers depend on: each change peels once, the next frame reuses it.
  auto expectPeel = [&](const Scene& changed, const char* what) {
    const long before = DepthLayers::totalBuilds();
    RenderReport rep;
    const ImageRGBA img = r.render(changed, data, clip, &rep);
    EXPECT_EQ(DepthLayers::totalBuilds(), before + 1) << what;
    RayRenderer fresh;
    EXPECT_EQ(img.rgba, fresh.render(changed, data, clip).rgba) << what;
    const long after = DepthLayers::totalBuilds();
    r.render(changed, data, clip);
    EXPECT_EQ(DepthLayers::totalBuilds(), after) << what << ": not reused after the change";
  };
  Scene moved = s;
  moved.clip.objects[0].transform = glm::translate(glm::dmat4(1.0), glm::dvec3(4.0, 0.0, 0.0));
  clip.gl.poses[0] = moved.clip.objects[0].transform;
  expectPeel(moved, "pose");
  Scene orbit = moved;
  orbit.camera.azimuthDeg += 10.0;
  expectPeel(orbit, "camera");
  Scene larger = orbit;
  larger.render.width = 40;
  expectPeel(larger, "image size");
  // The layers of the size before are kept too (the viewer's preview and full-quality sizes).
  expectReused(orbit, "the size before");
  expectReused(larger, "and back");
  Scene cap = larger;
  cap.clip.maxPeelLayers = 3;
  expectPeel(cap, "layer cap");
}

// Two spheres, one beside the other, then one behind the other: the layer count rises from 2
// to 4 between two builds of the same DepthLayers. The layers issued without waiting (the
// last count plus one) are followed by the rest: none is lost, every layer is the one a
// fresh build peels; when the count falls again, the layers past it are cleared.
TEST(ViewerRender, DepthLayersLoseNoLayerWhenTheCountRises) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 48);
  Scene s = test::phantomScene(data, "ct-soft-tissue", Projection::Perspective, 1.0, 48);
  const double radius = 0.12 * data.grid.diagonal();
  ClipObject o;
  o.shape = ClipShape::sphere(glm::dvec3(0.0), radius);
  s.clip.objects = {o, o};
  s.clip.technique = ClipTechnique::RayDepth;
  const ClipResources res = resolveClipResources(s, data);
  ASSERT_EQ(res.gl.meshes.size(), 2u);
  const GpuMesh a(res.gl.meshes[0]), b(res.gl.meshes[1]);
  const Camera::Frame f = s.camera.frame();
  const glm::dvec3 c = data.grid.centre();
  const glm::dmat4 atCentre = glm::translate(glm::dmat4(1.0), c);
  const glm::dmat4 beside = glm::translate(glm::dmat4(1.0), c + 3.0 * radius * f.right);
  const glm::dmat4 behind = glm::translate(glm::dmat4(1.0), c + 3.0 * radius * f.forward);
  const int size = 48, cap = 8;
  DepthLayers::setSinglePass(false);  // the peel's speculative batch (the single-pass build: gl_depth_layers_test)
  DepthLayers layers;
  auto expectAsFresh = [&](const glm::dmat4& second, int count, const char* what) {
    DepthLayers fresh;
    fresh.build({{&a, atCentre}, {&b, second}}, s.camera, size, size, cap);
    EXPECT_EQ(fresh.layerCount(), count) << what;
    EXPECT_EQ(layers.layerCount(), count) << what;
    for (int i = 0; i < cap; ++i) EXPECT_TRUE(layers.readLayer(i) == fresh.readLayer(i)) << what << ", layer " << i;
  };
  layers.build({{&a, atCentre}, {&b, beside}}, s.camera, size, size, cap);
  EXPECT_EQ(layers.speculativeLayers(), 1);  // nothing known yet: one layer, then one by one
  expectAsFresh(beside, 2, "beside");
  layers.build({{&a, atCentre}, {&b, behind}}, s.camera, size, size, cap);
  EXPECT_EQ(layers.speculativeLayers(), 3);  // 2 + 1 issued unwaited, the fourth after them
  expectAsFresh(behind, 4, "behind (rising)");
  layers.build({{&a, atCentre}, {&b, beside}}, s.camera, size, size, cap);
  EXPECT_EQ(layers.speculativeLayers(), 5);  // 4 + 1: three were empty
  expectAsFresh(beside, 2, "beside again (falling)");
  DepthLayers::setSinglePass(true);

  // Through the ray caster: the same frames give a fresh renderer's image.
  RayRenderer r;
  ClipResources moving = res;
  for (const glm::dmat4& pose : {beside, behind, beside}) {
    moving.gl.poses = {atCentre, pose};
    RenderReport rep;
    const ImageRGBA img = r.render(s, data, moving, &rep);
    RayRenderer fresh;
    RenderReport freshRep;
    EXPECT_EQ(img.rgba, fresh.render(s, data, moving, &freshRep).rgba);
    EXPECT_EQ(rep.peelLayers, freshRep.peelLayers);
  }
}

}  // namespace
}  // namespace incise
