// The ray caster's clip techniques against the CPU reference with the exact clip geometry
// of resolveClipResources (clip.exact): posed analytic shapes and the torus, ray-depth
// clipping of meshes (paper 3.6 in one pass). Meshes are tessellated; the reference
// intersects the same tessellated mesh exactly, so only float depth and rasterization
// (pixel-centre coverage at silhouettes) remain. Tolerances are stated per test.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "io/load.h"
#include "render/reference/same_representation.h"
#include "render/clip/clip_resources.h"
#include "render/common/feature_key.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

struct Measured {
  test::ImageError err;
  RenderReport report;
};

// GL with `clip` vs the reference at the same dx and early termination with clip.exact.
Measured compareWithReference(const std::string& name, const Scene& scene, const VolumeData& data,
                              const ClipResources& clip, double rmseTol, double maxTol) {
  RayRenderer gl;
  Measured m;
  const ImageRGBA actual = gl.render(scene, data, clip, &m.report);
  ReferenceOptions opt;
  opt.stepMm = scene.render.stepMm;
  opt.earlyTermination = scene.render.earlyTermination;
  const ImageRGBA expected = ReferenceRenderer(opt).render(scene, data, nullptr, clip.exact);
  m.err = test::compareImages(actual, expected, 0.02);
  const bool failed = m.err.hasNonFinite || m.err.rmse >= rmseTol || m.err.maxError >= maxTol;
  const std::string what = test::reportImages(name, actual, expected, m.err, failed);
  test::keepArtifact(name, actual);
  std::printf("[ measure  ] %s: %s, > 0.02 at %.4f of pixels, %d peel layers, frame %.1f ms\n", name.c_str(),
              what.c_str(), m.err.fractionOver, m.report.peelLayers, m.report.frameMs);
  EXPECT_FALSE(m.err.hasNonFinite) << what;
  EXPECT_EQ(m.report.nonFinitePixels, 0) << name;
  EXPECT_LT(m.err.rmse, rmseTol) << name << ": " << what;
  EXPECT_LT(m.err.maxError, maxTol) << name << ": " << what;
  return m;
}

glm::dmat4 similarity(const glm::dvec3& t, double angle, const glm::dvec3& axis, double scale) {
  return glm::scale(glm::rotate(glm::translate(glm::dmat4(1.0), t), angle, glm::normalize(axis)), glm::dvec3(scale));
}

TEST(GlRayClip, AnalyticShapesHonourTheObjectTransform) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene scene = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 80);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  const glm::dvec3 c = data.grid.centre();
  scene.clip.technique = ClipTechnique::Analytic;
  scene.clip.mode = ClipMode::Cut;
  ClipObject box, cyl;
  box.shape = ClipShape::box(glm::dvec3(0.0), glm::dvec3(0.5, 0.3, 0.4) * r);
  box.transform = similarity(c + glm::dvec3(0.4, -0.4, 0.3) * r, 0.6, {1, 2, 0.5}, 1.3);
  cyl.shape = ClipShape::cylinder(glm::dvec3(0.0), 0.25 * r, 0.9 * r);
  cyl.transform = similarity(c + glm::dvec3(-0.3, 0.0, -0.2) * r, 1.1, {0.3, 1, 0}, 0.8);
  scene.clip.objects = {box, cyl};
  const ClipResources clip = resolveClipResources(scene, data);
  // Measured on llvmpipe: RMSE 3.5e-6, max 3.0e-4 (float vs double, as the untransformed cases).
  compareWithReference("gl-ray-posed-shapes", scene, data, clip, 1e-5, 1e-3);
}

TEST(GlRayClip, TorusBySphereTracing) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene scene = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 80);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  scene.clip.technique = ClipTechnique::Analytic;
  scene.clip.mode = ClipMode::Cut;
  ClipObject torus;
  torus.shape = ClipShape::torus(glm::dvec3(0.0), 0.6 * r, 0.3 * r);
  torus.transform = similarity(data.grid.centre() + glm::dvec3(0.2, -0.3, 0.5) * r, 0.7, {1, 0, 0.2}, 1.0);
  scene.clip.objects = {torus};
  const ClipResources clip = resolveClipResources(scene, data);
  EXPECT_TRUE(RayRenderer::variantFor(scene).has(Feature::ClipTorus));
  // Bisection to float precision: measured RMSE 1.2e-6, max 2.6e-5.
  compareWithReference("gl-ray-torus", scene, data, clip, 2e-4, 0.05);
}

// --- ClipTechnique::RayDepth -----------------------------------------------------------

Scene depthScene(const VolumeData& data, Projection p = Projection::Perspective, int size = 80) {
  Scene s = test::phantomScene(data, "fig9", p, 0.5, size);
  s.clip.technique = ClipTechnique::RayDepth;
  return s;
}

ClipObject shapeObject(const ClipShape& shape, const glm::dmat4& transform = glm::dmat4(1.0)) {
  ClipObject o;
  o.shape = shape;
  o.transform = transform;
  return o;
}

// The analytic shapes tessellated (detail 96) and peeled vs the reference on the same mesh
// (procedural shapes become meshes for depth techniques; clip.exact keeps the exact shapes,
// so the reference here gets the tessellated meshes explicitly).
ClipResources meshResources(const Scene& scene, const VolumeData& data) {
  ClipResources res = resolveClipResources(scene, data);
  res.exact = peeledMeshClipGeometry(scene, res);
  return res;
}

TEST(GlRayDepth, SphereCutAndBoxProbeMatchTheReference) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  const glm::dvec3 c = data.grid.centre();
  for (auto proj : {Projection::Perspective, Projection::Orthographic}) {
    Scene scene = depthScene(data, proj);
    scene.clip.mode = ClipMode::Cut;
    scene.clip.objects = {shapeObject(ClipShape::sphere(c + glm::dvec3(0.3, -0.3, 0.3) * r, 0.9 * r))};
    const std::string p = proj == Projection::Perspective ? "persp" : "ortho";
    // Grazing rays at the silhouette: pixel-centre coverage agrees with the exact ray-mesh
    // test; measured RMSE <= 7.6e-6, max <= 7.5e-4 (float window depth; all RayDepth cases).
    compareWithReference("gl-ray-depth-sphere-cut-" + p, scene, data, meshResources(scene, data), 2e-4, 0.03);
    scene.clip.mode = ClipMode::Probe;
    scene.clip.combine = ClipCombine::Intersection;
    scene.clip.objects.push_back(shapeObject(ClipShape::box(c, glm::dvec3(0.7, 0.5, 0.6) * r),
                                             similarity(glm::dvec3(0.0), 0.5, {0, 0, 1}, 1.0)));
    compareWithReference("gl-ray-depth-intersection-probe-" + p, scene, data, meshResources(scene, data), 2e-4, 0.03);
  }
}

TEST(GlRayDepth, TorusEdgeOnHasExactlyFourLayers) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene scene = depthScene(data, Projection::Orthographic, 64);
  scene.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 0.0, 0.0);  // looks along +y
  scene.camera.projection = Projection::Orthographic;
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  // Axis along world z (image up): every ray through the ring's plane crosses both tubes.
  scene.clip.objects = {shapeObject(ClipShape::torus(data.grid.centre(), 0.6 * r, 0.25 * r))};
  scene.clip.mode = ClipMode::Cut;
  const Measured m =
      compareWithReference("gl-ray-depth-torus-edge-on", scene, data, meshResources(scene, data), 2e-4, 0.03);
  EXPECT_EQ(m.report.peelLayers, 4);
  EXPECT_EQ(m.report.capHitPixels, 0);
}

TEST(GlRayDepth, CameraInsideAClipSphere) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene scene = depthScene(data);
  const glm::dvec3 eye = scene.camera.frame().eye;
  // Centred on the eye, reaching a third into the volume: the near plane closes it.
  const double radius = glm::length(data.grid.centre() - eye) - 0.15 * data.grid.diagonal();
  scene.clip.objects = {shapeObject(ClipShape::sphere(eye, radius))};
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    scene.clip.mode = mode;
    compareWithReference(std::string("gl-ray-depth-camera-inside-") + (mode == ClipMode::Cut ? "cut" : "probe"), scene,
                         data, meshResources(scene, data), 2e-4, 0.03);
  }
}

TEST(GlRayDepth, CoincidentFacesPeelAsSeparateLayers) {
  // Issue 11: two clip objects with the same surface give every pixel two fragments at
  // exactly the same depth. Peeling that discarded z <= previous kept one of them, so the
  // other object's winding count stayed 0 and the intersection probe drew nothing.
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  Scene scene = depthScene(data);
  const ClipShape s = ClipShape::sphere(data.grid.centre() + glm::dvec3(0.2, -0.2, 0.2) * r, 0.7 * r);
  scene.clip.objects = {shapeObject(s), shapeObject(s)};
  for (ClipCombine combine : {ClipCombine::Intersection, ClipCombine::Union})
    for (ClipMode mode : {ClipMode::Probe, ClipMode::Cut}) {
      scene.clip.combine = combine;
      scene.clip.mode = mode;
      const std::string name = std::string("gl-ray-depth-coincident-") +
                               (combine == ClipCombine::Union ? "union-" : "intersection-") +
                               (mode == ClipMode::Cut ? "cut" : "probe");
      const Measured m = compareWithReference(name, scene, data, meshResources(scene, data), 2e-4, 0.03);
      EXPECT_EQ(m.report.peelLayers, 4) << name << ": each object's front and back are their own layers";
    }
}

// `n` cubes of edge 1.5 mm, 3 mm apart along the line through `c` in direction `dir`, as
// one mesh (one clip object with n components).
TriangleMesh cubeRow(const glm::dvec3& c, const glm::dvec3& dir, int n) {
  TriangleMesh all;
  for (int i = 0; i < n; ++i) {
    const TriangleMesh cube = ClipShape::box(c + (i - 0.5 * (n - 1)) * 3.0 * dir, glm::dvec3(0.75)).mesh(4);
    const uint32_t base = uint32_t(all.vertices.size());
    all.vertices.insert(all.vertices.end(), cube.vertices.begin(), cube.vertices.end());
    for (auto t : cube.triangles) all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return all;
}

TEST(GlRayDepth, MoreIntervalsThanTheRayKeepsAreReportedPerPixel) {
  // Issue 11: a ray keeps MAX_INTERVALS (16) visible intervals while max_peel_layers
  // allows 64 layers (up to 33 intervals); the rest were dropped silently. Now every pixel
  // that drops one is counted in the report, and the image is right where none drops.
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene scene = depthScene(data, Projection::Orthographic, 48);
  scene.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 0.0, 0.0);
  scene.camera.projection = Projection::Orthographic;
  scene.camera.orthoHeight = 24.0;
  scene.clip.maxPeelLayers = 64;
  scene.clip.mode = ClipMode::Probe;
  const glm::dvec3 forward = scene.camera.frame().forward;
  // One clip object (the renderers take its geometry from the resources below).
  scene.clip.objects = {shapeObject(ClipShape::box(data.grid.centre(), glm::dvec3(1.0)))};
  for (int cubes : {12, 20}) {
    ClipResources res;
    // Off the pixel grid by a fraction of a pixel (0.5 mm): no cube edge through a pixel centre.
    res.gl.meshes = {cubeRow(data.grid.centre() + glm::dvec3(0.13, 0.0, 0.07), forward, cubes)};
    res.gl.poses = {glm::dmat4(1.0)};
    ClipSettings meshesOnly = scene.clip;
    meshesOnly.objects.clear();
    res.exact = exactClipGeometry(meshesOnly, res.gl.meshes);
    RayRenderer gl;
    RenderReport report;
    const ImageRGBA img = gl.render(scene, data, res, &report);
    std::printf("[ measure  ] %d cubes in a row: %d layers, %ld pixels over the interval limit\n", cubes,
                report.peelLayers, report.intervalOverflowPixels);
    EXPECT_EQ(report.peelLayers, 2 * cubes);
    EXPECT_EQ(report.capHitPixels, 0);
    if (cubes <= kMaxDepthIntervals) {
      EXPECT_EQ(report.intervalOverflowPixels, 0);
      compareWithReference("gl-ray-depth-cube-row-12", scene, data, res, 2e-4, 0.03);
    } else {
      // The cubes' 1.5 mm face covers 3 x 3 pixels at 0.5 mm per pixel.
      EXPECT_GE(report.intervalOverflowPixels, 4);
      EXPECT_LE(report.intervalOverflowPixels, 16);
      bool warned = false;
      for (const auto& w : report.warnings) warned = warned || w.find("visible clip intervals") != std::string::npos;
      EXPECT_TRUE(warned) << "the report must warn about the dropped intervals";
      EXPECT_NE(report.toJson().find("\"interval_overflow_pixels\": " + std::to_string(report.intervalOverflowPixels)),
                std::string::npos)
          << report.toJson();
    }
    (void)img;
  }
}

TEST(GlRayDepth, BoxOutsideTheVolumeAndThroughTheNearPlane) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene scene = depthScene(data);
  const Camera::Frame f = scene.camera.frame();
  // From behind the eye to the volume's centre, off to one side so part of it misses the volume.
  const glm::dvec3 mid = 0.5 * (f.eye + data.grid.centre()) + 0.2 * data.grid.diagonal() * f.right;
  const double half = 0.5 * glm::length(data.grid.centre() - f.eye) + 5.0;
  const glm::dmat3 rot(f.right, f.up, -f.forward);
  scene.clip.objects = {
      shapeObject(ClipShape::box(mid, glm::dvec3(0.3 * data.grid.diagonal(), 0.25 * data.grid.diagonal(), half), rot))};
  scene.clip.mode = ClipMode::Cut;
  compareWithReference("gl-ray-depth-box-near-plane", scene, data, meshResources(scene, data), 2e-4, 0.03);
}

TEST(GlRayDepth, StanfordBunnyOverTheFig9Phantom) {
  const std::string rel = "meshes/stanford-bunny-npm/bunny_from_npm.obj";
  if (!test::hasSharedData(rel)) GTEST_SKIP() << "../shared/data/" << rel << " is absent";
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);
  Scene scene = depthScene(data, Projection::Perspective, 80);
  TriangleMesh bunny = loadMesh(test::sharedData(rel));
  glm::dvec3 lo, hi;
  bunny.bounds(lo, hi);
  const double scale = 0.9 * data.grid.diagonal() / std::sqrt(3.0) / std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  ClipObject o;
  o.meshPath = test::sharedData(rel);
  o.transform =
      glm::translate(glm::dmat4(1.0), data.grid.centre() + glm::dvec3(0.1, -0.1, 0.0) * data.grid.diagonal()) *
      glm::rotate(glm::dmat4(1.0), 1.5707963, glm::dvec3(1, 0, 0)) * glm::scale(glm::dmat4(1.0), glm::dvec3(scale)) *
      glm::translate(glm::dmat4(1.0), -0.5 * (lo + hi));
  scene.clip.objects = {o};
  // The bunny from the shared data repairs into a closed mesh (mesh_repair_test checks that
  // too): an exception from resolving it is a failure of the repair, not a reason to skip.
  ClipResources clip;
  try {
    clip = resolveClipResources(scene, data);
  } catch (const std::exception& e) {
    FAIL() << "the bunny is not usable for depth clipping: " << e.what();
  }
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    scene.clip.mode = mode;
    // Measured: RMSE 2.3e-6 / 4.1e-7, max 2.2e-4 / 2.6e-5 (cut / probe); bounds leave room for
    // silhouette pixels on other rasterizers.
    const Measured m = compareWithReference(
        std::string("gl-ray-depth-bunny-") + (mode == ClipMode::Cut ? "cut" : "probe"), scene, data, clip, 1e-3, 0.15);
    EXPECT_GE(m.report.peelLayers, 2);
    EXPECT_LT(m.err.fractionOver, 0.01);
  }
}

}  // namespace
}  // namespace incise
