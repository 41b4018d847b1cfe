#include "bench/table1_scenes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "io/large_buffer.h"
#include "io/load.h"

namespace incise::bench {

const std::vector<std::string>& datasetNames() {
  static const std::vector<std::string> n = {"engine", "bonsai", "ct"};
  return n;
}

Dataset loadDataset(const std::string& name, const std::string& dataRoot) {
  Dataset d;
  d.name = name;
  const std::string sv = dataRoot + "/opensciviz-engine-bonsai/";
  const std::string ts = dataRoot + "/totalsegmentator-ct-mr-examples/ct/";
  if (name == "engine" || name == "bonsai") {
    d.path = sv + name + ".nii.gz";
  } else if (name == "ct") {
    d.path = ts + "example_ct_sm.nii.gz";
    d.labelsPath = ts + "example_seg.nii.gz";
    d.segment = {5};  // liver
  } else {
    throw std::invalid_argument("--data: expected engine, bonsai or ct, got '" + name + "'");
  }
  const auto start = std::chrono::steady_clock::now();
  LoadOptions opt;
  opt.progress = false;
  Volume v = loadVolume(d.path, opt);
  std::optional<LabelMap> labels;
  if (!d.labelsPath.empty()) labels = loadLabelMap(d.labelsPath, opt);
  const auto convert = std::chrono::steady_clock::now();
  d.data = VolumeData::fromVolume(v, std::move(labels));
  const auto end = std::chrono::steady_clock::now();
  d.loadMs = std::chrono::duration<double, std::milli>(end - start).count();
  d.convertMs = std::chrono::duration<double, std::milli>(end - convert).count();
  d.tf = defaultTransferFunction(d.data.values, d.data.range.min, d.data.range.max, name == "ct");
  d.camera = Camera::framing(d.data.grid.centre(), d.data.grid.diagonal(), 30.0, 20.0);
  const glm::dvec3 sp = d.data.grid.spacing;
  d.stepMm = std::min({sp.x, sp.y, sp.z});
  return d;
}

const char* rowShadingName(RowShading s) {
  switch (s) {
    case RowShading::Off:
      return "off";
    case RowShading::Volume:
      return "volume";
    case RowShading::OnTheFly:
      return "volume, on-the-fly gradients";
    case RowShading::Skin:
      return "skin";
    case RowShading::Impregnation:
      return "impregnation";
    case RowShading::Surface:
      return "surface";
  }
  return "?";
}

const char* rowObjectName(RowObject o, const Dataset& d) {
  switch (o) {
    case RowObject::None:
      return "-";
    case RowObject::HalfSpace:
      return "half-space";
    case RowObject::Sphere:
      return "sphere";
    case RowObject::Concave:
      return d.segment.empty() ? "torus" : "segment";
  }
  return "?";
}

std::vector<Row> table1Rows() {
  using T = ClipTechnique;
  using O = RowObject;
  using S = RowShading;
  const ClipMode cut = ClipMode::Cut, probe = ClipMode::Probe;
  struct R {
    RowRenderer r;
    T t;
    ClipMode m;
    O o;
    S s;
  };
  const RowRenderer ray = RowRenderer::Ray, slice = RowRenderer::Slice;
  const std::vector<R> rows = {
      {ray, T::None, cut, O::None, S::Off},
      {ray, T::None, cut, O::None, S::Volume},
      {ray, T::None, cut, O::None, S::OnTheFly},
      {ray, T::Analytic, cut, O::HalfSpace, S::Off},
      {ray, T::Analytic, cut, O::HalfSpace, S::Volume},
      {ray, T::Analytic, cut, O::Sphere, S::Off},
      {ray, T::Analytic, probe, O::Sphere, S::Off},
      {ray, T::RayDepth, cut, O::Concave, S::Off},
      {ray, T::RayDepth, cut, O::Concave, S::Volume},
      {ray, T::RayDepth, cut, O::Concave, S::Skin},
      {ray, T::RayDepth, cut, O::Concave, S::Impregnation},
      {ray, T::RayDepth, cut, O::Concave, S::Surface},
      {ray, T::RayDepth, probe, O::Concave, S::Off},
      {ray, T::RayDepth, probe, O::Concave, S::Volume},
      {ray, T::RayDepth, probe, O::Concave, S::Impregnation},
      {ray, T::VoxelBinary, probe, O::Concave, S::Off},
      {ray, T::VoxelBinary, cut, O::Concave, S::Off},
      {ray, T::VoxelDistance, cut, O::Concave, S::Off},
      {ray, T::VoxelDistance, cut, O::Concave, S::Volume},
      {ray, T::VoxelDistance, cut, O::Concave, S::Impregnation},
      {ray, T::VoxelDistance, cut, O::Concave, S::Skin},
      {ray, T::VoxelDistance, cut, O::Concave, S::Surface},
      {ray, T::VoxelDistance, probe, O::Concave, S::Off},
      {slice, T::None, cut, O::None, S::Off},
      {slice, T::None, cut, O::None, S::Volume},
      {slice, T::SingleBoundary, cut, O::Sphere, S::Off},
      {slice, T::TwoPass, cut, O::Sphere, S::Off},
      {slice, T::DepthShift, probe, O::Sphere, S::Off},
      {slice, T::InverseZ, cut, O::Sphere, S::Off},
      {slice, T::ShadowTest, cut, O::Sphere, S::Off},
      {slice, T::Multipass, cut, O::Concave, S::Off},
      {slice, T::Multipass, cut, O::Concave, S::Volume},
      {slice, T::Multipass, cut, O::Concave, S::Surface},
      {slice, T::VoxelBinary, cut, O::Concave, S::Off},
      {slice, T::VoxelDistance, cut, O::Concave, S::Off},
      {slice, T::VoxelDistance, cut, O::Concave, S::Impregnation},
  };
  std::vector<Row> out;
  for (const R& r : rows) {
    static const char* objects[] = {"none", "half-space", "sphere", "concave"};
    static const char* shadings[] = {"off", "volume", "on-the-fly", "skin", "impregnation", "surface"};
    std::string id = std::string(r.r == ray ? "ray" : "slice") + "." + clipTechniqueName(r.t);
    if (r.o != O::None) id += std::string(".") + objects[int(r.o)] + (r.m == probe ? "-probe" : "-cut");
    id += std::string(".") + shadings[int(r.s)];
    out.push_back(Row{id, r.r, r.t, r.m, r.o, r.s});
  }
  return out;
}

Scene sceneFor(const Dataset& d, const Row& row, int size) {
  Scene s;
  s.tf = d.tf;
  s.tfSet = true;
  s.camera = d.camera;
  s.cameraSet = true;
  s.render.width = s.render.height = size;
  s.render.stepMm = d.stepMm;
  s.render.renderer = row.renderer == RowRenderer::Ray ? RendererChoice::Ray : RendererChoice::Slice;
  const glm::dvec3 c = d.data.grid.centre();
  const double diag = d.data.grid.diagonal();
  if (row.object != RowObject::None) {
    s.clip.technique = row.technique;
    s.clip.mode = row.mode;
    ClipObject o;
    switch (row.object) {
      case RowObject::HalfSpace:
        o.shape = ClipShape::halfSpace(c, d.camera.frame().right);
        break;
      case RowObject::Sphere:
        o.shape = ClipShape::sphere(c - 0.15 * diag * d.camera.frame().forward, 0.25 * diag);
        break;
      case RowObject::Concave:
        if (d.segment.empty())
          o.shape = ClipShape::torus(c, 0.2 * diag, 0.08 * diag);
        else
          o.labels = d.segment;
        break;
      case RowObject::None:
        break;
    }
    s.clip.objects = {o};
  }
  if (row.shading != RowShading::Off) {
    s.shading.enabled = true;
    s.shading.lights = {Light{}};
    s.shading.precomputedGradients = row.shading != RowShading::OnTheFly;
    switch (row.shading) {
      case RowShading::Skin:
        s.shading.clipSurface = ClipSurfaceModel::Skin;
        break;
      case RowShading::Impregnation:
        s.shading.clipSurface = ClipSurfaceModel::Impregnation;
        break;
      case RowShading::Surface:
        s.shading.clipSurface = ClipSurfaceModel::Surface;
        break;
      default:
        break;
    }
  }
  return s;
}

}  // namespace incise::bench

namespace incise::bench {

SyntheticCt syntheticCt(glm::ivec3 dims, glm::dvec3 spacing) {
  Grid g;
  g.dims = dims;
  g.spacing = spacing;
  g.origin = -0.5 * glm::dvec3(dims - 1) * spacing;
  std::vector<int16_t> hu = largeVector<int16_t>(g.voxelCount());
  LabelMap lm;
  lm.grid = g;
  lm.labels = largeVector<int32_t>(g.voxelCount());
  const glm::dvec3 half = 0.5 * glm::dvec3(dims) * spacing;
  // The grid is axis-aligned: world x depends on i alone (and so on), so the sines and the
  // nodule centres are tabulated once (the same values as per voxel, faster to generate).
  std::vector<double> wx(size_t(dims.x)), wy(size_t(dims.y)), wz(size_t(dims.z)), sinX(wx.size()), sinY(wy.size()),
      sinZ(wz.size());
  for (int i = 0; i < dims.x; ++i)
    sinX[size_t(i)] = std::sin(0.35 * (wx[size_t(i)] = g.toWorld(glm::dvec3(i, 0, 0)).x));
  for (int j = 0; j < dims.y; ++j)
    sinY[size_t(j)] = std::sin(0.29 * (wy[size_t(j)] = g.toWorld(glm::dvec3(0, j, 0)).y));
  for (int k = 0; k < dims.z; ++k)
    sinZ[size_t(k)] = std::sin(0.23 * (wz[size_t(k)] = g.toWorld(glm::dvec3(0, 0, k)).z));
  glm::dvec3 nodule[8];
  for (int n = 0; n < 8; ++n) nodule[n] = glm::dvec3(0.3 * std::cos(n * 0.8), 0.1 * std::sin(n * 1.3), -0.8 + 0.2 * n);
  auto work = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          const glm::dvec3 p(wx[size_t(i)], wy[size_t(j)], wz[size_t(k)]);
          const glm::dvec3 q = p / half;  // [-1, 1]
          const size_t li = g.linearIndex(i, j, k);
          double v = -1000.0;
          int label = 0;
          const double body = (q.x * q.x) / 0.81 + (q.y * q.y) / 0.49;
          if (body < 1.0) {
            v = 40.0 + 30.0 * sinX[size_t(i)] * sinY[size_t(j)] * sinZ[size_t(k)];
            const double lx = std::abs(q.x) - 0.4, ly = q.y + 0.05;
            if (q.z > 0.0 && (lx * lx) / 0.06 + (ly * ly) / 0.12 < 1.0) {
              v = -800.0;
              label = 1;
            }
            const double sx = q.x, sy = q.y - 0.45;
            if (sx * sx + sy * sy < 0.012) {
              v = 700.0;
              label = 2;
            }
            const double hx = q.x + 0.35, hy = q.y + 0.05, hz = q.z + 0.2;
            if (q.z <= 0.0 && (hx * hx) / 0.09 + (hy * hy) / 0.09 + (hz * hz) / 0.09 < 1.0) {
              v = 60.0;
              label = 3;
            }
            for (int n = 0; n < 8; ++n) {  // nodules along the body
              if (glm::length((q - nodule[n]) * glm::dvec3(1.0, 1.0, 2.0)) < 0.06) {
                v = 120.0;
                label = 4 + n;
              }
            }
          }
          hu[li] = int16_t(std::lround(v));
          lm.labels[li] = label;
        }
  };
  std::thread other(work, 0, dims.z / 2);
  work(dims.z / 2, dims.z);
  other.join();
  SyntheticCt ct{Volume(g, std::move(hu)), std::move(lm)};
  ct.volume.unit = "HU";
  return ct;
}

Dataset syntheticDataset(glm::ivec3 dims, glm::dvec3 spacing) {
  Dataset d;
  d.name = "synthetic-ct-" + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z);
  const auto start = std::chrono::steady_clock::now();
  SyntheticCt ct = syntheticCt(dims, spacing);
  const auto convert = std::chrono::steady_clock::now();
  d.data = VolumeData::fromVolume(ct.volume, std::move(ct.labels));
  const auto end = std::chrono::steady_clock::now();
  d.loadMs = std::chrono::duration<double, std::milli>(end - start).count();
  d.convertMs = std::chrono::duration<double, std::milli>(end - convert).count();
  d.tf = TransferFunction::preset("ct-soft-tissue");
  d.camera = Camera::framing(d.data.grid.centre(), d.data.grid.diagonal(), 30.0, 20.0);
  d.stepMm = std::min({spacing.x, spacing.y, spacing.z});
  d.segment = {3};
  return d;
}

}  // namespace incise::bench
