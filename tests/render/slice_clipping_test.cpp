// The paper's depth-based and voxel clipping techniques in the slice renderer, each
// against the CPU reference (exact clip), on OSMesa llvmpipe. Every test prints its
// errors, so the run doubles as an accuracy table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <glm/gtc/matrix_transform.hpp>

#include "render/common/depth_layers.h"
#include "render/reference/reference_renderer.h"
#include "render/slice/slice_renderer.h"
#include "tests/support/gl_test_env.h"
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
  void clipWith(ClipTechnique t, ClipMode mode, const ClipShape& shape) { test::clipWith(scene_, t, mode, shape); }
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
    lastGl_ = gl;
    lastRef_ = ref;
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
  ImageRGBA lastGl_, lastRef_;  // the images of the last compare()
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

// Matching the reference says nothing if the clip leaves the image as it was (a technique
// that clips nothing would pass wherever the clip changes few pixels): the clipped GL image
// must also differ from the unclipped one, by as much as the reference says (the sphere cut
// changes RMSE 0.055, the probe 0.26, measured), and the reference must see that change too.
void expectClipChangedTheImage(const ImageRGBA& gl, const ImageRGBA& ref, const ImageRGBA& unclipped,
                               const std::string& report) {
  const double glChange = test::compareImages(gl, unclipped).rmse;
  const double refChange = test::compareImages(ref, unclipped).rmse;
  std::printf("  change by the clip: GL RMSE %.4f, reference %.4f\n", glChange, refChange);
  EXPECT_GT(refChange, 0.03) << "the clip does not change the reference image; " << report;
  EXPECT_GT(glChange, 0.7 * refChange) << report;
  EXPECT_LT(glChange, 1.3 * refChange) << report;
}

TEST_F(SliceClipping, ConvexCuttingTechniquesMatchReference) {
  scene_.clip = ClipSettings{};
  compare("slice unclipped");
  const ImageRGBA unclipped = lastGl_;
  for (ClipTechnique t :
       {ClipTechnique::TwoPass, ClipTechnique::InverseZ, ClipTechnique::ShadowTest, ClipTechnique::Multipass}) {
    clipWith(t, ClipMode::Cut, kSphere);
    renderer_.reset();
    const auto e = compare(std::string("sphere cut, ") + clipTechniqueName(t));
    SCOPED_TRACE(clipTechniqueName(t));
    expectAccurate(e, lastReport_);
    expectClipChangedTheImage(lastGl_, lastRef_, unclipped, lastReport_);
  }
}

TEST_F(SliceClipping, ConvexProbingTechniquesMatchReference) {
  scene_.clip = ClipSettings{};
  compare("slice unclipped");
  const ImageRGBA unclipped = lastGl_;
  for (ClipTechnique t : {ClipTechnique::DepthShift, ClipTechnique::ShadowTest, ClipTechnique::Multipass}) {
    clipWith(t, ClipMode::Probe, kSphere);
    renderer_.reset();
    const auto e = compare(std::string("sphere probe, ") + clipTechniqueName(t));
    SCOPED_TRACE(clipTechniqueName(t));
    expectAccurate(e, lastReport_);
    expectClipChangedTheImage(lastGl_, lastRef_, unclipped, lastReport_);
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
  clipWith(ClipTechnique::SingleBoundary, ClipMode::Cut,
           ClipShape::halfSpace(glm::dvec3(0, -5, 0), glm::dvec3(0, -1, 0)));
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
    const auto e =
        compare(mode == ClipMode::Cut ? "torus edge-on cut, multipass" : "torus edge-on probe, multipass", &r);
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

TEST_F(SliceClipping, MultipassProbeWithAnOddLayerCount) {
  // Issue 11: the camera inside one probe sphere looking at a second gives three layers
  // (back of the first, front and back of the second) and two visible pairs; L/2 pairs
  // lost the second sphere (RMSE 0.044 before the fix).
  scene_.camera.target = glm::dvec3(0.0, -16.0, 0.0);
  scene_.camera.distance = 6.0;
  scene_.camera.azimuthDeg = 0.0;
  scene_.camera.elevationDeg = 0.0;
  scene_.camera.nearMm = 0.5;
  scene_.camera.fovYDeg = 70.0;
  const glm::dvec3 eye = scene_.camera.frame().eye;
  ClipObject a, b;
  a.shape = ClipShape::sphere(eye + 0.6 * (glm::dvec3(0.0, -16.0, 0.0) - eye), 12.0);
  b.shape = ClipShape::sphere(glm::dvec3(0.0, 12.0, 0.0), 10.0);
  ASSERT_LT(glm::length(eye - a.shape->centre), 12.0) << "the camera must start inside the first sphere";
  scene_.clip.technique = ClipTechnique::Multipass;
  scene_.clip.mode = ClipMode::Probe;
  scene_.clip.objects = {a, b};
  RenderReport r;
  const test::ImageError e = compare("camera inside one of two probe spheres", &r);
  EXPECT_EQ(r.peelLayers % 2, 1) << "the scene must peel an odd number of layers";
  expectAccurate(e, lastReport_);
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
  const glm::dmat4 pose =
      glm::translate(glm::dmat4(1.0), glm::dvec3(8, -8, 8)) * glm::rotate(glm::dmat4(1.0), -1.2, glm::dvec3(0, 0, 1)) *
      glm::scale(glm::dmat4(1.0), glm::dvec3(4.0)) * glm::translate(glm::dmat4(1.0), glm::dvec3(0, -4.8, 0));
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
      expectAccurate(
          compare(std::string("two spheres, ") + (combine == ClipCombine::Union ? "union, " : "intersection, ") +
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

namespace incise {
namespace {

TEST_F(SliceClipping, VoxelClipOfASegmentPlusASphere) {
  // Issue 6: one distance volume per chosen segment plus a sphere, combined by union on
  // one clip grid. The reference clips with the segment's mesh and the exact sphere, so
  // the difference is the label surface vs its smoothed mesh (about a voxel).
  data_ = test::phantomData("segmentation", 48);
  scene_ = test::phantomScene(data_, "ct-soft-tissue", Projection::Perspective, 1.0, 64);
  scene_.clip.technique = ClipTechnique::VoxelDistance;
  scene_.clip.mode = ClipMode::Cut;
  ClipObject liver, sphere;
  liver.labels = {2};
  liver.sdfSpacingMm = 2.0;
  // The sphere opens the body wall in front of the liver (the camera looks from anterior-right).
  sphere.shape = ClipShape::sphere(glm::dvec3(-28, -50, 10), 32.0);
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), -30.0, 15.0);
  scene_.clip.objects = {liver, sphere};
  const ClipResources res = resolveClipResources(scene_, data_);
  ASSERT_TRUE(res.gl.volume.has_value());
  ensureRenderer();
  const ImageRGBA gl = renderer_->render(scene_, data_, res.gl);
  const ImageRGBA ref = ReferenceRenderer({0.25, 0.0, 0}).render(scene_, data_, nullptr, res.exact);
  const auto e = test::compareImages(gl, ref, 0.1);
  std::printf("segment + sphere, voxel-distance union: RMSE %.4f max %.3f over %.2f%%\n", e.rmse, e.maxError,
              100 * e.fractionOver);
  EXPECT_LT(e.rmse, 0.03) << test::reportImages("segment-plus-sphere", gl, ref, e, true);
  // Both objects cut: the image differs from the sphere alone.
  scene_.clip.objects = {sphere};
  renderer_.reset();
  ensureRenderer();
  const ImageRGBA sphereOnly = renderer_->render(scene_, data_, resolveClipResources(scene_, data_).gl);
  EXPECT_GT(test::compareImages(gl, sphereOnly, 0.05).fractionOver, 0.005);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

// Lit volumes (paper section 5) in the slice renderer: the ray caster's optical model on
// every slice fragment, the surface model (5.5) interleaved with multipass depth pairs,
// the impregnation layer with voxel-distance clipping.
void light(Scene& s, ClipSurfaceModel model) {
  s.shading.enabled = true;
  Light head;
  Light side;
  side.headlight = false;
  side.direction = glm::normalize(glm::dvec3(-0.3, 0.8, -0.5));
  side.colour = glm::dvec3(0.6, 0.5, 0.4);
  s.shading.lights = {head, side};
  s.shading.precomputedGradients = false;  // central differences, as the reference
  s.shading.clipSurface = model;
  s.shading.weight = WeightFunction::Linear;
  s.shading.layerThicknessMm = 3.0;  // dx_srf of the surface model, the impregnation layer
  s.shading.markClipSurface = model == ClipSurfaceModel::Surface;
}

bool compiles(const gl::ProgramSources& src, const std::string& file) {
  const auto& f = src.fragment.files;
  return std::find(f.begin(), f.end(), file) != f.end();
}

TEST_F(SliceClipping, LitVariantsCompileOnlyWhatTheSceneCallsFor) {
  scene_.clip = ClipSettings{};
  const SliceVariant plain = SliceRenderer::variantFor(scene_);
  EXPECT_EQ(plain.name(), "slice+slice/clip_none.glsl");
  const auto plainSrc = SliceRenderer::sources(plain);
  for (const char* f : {"common/optical_model.glsl", "common/gradient_central.glsl", "common/shade_phong.glsl"})
    EXPECT_FALSE(compiles(plainSrc, f)) << f;
  EXPECT_EQ(plainSrc.fragment.text.find("blinnPhong"), std::string::npos);
  light(scene_, ClipSurfaceModel::None);
  const SliceVariant lit = SliceRenderer::variantFor(scene_);
  EXPECT_TRUE(lit.key.has(Feature::Shading));
  EXPECT_NE(lit.name(), plain.name());  // its own program in the cache
  const auto litSrc = SliceRenderer::sources(lit);
  for (const char* f : {"common/optical_model.glsl", "common/gradient_central.glsl", "common/shade_phong.glsl",
                        "common/clip_surface_none.glsl"})
    EXPECT_TRUE(compiles(litSrc, f)) << f;
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
  light(scene_, ClipSurfaceModel::Impregnation);
  EXPECT_TRUE(
      compiles(SliceRenderer::sources(SliceRenderer::variantFor(scene_)), "common/clip_surface_impregnation.glsl"));
  clipWith(ClipTechnique::Multipass, ClipMode::Cut, kSphere);
  light(scene_, ClipSurfaceModel::Surface);
  EXPECT_TRUE(SliceRenderer::variantFor(scene_).key.has(Feature::ClipSurface));
  // The convex techniques that draw the interval a clip surface starts in its own sweep
  // draw the surface model too (issue 15); the one-sweep cuts and voxels are refused.
  for (ClipTechnique t : {ClipTechnique::TwoPass, ClipTechnique::SingleBoundary}) {
    clipWith(t, ClipMode::Cut, kSphere);
    EXPECT_TRUE(SliceRenderer::variantFor(scene_).key.has(Feature::ClipSurface)) << clipTechniqueName(t);
  }
  for (ClipTechnique t : {ClipTechnique::InverseZ, ClipTechnique::ShadowTest, ClipTechnique::VoxelDistance}) {
    clipWith(t, ClipMode::Cut, kSphere);
    EXPECT_THROW(SliceRenderer::variantFor(scene_), std::invalid_argument) << clipTechniqueName(t);
  }
  // The impregnation layer: every technique with a distance or a clip surface to measure it
  // from (issue 15: the depth techniques measure it along the ray); a binary mask has neither.
  light(scene_, ClipSurfaceModel::Impregnation);
  for (ClipTechnique t : {ClipTechnique::Multipass, ClipTechnique::ShadowTest, ClipTechnique::InverseZ,
                          ClipTechnique::TwoPass, ClipTechnique::DepthShift, ClipTechnique::SingleBoundary}) {
    clipWith(t, t == ClipTechnique::DepthShift ? ClipMode::Probe : ClipMode::Cut, kSphere);
    const auto src = SliceRenderer::sources(SliceRenderer::variantFor(scene_));
    EXPECT_TRUE(compiles(src, "common/clip_surface_impregnation.glsl")) << clipTechniqueName(t);
    EXPECT_TRUE(compiles(src, "slice/clip_layer_distance.glsl")) << clipTechniqueName(t);
  }
  clipWith(ClipTechnique::VoxelBinary, ClipMode::Cut, kSphere);
  EXPECT_THROW(SliceRenderer::variantFor(scene_), std::invalid_argument);
  clipWith(ClipTechnique::Multipass, ClipMode::Cut, kSphere);
  light(scene_, ClipSurfaceModel::Skin);
  EXPECT_TRUE(compiles(SliceRenderer::sources(SliceRenderer::variantFor(scene_)), "common/clip_surface_skin.glsl"));
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
  scene_.clip.fadeWidthMm = 2.0;  // fading lights the volume only
  EXPECT_THROW(SliceRenderer::variantFor(scene_), std::invalid_argument);
  ensureRenderer();
  EXPECT_THROW(renderer_->render(scene_, data_, proceduralClipGeometry(scene_, data_)), std::invalid_argument);
}

// Lit fig9 at dx 0.5 mm against the reference at 0.1 mm (measured on llvmpipe): RMSE 0.0147
// (unclipped), 0.0143 (sphere cut, surface model), 0.0067 (probe), 0.0146 (impregnation);
// max 0.370 everywhere, the same pixel on the silhouette of the opaque one-voxel shell that
// is 0.262 unlit (lighting brightens the shell); 0.63% of pixels over 0.1. Stated: RMSE
// < 0.02, max < 0.45, fewer than 1.5% of pixels over 0.1.
constexpr double kLitRmse = 0.02, kLitMax = 0.45, kLitOver = 0.015;

// What a clip surface model adds: (with model) - (without), offset by 0.5.
ImageRGBA difference(const ImageRGBA& a, const ImageRGBA& b) {
  ImageRGBA d = a;
  for (size_t i = 0; i < d.rgba.size(); ++i) d.rgba[i] = i % 4 == 3 ? 1.0f : 0.5f + a.rgba[i] - b.rgba[i];
  return d;
}

void expectLitAccurate(const test::ImageError& e, const std::string& report, double rmse, double maxError,
                       double fractionOver) {
  EXPECT_FALSE(e.hasNonFinite) << report;
  EXPECT_LT(e.rmse, rmse) << report;
  EXPECT_LT(e.maxError, maxError) << report;
  EXPECT_LT(e.fractionOver, fractionOver) << report;
}

TEST_F(SliceClipping, LitUnclippedPhantomsMatchReference) {
  scene_.clip = ClipSettings{};
  light(scene_, ClipSurfaceModel::None);
  RenderReport r;
  const auto fig9 = compare("lit unclipped fig9", &r);
  EXPECT_EQ(r.nonFinitePixels, 0);
  expectLitAccurate(fig9, lastReport_, kLitRmse, kLitMax, kLitOver);
  data_ = test::phantomData("segmentation", 48);
  scene_ = test::phantomScene(data_, "ct-soft-tissue", Projection::Perspective, 0.5, 64);
  light(scene_, ClipSurfaceModel::None);
  renderer_.reset();
  // No one-voxel opaque shell here: measured RMSE 0.0010 / 0.0012, max 0.022 (both projections).
  expectLitAccurate(compare("lit unclipped segmentation"), lastReport_, 0.003, 0.05, 0.001);
  scene_.camera.projection = Projection::Orthographic;
  expectLitAccurate(compare("lit unclipped segmentation, ortho"), lastReport_, 0.003, 0.05, 0.001);
}

TEST_F(SliceClipping, LitMultipassSurfaceModelMatchesReference) {
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    clipWith(ClipTechnique::Multipass, mode, kSphere);
    light(scene_, ClipSurfaceModel::Surface);
    renderer_.reset();
    const auto e = compare(mode == ClipMode::Cut ? "lit sphere cut, surface model" : "lit sphere probe, surface model");
    expectLitAccurate(e, lastReport_, kLitRmse, kLitMax, kLitOver);
  }
  // The concave torus edge-on: several pairs per pixel, each start a lit clip surface.
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 0.0, 0.0);
  clipWith(ClipTechnique::Multipass, ClipMode::Probe, ClipShape::torus(glm::dvec3(0), 14.0, 5.0));
  light(scene_, ClipSurfaceModel::Surface);
  expectLitAccurate(compare("lit torus probe, surface model"), lastReport_, kLitRmse, kLitMax, kLitOver);
}

TEST_F(SliceClipping, LitVoxelDistanceImpregnationMatchesReference) {
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
  scene_.clip.objects[0].sdfSpacingMm = 1.0;
  light(scene_, ClipSurfaceModel::Impregnation);
  expectLitAccurate(compare("lit sphere cut, impregnation 3 mm"), lastReport_, kLitRmse, kLitMax, kLitOver);
  // The layer's own term (with - without it), GL against the reference: the reference's
  // distance is the exact sphere's, GL's the 1 mm clip texture's.
  ensureRenderer();
  const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 128);
  Scene none = scene_;
  none.shading.clipSurface = ClipSurfaceModel::None;
  const ReferenceRenderer ref({0.1, 0.0, 0});
  const ImageRGBA glTerm = difference(renderer_->render(scene_, data_, geo), renderer_->render(none, data_, geo));
  const ImageRGBA refTerm = difference(ref.render(scene_, data_), ref.render(none, data_));
  const auto size = test::compareImages(refTerm, difference(glTerm, glTerm), 0.05);  // against a zero term
  const auto e = test::compareImages(glTerm, refTerm, 0.05);
  std::printf("impregnation term: reference's RMSE %.4f max %.3f; GL's error RMSE %.4f max %.3f\n", size.rmse,
              size.maxError, e.rmse, e.maxError);
  // Measured: the reference's term RMSE 0.025 (max 0.35); GL's error RMSE 0.0051, max 0.13
  // (the texture's normal and one slice at the cut face). Stated: RMSE < 0.01.
  EXPECT_GT(size.rmse, 0.01);  // the layer is visible
  EXPECT_LT(e.rmse, 0.01);
}

TEST_F(SliceClipping, SurfaceModelConvergesAsTheSliceDistanceShrinks) {
  // Paper 5.5: the surface's contribution depends on dx_srf, not on dx, so the images at
  // dx, dx/2, dx/4 converge to the reference and the cut face does not fade away.
  clipWith(ClipTechnique::Multipass, ClipMode::Cut, kSphere);
  light(scene_, ClipSurfaceModel::Surface);
  ensureRenderer();
  const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 128);
  const ImageRGBA ref = ReferenceRenderer({0.05, 0.0, 0}).render(scene_, data_);
  // The surface term alone, GL against the reference.
  Scene refNone = scene_;
  refNone.shading.clipSurface = ClipSurfaceModel::None;
  const ImageRGBA refTerm = difference(ref, ReferenceRenderer({0.05, 0.0, 0}).render(refNone, data_));
  Scene unlitSurface = scene_;
  unlitSurface.shading.clipSurface = ClipSurfaceModel::None;
  std::vector<ImageRGBA> images;
  std::vector<double> toRef, surface, termError;
  for (double dx : {0.5, 0.25, 0.125}) {
    scene_.render.stepMm = dx;
    unlitSurface.render.stepMm = dx;
    images.push_back(renderer_->render(scene_, data_, geo));
    const ImageRGBA none = renderer_->render(unlitSurface, data_, geo);
    toRef.push_back(test::compareImages(images.back(), ref, 0.1).rmse);
    const auto c = test::compareImages(images.back(), none, 0.05);
    surface.push_back(c.rmse);
    const auto t = test::compareImages(difference(images.back(), none), refTerm, 0.05);
    std::printf(
        "surface model, dx %.3f: RMSE to reference %.4f; surface term (vs no model) RMSE %.4f max %.3f, "
        "%.1f%% of pixels > 0.05; its error vs the reference's term RMSE %.4f max %.3f\n",
        dx, toRef.back(), c.rmse, c.maxError, 100.0 * c.fractionOver, t.rmse, t.maxError);
    termError.push_back(t.rmse);
  }
  const double d1 = test::compareImages(images[0], images[1], 0.1).rmse;
  const double d2 = test::compareImages(images[1], images[2], 0.1).rmse;
  std::printf("surface model: |I(dx) - I(dx/2)| %.4f, |I(dx/2) - I(dx/4)| %.4f\n", d1, d2);
  // Measured on llvmpipe: RMSE to the reference 0.0144, 0.0068, 0.0035 (halving with dx);
  // successive differences 0.0174, 0.0084; the surface term RMSE 0.0123, 0.0122, 0.0122
  // (max 0.13, 3.8% of pixels over 0.05), within RMSE 0.0010 (max 0.031) of the reference's.
  EXPECT_LT(d2, 0.7 * d1);
  EXPECT_LT(toRef[1], toRef[0]);
  EXPECT_LT(toRef[2], toRef[1]);
  EXPECT_LT(toRef[2], 0.006);
  for (double s : surface) EXPECT_GT(s, 0.9 * surface[0]);  // the surface term does not vanish
  EXPECT_GT(surface[2], 0.008);
  for (double t : termError) EXPECT_LT(t, 0.003);
}

// Issue 13: the slice renderer's speed levers (scissor boxes around the volume's
// cross-section per slice, empty-space skipping, multipass in one sweep) change no value:
// the float images with and without them are equal bit for bit.
TEST_F(SliceClipping, SpeedLeversChangeNoPixel) {
  SliceRenderer off;
  off.setLevers(false);
  ensureRenderer();
  auto expectSame = [&](const std::string& name) {
    const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 96);
    RenderReport on, without;
    const ImageRGBA a = renderer_->render(scene_, data_, geo, &on);
    const ImageRGBA b = off.render(scene_, data_, geo, &without);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    size_t differ = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) differ += a.rgba[i] != b.rgba[i] ? 1 : 0;
    std::printf("%-40s %zu values differ; %.1f ms with the levers, %.1f ms without\n", name.c_str(), differ, on.frameMs,
                without.frameMs);
    EXPECT_EQ(differ, 0u) << name;
  };
  scene_.clip = ClipSettings{};
  expectSame("unclipped");
  scene_.camera = Camera::framing(data_.grid.centre(), data_.grid.diagonal(), 0.0, 0.0);
  clipWith(ClipTechnique::Multipass, ClipMode::Cut, ClipShape::torus(glm::dvec3(0), 14.0, 5.0));
  expectSame("torus edge-on cut, multipass");
  clipWith(ClipTechnique::Multipass, ClipMode::Probe, ClipShape::torus(glm::dvec3(0), 14.0, 5.0));
  expectSame("torus edge-on probe, multipass");
  SetUp();
  clipWith(ClipTechnique::DepthShift, ClipMode::Probe, kSphere);
  light(scene_, ClipSurfaceModel::None);
  expectSame("lit sphere probe, depth-shift");
  // The impregnation layer of clip meshes finds each fragment's pair in the merged sweep.
  clipWith(ClipTechnique::Multipass, ClipMode::Cut, kSphere);
  light(scene_, ClipSurfaceModel::Impregnation);
  expectSame("lit sphere cut, impregnation, multipass");
  clipWith(ClipTechnique::VoxelDistance, ClipMode::Cut, kSphere);
  scene_.shading = Shading{};
  scene_.clip.explodeOffsetMm = glm::dvec3(0.0, 0.0, 12.0);
  expectSame("exploded sphere cut, voxel-distance");
  data_ = test::phantomData("segmentation", 48);
  scene_ = test::phantomScene(data_, "ct-soft-tissue", Projection::Orthographic, 0.5, 64);
  expectSame("segmentation, orthographic");
}

// Issue 15: volume tagging in the slice renderer, classified per slice fragment as the ray
// caster does (common/classify_tagged.glsl), against the reference.
class SliceTagging : public SliceClipping {
 protected:
  void SetUp() override {
    data_ = test::phantomData("segmentation", 48);
    scene_ = test::phantomScene(data_, "ct-soft-tissue", Projection::Perspective, 0.5, 64);
    // The body ghosted, so that the organs inside show: the liver recoloured, the kidney
    // with its own transfer function.
    SegmentStyle body, liver, kidney;
    body.label = 1;
    body.visibility = SegmentVisibility::Ghosted;
    liver.label = 2;
    liver.colour = glm::dvec3(0.2, 1.0, 0.2);
    kidney.label = 3;
    kidney.tf = TransferFunction::preset("ct-bone");
    scene_.segments = {body, liver, kidney};
  }
};

TEST_F(SliceTagging, StylesMatchReference) {
  Scene untagged = scene_;
  untagged.segments.clear();
  ensureRenderer();
  const ImageRGBA plain = renderer_->render(untagged, data_, proceduralClipGeometry(untagged, data_));
  const auto e = compare("tagged segmentation (ghost, colour, tf)");
  expectAccurate(e, lastReport_);
  // The styles are visible: the tagged image is not the untagged one.
  const ImageRGBA tagged = renderer_->render(scene_, data_, proceduralClipGeometry(scene_, data_));
  EXPECT_GT(test::compareImages(tagged, plain, 0.1).rmse, 0.02);
  // A clipped segment (volume clipping by label: the body) and a lit view.
  scene_.segments[0].visibility = SegmentVisibility::Clipped;
  expectAccurate(compare("tagged, body clipped"), lastReport_);
  light(scene_, ClipSurfaceModel::None);
  expectLitAccurate(compare("tagged, lit"), lastReport_, kLitRmse, kLitMax, kLitOver);
}

TEST_F(SliceTagging, WithASliceClipTechnique) {
  ensureRenderer();
  const ImageRGBA unclipped = renderer_->render(scene_, data_, proceduralClipGeometry(scene_, data_));
  // The liver's near side cut away.
  const ClipShape sphere = ClipShape::sphere(glm::dvec3(-28, 5, 40), 24.0);
  for (ClipTechnique t : {ClipTechnique::TwoPass, ClipTechnique::Multipass, ClipTechnique::VoxelDistance}) {
    clipWith(t, ClipMode::Cut, sphere);
    renderer_.reset();
    const std::string name = std::string("tagged, sphere cut, ") + clipTechniqueName(t);
    SCOPED_TRACE(name);
    expectAccurate(compare(name), lastReport_);
    const ImageRGBA cut = renderer_->render(scene_, data_, proceduralClipGeometry(scene_, data_));
    EXPECT_GT(test::compareImages(cut, unclipped, 0.1).rmse, 0.005);  // the cut shows
  }
}

TEST_F(SliceTagging, WithoutALabelMapWarns) {
  data_ = test::phantomData("fig9", 32);
  RenderReport r;
  ensureRenderer();
  renderer_->render(scene_, data_, proceduralClipGeometry(scene_, data_), &r);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_EQ(r.warnings[0], "scene.segments: the volume has no label map, so volume tagging changes nothing");
}

// Issue 15: the surface model (5.5) with the convex techniques that draw the interval a clip
// surface starts in its own sweep: single boundary probing, two-pass's second sweep, depth
// shift, the shadow test probing.
TEST_F(SliceClipping, LitConvexSurfaceModelMatchesReference) {
  struct Case {
    ClipTechnique technique;
    ClipMode mode;
  };
  for (Case c : {Case{ClipTechnique::TwoPass, ClipMode::Cut}, Case{ClipTechnique::DepthShift, ClipMode::Probe},
                 Case{ClipTechnique::ShadowTest, ClipMode::Probe}}) {
    clipWith(c.technique, c.mode, kSphere);
    light(scene_, ClipSurfaceModel::Surface);
    renderer_.reset();
    const std::string name = std::string("lit sphere ") + (c.mode == ClipMode::Cut ? "cut" : "probe") +
                             ", surface model, " + clipTechniqueName(c.technique);
    SCOPED_TRACE(name);
    const auto e = compare(name);
    expectLitAccurate(e, lastReport_, kLitRmse, kLitMax, kLitOver);
    // The surface term is there: the image differs from the volume-lit one.
    Scene none = scene_;
    none.shading.clipSurface = ClipSurfaceModel::None;
    const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 128);
    const double term =
        test::compareImages(renderer_->render(scene_, data_, geo), renderer_->render(none, data_, geo), 0.05).rmse;
    std::printf("  surface term RMSE %.4f\n", term);
    EXPECT_GT(term, 0.008);
  }
  // Single boundary probing a half-space (exact for it).
  clipWith(ClipTechnique::SingleBoundary, ClipMode::Probe,
           ClipShape::halfSpace(glm::dvec3(0, -5, 0), glm::dvec3(0, -1, 0)));
  light(scene_, ClipSurfaceModel::Surface);
  renderer_.reset();
  expectLitAccurate(compare("lit half-space probe, surface model, single-boundary"), lastReport_, kLitRmse, kLitMax,
                    kLitOver);
}

TEST_F(SliceClipping, SurfaceModelRefusalsGiveThePapersReason) {
  light(scene_, ClipSurfaceModel::Surface);
  for (ClipTechnique t : {ClipTechnique::InverseZ, ClipTechnique::ShadowTest}) {
    clipWith(t, ClipMode::Cut, kSphere);
    try {
      SliceRenderer::variantFor(scene_);
      ADD_FAILURE() << clipTechniqueName(t) << " was not refused";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()),
                "shading.clip_surface: the surface model (paper 5.5) draws the clip surface as a layer between the "
                "slices in front of it and behind it; '" +
                    std::string(clipTechniqueName(t)) +
                    "' cuts in one sweep of slices, so the surface a cut shows (the back faces) lies inside that "
                    "sweep (use two-pass, multipass or the ray caster)");
    }
  }
  clipWith(ClipTechnique::VoxelBinary, ClipMode::Cut, kSphere);
  try {
    SliceRenderer::variantFor(scene_);
    ADD_FAILURE() << "voxel-binary was not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "shading.clip_surface: the surface model (paper 5.5) draws the clip surface as a layer between the slices "
        "in front of it and behind it; voxel clipping ('voxel-binary') decides per fragment in one sweep and has "
        "no surface geometry to draw it from (use impregnation, a depth technique or the ray caster)");
  }
}

// Issue 15: the skin model (5.2): the first slice of an interval that starts on a clip
// surface is lit with the clip normal; its weight is one slice, so the reference runs at
// the slice distance here (at 0.1 mm its skin would be a fifth as thick).
TEST_F(SliceClipping, LitSkinModelMatchesReference) {
  struct Case {
    ClipTechnique technique;
    ClipMode mode;
  };
  for (Case c : {Case{ClipTechnique::Multipass, ClipMode::Cut}, Case{ClipTechnique::TwoPass, ClipMode::Cut},
                 Case{ClipTechnique::DepthShift, ClipMode::Probe}, Case{ClipTechnique::ShadowTest, ClipMode::Cut},
                 Case{ClipTechnique::InverseZ, ClipMode::Cut}, Case{ClipTechnique::VoxelDistance, ClipMode::Cut}}) {
    clipWith(c.technique, c.mode, kSphere);
    if (c.technique == ClipTechnique::VoxelDistance) scene_.clip.objects[0].sdfSpacingMm = 1.0;
    light(scene_, ClipSurfaceModel::Skin);
    renderer_.reset();
    ensureRenderer();
    const std::string name = std::string("lit sphere ") + (c.mode == ClipMode::Cut ? "cut" : "probe") + ", skin, " +
                             clipTechniqueName(c.technique);
    SCOPED_TRACE(name);
    const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 128);
    Scene none = scene_;
    none.shading.clipSurface = ClipSurfaceModel::None;
    const ImageRGBA gl = renderer_->render(scene_, data_, geo);
    const ImageRGBA glNone = renderer_->render(none, data_, geo);
    const ReferenceRenderer ref({scene_.render.stepMm, 0.0, 0});
    const ImageRGBA rf = ref.render(scene_, data_);
    const auto e = test::compareImages(gl, rf, 0.1);
    // The skin's own term (with - without it), GL against the reference.
    const ImageRGBA glTerm = difference(gl, glNone), refTerm = difference(rf, ref.render(none, data_));
    const auto size = test::compareImages(refTerm, difference(glTerm, glTerm), 0.05);
    const auto t = test::compareImages(glTerm, refTerm, 0.05);
    // The mean brightening by the skin (the term's mean over the colour channels).
    auto mean = [](const ImageRGBA& term) {
      double sum = 0.0;
      for (size_t i = 0; i < term.rgba.size(); ++i)
        if (i % 4 != 3) sum += term.rgba[i] - 0.5;
      return sum / double(term.rgba.size() / 4 * 3);
    };
    const double glMean = mean(glTerm), refMean = mean(refTerm);
    std::printf(
        "%-40s RMSE %.4f max %.3f over %.2f%%; skin term RMSE %.4f mean %.5f (GL's mean %.5f), its error RMSE "
        "%.4f max %.3f\n",
        name.c_str(), e.rmse, e.maxError, 100.0 * e.fractionOver, size.rmse, refMean, glMean, t.rmse, t.maxError);
    const std::string report = test::reportImages(name, gl, rf, e, e.rmse > 0.03 || std::getenv("INCISE_KEEP_IMAGES"));
    expectLitAccurate(e, report, kLitRmse, kLitMax, kLitOver);
    EXPECT_GT(size.rmse, 0.001);  // the skin is visible
    EXPECT_LT(t.rmse, size.rmse);
    EXPECT_NEAR(glMean, refMean, 0.35 * std::abs(refMean));
  }
}

// Issue 15: the impregnation layer (5.2-5.4) with the depth techniques. Depth images carry no
// distance, so the layer is measured from the clip surface each interval starts on, along the
// ray and projected on its face normal (slice/clip_layer_distance.glsl), as the ray caster
// measures it for clip meshes and the CPU reference for the depth techniques
// (render/reference/layer_distance.h). Against the exact reference (the sphere itself, not its
// tessellation), at the lit bounds of the other slice tests; the layer's own term (with -
// without it) within the bound of the voxel-distance layer's.
TEST_F(SliceClipping, LitMeshImpregnationMatchesReference) {
  struct Case {
    ClipTechnique technique;
    ClipMode mode;
  };
  for (Case c : {Case{ClipTechnique::Multipass, ClipMode::Cut}, Case{ClipTechnique::Multipass, ClipMode::Probe},
                 Case{ClipTechnique::TwoPass, ClipMode::Cut}, Case{ClipTechnique::DepthShift, ClipMode::Probe},
                 Case{ClipTechnique::InverseZ, ClipMode::Cut}, Case{ClipTechnique::ShadowTest, ClipMode::Cut},
                 Case{ClipTechnique::ShadowTest, ClipMode::Probe}}) {
    clipWith(c.technique, c.mode, kSphere);
    light(scene_, ClipSurfaceModel::Impregnation);
    renderer_.reset();
    const std::string name = std::string("lit sphere ") + (c.mode == ClipMode::Cut ? "cut" : "probe") +
                             ", impregnation 3 mm, " + clipTechniqueName(c.technique);
    SCOPED_TRACE(name);
    RenderReport r;
    const auto e = compare(name, &r);
    EXPECT_NE(r.variant.find("impregnation"), std::string::npos) << r.variant;
    expectLitAccurate(e, lastReport_, kLitRmse, kLitMax, kLitOver);
    const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 128);
    Scene none = scene_;
    none.shading.clipSurface = ClipSurfaceModel::None;
    const ReferenceRenderer ref({0.1, 0.0, 0});
    const ImageRGBA glTerm = difference(lastGl_, renderer_->render(none, data_, geo));
    const ImageRGBA refTerm = difference(lastRef_, ref.render(none, data_));
    const auto size = test::compareImages(refTerm, difference(glTerm, glTerm), 0.05);  // against a zero term
    const auto t = test::compareImages(glTerm, refTerm, 0.05);
    std::printf("  impregnation term: reference's RMSE %.4f max %.3f; GL's error RMSE %.4f max %.3f\n", size.rmse,
                size.maxError, t.rmse, t.maxError);
    // Measured on llvmpipe: images RMSE 0.0145 (cut) and 0.0083 (probe), the same for every
    // technique of a mode; the reference's term RMSE 0.0063 (cut, max 0.13) and 0.0104 (probe,
    // max 0.29), GL's error on it RMSE 0.0009 and 0.0030 (the tessellation's face normals and one
    // slice at the clip surface). Stated: the term visible, GL's error on it under half its size
    // and under the voxel-distance layer's bound.
    EXPECT_GT(size.rmse, 0.004);  // the layer is visible (before issue 15 the scene was refused)
    EXPECT_LT(t.rmse, 0.5 * size.rmse);
    EXPECT_LT(t.rmse, 0.01);
  }
  // Single boundary probing a half-space (exact for it): the layer is planar, its distance exact.
  clipWith(ClipTechnique::SingleBoundary, ClipMode::Probe,
           ClipShape::halfSpace(glm::dvec3(0, -5, 0), glm::dvec3(0, -1, 0)));
  light(scene_, ClipSurfaceModel::Impregnation);
  renderer_.reset();
  expectLitAccurate(compare("lit half-space probe, impregnation, single-boundary"), lastReport_, kLitRmse, kLitMax,
                    kLitOver);
}

// As the ray caster's GlRayEffects.MeshImpregnationConvergesAsDxShrinks: the slices at dx 2,
// 1, 0.5, 0.25 mm against the reference at 0.0625 mm; the error falls with dx.
TEST_F(SliceClipping, MeshImpregnationConvergesAsTheSliceDistanceShrinks) {
  for (ClipTechnique t : {ClipTechnique::Multipass, ClipTechnique::TwoPass}) {
    SetUp();
    clipWith(t, ClipMode::Cut, kSphere);
    light(scene_, ClipSurfaceModel::Impregnation);
    scene_.render.width = scene_.render.height = 48;
    ensureRenderer();
    const GlClipGeometry geo = proceduralClipGeometry(scene_, data_, 128);
    const ImageRGBA fine = ReferenceRenderer({0.0625, 0.0, 0}).render(scene_, data_);
    double prev = 1e9;
    for (double dx : {2.0, 1.0, 0.5, 0.25}) {
      scene_.render.stepMm = dx;
      const auto e = test::compareImages(renderer_->render(scene_, data_, geo), fine);
      std::printf("[ measure  ] slice %s impregnation at dx %g vs the reference at 0.0625: RMSE %.5f max %.4f\n",
                  clipTechniqueName(t), dx, e.rmse, e.maxError);
      EXPECT_LT(e.rmse, 0.8 * prev) << clipTechniqueName(t) << " dx " << dx;
      prev = e.rmse;
    }
    // Measured on llvmpipe (both techniques): RMSE 0.0729, 0.0297, 0.0126, 0.0062.
    EXPECT_LT(prev, 0.01) << clipTechniqueName(t);
  }
}

}  // namespace
}  // namespace incise
