// Hard cases of issue 11 in the GL-free parts: the step scheme, the reference's optical
// model at extreme opacities, exact clip intervals for grazing, coincident and degenerate
// geometry. Each test says what could go wrong and why it does not; the answers are
// analytic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "render/reference/mesh_intervals.h"
#include "render/reference/reference_renderer.h"
#include "render/step_scheme.h"

namespace incise {
namespace {

// Steps of [a, b] at dx: the lengths must add up to b - a exactly enough that no sliver
// of the interval is lost or doubled, with no zero-length or negative step, as dx -> 0
// (a million steps) and for dx far larger than the interval (one step of its length).
TEST(HardCasesReference, StepLengthsAddUpForTinyAndHugeSteps) {
  for (const double dx : {1e-6, 1e-3, 0.37, 5.0, 1e6})
    for (const auto& [a, b] : {std::pair{-800.25, -799.0}, std::pair{0.0, 1.0}, std::pair{3.0, 3.0 + 1e-9}}) {
      double sum = 0.0, last = a;
      long n = 0;
      bool ordered = true;
      forEachStep(a, b, dx, [&](double mid, double ds) {
        ordered = ordered && ds > 0.0 && mid > last && mid < b;
        last = mid;
        sum += ds;
        ++n;
        return true;
      });
      EXPECT_TRUE(ordered) << "dx " << dx << " on [" << a << ", " << b << "]";
      EXPECT_NEAR(sum, b - a, 1e-9 * std::max(1.0, std::abs(a))) << "dx " << dx;
      EXPECT_EQ(n, std::max(1L, long(std::ceil((b - a) / dx - 1e-9)))) << "dx " << dx;
    }
  // An empty or reversed interval has no step at all.
  long n = 0;
  forEachStep(2.0, 2.0, 0.5, [&](double, double) { return ++n, true; });
  forEachStep(2.0, 1.0, 0.5, [&](double, double) { return ++n, true; });
  EXPECT_EQ(n, 0);
}

VolumeData constantCube(float value) {
  Grid g;
  g.dims = glm::ivec3(32);
  g.origin = glm::dvec3(-15.5);
  return VolumeData::fromVolume(Volume::fromFloats(g, std::vector<float>(g.voxelCount(), value)));
}

Scene uniformScene(double opacity) {
  Scene s;
  s.tf.window = 1.0;
  s.tf.level = 0.5;
  s.tf.points = {{0.0, glm::dvec3(0.8, 0.5, 0.2), opacity}, {1.0, glm::dvec3(0.8, 0.5, 0.2), opacity}};
  return s;
}

// A homogeneous slab of length L: T = exp(-tau L) and C = c (1 - T) exactly, whatever dx.
// With opacity 1e-12 per mm, 1 - exp(-tau dx) per step keeps 4 digits in double; with 0.999
// per mm T underflows towards 1e-96 over 32 mm and must stay finite and non-negative.
// The reference is the judge, so it must get both to a stated relative precision.
TEST(HardCasesReference, OpacityCorrectionKeepsPrecisionAtBothExtremes) {
  const VolumeData data = constantCube(0.5f);
  double worst = 0.0;
  for (const double opacity : {1e-12, 1e-9, 3e-8, 1e-4, 0.5, 0.999})
    for (const double dx : {0.01, 0.0123, 0.5, 7.0}) {
      const Scene s = uniformScene(opacity);
      ReferenceOptions opt;
      opt.stepMm = dx;
      const ReferenceRenderer ref(opt);
      // Along +x through the cube's middle: 32 mm of volume (the cells' extent).
      const auto r = ref.traceRay(s, data, glm::dvec3(-40, 0.25, 0.25), glm::dvec3(1, 0, 0), 0.0, ClipGeometry{});
      const double tau = extinctionFromOpacity(opacity);
      const double T = std::exp(-tau * 32.0);
      const double oneMinusT = -std::expm1(-tau * 32.0);
      EXPECT_TRUE(std::isfinite(r.transmittance) && r.transmittance >= 0.0);
      worst = std::max(worst, std::abs(r.colour.r / 0.8 / oneMinusT - 1.0));
      EXPECT_NEAR(r.transmittance, T, 1e-12 + 1e-9 * T) << "opacity " << opacity << ", dx " << dx;
      EXPECT_NEAR(r.colour.r / 0.8, oneMinusT, 1e-7 * oneMinusT) << "opacity " << opacity << ", dx " << dx;
      EXPECT_NEAR(r.colour.b / 0.2, oneMinusT, 1e-7 * oneMinusT) << "opacity " << opacity << ", dx " << dx;
    }
  std::printf("[ measure  ] reference opacity correction: worst relative error of 1 - T %.3g\n", worst);
}

// A ray tangent to a clip sphere: the discriminant is 0 (or -1 ulp, or +1 ulp), the
// interval empty or of zero length; sqrt of a negative number would give NaN. The exact
// intervals are never NaN, never reversed, and the traced colour is continuous across the
// tangent: 1e-12 mm inside the tangent the chord is 2 sqrt(2 r 1e-12) ~ 1e-5 mm, so the
// transmittance may change by tau * 1e-5 relative (2e-6 here), not by a whole interval.
TEST(HardCasesReference, GrazingRaysTangentToAClipSphere) {
  const VolumeData data = constantCube(0.5f);
  Scene s = uniformScene(0.2);
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Cut;
  ClipObject o;
  o.shape = ClipShape::sphere(glm::dvec3(0.0), 10.0);
  s.clip.objects = {o};
  const ClipGeometry clip = exactClipGeometry(s.clip);
  ReferenceOptions opt;
  opt.stepMm = 0.25;
  const ReferenceRenderer ref(opt);
  ReferenceRenderer::RayResult prev;
  for (int k = -4; k <= 4; ++k) {
    const double y = 10.0 + k * 1e-12;
    const glm::dvec3 org(-40, y, 0), dir(1, 0, 0);
    for (const auto& iv : clip.inside(org, dir, 0.0, 100.0)) {
      EXPECT_TRUE(std::isfinite(iv.t0) && std::isfinite(iv.t1)) << y;
      EXPECT_LE(iv.t0, iv.t1) << y;
    }
    const auto r = ref.traceRay(s, data, org, dir, 0.0, clip);
    EXPECT_TRUE(std::isfinite(r.colour.r) && std::isfinite(r.transmittance)) << y;
    if (k > -4) {
      EXPECT_NEAR(r.transmittance, prev.transmittance, 1e-5 * prev.transmittance)
          << "discontinuous at the tangent, y " << y;
    }
    prev = r;
  }
}

// Coincident clip surfaces in the judge: two identical spheres (union, intersection) give
// the one sphere's intervals, and two boxes sharing a face give one merged interval in a
// union, not two touching ones (which would restart the step scheme at the seam and mark
// the seam as a clip surface for the skin model).
TEST(HardCasesReference, CoincidentClipSurfacesCombineExactly) {
  ClipSettings two;
  ClipObject a, b;
  a.shape = b.shape = ClipShape::sphere(glm::dvec3(1, 2, 3), 7.0);
  two.objects = {a, b};
  const glm::dvec3 o(-30, 2.5, 3.25), d = glm::normalize(glm::dvec3(1, 0.01, 0));
  const auto one = a.shape->intersect(o, d, 0.0, 100.0);
  ASSERT_EQ(one.size(), 1u);
  for (ClipCombine c : {ClipCombine::Union, ClipCombine::Intersection}) {
    two.combine = c;
    const auto both = exactClipGeometry(two).inside(o, d, 0.0, 100.0);
    ASSERT_EQ(both.size(), 1u) << enumName(c);
    EXPECT_EQ(both[0].t0, one[0].t0);
    EXPECT_EQ(both[0].t1, one[0].t1);
  }
  ClipSettings abutting;
  ClipObject l, r;
  l.shape = ClipShape::box(glm::dvec3(-4, 0, 0), glm::dvec3(5, 5, 5));  // x in [-9, 1]
  r.shape = ClipShape::box(glm::dvec3(6, 0, 0), glm::dvec3(5, 5, 5));   // x in [1, 11]
  abutting.objects = {l, r};
  abutting.combine = ClipCombine::Union;
  const auto merged = exactClipGeometry(abutting).inside(glm::dvec3(-30, 0.5, 0.25), glm::dvec3(1, 0, 0), 0.0, 100.0);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_DOUBLE_EQ(merged[0].t0, 21.0);
  EXPECT_DOUBLE_EQ(merged[0].t1, 41.0);
  // Intersection of the two: the shared face only, a zero-length interval, which is dropped.
  abutting.combine = ClipCombine::Intersection;
  EXPECT_TRUE(exactClipGeometry(abutting).inside(glm::dvec3(-30, 0.5, 0.25), glm::dvec3(1, 0, 0), 0.0, 100.0).empty());
}

// A clip plane exactly on the volume's face: the volume interval and the clip interval
// share an end. The visible part is the volume beyond the plane, exactly; the empty part
// in front is not a zero-length step that would add a spurious skin sample.
TEST(HardCasesReference, ClipPlaneOnTheVolumeFaceLeavesTheVolumeIntervalExact) {
  const VolumeData data = constantCube(0.5f);
  Scene s = uniformScene(0.2);
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Probe;
  ClipObject o;
  o.shape = ClipShape::halfSpace(glm::dvec3(-16.0, 0, 0), glm::dvec3(-1, 0, 0));  // inside: x > -16
  s.clip.objects = {o};
  ReferenceOptions opt;
  opt.stepMm = 0.5;
  const ReferenceRenderer ref(opt);
  const glm::dvec3 org(-40, 0.25, 0.25), dir(1, 0, 0);
  const auto clipped = ref.traceRay(s, data, org, dir, 0.0, exactClipGeometry(s.clip));
  const auto plain = ref.traceRay(uniformScene(0.2), data, org, dir, 0.0, ClipGeometry{});
  EXPECT_DOUBLE_EQ(clipped.transmittance, plain.transmittance);
  EXPECT_DOUBLE_EQ(clipped.colour.g, plain.colour.g);
}

// Degenerate triangles in a clip mesh (zero area: a repeated vertex, three collinear
// vertices) have no normal; a ray through them must neither count a crossing (flipping the
// winding of the whole ray behind) nor produce NaN. The box with them added has the box's
// intervals, also for rays through the degenerate triangles' points.
TEST(HardCasesReference, DegenerateTrianglesDoNotChangeMeshIntervals) {
  const ClipShape box = ClipShape::box(glm::dvec3(0), glm::dvec3(5, 4, 3));
  const TriangleMesh clean = box.mesh(4);
  TriangleMesh dirty = clean;
  const uint32_t v = uint32_t(dirty.vertices.size());
  dirty.vertices.push_back(glm::dvec3(-1, -1, 0));
  dirty.vertices.push_back(glm::dvec3(1, 1, 0));
  dirty.vertices.push_back(glm::dvec3(0, 0, 0));  // collinear with the two above
  dirty.triangles.push_back({v, v + 1, v + 2});
  dirty.triangles.push_back({v, v, v + 1});
  dirty.triangles.push_back({0, 0, 0});
  const MeshIntervals a(clean), b(dirty);
  for (const glm::dvec3 o : {glm::dvec3(0, 0, -20), glm::dvec3(0.5, 0.5, -20), glm::dvec3(-1, -1, -20)})
    for (const glm::dvec3 d : {glm::dvec3(0, 0, 1), glm::normalize(glm::dvec3(0.01, 0.02, 1))}) {
      const auto ia = a.intervals(o, d, 0.0, 100.0), ib = b.intervals(o, d, 0.0, 100.0);
      ASSERT_EQ(ia.size(), ib.size());
      for (size_t i = 0; i < ia.size(); ++i) {
        EXPECT_NEAR(ia[i].t0, ib[i].t0, 1e-12);
        EXPECT_NEAR(ia[i].t1, ib[i].t1, 1e-12);
        EXPECT_TRUE(std::isfinite(ib[i].n0.x) && std::isfinite(ib[i].n1.x));
      }
    }
}

}  // namespace
}  // namespace incise
