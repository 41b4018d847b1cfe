// Issue 13, session 7: the slice renderer's multipass levers (SliceLevers::clipRect, pairsAtOnce,
// pairTileRanges, surfaceInSweep) change no pixel. Each lever alone (on the renderer without
// levers and on session 6's set), and all of them, are compared value for value with the renderer
// without levers, on scenes that reach their edges: several depth pairs per pixel, two clip
// surfaces between two slices (two surface layers drawn before one slice, in pair order), a
// camera inside the clip object (no rectangle: the whole window), a clip object partly outside
// the window (the rectangle clamped), more than 8 pairs (the surface model back to one sweep per
// pair), and frames that move the camera or change the shading between one renderer's frames.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "render/slice/slice_renderer.h"
#include "segmentation/clip_shapes.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

class SliceSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = test::makeTestContext(); }
  static void TearDownTestSuite() { ctx_.reset(); }
  void SetUp() override {
    data_ = test::phantomData("segmentation", 48);
    scene_ = test::phantomScene(data_, "ct-soft-tissue", Projection::Perspective, 0.5, 64);
  }
  void multipass(ClipMode mode, std::vector<ClipShape> shapes) {
    scene_.clip.technique = ClipTechnique::Multipass;
    scene_.clip.mode = mode;
    scene_.clip.objects.clear();
    for (const auto& s : shapes) {
      ClipObject o;
      o.shape = s;
      scene_.clip.objects.push_back(o);
    }
    geometry_ = proceduralClipGeometry(scene_, data_, 96);
  }
  void light(ClipSurfaceModel model) { test::litWithClipSurface(scene_, model); }
  // The session-7 levers, each alone on the renderer without levers and on session 6's set, and
  // all of them, against no lever: the same float values. Returns the all-levers renderer's stats.
  SliceFrameStats expectEveryLeverExact(const std::string& name) {
    SliceRenderer none;
    none.setLevers(SliceLevers::none());
    const ImageRGBA ref = none.render(scene_, data_, geometry_);
    std::printf("%-46s %zu values unlike the first pixel's\n", name.c_str(), test::valuesUnlikeTheFirstPixel(ref));
    EXPECT_GT(test::valuesUnlikeTheFirstPixel(ref), 90u) << name << ": the scene shows nothing";
    // The surface layers in the sweep from 2 pairs on (the product's default is 4): these scenes have 2-3.
    SliceLevers allLevers;
    allLevers.surfaceInSweepMinPairs = 2;
    std::vector<std::pair<std::string, SliceLevers>> sets = {{"all", allLevers},
                                                             {"session 6", SliceLevers::session6()}};
    struct Lever {
      const char* name;
      bool SliceLevers::*field;
    };
    for (const Lever& l :
         {Lever{"clip rect", &SliceLevers::clipRect}, Lever{"pairs at once", &SliceLevers::pairsAtOnce},
          Lever{"pair tile ranges", &SliceLevers::pairTileRanges},
          Lever{"surface in sweep", &SliceLevers::surfaceInSweep}}) {
      SliceLevers alone = SliceLevers::none();
      alone.*l.field = true;
      alone.surfaceInSweepMinPairs = 2;
      if (l.field == &SliceLevers::pairTileRanges) alone.scissors = alone.tiles = alone.clipTiles = true;
      if (l.field == &SliceLevers::surfaceInSweep) alone.oneSweep = true;
      sets.emplace_back(std::string(l.name) + " alone", alone);
      SliceLevers on6 = SliceLevers::session6();
      on6.*l.field = true;
      on6.surfaceInSweepMinPairs = 2;
      sets.emplace_back(std::string(l.name) + " on session 6", on6);
    }
    SliceFrameStats all;
    for (const auto& [lever, levers] : sets) {
      SliceRenderer r;
      r.setLevers(levers);
      RenderReport rep;
      r.render(scene_, data_, geometry_);  // a second frame: the reused clip data
      const ImageRGBA img = r.render(scene_, data_, geometry_, &rep);
      const size_t n = test::differingValues(img, ref);
      std::printf("%-46s %-30s %zu values differ (%d layers, %d sweeps%s)\n", name.c_str(), lever.c_str(), n,
                  rep.peelLayers, r.lastFrame().sweeps,
                  r.lastFrame().surfaceInSweep ? ", surface layers in the sweep" : "");
      EXPECT_EQ(n, 0u) << name << ", " << lever;
      if (lever == "all") all = r.lastFrame();
    }
    return all;
  }
  // The camera's frame as a rotation: columns right, up, forward.
  glm::dmat3 viewAxes() const {
    const auto f = scene_.camera.frame();
    return glm::dmat3(f.right, f.up, f.forward);
  }
  // Cut: opens the body on the camera's side; probe: keeps its middle (the phantom: 160 mm).
  ClipShape cutSphere() const { return ClipShape::sphere(test::towardsEye(scene_, data_, 0.12), 0.2 * diagonal()); }
  ClipShape probeSphere() const { return ClipShape::sphere(data_.grid.centre(), 0.2 * diagonal()); }
  double diagonal() const { return data_.grid.diagonal(); }
  static std::unique_ptr<gl::GlContext> ctx_;
  VolumeData data_;
  Scene scene_;
  GlClipGeometry geometry_;
};
std::unique_ptr<gl::GlContext> SliceSweep::ctx_;

TEST_F(SliceSweep, SurfaceLayersInTheSweepChangeNoPixel) {
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    multipass(mode, {mode == ClipMode::Cut ? cutSphere() : probeSphere()});
    light(ClipSurfaceModel::Surface);
    const SliceFrameStats s =
        expectEveryLeverExact(mode == ClipMode::Cut ? "sphere cut, surface" : "sphere probe, surface");
    EXPECT_EQ(s.sweeps, 1);
    // Cutting, the sphere makes two pairs (before and behind it); probing, one.
    EXPECT_EQ(s.surfaceInSweep, mode == ClipMode::Cut) << "the surface layers were drawn one sweep a pair";
    ASSERT_TRUE(s.clipRect.has_value());
    EXPECT_LT(s.clipRect->x1 - s.clipRect->x0, scene_.render.width) << "the sphere covers part of the window";
  }
  // Several pairs per pixel: the concave torus edge-on, through the fig9 cube.
  data_ = test::phantomData("fig9", 48);
  scene_ = test::phantomScene(data_, "fig9", Projection::Perspective, 0.5, 64);
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 0.0, 0.0);
  for (ClipMode mode : {ClipMode::Probe, ClipMode::Cut}) {
    multipass(mode, {ClipShape::torus(glm::dvec3(0), 14.0, 5.0)});
    light(ClipSurfaceModel::Surface);
    const SliceFrameStats s =
        expectEveryLeverExact(mode == ClipMode::Cut ? "torus edge-on cut, surface" : "torus edge-on probe, surface");
    EXPECT_TRUE(s.surfaceInSweep);
  }
  // The default levers keep one sweep per pair below 4 pairs (the torus cut: 3).
  SliceRenderer byDefault;
  byDefault.render(scene_, data_, geometry_);
  EXPECT_FALSE(byDefault.lastFrame().surfaceInSweep);
  EXPECT_EQ(byDefault.lastFrame().sweeps, 3);
  scene_.camera.projection = Projection::Orthographic;
  expectEveryLeverExact("torus edge-on cut, surface, orthographic");
}

// Two slabs 0.1 mm thick and 0.1 mm apart, tilted 25 degrees from the view plane, with slices
// 0.5 mm apart: at many pixels both slabs' clip surfaces start between the same two slices, so
// two layers go before one slice (in pair order, by the stencil bits); the pairs between them hold
// no slice at all. Reversing that order fails this test.
TEST_F(SliceSweep, TwoClipSurfacesBetweenTwoSlices) {
  const auto fr = scene_.camera.frame();
  const glm::dvec3 c = data_.grid.centre();
  const glm::dmat3 tilt = glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(25.0), fr.right)) * viewAxes();
  const glm::dvec3 n = tilt[2];  // the slabs' normal
  const glm::dvec3 half(0.3 * diagonal(), 0.3 * diagonal(), 0.05);
  for (ClipMode mode : {ClipMode::Probe, ClipMode::Cut}) {
    multipass(mode, {ClipShape::box(c - 0.1 * n, half, tilt), ClipShape::box(c + 0.1 * n, half, tilt)});
    light(ClipSurfaceModel::Surface);
    const SliceFrameStats s =
        expectEveryLeverExact(mode == ClipMode::Cut ? "two thin slabs cut, surface" : "two thin slabs probe, surface");
    EXPECT_TRUE(s.surfaceInSweep);
    scene_.shading = Shading{};
    if (mode == ClipMode::Cut) expectEveryLeverExact("two thin slabs cut");  // probing keeps no slice
  }
}

// The clip rectangle's edges: the camera inside the clip sphere (its box reaches behind the eye:
// the whole window), and a sphere whose projection leaves the window (the rectangle clamped).
TEST_F(SliceSweep, ClipRectangleAtTheWindowsEdges) {
  const glm::dvec3 eye = scene_.camera.frame().eye;
  multipass(ClipMode::Cut, {ClipShape::sphere(eye + 8.0 * scene_.camera.frame().forward, 20.0)});
  const SliceFrameStats inside = expectEveryLeverExact("camera inside the sphere, cut");
  ASSERT_TRUE(inside.clipRect.has_value());
  EXPECT_EQ(inside.clipRect->x1 - inside.clipRect->x0, scene_.render.width);
  EXPECT_EQ(inside.clipRect->y1 - inside.clipRect->y0, scene_.render.height);
  light(ClipSurfaceModel::Surface);
  expectEveryLeverExact("camera inside the sphere, cut, surface");
  scene_.shading = Shading{};
  const auto fr = scene_.camera.frame();
  const double d = data_.grid.diagonal();
  multipass(ClipMode::Probe, {ClipShape::sphere(data_.grid.centre() + 0.45 * d * fr.right + 0.1 * d * fr.up, 0.3 * d)});
  const SliceFrameStats edge = expectEveryLeverExact("sphere past the window's right edge, probe");
  ASSERT_TRUE(edge.clipRect.has_value());
  EXPECT_EQ(edge.clipRect->x1, scene_.render.width) << "the sphere reaches past the right edge";
  EXPECT_GT(edge.clipRect->x0, 0);
  light(ClipSurfaceModel::Surface);
  expectEveryLeverExact("sphere past the window's right edge, probe, surface");
}

// Ten cubes in a row along the view: 20 layers, 11 pairs when cutting: past the 8 stencil bits,
// so the surface model keeps one sweep per pair (and the pairs take two passes of 8).
TEST_F(SliceSweep, MoreThanEightPairsKeepOneSweepPerPair) {
  const glm::dvec3 c = data_.grid.centre(), f = scene_.camera.frame().forward;
  const double d = data_.grid.diagonal();
  TriangleMesh row;
  for (int i = 0; i < 10; ++i) {
    const TriangleMesh cube = ClipShape::box(c + (i - 4.5) * 0.05 * d * f, glm::dvec3(0.02 * d), viewAxes()).mesh(4);
    const uint32_t base = uint32_t(row.vertices.size());
    row.vertices.insert(row.vertices.end(), cube.vertices.begin(), cube.vertices.end());
    for (auto t : cube.triangles) row.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  multipass(ClipMode::Cut, {cutSphere()});  // the scene's clip object; the geometry drawn is the row
  geometry_ = GlClipGeometry{};
  geometry_.meshes = {row};
  geometry_.poses = {glm::dmat4(1.0)};
  scene_.clip.maxPeelLayers = 32;
  const SliceFrameStats unlit = expectEveryLeverExact("10 cubes in a row, cut");
  EXPECT_EQ(unlit.sweeps, 1);
  light(ClipSurfaceModel::Surface);
  const SliceFrameStats lit = expectEveryLeverExact("10 cubes in a row, cut, surface");
  EXPECT_FALSE(lit.surfaceInSweep);
  EXPECT_EQ(lit.sweeps, 11) << "20 layers: 11 pairs when cutting";
}

// One renderer across frames that move the camera and switch the shading (the clip data reused or
// rebuilt, the surface layers in the sweep or not) draws what a fresh renderer without levers does.
TEST_F(SliceSweep, OneRendererAcrossChangingFramesDrawsWhatAFreshOneDoes) {
  multipass(ClipMode::Cut, {cutSphere()});
  SliceRenderer reused;  // every lever on, the surface layers in the sweep from 2 pairs on
  SliceLevers levers;
  levers.surfaceInSweepMinPairs = 2;
  reused.setLevers(levers);
  auto expectFresh = [&](const std::string& what) {
    SliceRenderer fresh;
    fresh.setLevers(SliceLevers::none());
    const ImageRGBA a = reused.render(scene_, data_, geometry_), b = fresh.render(scene_, data_, geometry_);
    EXPECT_EQ(test::differingValues(a, b), 0u) << what;
    return a;
  };
  expectFresh("unlit");
  light(ClipSurfaceModel::Surface);
  const ImageRGBA surface = expectFresh("the surface model");
  EXPECT_TRUE(reused.lastFrame().surfaceInSweep);
  light(ClipSurfaceModel::None);
  EXPECT_GT(test::differingValues(expectFresh("volume shading"), surface), 100u)
      << "the shading change changed nothing";
  light(ClipSurfaceModel::Surface);
  expectFresh("the surface model again");
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 60.0, 10.0);
  expectFresh("another camera");
  scene_.clip.mode = ClipMode::Probe;
  expectFresh("probe instead of cut");
  scene_.render.width = 48;
  expectFresh("another image size");
  light(ClipSurfaceModel::Skin);
  expectFresh("the skin model");
}

}  // namespace
}  // namespace incise
