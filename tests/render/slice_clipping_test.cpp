// The paper's depth-based and voxel clipping techniques in the slice renderer, each
// against the CPU reference (exact clip), on OSMesa llvmpipe. Every test prints its
// errors, so the run doubles as an accuracy table.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include <glm/gtc/matrix_transform.hpp>

#include "render/depth_layers.h"
#include "render/reference/reference_renderer.h"
#include "render/slice_renderer.h"
#include "tests/render/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

class SliceClipping : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = test::makeTestContext(); }
  static void TearDownTestSuite() { ctx_.reset(); }
  void SetUp() override {
    data_ = test::phantomData("fig9", 48);
    scene_ = test::phantomScene(data_, "fig9", Projection::Perspective, 0.5, 64);
  }
  void clipWith(ClipTechnique t, ClipMode mode, const ClipShape& shape) {
    scene_.clip.technique = t;
    scene_.clip.mode = mode;
    ClipObject o;
    o.shape = shape;
    scene_.clip.objects = {o};
  }
  // Renders with the slice renderer and the reference; returns the error.
  test::ImageError compare(const std::string& name, RenderReport* report = nullptr) {
    ensureRenderer();
    const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 128);
    RenderReport r;
    const ImageRGBA gl = renderer_->render(scene_, data_, geo, &r);
    const ImageRGBA ref = ReferenceRenderer({0.1, 0.0, 0}).render(scene_, data_);
    const test::ImageError e = test::compareImages(gl, ref, 0.1);
    std::printf("%-34s RMSE %.4f  max %.3f  pixels > 0.1: %.2f%%  layers %d  (%.1f ms)\n", name.c_str(), e.rmse,
                e.maxError, 100.0 * e.fractionOver, r.peelLayers, r.frameMs);
    lastReport_ = test::reportImages(name, gl, ref, e, e.rmse > 0.03 || std::getenv("INCISE_KEEP_IMAGES"));
    if (report) *report = r;
    return e;
  }
  void ensureRenderer() {
    if (!renderer_) renderer_ = std::make_unique<SliceRenderer>();
  }
  static std::unique_ptr<gl::GlContext> ctx_;
  std::unique_ptr<SliceRenderer> renderer_;
  VolumeData data_;
  Scene scene_;
  std::string lastReport_;
};
std::unique_ptr<gl::GlContext> SliceClipping::ctx_;

// Centred near the corner the camera sees, so the cut opens the opaque boundary shell.
const ClipShape kSphere = ClipShape::sphere(glm::dvec3(12, -12, 12), 16.0);

// Slices sample at fixed planes and clip per fragment, so the reference (exact intervals,
// midpoint steps of 0.1 mm) differs by up to one slice at every clip surface and volume
// face; the largest errors sit on the silhouette of the cube's opaque one-voxel boundary
// shell (0.26 unclipped). Stated tolerance for every correct technique: RMSE < 0.02,
// max < 0.35, fewer than 2% of pixels off by more than 0.1.
void expectAccurate(const test::ImageError& e, const std::string& report) {
  EXPECT_FALSE(e.hasNonFinite) << report;
  EXPECT_LT(e.rmse, 0.02) << report;
  EXPECT_LT(e.maxError, 0.35) << report;
  EXPECT_LT(e.fractionOver, 0.02) << report;
}

TEST_F(SliceClipping, UnclippedMatchesReference) {
  scene_.clip = ClipSettings{};
  expectAccurate(compare("slice unclipped"), lastReport_);
}

TEST_F(SliceClipping, ConvexCuttingTechniquesMatchReference) {
  for (ClipTechnique t : {ClipTechnique::TwoPass, ClipTechnique::InverseZ, ClipTechnique::ShadowTest,
                          ClipTechnique::Multipass}) {
    clipWith(t, ClipMode::Cut, kSphere);
    renderer_.reset();
    const auto e = compare(std::string("sphere cut, ") + clipTechniqueName(t));
    SCOPED_TRACE(clipTechniqueName(t));
    expectAccurate(e, lastReport_);
  }
}

TEST_F(SliceClipping, ConvexProbingTechniquesMatchReference) {
  for (ClipTechnique t : {ClipTechnique::DepthShift, ClipTechnique::ShadowTest, ClipTechnique::Multipass}) {
    clipWith(t, ClipMode::Probe, kSphere);
    renderer_.reset();
    const auto e = compare(std::string("sphere probe, ") + clipTechniqueName(t));
    SCOPED_TRACE(clipTechniqueName(t));
    expectAccurate(e, lastReport_);
  }
}

TEST_F(SliceClipping, SingleBoundaryShowsItsViewDependentError) {
  // Fig. 9h: one depth boundary cannot cut a sphere out of a cube: cutting with the front
  // faces alone removes everything behind them too.
  clipWith(ClipTechnique::SingleBoundary, ClipMode::Cut, kSphere);
  const auto single = compare("sphere cut, single-boundary");
  clipWith(ClipTechnique::TwoPass, ClipMode::Cut, kSphere);
  renderer_.reset();
  const auto twoPass = compare("sphere cut, two-pass");
  EXPECT_GT(single.rmse, 3.0 * twoPass.rmse);
  EXPECT_GT(single.fractionOver, 0.02);
  // For a half-space the single boundary is exact.
  clipWith(ClipTechnique::SingleBoundary, ClipMode::Cut, ClipShape::halfSpace(glm::dvec3(0, -5, 0), glm::dvec3(0, -1, 0)));
  renderer_.reset();
  expectAccurate(compare("half-space cut, single-boundary"), lastReport_);
}

TEST_F(SliceClipping, MultipassHandlesTheConcaveTorusEdgeOn) {
  // Seen edge-on the torus has 4 depth layers; its hole must stay.
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 0.0, 0.0);
  const ClipShape torus = ClipShape::torus(glm::dvec3(0), 14.0, 5.0);
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    clipWith(ClipTechnique::Multipass, mode, torus);
    renderer_.reset();
    RenderReport r;
    const auto e = compare(mode == ClipMode::Cut ? "torus edge-on cut, multipass" : "torus edge-on probe, multipass", &r);
    EXPECT_EQ(r.peelLayers, 4);
    EXPECT_EQ(r.capHitPixels, 0);
    expectAccurate(e, lastReport_);
  }
}

TEST_F(SliceClipping, PeelCapIsReportedWithTheAffectedPixels) {
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 0.0, 0.0);
  clipWith(ClipTechnique::Multipass, ClipMode::Cut, ClipShape::torus(glm::dvec3(0), 14.0, 5.0));
  scene_.clip.maxPeelLayers = 2;
  RenderReport r;
  compare("torus, cap of 2 layers", &r);
  EXPECT_EQ(r.peelLayers, 2);
  EXPECT_GT(r.capHitPixels, 0);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("cap of 2 layers"), std::string::npos);
}

TEST_F(SliceClipping, CameraInsideTheClipSphere) {
  // The near plane closes the interval: a camera inside a probe sphere sees its inside.
  scene_.camera.distance = 10.0;
  scene_.camera.nearMm = 1.0;
  scene_.camera.target = glm::dvec3(0.0);
  const ClipShape big = ClipShape::sphere(scene_.camera.frame().eye, 20.0);
  for (ClipTechnique t : {ClipTechnique::Multipass, ClipTechnique::ShadowTest}) {
    for (ClipMode mode : {ClipMode::Probe, ClipMode::Cut}) {
      clipWith(t, mode, big);
      renderer_.reset();
      expectAccurate(compare(std::string("camera inside, ") + (mode == ClipMode::Probe ? "probe, " : "cut, ") +
                             clipTechniqueName(t)),
                     lastReport_);
    }
  }
  clipWith(ClipTechnique::DepthShift, ClipMode::Probe, big);
  renderer_.reset();
  expectAccurate(compare("camera inside, probe, depth-shift"), lastReport_);
  for (ClipTechnique t : {ClipTechnique::TwoPass, ClipTechnique::InverseZ}) {
    clipWith(t, ClipMode::Cut, big);
    renderer_.reset();
    expectAccurate(compare(std::string("camera inside, cut, ") + clipTechniqueName(t)), lastReport_);
  }
}

TEST_F(SliceClipping, BoxPartlyOutsideTheVolumeAndCrossingTheNearPlane) {
  scene_.camera.distance = 40.0;
  scene_.camera.nearMm = 5.0;
  const glm::dvec3 eye = scene_.camera.frame().eye;
  const ClipShape box = ClipShape::box(0.5 * eye, glm::dvec3(14, 30, 12));
  for (ClipTechnique t : {ClipTechnique::Multipass, ClipTechnique::ShadowTest}) {
    clipWith(t, ClipMode::Cut, box);
    renderer_.reset();
    expectAccurate(compare(std::string("box across near plane, cut, ") + clipTechniqueName(t)), lastReport_);
  }
}

TEST_F(SliceClipping, InverseZHasNoNaNOnGrazingRays) {
  // A thin box seen nearly edge-on: z_back - z_front -> 0 over many pixels, and slices
  // land exactly on z_mid.
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 0.0, 0.0);
  clipWith(ClipTechnique::InverseZ, ClipMode::Cut, ClipShape::box(glm::dvec3(0), glm::dvec3(15, 0.01, 15)));
  RenderReport r;
  const auto e = compare("grazing thin box, inverse-z", &r);
  EXPECT_FALSE(e.hasNonFinite);
  EXPECT_EQ(r.nonFinitePixels, 0);
  expectAccurate(e, lastReport_);
}

TEST_F(SliceClipping, BunnyMeshAsConcaveClipObject) {
  // Paper Fig. 11d: depth-based clipping with a real mesh. The bunny (about 10 mm) is
  // scaled to 40 mm and pushed through the cube's corner; the reference intersects the
  // same triangles exactly (winding numbers).
  const std::string bunny = test::sharedData("meshes/stanford-bunny-npm/bunny_from_npm.obj");
  if (!test::hasSharedData("meshes/stanford-bunny-npm/bunny_from_npm.obj")) GTEST_SKIP() << "no " << bunny;
  const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), glm::dvec3(8, -8, 8)) *
                          glm::rotate(glm::dmat4(1.0), -1.2, glm::dvec3(0, 0, 1)) *
                          glm::scale(glm::dmat4(1.0), glm::dvec3(4.0)) *
                          glm::translate(glm::dmat4(1.0), glm::dvec3(0, -4.8, 0));
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    scene_.clip.technique = ClipTechnique::Multipass;
    scene_.clip.mode = mode;
    ClipObject o;
    o.meshPath = bunny;
    o.transform = pose;
    scene_.clip.objects = {o};
    const ClipResources res = resolveClipResources(scene_, data_);
    ensureRenderer();
    RenderReport r;
    const ImageRGBA gl = renderer_->render(scene_, data_, res.gl, &r);
    const ImageRGBA ref = ReferenceRenderer({0.1, 0.0, 0}).render(scene_, data_, nullptr, res.exact);
    const test::ImageError e = test::compareImages(gl, ref, 0.1);
    const std::string name = mode == ClipMode::Cut ? "bunny cut, multipass" : "bunny probe, multipass";
    std::printf("%-34s RMSE %.4f  max %.3f  pixels > 0.1: %.2f%%  layers %d  (%.1f ms)\n", name.c_str(), e.rmse,
                e.maxError, 100.0 * e.fractionOver, r.peelLayers, r.frameMs);
    EXPECT_GE(r.peelLayers, 4);  // the ears and the body overlap along many rays
    expectAccurate(e, test::reportImages(name, gl, ref, e, e.rmse > 0.02));
    if (mode == ClipMode::Cut) test::keepArtifact("bunny-cut-multipass", gl);
  }
}

TEST_F(SliceClipping, TechniquesRefuseModesTheyCannotDo) {
  EXPECT_THROW(makeSliceClipTechnique(ClipTechnique::TwoPass, ClipMode::Probe), std::invalid_argument);
  EXPECT_THROW(makeSliceClipTechnique(ClipTechnique::DepthShift, ClipMode::Cut), std::invalid_argument);
  EXPECT_THROW(makeSliceClipTechnique(ClipTechnique::InverseZ, ClipMode::Probe), std::invalid_argument);
}

TEST_F(SliceClipping, VoxelDistanceBeatsBinaryAndImprovesWithResolution) {
  // Paper Fig. 9a/b: nearest sampling of a binary clip volume is jaggy; a trilinear
  // signed distance volume is not, and its error falls as the clip texture gets finer.
  double previous = 1e9;
  for (double spacing : {4.0, 2.0, 1.0}) {
    clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
    scene_.clip.objects[0].sdfSpacingMm = spacing;
    renderer_.reset();
    const auto e = compare("sphere cut, voxel-distance, " + std::to_string(spacing) + " mm");
    EXPECT_LT(e.rmse, previous);
    previous = e.rmse;
  }
  clipWith(ClipTechnique::VoxelBinary, ClipMode::Cut, kSphere);
  scene_.clip.objects[0].sdfSpacingMm = 2.0;
  renderer_.reset();
  const auto binary = compare("sphere cut, voxel-binary, 2 mm");
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
  scene_.clip.objects[0].sdfSpacingMm = 2.0;
  renderer_.reset();
  const auto distance = compare("sphere cut, voxel-distance, 2 mm");
  EXPECT_GT(binary.rmse, distance.rmse);
}

TEST_F(SliceClipping, PosedClipVolumeMatchesRevoxelizing) {
  // Moving, rotating and scaling through texture coordinates equals voxelizing the moved
  // object (paper section 4), within the resampling error of the clip texture.
  const ClipShape box = ClipShape::box(glm::dvec3(0), glm::dvec3(10, 6, 8));
  const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), glm::dvec3(14, -14, 14)) *
                          glm::rotate(glm::dmat4(1.0), 0.5, glm::dvec3(0.3, 0.2, 0.9)) *
                          glm::scale(glm::dmat4(1.0), glm::dvec3(1.2));
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, box);
  scene_.clip.objects[0].sdfSpacingMm = 1.0;
  scene_.clip.objects[0].transform = pose;
  ensureRenderer();
  const GlClipGeometry moved = proceduralClipGeometry(scene_, data_);
  const ImageRGBA a = renderer_->render(scene_, data_, moved);
  // The same pose applied to the shape itself, voxelized at its new place.
  ClipShape posed = box;
  posed.centre = glm::dvec3(pose[3]);
  posed.rotation = glm::dmat3(pose) / 1.2;
  posed.scale = 1.2;
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, posed);
  scene_.clip.objects[0].sdfSpacingMm = 1.0;
  renderer_.reset();
  ensureRenderer();
  const ImageRGBA b = renderer_->render(scene_, data_, proceduralClipGeometry(scene_, data_));
  const auto e = test::compareImages(a, b, 0.1);
  std::printf("posed clip texture vs re-voxelized: RMSE %.4f max %.3f\n", e.rmse, e.maxError);
  EXPECT_LT(e.rmse, 0.01) << test::reportImages("posed-vs-revoxelized", a, b, e, true);
  // ... and the cut is really there (it opens the cube's opaque shell).
  scene_.clip = ClipSettings{};
  const ImageRGBA unclipped = renderer_->render(scene_, data_, GlClipGeometry{});
  EXPECT_GT(test::compareImages(a, unclipped, 0.1).fractionOver, 0.03);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST_F(SliceClipping, FadedClipVolumeMatchesReference) {
  // The paper's outlook: a continuous clip volume fades the cut over 6 mm.
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
  scene_.clip.objects[0].sdfSpacingMm = 1.0;
  scene_.clip.fadeWidthMm = 6.0;
  expectAccurate(compare("sphere cut faded 6 mm, voxel-distance"), lastReport_);
}

TEST_F(SliceClipping, ExplodedViewMatchesReference) {
  // Fig. 11a: the clipped-away sphere is drawn beside the rest, displaced 30 mm.
  scene_.camera = Camera::framing(data_.grid.centre() + glm::dvec3(15, 0, 0), 2.0 * data_.grid.diagonal(), 35.0, 25.0);
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
  scene_.clip.objects[0].sdfSpacingMm = 1.0;
  scene_.clip.explodeOffsetMm = glm::dvec3(30, -10, 10);
  const auto e = compare("exploded sphere, voxel-distance");
  expectAccurate(e, lastReport_);
  EXPECT_THROW(
      {
        clipWith(ClipTechnique::Multipass, ClipMode::Cut, kSphere);
        scene_.clip.explodeOffsetMm = glm::dvec3(30, 0, 0);
        renderer_.reset();
        compare("exploded multipass (refused)");
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST_F(SliceClipping, MultipassCombinesSeveralObjects) {
  // Two overlapping spheres: union and intersection by per-object winding counts.
  ClipObject a, b;
  a.shape = ClipShape::sphere(glm::dvec3(12, -12, 12), 14.0);
  b.shape = ClipShape::sphere(glm::dvec3(12, -2, 16), 12.0);
  for (ClipCombine combine : {ClipCombine::Union, ClipCombine::Intersection})
    for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
      scene_.clip.technique = ClipTechnique::Multipass;
      scene_.clip.mode = mode;
      scene_.clip.combine = combine;
      scene_.clip.objects = {a, b};
      renderer_.reset();
      expectAccurate(compare(std::string("two spheres, ") + (combine == ClipCombine::Union ? "union, " : "intersection, ") +
                             (mode == ClipMode::Cut ? "cut" : "probe")),
                     lastReport_);
    }
  scene_.clip.technique = ClipTechnique::ShadowTest;
  renderer_.reset();
  EXPECT_THROW(compare("two spheres, shadow-test (refused)"), std::invalid_argument);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST_F(SliceClipping, HalfSpaceMeshReachingBeyondTheFarPlane) {
  // A half-space becomes a box far larger than the view frustum: its back faces lie
  // beyond the far plane and must still close the inside (depth clamping in the peel).
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    clipWith(ClipTechnique::Multipass, mode, ClipShape::halfSpace(glm::dvec3(3, -2, 1), glm::dvec3(0.3, -1, 0.2)));
    renderer_.reset();
    expectAccurate(compare(mode == ClipMode::Cut ? "half-space cut, multipass" : "half-space probe, multipass"),
                   lastReport_);
  }
}

}  // namespace
}  // namespace incise
