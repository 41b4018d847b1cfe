#include "segmentation/phantoms.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "segmentation/clip_shapes.h"

namespace incise {

const std::vector<std::string>& phantomNames() {
  static const std::vector<std::string> names = {"fig9", "segmentation", "segmentation-aniso", "segmentation-oblique"};
  return names;
}

double fig9Profile(double h) {
  // Four linear ramps: up, down, up, down (a triangle wave between 0.2 and 0.8).
  h = std::clamp(h, 0.0, 1.0);
  const double phase = std::fmod(h * 2.0, 1.0);
  const double tri = phase < 0.5 ? phase * 2.0 : 2.0 - phase * 2.0;
  return 0.2 + 0.6 * tri;
}

namespace {

Grid centredGrid(glm::ivec3 dims, glm::dvec3 spacing, glm::dmat3 dir = glm::dmat3(1.0)) {
  Grid g;
  g.dims = dims;
  g.spacing = spacing;
  g.direction = dir;
  // Put the grid's centre at the world origin.
  g.origin = glm::dvec3(0.0);
  g.origin = -g.toWorld((glm::dvec3(dims) - 1.0) * 0.5) + g.origin;
  return g;
}

Phantom fig9(int n) {
  Phantom p;
  p.name = "fig9";
  p.description =
      "the paper's Fig. 9 test cube: piecewise linear values along the vertical (S) axis, "
      "value 1 on the outer voxel layer";
  Grid g = centredGrid(glm::ivec3(n), glm::dvec3(1.0));
  std::vector<float> v(g.voxelCount());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const bool boundary = i == 0 || j == 0 || k == 0 || i == n - 1 || j == n - 1 || k == n - 1;
        v[g.linearIndex(i, j, k)] = boundary ? 1.0f : float(fig9Profile(double(k) / (n - 1)));
      }
  p.volume = Volume::fromFloats(g, std::move(v));
  return p;
}

// The segmentation phantom: a body ellipsoid with nested organs, in mm around the origin.
// CT-like values (HU) per tissue; soft tissue 40, "liver" 60, "kidney" 150, torus
// "bowel" -100, thin shell "capsule" 300, a one-voxel "nodule" 500 and air -1000.
std::vector<PhantomSegment> segmentationAnatomy(double voxelMm) {
  using S = ClipShape;
  std::vector<PhantomSegment> segs;
  // Ellipsoids by scaling a unit sphere are not exact SDFs; use spheres, boxes, tori and
  // shells whose distances are exact, arranged like organs.
  const S body = S::cylinder({0, 0, 0}, 70.0, 60.0);
  const S liver = S::sphere({-28, 5, 10}, 26.0);
  const S kidney = S::box({30, 20, -10}, {10, 14, 20});
  const S bowel = S::torus({18, -20, 25}, 18.0, 6.0);
  const S capsule = S::sphere({-20, -30, -30}, 14.0);
  const double shellHalf = 1.5;  // a 3 mm thin shell
  const glm::dvec3 nodule(40.0, -40.0, -40.0);
  segs.push_back({1, "body", [body](const glm::dvec3& p) { return body.sdf(p); }});
  segs.push_back({2, "liver", [liver](const glm::dvec3& p) { return liver.sdf(p); }});
  segs.push_back({3, "kidney", [kidney](const glm::dvec3& p) { return kidney.sdf(p); }});
  segs.push_back({4, "bowel", [bowel](const glm::dvec3& p) { return bowel.sdf(p); }});
  segs.push_back(
      {5, "capsule", [capsule, shellHalf](const glm::dvec3& p) { return std::abs(capsule.sdf(p)) - shellHalf; }});
  // One voxel: a cube of one voxel's size (on the isotropic grid) around `nodule`.
  const S nod = S::box(nodule, glm::dvec3(0.5 * voxelMm));
  segs.push_back({6, "nodule", [nod](const glm::dvec3& p) { return nod.sdf(p); }});
  return segs;
}

Phantom segmentation(const std::string& name, glm::ivec3 dims, glm::dvec3 spacing, glm::dmat3 dir) {
  Phantom p;
  p.name = name;
  p.description =
      "segmentation phantom: a body (cylinder) with a liver (sphere), a kidney (box), "
      "bowel (torus), a 3 mm capsule (thin spherical shell) and a one-voxel nodule";
  Grid g = centredGrid(dims, spacing, dir);
  // Snap the grid so a voxel centre sits on the nodule's centre (the one-voxel segment).
  const glm::dvec3 nodule(40.0, -40.0, -40.0);
  const glm::dvec3 idx = g.toIndex(nodule);
  g.origin += g.toWorld(idx) - g.toWorld(glm::round(idx));
  p.segments = segmentationAnatomy(std::min({spacing.x, spacing.y, spacing.z}));
  const float hu[] = {-1000.f, 40.f, 60.f, 150.f, -100.f, 300.f, 500.f};
  std::vector<int16_t> v(g.voxelCount());
  LabelMap lm;
  lm.grid = g;
  lm.labels.assign(g.voxelCount(), 0);
  const std::array<uint8_t, 3> colours[] = {{0, 0, 0},       {230, 190, 160}, {170, 60, 50}, {220, 160, 60},
                                            {210, 120, 140}, {90, 160, 220},  {250, 250, 80}};
  for (const auto& s : p.segments) lm.table[s.label] = LabelInfo{s.name, colours[s.label]};
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const glm::dvec3 w = g.toWorld(glm::dvec3(i, j, k));
        int32_t label = 0;
        // Later segments lie inside earlier ones (organs inside the body).
        for (const auto& s : p.segments)
          if (s.sdf(w) < 0.0) label = s.label;
        // The nodule is exactly the voxel whose centre is the nodule centre.
        if (label == 6 && glm::length(w - nodule) > 1e-6) label = 1;
        const size_t li = g.linearIndex(i, j, k);
        lm.labels[li] = label;
        v[li] = int16_t(hu[label]);
      }
  p.volume = Volume(g, VoxelBuffer(std::move(v)));
  p.volume.unit = "HU";
  p.labels = std::move(lm);
  return p;
}

glm::dmat3 tilt(double degX, double degZ) {
  const double a = degX * std::numbers::pi / 180.0, b = degZ * std::numbers::pi / 180.0;
  const glm::dmat3 rx(1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a));
  const glm::dmat3 rz(std::cos(b), std::sin(b), 0, -std::sin(b), std::cos(b), 0, 0, 0, 1);
  return rz * rx;
}

}  // namespace

Phantom makePhantom(const std::string& name, int size) {
  if (name == "fig9") return fig9(size > 0 ? size : 128);
  const int n = size > 0 ? size : 80;
  const double mm = 160.0 / n;  // 160 mm field of view
  if (name == "segmentation") return segmentation(name, glm::ivec3(n), glm::dvec3(mm), glm::dmat3(1.0));
  if (name == "segmentation-aniso") {
    // 0.7 x 0.7 x 3 mm at the default size (as a thick-slice CT); coarser for smaller `size`.
    const glm::dvec3 spacing = glm::dvec3(0.7, 0.7, 3.0) * (80.0 / n);
    const glm::ivec3 dims(glm::round(glm::dvec3(160.0) / spacing));
    return segmentation(name, dims, spacing, glm::dmat3(1.0));
  }
  if (name == "segmentation-oblique") return segmentation(name, glm::ivec3(n), glm::dvec3(mm), tilt(20.0, 15.0));
  std::string known;
  for (const auto& k : phantomNames()) known += (known.empty() ? "" : ", ") + k;
  throw std::invalid_argument("unknown phantom '" + name + "'; expected one of: " + known);
}

}  // namespace incise
