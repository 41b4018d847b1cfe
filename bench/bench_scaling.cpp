// How cost grows (issue 13): frame time against image pixels (256^2 .. 2048^2), volume size
// (synthetic int16 CTs 128^3 .. 512^3 and 512x512x1000), peel layers (1..4 spheres along the
// view: 2..8 layers), clipped segments (1..40 of the TotalSegmentator CT's 61-label map), and
// the one-time costs (load, texture upload, gradient precomputation, distance volume, mesh,
// shader compile per variant), and the overhead of bricks (the same volume in 1, 8 and 64
// bricks, frames alternating), each with the exponent it shows: the log-log slope
// d ln(time) / d ln(size) between the first and the last point of a series.
// Frame times: median of --frames frames after a warm-up (RenderReport::frameMs, glFinish +
// CPU clock). Prints Markdown.
//
//   build/bench/incise_bench_scaling [--quick] [--frames 3] [--only image,volume,layers,segments,once,bricks]
//       [--big] (lit renders of the >= 512^3 volumes too) [--cold-shaders] (Mesa's shader disk cache off)
//       [--context osmesa|egl]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <thread>
#include <vector>

#include "bench/bench_common.h"
#include "bench/texture_memory.h"
#include "bench/table1_scenes.h"
#include "io/load.h"
#include "render/clip/clip_resources.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"
#include "render/slice/slice_renderer.h"
#include "render/common/volume_textures.h"

namespace incise::bench {
namespace {

struct Options {
  bool quick = false, big = false, coldShaders = false;
  int frames = 3;
  std::string only = "image,volume,layers,segments,once,bricks";
  std::string context = "osmesa";
};

double slope(double x0, double y0, double x1, double y1) { return std::log(y1 / y0) / std::log(x1 / x0); }

struct Timed {
  double ms = 0.0, firstMs = 0.0;
  int layers = 0;
  std::string error;
};

// First frame (compile, upload) then the median of `frames`.
template <typename Draw>
Timed timeFrames(int frames, Draw draw) {
  Timed t;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    RenderReport warm;
    draw(warm);
    t.firstMs = msSince(t0);
    std::vector<double> ms;
    for (int i = 0; i < frames; ++i) {
      RenderReport r;
      draw(r);
      ms.push_back(r.frameMs);
      t.layers = r.peelLayers;
    }
    t.ms = median(ms);
  } catch (const std::exception& e) {
    t.error = e.what();
  }
  return t;
}

Row rowOf(const std::string& id) {
  for (const auto& r : table1Rows())
    if (r.id == id) return r;
  throw std::logic_error("no row " + id);
}

void imageSeries(const Options& o, std::ostream& out) {
  const Dataset d = loadDataset("bonsai", INCISE_SHARED_DATA);
  out << "\n### Image pixels (bonsai 256^3, ray caster, step 1 mm)\n\n| pixels | plain ms | ms / Mpixel | shaded ms | "
         "ms / Mpixel |\n|---:|---:|---:|---:|---:|\n";
  RayRenderer ray;
  std::vector<int> sizes = o.quick ? std::vector<int>{256, 512} : std::vector<int>{256, 512, 1024, 2048};
  std::vector<double> plain, lit;
  for (int s : sizes) {
    const ClipResources none;
    const Timed a = timeFrames(
        o.frames, [&](RenderReport& r) { ray.render(sceneFor(d, rowOf("ray.none.off"), s), d.data, none, &r); });
    const Timed b = timeFrames(
        o.frames, [&](RenderReport& r) { ray.render(sceneFor(d, rowOf("ray.none.volume"), s), d.data, none, &r); });
    const double mp = double(s) * s / 1e6;
    out << "| " << s << "^2 | " << fmt(a.ms) << " | " << fmt(a.ms / mp) << " | " << fmt(b.ms) << " | " << fmt(b.ms / mp)
        << " |\n";
    plain.push_back(a.ms);
    lit.push_back(b.ms);
  }
  const double p0 = double(sizes.front()) * sizes.front(), p1 = double(sizes.back()) * sizes.back();
  out << "\nExponent in pixels: plain " << fmt(slope(p0, plain.front(), p1, plain.back()), 2) << ", shaded "
      << fmt(slope(p0, lit.front(), p1, lit.back()), 2) << " (1.0 = linear).\n";
}

void volumeSeries(const Options& o, std::ostream& out, gl::GlContext& ctx) {
  out << "\n### Volume size (synthetic int16 CT, 1 mm, ray caster, 256^2, step 1 mm)\n\n"
      << "| volume | voxels | generate ms | convert ms | first frame plain / shaded ms | plain ms | shaded ms | shaded "
         "on the fly ms | GPU 3D textures plain / shaded | B/voxel shaded |\n"
      << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::vector<glm::ivec3> dims = {{128, 128, 128}, {256, 256, 256}, {384, 384, 384}, {512, 512, 512}, {512, 512, 1000}};
  if (o.quick) dims = {{128, 128, 128}, {256, 256, 256}};
  std::vector<double> n, plain, nLit, shaded, vox, gen, conv;
  for (glm::ivec3 dm : dims) {
    Timed a, b;
    TextureMemory ma, mb;
    Dataset d = syntheticDataset(dm, glm::dvec3(1.0));
    const size_t voxels = d.data.grid.voxelCount();
    {
      RayRenderer ray;
      a = timeFrames(o.frames, [&](RenderReport& r) {
        ray.render(sceneFor(d, rowOf("ray.none.off"), 256), d.data, ClipResources{}, &r);
      });
      ma = textureMemory(ctx);
    }
    const bool lit = o.big || voxels < size_t(512) * 512 * 512;
    if (lit) {
      RayRenderer ray;
      b = timeFrames(o.frames, [&](RenderReport& r) {
        ray.render(sceneFor(d, rowOf("ray.none.volume"), 256), d.data, ClipResources{}, &r);
      });
      mb = textureMemory(ctx);
    }
    Timed c;  // lit with on-the-fly gradients: no gradient texture (2 B/voxel for the int16 volume)
    if (lit) {
      RayRenderer ray;
      c = timeFrames(o.frames, [&](RenderReport& r) {
        ray.render(sceneFor(d, rowOf("ray.none.on-the-fly"), 256), d.data, ClipResources{}, &r);
      });
    }
    auto cell = [](const Timed& t) { return t.error.empty() ? fmt(t.ms) : "failed: " + t.error; };
    out << "| " << dm.x << "x" << dm.y << "x" << dm.z << " | " << voxels << " | " << fmt(d.loadMs - d.convertMs, 0)
        << " | " << fmt(d.convertMs, 0) << " | " << (a.error.empty() ? fmt(a.firstMs, 0) : "-") << " / "
        << (lit && b.error.empty() ? fmt(b.firstMs, 0) : "-") << " | " << cell(a) << " | "
        << (lit ? cell(b) : "not run (--big)") << " | " << (lit ? cell(c) : "not run (--big)") << " | "
        << fmt(ma.bytes3d / 1048576.0, 0) << " / " << (lit && b.error.empty() ? fmt(mb.bytes3d / 1048576.0, 0) : "-")
        << " MiB | " << (lit && b.error.empty() ? fmt(double(mb.bytes3d) / double(voxels), 1) : "-") << " |\n";
    if (a.error.empty()) {
      n.push_back(std::cbrt(double(voxels)));
      plain.push_back(a.ms);
    }
    if (lit && b.error.empty()) {
      nLit.push_back(std::cbrt(double(voxels)));
      shaded.push_back(b.ms);
    }
    vox.push_back(double(voxels));
    gen.push_back(d.loadMs - d.convertMs);
    conv.push_back(d.convertMs);
  }
  if (n.size() >= 2)
    out << "\nExponent in edge length N (voxels^(1/3)): plain "
        << fmt(slope(n.front(), plain.front(), n.back(), plain.back()), 2) << " (" << int(n.front() + 0.5) << " to "
        << int(n.back() + 0.5) << ")";
  if (nLit.size() >= 2)
    out << ", shaded " << fmt(slope(nLit.front(), shaded.front(), nLit.back(), shaded.back()), 2) << " ("
        << int(nLit.front() + 0.5) << " to " << int(nLit.back() + 0.5) << ")";
  if (n.size() >= 2) out << " (1.0: linear in the samples per ray; memory grows as N^3).\n";
  if (vox.size() >= 2)
    out << "Exponent in voxels: generate " << fmt(slope(vox.front(), gen.front(), vox.back(), gen.back()), 2)
        << ", convert " << fmt(slope(vox.front(), conv.front(), vox.back(), conv.back()), 2) << ".\n";
}

// Brick overhead (render/common/bricks.h): the same synthetic CT drawn as one texture and in
// bricks (forced limits: 8 and 64 bricks), frames alternating between the renderers so that
// the load drifts alike for all; medians of --frames frames each after a warm-up.
void brickSeries(const Options& o, std::ostream& out) {
  const int n = o.quick ? 128 : 256, size = 256;
  Dataset d = syntheticDataset({n, n, n}, glm::dvec3(1.0));
  out << "\n### Bricks (synthetic int16 CT " << n << "^3, 1 mm, ray caster, " << size
      << "^2, step 1 mm, frames alternating)\n\n"
      << "| row | limit | bricks | ms | x one texture | texture MiB |\n|---|---:|---:|---:|---:|---:|\n";
  const int limits[] = {0, n / 2 + 2 * kBrickMargin, n / 4 + 2 * kBrickMargin};  // 1, 8, 64 bricks
  // Voxel clipping: also the bricks with the intervals of each ray kept between the draws (the
  // experiment INCISE_BRICK_KEEP_INTERVALS, shaders/ray/bricks.glsl) instead of each brick's
  // draw walking the ray's clip volume again.
  for (const char* row : {"ray.none.off", "ray.none.volume", "ray.voxel-distance.concave-cut.off"}) {
    Scene scene = sceneFor(d, rowOf(row), size);
    const bool voxel = scene.clip.enabled();
    if (voxel) scene.clip.objects[0].sdfSpacingMm = 4.0;  // a 64^3 clip volume: one texture under every limit
    std::vector<std::unique_ptr<RayRenderer>> rs;
    std::vector<int> rowLimits(std::begin(limits), std::end(limits));
    if (voxel) rowLimits.insert(rowLimits.end(), {limits[1], limits[2]});
    for (size_t i = 0; i < rowLimits.size(); ++i) {
      rs.push_back(std::make_unique<RayRenderer>());
      rs.back()->setMax3DTextureSize(rowLimits[i]);
      if (i >= 3) rs.back()->setDiagnosticDefines("#define INCISE_BRICK_KEEP_INTERVALS 1\n");
    }
    const ClipResources clip = voxel ? resolveClipResources(scene, d.data) : ClipResources{};
    std::vector<std::vector<double>> ms(rs.size());
    std::vector<RenderReport> last(rs.size());
    for (int f = 0; f <= o.frames; ++f)  // frame 0: warm-up (compile, upload)
      for (size_t i = 0; i < rs.size(); ++i) {
        RenderReport r;
        rs[i]->render(scene, d.data, clip, &r);
        if (f > 0) ms[i].push_back(r.frameMs);
        last[i] = r;
      }
    for (size_t i = 0; i < rs.size(); ++i)
      out << "| " << row << (i >= 3 ? " (intervals kept between draws)" : "") << " | "
          << (rowLimits[i] > 0 ? std::to_string(rowLimits[i]) : std::string("driver")) << " | " << rs[i]->brickCount()
          << " | " << fmt(median(ms[i])) << " | " << fmt(median(ms[i]) / median(ms[0]), 2) << "x | "
          << fmt(double(last[i].textureBytes) / 1048576.0, 1) << " |\n";
  }
}

// k spheres along the view direction: 2k depth layers.
void layerSeries(const Options& o, std::ostream& out) {
  const Dataset d = loadDataset("bonsai", INCISE_SHARED_DATA);
  out << "\n### Peel layers (bonsai, k spheres along the view, cut, 512^2)\n\n| spheres | layers found | ray-depth ms "
         "| multipass (slice) ms |\n|---:|---:|---:|---:|\n";
  const int size = o.quick ? 256 : 512;
  std::vector<double> L, rd, mp;
  for (int k = 1; k <= 4; ++k) {
    Scene s = sceneFor(d, rowOf("ray.ray-depth.concave-cut.off"), size);
    const Camera::Frame f = d.camera.frame();
    const double diag = d.data.grid.diagonal(), r = 0.35 * diag / (2.0 * k);
    s.clip.objects.clear();
    for (int i = 0; i < k; ++i) {
      ClipObject ob;
      ob.shape = ClipShape::sphere(d.data.grid.centre() + (double(i) - 0.5 * (k - 1)) * 2.1 * r * f.forward, r);
      s.clip.objects.push_back(ob);
    }
    const ClipResources res = resolveClipResources(s, d.data);
    Timed a, b;
    {
      RayRenderer ray;
      a = timeFrames(o.frames, [&](RenderReport& rep) { ray.render(s, d.data, res, &rep); });
    }
    {
      Scene m = s;
      m.clip.technique = ClipTechnique::Multipass;
      m.render.renderer = RendererChoice::Slice;
      SliceRenderer slice;
      b = timeFrames(o.frames, [&](RenderReport& rep) { slice.render(m, d.data, res.gl, &rep); });
    }
    out << "| " << k << " | " << a.layers << " | " << (a.error.empty() ? fmt(a.ms) : a.error) << " | "
        << (b.error.empty() ? fmt(b.ms) : b.error) << " |\n";
    if (a.error.empty() && b.error.empty() && a.layers > 0) {
      L.push_back(a.layers);
      rd.push_back(a.ms);
      mp.push_back(b.ms);
    }
  }
  if (L.size() >= 2)
    out << "\nExponent in layers: ray-depth " << fmt(slope(L.front(), rd.front(), L.back(), rd.back()), 2)
        << ", multipass " << fmt(slope(L.front(), mp.front(), L.back(), mp.back()), 2) << ".\n";
}

void segmentSeries(const Options& o, std::ostream& out) {
  const std::string ts = std::string(INCISE_SHARED_DATA) + "/totalsegmentator-ct-mr-examples/ct/";
  LoadOptions lo;
  lo.progress = false;
  Dataset d;
  d.name = "ct-large";
  Volume v = loadVolume(ts + "example_ct.nii.gz", lo);
  LabelMap lm = loadLabelMap(ts + "example_seg_fast_force_split.nii.gz", lo);
  std::vector<int> present;
  for (const auto& [label, count] : lm.voxelCounts()) present.push_back(label);
  d.data = VolumeData::fromVolume(v, std::move(lm));
  d.tf = TransferFunction::preset("ct-soft-tissue");
  d.camera = Camera::framing(d.data.grid.centre(), d.data.grid.diagonal(), 30.0, 20.0);
  d.stepMm = std::min({d.data.grid.spacing.x, d.data.grid.spacing.y, d.data.grid.spacing.z});
  out << "\n### Clipped segments (TotalSegmentator CT 122x101x112, 3 mm, 61 labels; cut; 256^2)\n\n"
      << "| segments | mesh ms | ray-depth ms (layers) | distance volume ms | voxel-distance ms | tagging (clipped) ms "
         "|\n|---:|---:|---:|---:|---:|---:|\n";
  std::vector<int> counts = o.quick ? std::vector<int>{1, 5} : std::vector<int>{1, 5, 10, 20, 40};
  std::vector<double> segs, meshS, rdS, distS, vdS, tagS;
  for (int n : counts) {
    d.segment.assign(present.begin(), present.begin() + std::min<size_t>(n, present.size()));
    Scene s = sceneFor(d, rowOf("ray.ray-depth.concave-cut.off"), 256);
    auto t0 = std::chrono::steady_clock::now();
    std::string meshMs, rd;
    try {
      const ClipResources res = resolveClipResources(s, d.data);
      meshMs = fmt(msSince(t0), 0);
      RayRenderer ray;
      const Timed a = timeFrames(o.frames, [&](RenderReport& rep) { ray.render(s, d.data, res, &rep); });
      rd = a.error.empty() ? fmt(a.ms) + " (" + std::to_string(a.layers) + ")" : a.error;
    } catch (const std::exception& e) {
      meshMs = "failed: " + std::string(e.what());
    }
    Scene sv = sceneFor(d, rowOf("ray.voxel-distance.concave-cut.off"), 256);
    t0 = std::chrono::steady_clock::now();
    std::string distMs, vd;
    try {
      const ClipResources res = resolveClipResources(sv, d.data);
      distMs = fmt(msSince(t0), 0);
      RayRenderer ray;
      const Timed a = timeFrames(o.frames, [&](RenderReport& rep) { ray.render(sv, d.data, res, &rep); });
      vd = a.error.empty() ? fmt(a.ms) : a.error;
    } catch (const std::exception& e) {
      distMs = "failed: " + std::string(e.what());
    }
    Scene st = sceneFor(d, rowOf("ray.none.off"), 256);
    for (int l : d.segment) st.segments.push_back(SegmentStyle{l, SegmentVisibility::Clipped});
    RayRenderer ray;
    const Timed t = timeFrames(o.frames, [&](RenderReport& rep) { ray.render(st, d.data, ClipResources{}, &rep); });
    out << "| " << d.segment.size() << " | " << meshMs << " | " << rd << " | " << distMs << " | " << vd << " | "
        << (t.error.empty() ? fmt(t.ms) : "refused: " + t.error) << " |\n";
    const std::pair<const std::string*, std::vector<double>*> cells[] = {
        {&meshMs, &meshS}, {&rd, &rdS}, {&distMs, &distS}, {&vd, &vdS}};
    for (const auto& [cell, series] : cells) {
      char* end = nullptr;
      const double x = std::strtod(cell->c_str(), &end);
      series->push_back(end != cell->c_str() ? x : std::nan(""));
    }
    tagS.push_back(t.error.empty() ? t.ms : std::nan(""));
    segs.push_back(double(d.segment.size()));
  }
  if (segs.size() >= 2) {
    // From the first to the last point measured (a refusal ends a series early).
    auto e = [&](const std::vector<double>& y) {
      size_t last = y.size();
      while (last > 0 && !std::isfinite(y[last - 1])) --last;
      if (last < 2 || !std::isfinite(y.front())) return std::string("-");
      std::string r = fmt(slope(segs.front(), y.front(), segs[last - 1], y[last - 1]), 2);
      if (last < y.size()) r += " (to " + std::to_string(int(segs[last - 1])) + ")";
      return r;
    };
    out << "\nExponent in segments (" << int(segs.front()) << " to " << int(segs.back()) << "): mesh " << e(meshS)
        << ", ray-depth " << e(rdS) << ", distance volume " << e(distS) << ", voxel-distance " << e(vdS) << ", tagging "
        << e(tagS) << ".\n";
  }
}

// The gradients alone: VolumeData::voxelGradient at every voxel on both cores, no GL (what
// VolumeTextures::updateGradients and the packed gradients compute before they upload).
// `reference`: VolumeData::gradient (six trilinear samples a voxel: what they computed before
// session 5) instead, for the comparison.
double gradientComputeMs(const VolumeData& data, bool reference = false) {
  const auto t0 = std::chrono::steady_clock::now();
  const glm::ivec3 n = data.grid.dims;
  double sums[2] = {0.0, 0.0};
  auto work = [&](int part) {
    double s = 0.0;
    for (int k = part; k < n.z; k += 2)
      for (int j = 0; j < n.y; ++j)
        for (int i = 0; i < n.x; ++i)
          s += (reference ? data.gradient(glm::dvec3(i, j, k)) : data.voxelGradient(i, j, k)).x;
    sums[part] = s;
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  const double ms = msSince(t0);
  if (!std::isfinite(sums[0] + sums[1])) throw std::logic_error("non-finite gradient");
  return ms;
}

void oneTimeCosts(const Options& o, std::ostream& out) {
  out << "\n### One-time costs\n\n| data | voxels | load ms | of which convert | volume upload ms | gradient compute "
         "ms (before: six samples) | gradients (compute + upload) ms | distance volume ms | mesh ms | first frame "
         "plain (setup) ms | first frame lit (setup) ms |\n"
      << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::vector<std::string> names = o.quick ? std::vector<std::string>{"engine"} : datasetNames();
  for (const auto& name : names) {
    const Dataset d = loadDataset(name, INCISE_SHARED_DATA);
    double upload = 0.0, grad = 0.0;
    {
      VolumeTextures tex;
      auto t0 = std::chrono::steady_clock::now();
      tex.update(d.data, d.tf, true);
      upload = msSince(t0);
      t0 = std::chrono::steady_clock::now();
      tex.updateGradients(d.data);
      grad = msSince(t0);
    }
    const double compute = gradientComputeMs(d.data), before = gradientComputeMs(d.data, true);
    auto t0 = std::chrono::steady_clock::now();
    const ClipResources v = resolveClipResources(sceneFor(d, rowOf("ray.voxel-distance.concave-cut.off"), 256), d.data);
    const double dist = msSince(t0);
    t0 = std::chrono::steady_clock::now();
    const ClipResources m = resolveClipResources(sceneFor(d, rowOf("ray.ray-depth.concave-cut.off"), 256), d.data);
    const double mesh = msSince(t0);
    // What a user waits for: the first frame of a new renderer (uploads, the packed
    // gradients of the lit one, the program's compile and the draw), 512^2.
    auto first = [&](const char* row) {
      RayRenderer ray;
      const auto s0 = std::chrono::steady_clock::now();
      RenderReport rep;
      ray.render(sceneFor(d, rowOf(row), 512), d.data, ClipResources{}, &rep);
      return fmt(msSince(s0), 0) + " (" + fmt(rep.setupMs, 0) + ")";
    };
    const std::string plainFirst = first("ray.none.off"), litFirst = first("ray.none.volume");
    out << "| " << name << " | " << d.data.grid.voxelCount() << " | " << fmt(d.loadMs, 0) << " | "
        << fmt(d.convertMs, 0) << " | " << fmt(upload, 0) << " | " << fmt(compute, 0) << " (" << fmt(before, 0)
        << ") | " << fmt(grad, 0) << " | " << fmt(dist, 0) << " | " << fmt(mesh, 0) << " | " << plainFirst << " | "
        << litFirst << " |\n";
  }
  // Shader compile per variant: the first frame of a new variant on a renderer whose textures
  // are already resident, less a steady frame.
  const Dataset d = loadDataset("engine", INCISE_SHARED_DATA);
  out << "\nShader build per variant (engine, 256^2: first frame of the variant on a warm renderer less its median "
         "frame):\n\n"
      << "| row | variant | build ms |\n|---|---|---:|\n";
  RayRenderer ray;
  ray.render(sceneFor(d, rowOf("ray.none.volume"), 256), d.data, ClipResources{}, nullptr);  // uploads
  for (const Row& row : table1Rows()) {
    if (row.renderer != RowRenderer::Ray) continue;
    const Scene s = sceneFor(d, row, 256);
    try {
      const ClipResources res = resolveClipResources(s, d.data);
      const Timed t = timeFrames(1, [&](RenderReport& rep) { ray.render(s, d.data, res, &rep); });
      RenderReport rep;
      ray.render(s, d.data, res, &rep);
      out << "| " << row.id << " | " << rep.variant << " | " << (t.error.empty() ? fmt(t.firstMs - t.ms, 0) : t.error)
          << " |\n";
    } catch (const std::exception& e) {
      out << "| " << row.id << " | - | refused: " << e.what() << " |\n";
    }
  }
}

int run(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value");
      return argv[++i];
    };
    if (a == "--quick") {
      o.quick = true;
      o.frames = 1;
    } else if (a == "--cold-shaders") {
      o.coldShaders = true;
    } else if (a == "--big") {
      o.big = true;
    } else if (a == "--frames") {
      o.frames = std::stoi(value());
    } else if (a == "--only") {
      o.only = value();
    } else if (a == "--context") {
      o.context = value();
    } else {
      throw std::invalid_argument("unknown option '" + a + "' (see the header of bench/bench_scaling.cpp)");
    }
  }
  // Mesa keeps compiled shaders on disk (~/.cache/mesa_shader_cache, on by default): what a
  // user's second start finds. --cold-shaders turns it off for this process (read when the
  // first context is made), so every program compiles as on a first start.
  if (o.coldShaders) setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
  auto ctx = gl::createContext(gl::backendFromName(o.context), 16, 16);
  std::cout << "## How cost grows (incise_bench_scaling)\n\nDevice: " << ctx->renderer()
            << "; Mesa's shader disk cache "
            << (o.coldShaders ? "off (--cold-shaders)" : "as configured (on unless MESA_SHADER_CACHE_DISABLE)")
            << ".\n";
  std::cout << std::unitbuf;  // every row as it is measured (a long run that dies keeps its rows)
  auto want = [&](const char* s) { return o.only.find(s) != std::string::npos; };
  auto series = [&](const char* name, auto run) {
    if (!want(name)) return;
    const auto t0 = std::chrono::steady_clock::now();
    run();
    std::cout << "\n(" << name << ": " << fmt(msSince(t0) / 1000.0, 0) << " s)\n";
  };
  series("image", [&] { imageSeries(o, std::cout); });
  series("volume", [&] { volumeSeries(o, std::cout, *ctx); });
  series("layers", [&] { layerSeries(o, std::cout); });
  series("segments", [&] { segmentSeries(o, std::cout); });
  series("once", [&] { oneTimeCosts(o, std::cout); });
  series("bricks", [&] { brickSeries(o, std::cout); });
  std::cout.flush();
  return 0;
}

}  // namespace
}  // namespace incise::bench

int main(int argc, char** argv) {
  try {
    return incise::bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "incise_bench_scaling: " << e.what() << "\n";
    return 1;
  }
}
