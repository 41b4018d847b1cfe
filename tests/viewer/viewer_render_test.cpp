// What the viewer needs of the GL ray caster (OSMesa, no window): a full-quality frame cast
// in bands between input polls is the one-call image bit for bit, a new frame abandons an
// unfinished one, and shader variants are compiled ahead by prepare().
#include <gtest/gtest.h>

#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "render/clip/clip_resources.h"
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

}  // namespace
}  // namespace incise
