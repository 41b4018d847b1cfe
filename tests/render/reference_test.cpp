// The CPU reference on scenes solved by hand: trilinear sampling, slab transmittance,
// opacity-correction invariance, exact clip intervals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "render/step_scheme.h"
#include "render/reference/reference_renderer.h"
#include "segmentation/phantoms.h"

namespace incise {
namespace {

Grid unitGrid(int n, double spacing = 1.0) {
  Grid g;
  g.dims = glm::ivec3(n);
  g.spacing = glm::dvec3(spacing);
  return g;
}

TEST(Trilinear, ThreeByThreeByThreeByHand) {
  // v(i,j,k) = i + 10 j + 100 k is reproduced exactly by trilinear interpolation.
  Grid g = unitGrid(3);
  std::vector<float> v(27);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) v[g.linearIndex(i, j, k)] = float(i + 10 * j + 100 * k);
  VolumeData d = VolumeData::fromVolume(Volume::fromFloats(g, v));
  EXPECT_DOUBLE_EQ(d.sample({0.5, 0.5, 0.5}), 55.5);
  EXPECT_DOUBLE_EQ(d.sample({1.25, 1.75, 0.1}), 1.25 + 17.5 + 10.0);
  EXPECT_DOUBLE_EQ(d.sample({2.0, 2.0, 2.0}), 222.0);
  // Outside the voxel centres the edge value holds (clamp to edge).
  EXPECT_DOUBLE_EQ(d.sample({-0.5, 0.0, 0.0}), 0.0);
  EXPECT_DOUBLE_EQ(d.sample({2.5, 0.0, 0.0}), 2.0);
  // A product term is bilinear, not linear: v = i*j at the cell centre (0.5,0.5) is 0.25.
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) v[g.linearIndex(i, j, k)] = float(i * j);
  d = VolumeData::fromVolume(Volume::fromFloats(g, v));
  EXPECT_DOUBLE_EQ(d.sample({0.5, 0.5, 1.0}), 0.25);
  EXPECT_DOUBLE_EQ(d.sample({1.5, 1.5, 1.0}), 2.25);
}

TEST(Integration, StepsCoverTheIntervalExactly) {
  double total = 0.0, lastMid = 0.0, lastDs = 0.0;
  int n = 0;
  forEachStep(1.0, 3.3, 0.5, [&](double mid, double ds) {
    total += ds;
    lastMid = mid;
    lastDs = ds;
    ++n;
    return true;
  });
  EXPECT_EQ(n, 5);
  EXPECT_NEAR(total, 2.3, 1e-12);
  EXPECT_NEAR(lastDs, 0.3, 1e-12);
  EXPECT_NEAR(lastMid, 3.15, 1e-12);
}

// A homogeneous slab: the transmittance through L mm must be exp(-tau L), any dx.
class Slab : public ::testing::Test {
 protected:
  void SetUp() override {
    Grid g = unitGrid(32, 2.0);
    g.origin = -g.toWorld(glm::dvec3(15.5));
    data = VolumeData::fromVolume(Volume::fromFloats(g, std::vector<float>(g.voxelCount(), 0.5f)));
    scene.tf = TransferFunction::preset("grayscale");  // opacity 0.05 at 0.5
    scene.render.width = scene.render.height = 8;
  }
  VolumeData data;
  Scene scene;
};

TEST_F(Slab, TransmittanceMatchesClosedForm) {
  const double tau = scene.tf.at(0.5).tau;
  EXPECT_NEAR(tau, -std::log(1.0 - 0.05), 1e-12);
  for (double dx : {2.0, 0.7, 0.1}) {
    ReferenceRenderer ref({dx, 0.0, 1});
    // Along +y through the centre: the extent is 64 mm.
    auto r = ref.traceRay(scene, data, glm::dvec3(0, -100, 0), glm::dvec3(0, 1, 0), 0.0, ClipGeometry{});
    EXPECT_NEAR(r.transmittance, std::exp(-tau * 64.0), 1e-12) << "dx " << dx;
    // Constant colour c: C = c (1 - T).
    EXPECT_NEAR(r.colour.r, 0.5 * (1.0 - std::exp(-tau * 64.0)), 1e-12);
  }
}

TEST_F(Slab, ClipSphereRemovesExactlyItsChord) {
  const double tau = scene.tf.at(0.5).tau;
  scene.clip.technique = ClipTechnique::Analytic;
  scene.clip.mode = ClipMode::Cut;
  ClipObject o;
  o.shape = ClipShape::sphere(glm::dvec3(0.0), 10.0);
  scene.clip.objects = {o};
  ReferenceRenderer ref({0.37, 0.0, 1});
  auto fn = exactClipGeometry(scene.clip);
  // A ray at offset 6 mm from the centre crosses a chord of 2*sqrt(100-36) = 16 mm.
  auto r = ref.traceRay(scene, data, glm::dvec3(6, -100, 0), glm::dvec3(0, 1, 0), 0.0, fn);
  EXPECT_NEAR(r.transmittance, std::exp(-tau * (64.0 - 16.0)), 1e-12);
  scene.clip.mode = ClipMode::Probe;
  r = ref.traceRay(scene, data, glm::dvec3(6, -100, 0), glm::dvec3(0, 1, 0), 0.0, fn);
  EXPECT_NEAR(r.transmittance, std::exp(-tau * 16.0), 1e-12);
}

TEST(Reference, OpacityCorrectionInvarianceOnHomogeneousBlock) {
  Grid g = unitGrid(24, 1.5);
  g.origin = -g.toWorld(glm::dvec3(11.5));
  VolumeData data = VolumeData::fromVolume(Volume::fromFloats(g, std::vector<float>(g.voxelCount(), 0.7f)));
  Scene s;
  s.tf = TransferFunction::preset("grayscale");
  s.render.width = s.render.height = 24;
  s.camera = Camera::framing(g.centre(), g.diagonal(), 30, 20);
  ReferenceRenderer a({0.8, 0.0, 2}), b({0.4, 0.0, 2});
  const ImageRGBA ia = a.render(s, data), ib = b.render(s, data);
  double maxDiff = 0.0;
  for (size_t i = 0; i < ia.rgba.size(); ++i) maxDiff = std::max(maxDiff, double(std::abs(ia.rgba[i] - ib.rgba[i])));
  EXPECT_LT(maxDiff, 1e-5);  // exact up to float storage: homogeneous means no quadrature error
}

TEST(Reference, Fig9PhantomRendersNonUniformWithoutNaN) {
  const Phantom p = makePhantom("fig9", 32);
  VolumeData data = VolumeData::fromVolume(p.volume);
  Scene s = defaultScene();
  s.render.width = s.render.height = 32;
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 35, 25);
  s.clip.objects[0].shape = ClipShape::sphere(glm::dvec3(5, -5, 5), 11.0);
  RenderReport report;
  const ImageRGBA img = ReferenceRenderer().render(s, data, &report);
  EXPECT_EQ(report.nonFinitePixels, 0);
  double lo = 1e9, hi = -1e9;
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    lo = std::min(lo, double(img.rgba[i]));
    hi = std::max(hi, double(img.rgba[i]));
  }
  EXPECT_GT(hi - lo, 0.2);
}

TEST(Camera, ConventionsAnteriorViewSuperiorUp) {
  Camera c;
  c.target = glm::dvec3(0.0);
  c.distance = 100;
  const auto f = c.frame();
  EXPECT_NEAR(f.eye.y, -100.0, 1e-12);  // anterior
  EXPECT_NEAR(f.up.z, 1.0, 1e-12);      // superior up
  // Facing the patient from anterior, the patient's left (+x) is on the image's right,
  // as on a radiological coronal display.
  EXPECT_NEAR(f.right.x, 1.0, 1e-12);
  glm::dvec3 o, d;
  c.ray(0, 0, 4, 4, o, d);  // the top-left pixel looks superior and toward the patient's right
  EXPECT_GT(d.z, 0.0);
  EXPECT_LT(d.x, 0.0);
  // Window depth round trip.
  c.nearMm = 2;
  c.farMm = 500;
  for (double z : {2.0, 10.0, 123.0, 499.0}) EXPECT_NEAR(c.eyeDepth(c.windowDepth(z)), z, 1e-9 * z);
  const glm::dvec4 clip = c.projectionMatrix(1.0) * c.view() * glm::dvec4(0, 23, 0, 1);  // 123 mm ahead
  EXPECT_NEAR(0.5 * clip.z / clip.w + 0.5, c.windowDepth(123.0), 1e-12);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST(Reference, SegmentStylesRecolourHideAndGhost) {
  const Phantom p = makePhantom("segmentation", 48);
  VolumeData data = VolumeData::fromVolume(p.volume, p.labels);
  Scene s;
  s.tf = TransferFunction::preset("ct-soft-tissue");
  SegmentStyle body{1, SegmentVisibility::Clipped}, liver{2, SegmentVisibility::Shown},
      kidney{3, SegmentVisibility::Clipped};
  liver.colour = glm::dvec3(1, 0, 0);
  s.segments = {body, liver, kidney};
  ReferenceRenderer ref({0.25, 0.0, 1});
  // Through the liver centre (-28, 5, 10) along +y: only red liver material is left.
  auto r = ref.traceRay(s, data, glm::dvec3(-28, -200, 10), glm::dvec3(0, 1, 0), 0.0, ClipGeometry{});
  EXPECT_LT(r.transmittance, 0.9);
  EXPECT_GT(r.colour.r, 0.05);
  EXPECT_DOUBLE_EQ(r.colour.g, 0.0);
  EXPECT_DOUBLE_EQ(r.colour.b, 0.0);
  // Through the kidney (30, 20, -10) along +z, clear of the other organs: body and kidney
  // clipped, nothing left.
  r = ref.traceRay(s, data, glm::dvec3(30, 20, -200), glm::dvec3(0, 0, 1), 0.0, ClipGeometry{});
  EXPECT_DOUBLE_EQ(r.transmittance, 1.0);
  // Ghosting scales the extinction: T_ghost = T_shown ^ ghostOpacity on a ray through the body only.
  s.segments = {SegmentStyle{1, SegmentVisibility::Ghosted, 0.25}};
  const auto ghost = ref.traceRay(s, data, glm::dvec3(60, -200, 55), glm::dvec3(0, 1, 0), 0.0, ClipGeometry{});
  s.segments = {SegmentStyle{1, SegmentVisibility::Shown}};
  const auto shown = ref.traceRay(s, data, glm::dvec3(60, -200, 55), glm::dvec3(0, 1, 0), 0.0, ClipGeometry{});
  ASSERT_LT(shown.transmittance, 0.99);
  EXPECT_NEAR(ghost.transmittance, std::pow(shown.transmittance, 0.25), 1e-9);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

class FadeAndExplode : public ::testing::Test {
 protected:
  void SetUp() override {
    Grid g;
    g.dims = glm::ivec3(32);
    g.spacing = glm::dvec3(2.0);
    g.origin = -g.toWorld(glm::dvec3(15.5));
    data = VolumeData::fromVolume(Volume::fromFloats(g, std::vector<float>(g.voxelCount(), 0.5f)));
    scene.tf = TransferFunction::preset("grayscale");
    scene.clip.technique = ClipTechnique::Analytic;
    scene.clip.mode = ClipMode::Cut;
    ClipObject o;
    o.shape = ClipShape::sphere(glm::dvec3(0.0), 10.0);
    scene.clip.objects = {o};
    clip = exactClipGeometry(scene.clip);
    tau = scene.tf.at(0.5).tau;
  }
  double transmittance(const glm::dvec3& origin) const {
    return ReferenceRenderer({0.05, 0.0, 1})
        .traceRay(scene, data, origin, glm::dvec3(0, 1, 0), 0.0, clip)
        .transmittance;
  }
  VolumeData data;
  Scene scene;
  ClipGeometry clip;
  double tau = 0;
};

TEST_F(FadeAndExplode, FadeIsSymmetricAroundTheSurfaceAndTendsToTheHardClip) {
  // Along a ray through the centre, the smoothstep fade removes exactly as much optical
  // depth inside the surface as it keeps outside: the total equals the hard cut
  // (chord 20 mm of 64 mm), up to the sphere's curvature (tiny for a 2 mm fade).
  scene.clip.fadeWidthMm = 2.0;
  EXPECT_NEAR(-std::log(transmittance({0, -100, 0})) / tau, 64.0 - 20.0, 0.02);
  scene.clip.fadeWidthMm = 0.0;
  const double hard = transmittance({6, -100, 0});
  scene.clip.fadeWidthMm = 0.01;
  EXPECT_NEAR(transmittance({6, -100, 0}), hard, 1e-4);
  scene.clip.fadeWidthMm = 8.0;  // a wide fade is visibly different
  EXPECT_GT(std::abs(transmittance({6, -100, 0}) - hard), 1e-3);
}

TEST_F(FadeAndExplode, ExplodedPartIsTheProbeDisplaced) {
  // The removed sphere, moved 100 mm along +x, is where a ray through x = 100 sees it:
  // 20 mm of medium through its centre, and the rest of the block is gone there.
  scene.clip.explodeOffsetMm = glm::dvec3(100, 0, 0);
  EXPECT_NEAR(transmittance({100, -100, 0}), std::exp(-tau * 20.0), 1e-9);
  // The block itself is still cut: 64 - 20 mm through its centre.
  EXPECT_NEAR(transmittance({0, -100, 0}), std::exp(-tau * 44.0), 1e-9);
  // A small displacement overlaps the parts: their media add where they overlap.
  scene.clip.explodeOffsetMm = glm::dvec3(0, 5, 0);
  EXPECT_NEAR(transmittance({0, -100, 0}), std::exp(-tau * 64.0), 1e-9);
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST(SegmentBoundaries, DistanceFieldsPlaceTheBoundaryWithinHalfAVoxel) {
  // The liver is an analytic sphere (segmentation phantom). Near its surface the nearest
  // label is a staircase; the segment's distance field places the surface between voxels.
  const Phantom p = makePhantom("segmentation", 48);
  VolumeData data = VolumeData::fromVolume(p.volume, p.labels);
  data.computeSegmentDistances({2});
  const auto& liverSdf = p.segments[1].sdf;  // label 2
  const double voxel = data.grid.spacing.x;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int nearestWrong = 0, smoothWrong = 0, samples = 0;
  double worstSmooth = 0.0;
  const glm::dvec3 c(-28, 5, 10);
  while (samples < 4000) {
    const glm::dvec3 dir = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    const glm::dvec3 w = c + dir * (26.0 + 1.5 * voxel * u(rng));  // within 1.5 voxels of the surface
    const glm::dvec3 idx = data.grid.toIndex(w);
    const bool truth = liverSdf(w) < 0.0;
    ++samples;
    nearestWrong += (data.labelAt(idx) == 2) != truth;
    if ((data.smoothLabelAt(idx) == 2) != truth) {
      ++smoothWrong;
      worstSmooth = std::max(worstSmooth, std::abs(liverSdf(w)));
    }
  }
  std::printf(
      "near the liver surface: nearest label wrong at %d of %d points, distance field at %d (worst %.2f mm = %.2f "
      "voxel)\n",
      nearestWrong, samples, smoothWrong, worstSmooth, worstSmooth / voxel);
  EXPECT_LT(smoothWrong * 3 / 2, nearestWrong);  // measured 176 vs 314 of 4000
  EXPECT_LT(worstSmooth, 0.5 * voxel);
}

}  // namespace
}  // namespace incise
