// Issue 13: the slice renderer's speed levers (SliceLevers) change no pixel. Each lever
// alone, all of them and the session-4 set are compared value for value with the renderer
// without levers, on scenes that exercise them: air around a body (occupied tiles), an
// exploded view (the removed part's tiles), one sweep per depth pair (the surface and skin
// models: the pairs' tiles), several pairs per pixel, and the reuse of the peeled layers
// and pairs across frames where the camera, the pose, the mode or the image size changes.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "render/slice/slice_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

class SliceSpeed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = test::makeTestContext(); }
  static void TearDownTestSuite() { ctx_.reset(); }
  void SetUp() override {
    data_ = test::phantomData("segmentation", 48);
    scene_ = test::phantomScene(data_, "ct-soft-tissue", Projection::Perspective, 0.5, 64);
  }
  void clipWith(ClipTechnique t, ClipMode mode, const ClipShape& shape) { test::clipWith(scene_, t, mode, shape); }
  void light(ClipSurfaceModel model) { test::litWithClipSurface(scene_, model); }
  // Every lever alone, all, and the session-4 set, against no lever: the same float values.
  void expectEveryLeverExact(const std::string& name) {
    const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 96);
    SliceRenderer none;
    none.setLevers(SliceLevers::none());
    const ImageRGBA ref = none.render(scene_, data_, geo);
    std::printf("%-44s %zu values unlike the first pixel's\n", name.c_str(), test::valuesUnlikeTheFirstPixel(ref));
    EXPECT_GT(test::valuesUnlikeTheFirstPixel(ref), 90u) << name << ": the scene shows nothing";
    std::vector<std::pair<std::string, SliceLevers>> sets = {{"all", SliceLevers{}},
                                                             {"session 4", SliceLevers::session4()}};
    auto only = [&](const char* lever, bool SliceLevers::*field, bool tiles) {
      SliceLevers l = SliceLevers::none();
      l.*field = true;
      if (tiles) l.scissors = l.tiles = true;
      sets.emplace_back(lever, l);
    };
    only("scissors (bands)", &SliceLevers::scissors, false);
    only("empty space", &SliceLevers::emptySpace, false);
    only("one sweep", &SliceLevers::oneSweep, false);
    only("reuse clip data", &SliceLevers::reuseClipData, false);
    only("tiles", &SliceLevers::tiles, true);
    only("clip tiles", &SliceLevers::clipTiles, true);
    SliceLevers occupiedTiles = SliceLevers::none();
    occupiedTiles.scissors = occupiedTiles.tiles = occupiedTiles.emptySpace = true;
    sets.emplace_back("tiles of occupied bricks", occupiedTiles);
    for (const auto& [lever, levers] : sets) {
      SliceRenderer r;
      r.setLevers(levers);
      RenderReport rep;
      r.render(scene_, data_, geo);  // a second frame: the reused clip data
      const ImageRGBA img = r.render(scene_, data_, geo, &rep);
      const size_t n = test::differingValues(img, ref);
      std::printf("%-44s %-26s %zu values differ (%.1f ms)\n", name.c_str(), lever.c_str(), n, rep.frameMs);
      EXPECT_EQ(n, 0u) << name << ", " << lever;
    }
  }
  static std::unique_ptr<gl::GlContext> ctx_;
  VolumeData data_;
  Scene scene_;
};
std::unique_ptr<gl::GlContext> SliceSpeed::ctx_;

// Cut: opens the body near the corner the camera sees; probe: keeps the middle of it.
const ClipShape kSphere = ClipShape::sphere(glm::dvec3(6, -6, 6), 12.0);
const ClipShape kProbeSphere = ClipShape::sphere(glm::dvec3(0), 16.0);

TEST_F(SliceSpeed, EveryLeverChangesNoPixelUnclipped) {
  expectEveryLeverExact("unclipped, perspective");
  scene_.camera.projection = Projection::Orthographic;
  expectEveryLeverExact("unclipped, orthographic");
  light(ClipSurfaceModel::None);
  expectEveryLeverExact("lit, orthographic");
}

TEST_F(SliceSpeed, EveryLeverChangesNoPixelWithMultipass) {
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    const std::string m = mode == ClipMode::Cut ? "cut" : "probe";
    clipWith(ClipTechnique::Multipass, mode, mode == ClipMode::Cut ? kSphere : kProbeSphere);
    expectEveryLeverExact("sphere " + m + ", multipass");
    light(ClipSurfaceModel::Surface);  // one sweep per pair, each with its pairs' tiles
    expectEveryLeverExact("lit sphere " + m + ", multipass, surface model");
    light(ClipSurfaceModel::Skin);
    expectEveryLeverExact("lit sphere " + m + ", multipass, skin model");
    scene_.shading = Shading{};
  }
  // Several pairs per pixel: the concave torus edge-on, through the fig9 cube.
  data_ = test::phantomData("fig9", 48);
  scene_ = test::phantomScene(data_, "fig9", Projection::Perspective, 0.5, 64);
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 0.0, 0.0);
  clipWith(ClipTechnique::Multipass, ClipMode::Probe, ClipShape::torus(glm::dvec3(0), 14.0, 5.0));
  expectEveryLeverExact("torus edge-on probe, multipass");
  light(ClipSurfaceModel::Surface);
  expectEveryLeverExact("lit torus edge-on probe, surface model");
  light(ClipSurfaceModel::Impregnation);
  clipWith(ClipTechnique::Multipass, ClipMode::Cut, ClipShape::torus(glm::dvec3(0), 14.0, 5.0));
  expectEveryLeverExact("lit torus edge-on cut, impregnation");
}

TEST_F(SliceSpeed, EveryLeverChangesNoPixelWithTheOtherTechniques) {
  // The convex techniques' tiles come from their face depths (two-pass: one set per sweep).
  clipWith(ClipTechnique::TwoPass, ClipMode::Cut, kSphere);
  expectEveryLeverExact("sphere cut, two-pass");
  light(ClipSurfaceModel::Surface);
  expectEveryLeverExact("lit sphere cut, two-pass, surface model");
  scene_.shading = Shading{};
  clipWith(ClipTechnique::SingleBoundary, ClipMode::Probe, kProbeSphere);
  expectEveryLeverExact("sphere probe, single boundary");
  clipWith(ClipTechnique::SingleBoundary, ClipMode::Cut, kSphere);
  expectEveryLeverExact("sphere cut, single boundary");
  clipWith(ClipTechnique::DepthShift, ClipMode::Probe, kProbeSphere);
  expectEveryLeverExact("sphere probe, depth shift");
  light(ClipSurfaceModel::Surface);
  expectEveryLeverExact("lit sphere probe, depth shift, surface model");
  scene_.shading = Shading{};
  clipWith(ClipTechnique::InverseZ, ClipMode::Cut, kSphere);
  expectEveryLeverExact("sphere cut, 1/z");
  clipWith(ClipTechnique::ShadowTest, ClipMode::Cut, kSphere);
  expectEveryLeverExact("sphere cut, shadow test");
  clipWith(ClipTechnique::ShadowTest, ClipMode::Probe, kProbeSphere);
  expectEveryLeverExact("sphere probe, shadow test");
  clipWith(ClipTechnique::VoxelBinary, ClipMode::Cut, kSphere);
  expectEveryLeverExact("sphere cut, voxel binary");
  // The exploded view: the removed part is drawn displaced, from its own bricks.
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
  scene_.clip.explodeOffsetMm = glm::dvec3(0.0, 0.0, 14.0);
  expectEveryLeverExact("exploded sphere cut, voxel distance");
}

// The peeled layers and pairs are reused only while what they depend on holds: after a
// change of camera, pose, mode or image size the reused renderer draws what a fresh one does.
TEST_F(SliceSpeed, ReusedClipDataFollowsEveryChange) {
  clipWith(ClipTechnique::Multipass, ClipMode::Cut, kSphere);
  GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 96);
  SliceRenderer reused;  // every lever on
  reused.render(scene_, data_, geo);
  auto expectFresh = [&](const std::string& what) {
    SliceRenderer fresh;
    fresh.setLevers(SliceLevers::none());
    const ImageRGBA a = reused.render(scene_, data_, geo), b = fresh.render(scene_, data_, geo);
    EXPECT_EQ(test::differingValues(a, b), 0u) << what;
    return a;
  };
  const ImageRGBA before = expectFresh("the same frame again");
  scene_.tf.window *= 0.7;  // the layers still hold
  expectFresh("another window");
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 60.0, 10.0);
  const ImageRGBA moved = expectFresh("another camera");
  EXPECT_GT(test::differingValues(moved, before), 100u) << "the camera move changed nothing";
  geo.poses[0] = glm::translate(glm::dmat4(1.0), glm::dvec3(4.0, 0.0, 0.0)) * geo.poses[0];
  const ImageRGBA posed = expectFresh("another pose, the same geometry id");
  EXPECT_GT(test::differingValues(posed, moved), 10u) << "the pose change changed nothing";
  scene_.clip.mode = ClipMode::Probe;
  expectFresh("probe instead of cut");
  light(ClipSurfaceModel::Surface);
  expectFresh("the surface model (normals peeled)");
  scene_.render.width = 48;
  expectFresh("another image size");
}

}  // namespace
}  // namespace incise
