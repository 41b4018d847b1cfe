// Hard cases of issue 11, GL against the CPU reference: each test says in its comment what
// could go wrong and why it does not. Every case asserts
//   - GL within a stated tolerance of the reference (same dx, same early termination, the
//     same clip geometry: meshes for depth techniques, exact shapes otherwise),
//   - no NaN or Inf in any channel of either image, none counted in the report,
//   - the same image bit for bit on a second frame and from a fresh renderer.
// Small on purpose (32^3 volumes, 32-48 pixel images): the file runs in seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "render/reference/same_representation.h"
#include "render/clip/clip_resources.h"
#include "render/common/feature_key.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/mesh_intervals.h"
#include "render/reference/reference_renderer.h"
#include "render/slice/slice_renderer.h"
#include "segmentation/phantoms.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"
#include "tests/support/mesh_test_util.h"

namespace incise {
namespace {

bool allFinite(const ImageRGBA& img) {
  return std::all_of(img.rgba.begin(), img.rgba.end(), [](float v) { return std::isfinite(v); });
}

bool identical(const ImageRGBA& a, const ImageRGBA& b) {
  return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

struct Judged {
  ImageRGBA gl, ref;
  RenderReport report;
  test::ImageError err;
};

enum class Gl { Ray, Slice };

ImageRGBA renderGl(Gl which, const Scene& scene, const VolumeData& data, const ClipResources& clip,
                   RenderReport* report, int frames) {
  ImageRGBA img;
  if (which == Gl::Ray) {
    RayRenderer r;
    for (int f = 0; f < frames; ++f) img = r.render(scene, data, clip, report);
  } else {
    SliceRenderer r;
    for (int f = 0; f < frames; ++f) img = r.render(scene, data, clip.gl, report);
  }
  return img;
}

// GL (`which`) against the reference with `clip.exact`; asserts the tolerances, finiteness
// and repeatability.
Judged judge(const std::string& name, const Scene& scene, const VolumeData& data, const ClipResources& clip,
             double rmseTol, double maxTol, Gl which = Gl::Ray) {
  Judged j;
  // Second frame of one renderer (cached programs, textures and layers) ...
  j.gl = renderGl(which, scene, data, clip, &j.report, 2);
  // ... and a fresh renderer give the first frame's image, bit for bit.
  RenderReport fresh;
  const ImageRGBA again = renderGl(which, scene, data, clip, &fresh, 1);
  ReferenceOptions opt;
  opt.stepMm = scene.render.stepMm;
  opt.earlyTermination = scene.render.earlyTermination;
  j.ref = ReferenceRenderer(opt).render(scene, data, nullptr, clip.exact);
  const ImageRGBA refAgain = ReferenceRenderer(opt).render(scene, data, nullptr, clip.exact);
  j.err = test::compareImages(j.gl, j.ref, 0.02);
  const bool failed = j.err.hasNonFinite || j.err.rmse >= rmseTol || j.err.maxError >= maxTol;
  const std::string what = test::reportImages("hard-" + name, j.gl, j.ref, j.err, failed);
  std::printf("[ measure  ] %s (%s, %d layers)\n", what.c_str(), j.report.variant.c_str(), j.report.peelLayers);
  EXPECT_TRUE(allFinite(j.gl)) << name;
  EXPECT_TRUE(allFinite(j.ref)) << name;
  EXPECT_EQ(j.report.nonFinitePixels, 0) << name;
  EXPECT_TRUE(identical(j.gl, again)) << name << ": a fresh renderer draws another image";
  EXPECT_TRUE(identical(j.ref, refAgain)) << name << ": the reference is not repeatable";
  EXPECT_LT(j.err.rmse, rmseTol) << what;
  EXPECT_LT(j.err.maxError, maxTol) << what;
  return j;
}

// The scene's clip objects as the GL renderers get them, with the reference judging the
// same tessellated meshes (depth techniques) instead of the exact shapes.
ClipResources sameMeshes(const Scene& scene, const VolumeData& data) {
  ClipResources res = resolveClipResources(scene, data);
  res.exact = peeledMeshClipGeometry(scene, res);
  return res;
}

ClipObject shapeObject(const ClipShape& shape) {
  ClipObject o;
  o.shape = shape;
  return o;
}

// fig9 at 32^3 (1 mm voxels, centred at the origin, extent [-16, 16] mm), 32 x 32 pixels.
Scene smallScene(const VolumeData& data, Projection p = Projection::Perspective, double dx = 0.5, int px = 32) {
  return test::phantomScene(data, "fig9", p, dx, px);
}

// Looking along +y (azimuth 0, elevation 0), orthographic: eye depth is world y minus the
// eye's y, window depth is linear in it.
Scene frontOrtho(const VolumeData& data, double dx, int px = 32) {
  Scene s = smallScene(data, Projection::Orthographic, dx, px);
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 0.0, 0.0);
  s.camera.projection = Projection::Orthographic;
  s.camera.orthoHeight = 40.0;
  return s;
}

// The slice renderer's tolerance (slice_clipping_test): slices sample at fixed planes and
// clip per fragment, so the reference differs by up to one slice at every clip surface.
constexpr double kSliceRmse = 0.02, kSliceMax = 0.35;
// The ray caster's tolerance on the same mesh / shape: float vs double, window depth in
// float (measured RMSE <= 1e-5 in gl_ray_clip_test; silhouette pixels allowed up to 0.03).
constexpr double kRayRmse = 2e-4, kRayMax = 0.03;

// --- the 1/z mapping (paper 3.4) -------------------------------------------------------

// g(z) = 0.5 z_scale / (z - z_mid) + 0.5 divides by zero where a slice lies exactly at
// z_mid and by ~0 / ~0 where a ray grazes the clip box (z_scale -> 0). The shader treats
// z == z_mid as inside (removed: the midpoint of [z_front, z_back] is inside a convex
// object) and z_scale <= 0 as no object, so neither yields NaN or a wrong pixel. Here the
// box's mid plane is exactly a slice plane (orthographic: z_mid is the mid eye depth) and
// the same box is flattened to 0.02 mm, seen edge-on.
TEST(HardCases, InverseZAtZMidAndOnGrazingRays) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  const double dx = 0.5;
  Scene s = frontOrtho(data, dx);
  // Slices sit at eye depth zMin + (k + 0.5) dx with zMin the volume's front face (y = -16).
  const double slice10 = -16.0 + 10.5 * dx;
  s.clip.technique = ClipTechnique::InverseZ;
  s.clip.mode = ClipMode::Cut;
  for (double halfY : {4.0 * dx, 0.01}) {
    s.clip.objects = {shapeObject(ClipShape::box(glm::dvec3(2.3, slice10, 1.7), glm::dvec3(9.0, halfY, 8.0)))};
    judge(halfY > 1.0 ? "inverse-z-box-mid-on-a-slice" : "inverse-z-grazing-flat-box", s, data, sameMeshes(s, data),
          kSliceRmse, kSliceMax, Gl::Slice);
  }
  // Perspective: rays graze the sphere's silhouette over a whole ring of pixels.
  Scene p = smallScene(data, Projection::Perspective, dx);
  p.clip.technique = ClipTechnique::InverseZ;
  p.clip.mode = ClipMode::Cut;
  p.clip.objects = {shapeObject(ClipShape::sphere(glm::dvec3(3, -4, 3), 11.0))};
  judge("inverse-z-sphere-silhouette", p, data, sameMeshes(p, data), kSliceRmse, kSliceMax, Gl::Slice);
}

// --- coincident surfaces ---------------------------------------------------------------

// A clip plane exactly on a slice plane: every fragment of that slice is a tie between
// inside and outside. Whichever way the float depth test breaks it, only that one slice
// (weight dx) moves, never a whole ray; the single-boundary, two-pass and multipass tests
// must all stay within the slice tolerance.
TEST(HardCases, ClipPlaneCoincidentWithASlicePlane) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  const double dx = 0.5;
  Scene s = frontOrtho(data, dx);
  const double slice12 = -16.0 + 12.5 * dx;
  for (ClipTechnique t : {ClipTechnique::SingleBoundary, ClipTechnique::TwoPass, ClipTechnique::Multipass})
    for (double side : {-1.0, 1.0}) {
      // The eye in the half-space (side +1, removing y < slice12) is the single boundary's
      // blind spot (it sees the back face only: paper Fig. 9h), not a coincidence case.
      if (t == ClipTechnique::SingleBoundary && side > 0.0) continue;
      s.clip.technique = t;
      s.clip.mode = ClipMode::Cut;
      // Inside is the side against the normal: side -1 removes y > slice12, +1 y < slice12.
      s.clip.objects = {shapeObject(ClipShape::halfSpace(glm::dvec3(0, slice12, 0), glm::dvec3(0, side, 0)))};
      judge(std::string("plane-on-a-slice-") + clipTechniqueName(t) + (side > 0 ? "-front-removed" : "-back-removed"),
            s, data, sameMeshes(s, data), kSliceRmse, kSliceMax, Gl::Slice);
    }
}

// A clip box face exactly on the volume's front face: the visible interval starts where
// the volume's does (t_clip == t_volume), a zero-length interval or an empty first step
// if the comparison goes the wrong way. Both renderers intersect [t_volume] with the clip
// intervals and drop empty ones, so the image is the reference's. Probe (the kept part
// starts at the shared face) and cut (the removed part ends there), analytic and meshes.
TEST(HardCases, ClipSurfaceCoincidentWithAVolumeFace) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  Scene s = frontOrtho(data, 0.5);
  const ClipShape box = ClipShape::box(glm::dvec3(-2.0, -8.0, 1.0), glm::dvec3(9.0, 8.0, 10.0));  // y from -16
  s.clip.objects = {shapeObject(box)};
  for (ClipTechnique t : {ClipTechnique::Analytic, ClipTechnique::RayDepth})
    for (ClipMode mode : {ClipMode::Probe, ClipMode::Cut}) {
      s.clip.technique = t;
      s.clip.mode = mode;
      const std::string name =
          std::string("box-on-volume-face-") + clipTechniqueName(t) + (mode == ClipMode::Probe ? "-probe" : "-cut");
      judge(name, s, data, t == ClipTechnique::RayDepth ? sameMeshes(s, data) : resolveClipResources(s, data),
            t == ClipTechnique::Analytic ? 1e-5 : kRayRmse, t == ClipTechnique::Analytic ? 1e-3 : kRayMax);
    }
}

// Two clip boxes sharing a face (union, probe): one interval ends where the next begins,
// at the same t, and for meshes a back face and a front face peel at the same depth.
// Union merges touching intervals; the winding counts are per object, so the order the
// coincident faces peel in cannot drop the seam. The image must be the one box's that
// the two make up, for the analytic and the ray-depth technique.
TEST(HardCases, ClipSurfaceCoincidentWithAnotherClipSurface) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  Scene s = smallScene(data, Projection::Perspective, 0.5);
  const ClipShape left = ClipShape::box(glm::dvec3(-4.0, -3.0, 2.0), glm::dvec3(5.0, 9.0, 8.0));
  const ClipShape right = ClipShape::box(glm::dvec3(6.0, -3.0, 2.0), glm::dvec3(5.0, 9.0, 8.0));
  const ClipShape whole = ClipShape::box(glm::dvec3(1.0, -3.0, 2.0), glm::dvec3(10.0, 9.0, 8.0));
  s.clip.mode = ClipMode::Probe;
  s.clip.combine = ClipCombine::Union;
  for (ClipTechnique t : {ClipTechnique::Analytic, ClipTechnique::RayDepth}) {
    s.clip.technique = t;
    s.clip.objects = {shapeObject(left), shapeObject(right)};
    const bool mesh = t == ClipTechnique::RayDepth;
    const Judged two = judge(std::string("abutting-boxes-") + clipTechniqueName(t), s, data,
                             mesh ? sameMeshes(s, data) : resolveClipResources(s, data), mesh ? kRayRmse : 1e-5,
                             mesh ? kRayMax : 1e-3);
    Scene one = s;
    one.clip.objects = {shapeObject(whole)};
    const Judged single = judge(std::string("the-one-box-") + clipTechniqueName(t), one, data,
                                mesh ? sameMeshes(one, data) : resolveClipResources(one, data), mesh ? kRayRmse : 1e-5,
                                mesh ? kRayMax : 1e-3);
    const test::ImageError seam = test::compareImages(two.gl, single.gl);
    std::printf("[ measure  ] %s: two abutting boxes vs one box: RMSE %.3g, max %.3g\n", clipTechniqueName(t),
                seam.rmse, seam.maxError);
    EXPECT_LT(seam.rmse, mesh ? kRayRmse : 1e-5) << clipTechniqueName(t);
    EXPECT_LT(seam.maxError, mesh ? kRayMax : 1e-3) << clipTechniqueName(t);
  }
}

// --- the camera inside things, clip meshes through near and far --------------------------

// The eye inside the clip sphere and inside the volume: rays start inside both. A depth
// technique sees no front face for the sphere (the ray starts inside, so the winding starts
// at 1); the analytic test starts at the near plane with the sphere's interval clipped to
// it. The volume interval starts at the near plane, not at a face behind the eye.
TEST(HardCases, CameraInsideTheClipObjectAndInsideTheVolume) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  Scene s = smallScene(data, Projection::Perspective, 0.5);
  s.camera.target = glm::dvec3(1.0, 2.0, -1.0);
  s.camera.distance = 9.0;  // the eye is 9 mm from the target: inside the 32 mm cube
  s.camera.nearMm = 0.5;
  s.camera.fovYDeg = 70.0;
  const glm::dvec3 eye = s.camera.frame().eye;
  const glm::dvec3 eyeIndex = data.grid.toIndex(eye);
  for (int a = 0; a < 3; ++a) ASSERT_LT(std::abs(eyeIndex[a] - 15.5), 15.5) << "the eye must be inside the volume";
  // Unclipped, the eye inside the volume.
  judge("eye-inside-the-volume", s, data, ClipResources{}, 1e-5, 1e-3);
  s.clip.objects = {shapeObject(ClipShape::sphere(eye + glm::dvec3(0.5, 1.0, -0.5), 6.0))};
  for (ClipTechnique t : {ClipTechnique::Analytic, ClipTechnique::RayDepth})
    for (ClipMode mode : {ClipMode::Probe, ClipMode::Cut}) {
      s.clip.technique = t;
      s.clip.mode = mode;
      const bool mesh = t == ClipTechnique::RayDepth;
      judge(
          std::string("eye-inside-the-sphere-") + clipTechniqueName(t) + (mode == ClipMode::Probe ? "-probe" : "-cut"),
          s, data, mesh ? sameMeshes(s, data) : resolveClipResources(s, data), mesh ? kRayRmse : 1e-5,
          mesh ? kRayMax : 1e-3);
    }
}

// A clip box from behind the eye to beyond the far plane: its front faces are clipped by
// the near plane and its back faces by the far plane. Without depth clamping the peel
// would lose both and the winding would start (and end) wrong; clamped, the ray starts
// inside at the near plane and stays inside through the far plane. The far plane here
// cuts the volume, which both renderers march to its end regardless (the far plane bounds
// only rasterized clip geometry).
TEST(HardCases, ClipMeshCrossingTheNearAndTheFarPlane) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  Scene s = smallScene(data, Projection::Perspective, 0.5);
  const Camera::Frame f = s.camera.frame();
  const double toCentre = glm::length(data.grid.centre() - f.eye);
  s.camera.farMm = toCentre;  // through the middle of the volume
  // A box along the view axis, off to one side, from 20 mm behind the eye to 40 mm past far.
  const double len = toCentre + 60.0;
  const glm::dvec3 mid = f.eye + f.forward * (0.5 * len - 20.0) + 4.0 * f.right;
  const glm::dmat3 rot(f.right, f.up, -f.forward);
  s.clip.technique = ClipTechnique::RayDepth;
  s.clip.objects = {shapeObject(ClipShape::box(mid, glm::dvec3(6.0, 5.0, 0.5 * len), rot))};
  for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
    s.clip.mode = mode;
    judge(std::string("box-through-near-and-far-") + (mode == ClipMode::Cut ? "cut" : "probe"), s, data,
          sameMeshes(s, data), kRayRmse, kRayMax);
  }
}

// --- depth complexity --------------------------------------------------------------------

// `n` 1.5 mm cubes in a row along `dir`, 3 mm apart (one mesh).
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

// Per pixel, from the exact geometry: how many mesh crossings a ray has beyond its near
// plane, and how many visible (inside and in the volume) intervals it has in probe mode.
struct Complexity {
  long pixelsOverLayers = 0, pixelsOverIntervals = 0;
};
Complexity exactComplexity(const Scene& s, const VolumeData& data, const ClipResources& res, int layerCap,
                           int intervalCap) {
  Complexity c;
  const MeshIntervals mesh(res.gl.meshes[0]);
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      glm::dvec3 o, d;
      s.camera.ray(x, y, s.render.width, s.render.height, o, d);
      const double tNear = s.camera.nearT(d);
      long layers = 0;
      for (const auto& h : mesh.hits(o, d)) layers += h.t > tNear;
      c.pixelsOverLayers += layers > layerCap;
      double t0 = 0, t1 = 0;
      if (!intersectVolume(data.grid, o, d, t0, t1)) continue;
      const auto in = res.exact.inside(o, d, std::max(t0, tNear), t1);
      c.pixelsOverIntervals += long(in.size()) > intervalCap;
    }
  return c;
}

// More depth layers than clip.max_peel_layers, and more visible intervals than the ray
// caster keeps (kMaxDepthIntervals): the image is wrong at those pixels by construction.
// What must not happen is that it is silently wrong: the report counts exactly the pixels
// that the exact geometry says are over each limit (and warns), and every other pixel
// matches the reference.
TEST(HardCases, DepthComplexityAboveThePeelCapAndTheIntervalLimitIsReportedPerPixel) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 64);  // 18 cubes 3 mm apart fit in 64 mm
  Scene s = frontOrtho(data, 0.5, 32);
  s.camera.orthoHeight = 16.0;  // 0.5 mm pixels
  s.clip.technique = ClipTechnique::RayDepth;
  s.clip.mode = ClipMode::Probe;
  s.clip.objects = {shapeObject(ClipShape::box(data.grid.centre(), glm::dvec3(1.0)))};  // replaced below
  const glm::dvec3 forward = s.camera.frame().forward;
  struct Case {
    int cubes, cap;
  };
  for (const Case k : {Case{4, 6}, Case{9, 64}}) {  // 8 layers over a cap of 6; 9 intervals, the limit 16 not hit
    for (int extra : {0, 9}) {                      // 18 cubes: over the interval limit
      const int cubes = k.cubes + extra;
      if (cubes > 10 && k.cap < 64) continue;
      s.clip.maxPeelLayers = k.cap;
      ClipResources res;
      // Off the pixel grid by a fraction of a pixel: no cube edge through a pixel centre.
      res.gl.meshes = {cubeRow(data.grid.centre() + glm::dvec3(0.13, 0.0, 0.07), forward, cubes)};
      res.gl.poses = {glm::dmat4(1.0)};
      ClipSettings meshesOnly = s.clip;
      meshesOnly.objects.clear();
      res.exact = exactClipGeometry(meshesOnly, res.gl.meshes);
      const Complexity want = exactComplexity(s, data, res, k.cap, kMaxDepthIntervals);
      RayRenderer gl;
      RenderReport report;
      const ImageRGBA img = gl.render(s, data, res, &report);
      std::printf("[ measure  ] %d cubes, cap %d: cap-hit pixels %ld (exact %ld), interval overflow %ld (exact %ld)\n",
                  cubes, k.cap, report.capHitPixels, want.pixelsOverLayers, report.intervalOverflowPixels,
                  want.pixelsOverIntervals);
      EXPECT_TRUE(allFinite(img));
      EXPECT_EQ(report.capHitPixels, want.pixelsOverLayers) << cubes << " cubes, cap " << k.cap;
      EXPECT_EQ(report.intervalOverflowPixels, want.pixelsOverIntervals) << cubes << " cubes";
      if (want.pixelsOverLayers > 0 || want.pixelsOverIntervals > 0) {
        EXPECT_FALSE(report.warnings.empty()) << "over a limit without a warning";
      } else {
        judge("cube-row-" + std::to_string(cubes), s, data, res, kRayRmse, kRayMax);
      }
    }
  }
}

// --- the surface model on slivers --------------------------------------------------------

// The surface model (5.5) draws the clip surface as a lit layer of virtual thickness dx_srf
// before the interval behind it. Drawn at full thickness whatever the interval's length, a
// sliver of the clip object (a ray grazing its silhouette) jumps from nothing to a full layer:
// rasterized depth layers and exact ray-mesh hits disagree on such rays (llvmpipe snaps
// vertices to 1/256 pixel), and the feature matrix found a 0.034 mm sliver of a segment
// probe drawn by the reference and missed by GL (max error 0.34 at one pixel). The layer's
// thickness is min(dx_srf, len) instead (optics::surfaceLayerThickness, both renderers and
// the reference): here a probe slab seen face-on, 0.02 / 0.5 / 2 / 6 mm thick, dx_srf 2 mm.
// The layer grows with the slab up to dx_srf, then stays; GL matches the reference for the
// analytic slab, its mesh (ray-depth) and the slice renderer's multipass.
TEST(HardCases, TheSurfaceModelsLayerIsNoThickerThanTheSliverBehindIt) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  Scene s = frontOrtho(data, 0.5);
  s.shading.enabled = true;
  s.shading.clipSurface = ClipSurfaceModel::Surface;
  s.shading.layerThicknessMm = 2.0;
  s.clip.mode = ClipMode::Probe;
  s.render.background = glm::dvec3(0.0);
  const auto contrast = [](const ImageRGBA& img) {  // the centre pixel against the black background
    const float* p = img.at(img.width / 2, img.height / 2);
    return double(p[0] + p[1] + p[2]);
  };
  for (ClipTechnique t : {ClipTechnique::Analytic, ClipTechnique::RayDepth, ClipTechnique::Multipass}) {
    s.clip.technique = t;
    std::vector<double> seen;
    for (double thick : {0.02, 0.5, 2.0, 6.0}) {
      s.clip.objects = {shapeObject(ClipShape::box(glm::dvec3(0.5, 0.0, 0.5), glm::dvec3(10.0, thick / 2, 10.0)))};
      const std::string name = std::string("surface-layer-slab-") + clipTechniqueName(t) + "-" + std::to_string(thick);
      const bool slice = t == ClipTechnique::Multipass, analytic = t == ClipTechnique::Analytic;
      const Judged j = judge(name, s, data, analytic ? resolveClipResources(s, data) : sameMeshes(s, data),
                             slice      ? kSliceRmse
                             : analytic ? 1e-5
                                        : kRayRmse,
                             slice      ? kSliceMax
                             : analytic ? 1e-3
                                        : kRayMax,
                             slice ? Gl::Slice : Gl::Ray);
      seen.push_back(contrast(j.gl));
      std::printf("[ measure  ] %s: centre pixel %.4f (reference %.4f)\n", name.c_str(), contrast(j.gl),
                  contrast(j.ref));
    }
    const std::string tn = clipTechniqueName(t);
    EXPECT_GT(seen[2], 0.02) << tn << ": the 2 mm slab's layer must show";
    EXPECT_LT(seen[0], 0.05 * seen[2]) << tn << ": a 0.02 mm sliver drew (nearly) a full layer";
    EXPECT_LT(seen[0], seen[1]) << tn;
    EXPECT_LT(seen[1], seen[2]) << tn;
  }
}

// --- the step dx ---------------------------------------------------------------------------

// dx -> 0: thousands of steps per ray, each alpha tiny; float accumulation of T and colour
// must not drift from the double reference. dx large (bigger than the clip object and
// most of the volume): one or two steps per interval, the last one shortened; intervals
// shorter than dx must still get their true length. Both at the reference's dx.
TEST(HardCases, StepTowardsZeroAndLargerThanTheClipObject) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  for (double dx : {0.02, 12.0}) {
    Scene s = smallScene(data, Projection::Perspective, dx);
    s.clip.technique = ClipTechnique::Analytic;
    s.clip.mode = ClipMode::Cut;
    s.clip.objects = {shapeObject(ClipShape::sphere(glm::dvec3(4, -5, 4), 9.0))};
    // Measured: see the printed RMSE; float rounding over 1600 steps stays below 1e-5.
    judge("dx-" + std::to_string(dx), s, data, resolveClipResources(s, data), 2e-5, 2e-3);
  }
}

// --- transfer functions at the extremes ------------------------------------------------------

TransferFunction uniformTf(double opacity) {
  TransferFunction tf;
  tf.window = 1.0;
  tf.level = 0.5;
  tf.points = {{0.0, glm::dvec3(0.9, 0.6, 0.3), opacity}, {1.0, glm::dvec3(0.3, 0.7, 0.9), opacity}};
  return tf;
}

// Very opaque (opacity 0.999 per mm: alpha ~ 1 in one step, T underflows towards 0 and
// early termination decides) and very transparent (1e-6 per mm: alpha ~ 5e-7 a step,
// where 1 - exp(-x) in float keeps one or two digits: exp(-x) rounds to a float within
// 6e-8 of 1). The transparent image is the
// background plus a faint signal; the test judges that signal relative to its size, so
// a loss of precision in the opacity correction shows even though it is tiny in absolute
// terms.
TEST(HardCases, VeryOpaqueAndVeryTransparentTransferFunctions) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  Scene s = smallScene(data, Projection::Perspective, 0.5);
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Cut;
  s.clip.objects = {shapeObject(ClipShape::sphere(glm::dvec3(4, -5, 4), 9.0))};
  s.tf = uniformTf(0.999);
  judge("tf-very-opaque", s, data, resolveClipResources(s, data), 1e-5, 1e-3);
  s.tf = uniformTf(1e-6);
  s.render.background = glm::dvec3(0.0);  // the image is the signal alone
  const Judged t = judge("tf-very-transparent", s, data, resolveClipResources(s, data), 1e-5, 1e-3);
  double signal = 0.0, worstRelative = 0.0;
  for (size_t i = 0; i < t.ref.rgba.size(); ++i)
    if (i % 4 != 3) signal = std::max(signal, double(t.ref.rgba[i]));
  // Relative to the pixel's own signal, where it is at least a tenth of the brightest (rays
  // through a corner of the volume have too short a path for float interval ends).
  for (size_t i = 0; i < t.ref.rgba.size(); ++i)
    if (i % 4 != 3 && t.ref.rgba[i] > 0.1 * signal)
      worstRelative = std::max(worstRelative, std::abs(double(t.gl.rgba[i]) / t.ref.rgba[i] - 1.0));
  std::printf("[ measure  ] very transparent: signal up to %.3g, worst relative error %.3g\n", signal, worstRelative);
  EXPECT_GT(signal, 1e-5);
  EXPECT_LT(worstRelative, 1e-3) << "the opacity correction loses precision for small alpha";
}

// --- gradients ---------------------------------------------------------------------------------

// A constant volume has a zero gradient everywhere: normalize(0) is NaN. The optical model
// fades the lit colour to the unlit one below a gradient confidence (optics::
// gradientConfidence), so the image is finite and equals the reference's, with gradients
// on the fly and precomputed, and with the clip surface model lit by the clip normal.
TEST(HardCases, ZeroGradientsLightWithoutNaN) {
  auto ctx = test::makeTestContext();
  Grid g;
  g.dims = glm::ivec3(32);
  g.origin = glm::dvec3(-15.5);
  const VolumeData data = VolumeData::fromVolume(Volume::fromFloats(g, std::vector<float>(g.voxelCount(), 0.4f)));
  Scene s = smallScene(data, Projection::Perspective, 0.5);
  s.tf = uniformTf(0.05);
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Cut;
  s.clip.objects = {shapeObject(ClipShape::sphere(glm::dvec3(4, -5, 4), 9.0))};
  for (bool precomputed : {false, true})
    for (ClipSurfaceModel m : {ClipSurfaceModel::None, ClipSurfaceModel::Surface}) {
      s.shading.precomputedGradients = precomputed;
      s.shading.clipSurface = m;
      judge(std::string("zero-gradient-") + (precomputed ? "precomputed-" : "on-the-fly-") + enumName(m), s, data,
            resolveClipResources(s, data), 2e-5, 2e-3);
    }
}

// The impregnation layer is lit by the clip distance field's gradient. On a slab's medial
// plane the field has a ridge: its central-difference gradient is zero there (the two
// faces' normals cancel), so the "normal" is undefined. The clip-volume normal falls back
// to zero (no surface term, the volume's own light) instead of NaN; GL's voxel distance
// is a representation of the exact slab the reference uses, so the bound is the voxel
// technique's (one clip voxel at the surface), and the medial plane must not show.
TEST(HardCases, DistanceFieldGradientAtTheMedialAxis) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 32);
  Scene s = smallScene(data, Projection::Perspective, 0.5);
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = false;
  s.shading.clipSurface = ClipSurfaceModel::Impregnation;
  s.shading.layerThicknessMm = 4.0;  // thicker than the slab's half width: the layer reaches the medial plane
  s.clip.technique = ClipTechnique::VoxelDistance;
  s.clip.mode = ClipMode::Probe;
  ClipObject slab = shapeObject(ClipShape::box(glm::dvec3(0.0), glm::dvec3(12.0, 3.0, 12.0)));
  slab.sdfSpacingMm = 1.0;
  s.clip.objects = {slab};
  judge("medial-axis-impregnation", s, data, resolveClipResources(s, data), 0.02, 0.3);
}

// --- segments -----------------------------------------------------------------------------------

// A one-voxel segment (the phantom's nodule) and a segment thinner than dx: a mesh of a
// single voxel is tiny (an octahedron of 1/6 of the voxel) and a step of dx can step over
// it; the depth technique rasterizes it (its layers are exact) and the voxel technique
// probes at least every half clip voxel along the ray (issue 11's thin-structure fix), so
// neither loses it. Probe mode: the image is the segment alone, which must be drawn.
TEST(HardCases, OneVoxelSegmentAndASegmentThinnerThanTheStep) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 32);  // 5 mm voxels
  // ct-bone shows the nodule's 500 HU (and hides the 40 HU body around it).
  Scene s = test::phantomScene(data, "ct-bone", Projection::Perspective, 8.0, 48);  // dx > the voxel
  // Look at the nodule (40, -40, -40) from close by.
  s.camera.target = glm::dvec3(40, -40, -40);
  s.camera.distance = 60.0;
  s.camera.fovYDeg = 20.0;
  s.camera.nearMm = 1.0;
  s.render.background = glm::dvec3(0.0);
  ClipObject nodule;
  nodule.labels = {6};
  s.clip.objects = {nodule};
  s.clip.mode = ClipMode::Probe;
  for (ClipTechnique t : {ClipTechnique::RayDepth, ClipTechnique::VoxelDistance}) {
    s.clip.technique = t;
    const ClipResources res = resolveClipResources(s, data);
    // Ray-depth: the same segment mesh for both (float rounding). Voxel distance: the
    // reference has the mesh, GL the distance volume of the label map (representation error
    // of one clip voxel at the surface).
    const bool voxel = t == ClipTechnique::VoxelDistance;
    const Judged j = judge(std::string("one-voxel-nodule-") + clipTechniqueName(t), s, data, res,
                           voxel ? 0.05 : kRayRmse, voxel ? 0.6 : kRayMax);
    long drawn = 0, drawnRef = 0;
    for (size_t i = 0; i < j.gl.rgba.size(); i += 4) {
      drawn += j.gl.rgba[i] + j.gl.rgba[i + 1] + j.gl.rgba[i + 2] > 0.01f;
      drawnRef += j.ref.rgba[i] + j.ref.rgba[i + 1] + j.ref.rgba[i + 2] > 0.01f;
    }
    std::printf("[ measure  ] %s: nodule drawn at %ld pixels (reference %ld)\n", clipTechniqueName(t), drawn, drawnRef);
    EXPECT_GT(drawnRef, 4) << "the reference must show the nodule";
    EXPECT_GT(drawn, drawnRef / 2) << clipTechniqueName(t) << " lost the one-voxel segment";
  }
}

// --- grids ---------------------------------------------------------------------------------------

// 0.5 x 0.5 x 5 mm voxels, an oblique direction matrix, an origin at z = -800 mm (where the
// DICOM series of the shared data sit), int32 and float data. The renderers sample in
// texture space, so world coordinates far from zero must not reach float arithmetic as
// large numbers (800 mm in float is 6e-5 mm resolution, enough); anisotropic spacing and
// oblique axes go through one index <-> world map for both. Integer data are uploaded as
// their physical floats unless native textures are asked for.
TEST(HardCases, AnisotropicObliqueFarFromTheOriginIntAndFloat) {
  auto ctx = test::makeTestContext();
  for (bool asInt : {true, false}) {
    Grid g;
    g.dims = glm::ivec3(32, 32, 8);
    g.spacing = glm::dvec3(0.5, 0.5, 5.0);
    const double a = 0.35, b = 0.5;
    const glm::dmat3 rx(1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a));
    const glm::dmat3 rz(std::cos(b), std::sin(b), 0, -std::sin(b), std::cos(b), 0, 0, 0, 1);
    g.direction = rz * rx;
    g.origin = glm::dvec3(-180.0, -150.0, -800.0);
    std::vector<int32_t> iv(g.voxelCount());
    std::vector<float> fv(g.voxelCount());
    for (int k = 0; k < g.dims.z; ++k)
      for (int j = 0; j < g.dims.y; ++j)
        for (int i = 0; i < g.dims.x; ++i) {
          const int32_t v = int32_t(-1000 + 60 * ((i / 4 + j / 4 + k) % 5) + 40 * k);
          iv[g.linearIndex(i, j, k)] = v;
          fv[g.linearIndex(i, j, k)] = float(v) + 0.25f;
        }
    const Volume vol = asInt ? Volume(g, VoxelBuffer(std::move(iv))) : Volume::fromFloats(g, std::move(fv));
    ASSERT_EQ(vol.scalarType(), asInt ? ScalarType::Int32 : ScalarType::Float32);
    const VolumeData data = VolumeData::fromVolume(vol);
    Scene s = test::phantomScene(data, "grayscale", Projection::Perspective, 0.25, 40);
    s.tf.window = 600.0;  // -1100 .. -500, the data's range
    s.tf.level = -800.0;
    s.tf.points = {{0.0, glm::dvec3(0.2, 0.3, 0.8), 0.0}, {1.0, glm::dvec3(1.0, 0.8, 0.5), 0.3}};
    s.clip.technique = ClipTechnique::Analytic;
    s.clip.mode = ClipMode::Cut;
    s.clip.objects = {shapeObject(ClipShape::sphere(data.grid.centre() + glm::dvec3(3, -4, 6), 9.0))};
    const Judged j = judge(std::string("far-oblique-aniso-") + (asInt ? "int32" : "float"), s, data,
                           resolveClipResources(s, data), 2e-5, 2e-3);
    // The volume must be in the picture: a framing or placement error far from the origin
    // would leave the background.
    long drawn = 0;
    for (size_t i = 0; i < j.gl.rgba.size(); i += 4)
      drawn += std::abs(j.gl.rgba[i] - float(s.render.background.x)) > 0.05f;
    EXPECT_GT(drawn, long(j.gl.rgba.size() / 4 / 4)) << "the volume is not in the image";
  }
}

}  // namespace
}  // namespace incise
