// Voxel clipping in the ray caster (paper section 4) against the exact clip geometry:
// the nearest mask vs the trilinear signed distance, the distance's error as the clip
// texture's spacing shrinks, and a posed clip volume vs re-voxelizing at the new pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "render/clip/clip_resources.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "render/reference/same_representation.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

Scene voxelScene(const VolumeData& data, ClipTechnique t, double spacing) {
  Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 64);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  const double a = 0.5;
  const glm::dmat3 rot(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  s.clip.technique = t;
  s.clip.mode = ClipMode::Cut;
  s.clip.combine = ClipCombine::Union;
  ClipObject sphere, box;
  sphere.shape = ClipShape::sphere(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.8 * r);
  sphere.sdfSpacingMm = spacing;
  box.shape =
      ClipShape::box(data.grid.centre() + glm::dvec3(-0.5, -0.4, -0.3) * r, glm::dvec3(0.35, 0.3, 0.4) * r, rot);
  s.clip.objects = {sphere, box};
  return s;
}

test::ImageError againstExact(RayRenderer& gl, const std::string& name, const Scene& s, const VolumeData& data) {
  const ClipResources clip = resolveClipResources(s, data);
  RenderReport rep;
  const ImageRGBA actual = gl.render(s, data, clip, &rep);
  ReferenceOptions opt;
  opt.stepMm = s.render.stepMm;
  opt.earlyTermination = s.render.earlyTermination;
  const ImageRGBA expected = ReferenceRenderer(opt).render(s, data, nullptr, clip.exact);
  const auto err = test::compareImages(actual, expected);
  test::keepArtifact(name, actual);
  std::printf("[ measure  ] %s vs the exact clip: %s (variant %s, frame %.1f ms)\n", name.c_str(),
              test::reportImages(name, actual, expected, err, false).c_str(), rep.variant.c_str(), rep.frameMs);
  EXPECT_FALSE(err.hasNonFinite) << name;
  EXPECT_EQ(rep.nonFinitePixels, 0) << name;
  return err;
}

// Pixels that differ from the background by more than 1e-3 in any channel.
int touchedPixels(const ImageRGBA& img, const glm::dvec3& bg) {
  int n = 0;
  for (size_t p = 0; p * 4 < img.rgba.size(); ++p)
    for (int c = 0; c < 3; ++c)
      if (std::abs(img.rgba[p * 4 + c] - bg[c]) > 1e-3) {
        ++n;
        break;
      }
  return n;
}

TEST(GlRayVoxel, AStructureThinnerThanTheStepIsNotSteppedOver) {
  // Issue 11: the ray caster probed the clip volume only at step boundaries, so a probe slab
  // thinner than dx vanished at most pixels. A 1 mm slab on a 0.5 mm clip texture, dx 3 mm:
  // the slab must show where the reference (exact slab) shows it.
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 3.0, 64);
  s.clip.mode = ClipMode::Probe;
  ClipObject slab;
  const glm::dvec3 f = s.camera.frame().forward;
  // A slab facing the camera (local z along the view direction), through the centre.
  const glm::dvec3 x = glm::normalize(glm::cross(f, glm::dvec3(0, 0, 1))), y = glm::cross(f, x);
  slab.shape = ClipShape::box(data.grid.centre(), glm::dvec3(100.0, 100.0, 0.5), glm::dmat3(x, y, f));
  slab.sdfSpacingMm = 0.5;
  s.clip.objects = {slab};
  for (ClipTechnique t : {ClipTechnique::VoxelBinary, ClipTechnique::VoxelDistance}) {
    s.clip.technique = t;
    const ClipResources clip = resolveClipResources(s, data);
    RayRenderer gl;
    const ImageRGBA actual = gl.render(s, data, clip, nullptr);
    ReferenceOptions opt;
    opt.stepMm = s.render.stepMm;
    const ImageRGBA expected = ReferenceRenderer(opt).render(s, data, nullptr, clip.exact);
    const int a = touchedPixels(actual, s.render.background), e = touchedPixels(expected, s.render.background);
    std::printf("[ measure  ] thin slab, %s: %d pixels drawn, reference %d\n", clipTechniqueName(t), a, e);
    ASSERT_GT(e, 1000) << "the slab must cover most of the volume's image";
    EXPECT_GT(a, 0.97 * e) << clipTechniqueName(t) << ": the slab was stepped over";
    EXPECT_LT(a, 1.03 * e) << clipTechniqueName(t);
  }
}

TEST(GlRayVoxel, TrilinearDistanceBeatsTheNearestMask) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  RayRenderer gl;
  const auto binary =
      againstExact(gl, "gl-ray-voxel-binary-2mm", voxelScene(data, ClipTechnique::VoxelBinary, 2.0), data);
  const auto distance =
      againstExact(gl, "gl-ray-voxel-distance-2mm", voxelScene(data, ClipTechnique::VoxelDistance, 2.0), data);
  // Measured: binary RMSE 0.0137, max 0.28 (staircase of 2 mm cells); distance RMSE 0.0014,
  // max 0.052 (trilinear rounding of the box's edges).
  EXPECT_LT(distance.rmse, 0.25 * binary.rmse);
  EXPECT_LT(binary.rmse, 0.03);
  EXPECT_LT(distance.rmse, 0.004);
}

TEST(GlRayVoxel, DistanceErrorFallsWithTheClipSpacing) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  RayRenderer gl;
  double prev = 1e9;
  for (double spacing : {4.0, 2.0, 1.0}) {
    const auto e = againstExact(gl, "gl-ray-voxel-distance-" + std::to_string(int(spacing)) + "mm",
                                voxelScene(data, ClipTechnique::VoxelDistance, spacing), data);
    EXPECT_LT(e.rmse, prev) << spacing << " mm";
    prev = e.rmse;
  }
  EXPECT_LT(prev, 0.002);  // measured RMSE 0.0045, 0.0014, 0.00047 at 4, 2, 1 mm
}

TEST(GlRayVoxel, PosedClipVolumeRendersLikeRevoxelizing) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  RayRenderer gl;
  const glm::dvec3 c = data.grid.centre();
  const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), c + glm::dvec3(3.0, -2.0, 1.0)) *
                          glm::rotate(glm::dmat4(1.0), 0.6, glm::normalize(glm::dvec3(1, 2, 3))) *
                          glm::scale(glm::dmat4(1.0), glm::dvec3(0.85)) * glm::translate(glm::dmat4(1.0), -c);
  for (auto t : {ClipTechnique::VoxelDistance, ClipTechnique::VoxelBinary}) {
    // Objects well inside the data's box: the clip grid (the data's box, posed) covers them.
    Scene posed = voxelScene(data, t, 1.5);
    const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
    posed.clip.objects[0].shape->centre = c + glm::dvec3(0.3, -0.3, 0.3) * r;
    posed.clip.objects[0].shape->radius = 0.5 * r;
    posed.clip.objects[1].shape->centre = c + glm::dvec3(-0.35, -0.3, -0.2) * r;
    posed.clip.objects[1].shape->halfExtents = glm::dvec3(0.3, 0.25, 0.35) * r;
    Scene direct = posed;
    for (auto& o : posed.clip.objects) o.transform = pose;
    for (auto& o : direct.clip.objects) {  // the same shapes placed at the pose, voxelized there
      const glm::dmat3 a(pose);
      const double s = std::cbrt(glm::determinant(a));
      o.shape->centre = glm::dvec3(pose * glm::dvec4(o.shape->centre, 1.0));
      o.shape->rotation = (a / s) * o.shape->rotation;
      o.shape->scale *= s;
    }
    const ImageRGBA a = gl.render(posed, data), b = gl.render(direct, data);
    const auto e = test::compareImages(a, b);
    const std::string name = std::string("gl-ray-voxel-posed-") + clipTechniqueName(t);
    const bool failed = e.rmse >= 1e-3;
    std::printf("[ measure  ] %s vs re-voxelized: %s\n", name.c_str(),
                test::reportImages(name, a, b, e, failed).c_str());
    // Different sampling grids of the same posed object: interpolation differences only
    // (measured RMSE 7.6e-5 / max 2.3e-3 distance, 7.0e-4 / 0.011 binary).
    EXPECT_LT(e.rmse, t == ClipTechnique::VoxelDistance ? 1e-3 : 5e-3) << name;
  }
}

TEST(GlRayVoxel, BinaryClipAgreesWithItsSameRepresentationReferenceAtLargeSteps) {
  // Issue 11: with a 5 mm binary clip texture and dx above half a clip voxel (4-8 mm), GL
  // differed from the same-representation reference by RMSE 4e-3 to 7e-3 (bound 1e-3). The
  // mask was probed at points every half clip voxel from the volume's entry, which lies on a
  // clip voxel face, so every other probe sat exactly on a face, where which voxel a point
  // reads is float rounding. Both now walk the voxels (clip_voxel.glsl); measured RMSE
  // 2.3e-6 to 3.2e-6. Both fast-path settings.
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  for (const bool fast : {true, false})
    for (double dx : {4.0, 6.0, 8.0}) {
      Scene s = voxelScene(data, ClipTechnique::VoxelBinary, 5.0);
      s.render.stepMm = dx;
      const ClipResources clip = resolveClipResources(s, data);
      RayRenderer gl;
      gl.setFastPaths(fast);
      RenderReport rep;
      const ImageRGBA actual = gl.render(s, data, clip, &rep);
      const ImageRGBA expected = renderReference(s, data, clip, ReferenceMode::SameRepresentation);
      const auto e = test::compareImages(actual, expected);
      const std::string name = "gl-ray-voxel-binary-5mm-dx" + std::to_string(int(dx)) + (fast ? "-fast" : "-plain");
      std::printf("[ measure  ] %s vs same-representation: %s\n", name.c_str(),
                  test::reportImages(name, actual, expected, e, e.rmse >= 1e-3).c_str());
      EXPECT_LT(e.rmse, 1e-3) << name;
      EXPECT_EQ(rep.intervalOverflowPixels, 0) << name;
    }
}

}  // namespace
}  // namespace incise
