// Interaction frame times of the viewer (`incise view`) in a 512x512 3D pane, rendered as
// the viewer renders (one long-lived RayRenderer: data, textures, meshes and programs stay
// resident; a drag changes only the clip object's pose):
//   ct        the TotalSegmentator CT of ../shared/data, the colon (label 20, concave) cut
//             by ray-depth clipping, light and the skin clip-surface model
//   phantom   the segmentation phantom, the liver (label 2) cut the same way
// Benchmarks (wall time per frame, readback included):
//   preview_<size>  the drag preview at size x size, step x 2 (x 4 at 64: the viewer's
//                   preview step; the viewer upscales the image),
//                   with the pose moved 1 mm per frame; counters: peel_ms (beginFrame:
//                   setup and depth peeling), cast_ms (ray casting and readback)
//   full            the full-quality 512x512 frame as one call (what the viewer did before)
//   refine          the viewer's progressive refinement: beginFrame, then 40 ms bands
//                   (app/viewer/refine.h) with an input poll between two; to_full_ms is the
//                   time from the mouse stopping to the last band (the viewer's 0.15 s
//                   settling delay included), max_band_ms the longest the input waits.
// cpu_ms: the process's CPU time per frame, every thread (the work, whatever the load).
// The first render of each configuration (uploads, program builds) is done before timing.
// Run: build/bench/incise_bench_viewer (OSMesa llvmpipe here; the window uses GLX on the
// same llvmpipe, so the figures carry over).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>

#include "app/scene_data.h"
#include "app/viewer/refine.h"
#include "app/viewer/view_math.h"
#include "render/clip/clip_resources.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"

namespace incise {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
// CPU time of the whole process (every thread: llvmpipe's rasterizer threads too), ms. On a
// loaded machine the wall time is mostly waiting; this is the work itself, which two idle
// cores would do in about half the time.
double processCpuMs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

const std::string kCt = std::string(INCISE_SHARED_DATA) + "/totalsegmentator-ct-mr-examples/ct/example_ct.nii.gz";
const std::string kSeg = std::string(INCISE_SHARED_DATA) + "/totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz";
constexpr int kColon = 20, kLiver = 2;
constexpr int kPane = 512;
constexpr double kSettleMs = 150.0;  // the viewer refines 0.15 s after the last input
constexpr double kBandMs = 40.0;     // the viewer's band budget

struct Case {
  Scene scene;
  VolumeData data;
  ClipResources clip;
  bool ok = false;
};

struct Fixture {
  std::unique_ptr<gl::GlContext> ctx = gl::createContext(gl::Backend::OSMesa, 16, 16);
  RayRenderer renderer;
  std::map<std::string, Case> cases;

  Case& get(const std::string& name) {
    auto it = cases.find(name);
    if (it != cases.end()) return it->second;
    Case& c = cases[name];
    Scene& s = c.scene;
    int label = kLiver;
    if (name == "ct") {
      if (!std::filesystem::exists(kCt) || !std::filesystem::exists(kSeg)) return c;
      s.volume.path = kCt;
      s.volume.labelsPath = kSeg;
      label = kColon;
    } else {
      s.volume.phantom = "segmentation";
    }
    const auto t0 = Clock::now();
    LoadedScene loaded = loadSceneData(s);
    c.data = std::move(loaded.data);
    s.camera =
        viewer::fitCamera(Camera::framing(c.data.grid.centre(), c.data.grid.diagonal(), 30.0, 20.0), c.data.grid, 1.0);
    s.render.width = s.render.height = kPane;
    s.shading.enabled = true;
    s.shading.lights = {Light{}};
    s.shading.clipSurface = ClipSurfaceModel::Skin;
    ClipObject o;
    o.labels = {label};
    s.clip.objects = {o};
    s.clip.mode = ClipMode::Cut;
    s.clip.technique = ClipTechnique::RayDepth;
    const auto r0 = Clock::now();
    c.clip = resolveClipResources(s, c.data, 96);
    size_t triangles = 0;
    for (const auto& m : c.clip.gl.meshes) triangles += m.triangles.size();
    std::cout << name << ": " << c.data.grid.dims.x << "x" << c.data.grid.dims.y << "x" << c.data.grid.dims.z
              << " voxels, loaded in " << msSince(t0) << " ms; clip mesh " << triangles << " triangles in "
              << msSince(r0) << " ms (the viewer's worker thread)\n";
    c.ok = true;
    return c;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// A drag step: the clip object moves 1 mm; only its pose changes.
void movePose(Case& c, Scene& s, int frame) {
  const double dx = (frame % 20) - 10.0;
  s.clip.objects[0].transform = glm::translate(glm::dmat4(1.0), glm::dvec3(dx, 0.0, 0.0));
  c.clip.gl.poses[0] = s.clip.objects[0].transform;
}

void preview(benchmark::State& state, const std::string& name, int size) {
  Fixture& f = fixture();
  Case& c = f.get(name);
  if (!c.ok) {
    state.SkipWithError("the TotalSegmentator CT is not in ../shared/data");
    return;
  }
  Scene s = c.scene;
  s.render.width = s.render.height = size;
  // The viewer's preview step: x 2, growing to x 4 at an eighth of the pane.
  s.render.stepMm *= std::max(2.0, std::min(4.0, 0.5 * kPane / size));
  RenderReport warm;
  f.renderer.render(s, c.data, c.clip, &warm);  // uploads and the program build: before timing
  double wall = 0.0, peel = 0.0, cast = 0.0;
  int frames = 0, layers = 0;
  const double cpu0 = processCpuMs();
  for (auto _ : state) {
    movePose(c, s, frames);
    RenderReport rep;
    const auto t0 = Clock::now();
    f.renderer.beginFrame(s, c.data, c.clip);
    const double p = msSince(t0);
    const ImageRGBA img = f.renderer.castTile(0, 0, size, size);
    f.renderer.endFrame(&rep);
    benchmark::DoNotOptimize(img.rgba.data());
    const double w = msSince(t0);
    wall += w;
    peel += p;
    cast += w - p;
    layers = std::max(layers, rep.peelLayers);
    ++frames;
  }
  state.counters["wall_ms"] = wall / std::max(1, frames);
  state.counters["peel_ms"] = peel / std::max(1, frames);
  state.counters["cast_ms"] = cast / std::max(1, frames);
  state.counters["cpu_ms"] = (processCpuMs() - cpu0) / std::max(1, frames);
  state.counters["peel_layers"] = layers;
}

void full(benchmark::State& state, const std::string& name) {
  Fixture& f = fixture();
  Case& c = f.get(name);
  if (!c.ok) {
    state.SkipWithError("the TotalSegmentator CT is not in ../shared/data");
    return;
  }
  Scene s = c.scene;
  RenderReport warm;
  f.renderer.render(s, c.data, c.clip, &warm);
  double wall = 0.0;
  int frames = 0, layers = 0;
  const double cpu0 = processCpuMs();
  for (auto _ : state) {
    movePose(c, s, frames);
    RenderReport rep;
    const auto t0 = Clock::now();
    const ImageRGBA img = f.renderer.render(s, c.data, c.clip, &rep);
    benchmark::DoNotOptimize(img.rgba.data());
    wall += msSince(t0);
    layers = std::max(layers, rep.peelLayers);
    ++frames;
  }
  state.counters["wall_ms"] = wall / std::max(1, frames);
  state.counters["cpu_ms"] = (processCpuMs() - cpu0) / std::max(1, frames);
  state.counters["peel_layers"] = layers;
}

void refine(benchmark::State& state, const std::string& name) {
  Fixture& f = fixture();
  Case& c = f.get(name);
  if (!c.ok) {
    state.SkipWithError("the TotalSegmentator CT is not in ../shared/data");
    return;
  }
  Scene s = c.scene;
  f.renderer.render(s, c.data, c.clip);
  double toFull = 0.0, begin = 0.0, maxBand = 0.0;
  int frames = 0, bands = 0;
  const double cpu0 = processCpuMs();
  for (auto _ : state) {
    movePose(c, s, frames);
    const auto t0 = Clock::now();
    f.renderer.beginFrame(s, c.data, c.clip);
    begin += msSince(t0);
    maxBand = std::max(maxBand, msSince(t0));
    viewer::BandSchedule schedule(kPane, kBandMs);
    while (!schedule.done()) {
      const viewer::Band b = schedule.next();
      const auto b0 = Clock::now();
      const ImageRGBA tile = f.renderer.castTile(0, b.row, kPane, b.rows);
      benchmark::DoNotOptimize(tile.rgba.data());
      const double ms = msSince(b0);
      schedule.finished(b, ms);
      maxBand = std::max(maxBand, ms);
    }
    f.renderer.endFrame();
    toFull += kSettleMs + msSince(t0);
    bands += schedule.bands();
    ++frames;
  }
  state.counters["to_full_ms"] = toFull / std::max(1, frames);
  state.counters["begin_ms"] = begin / std::max(1, frames);
  state.counters["max_band_ms"] = maxBand;
  state.counters["bands"] = double(bands) / std::max(1, frames);
  state.counters["cpu_ms"] = (processCpuMs() - cpu0) / std::max(1, frames);
}

BENCHMARK_CAPTURE(preview, ct_64, std::string("ct"), 64)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK_CAPTURE(preview, ct_128, std::string("ct"), 128)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK_CAPTURE(preview, ct_256, std::string("ct"), 256)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(full, ct, std::string("ct"))->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(refine, ct, std::string("ct"))->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(preview, phantom_64, std::string("phantom"), 64)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK_CAPTURE(preview, phantom_128, std::string("phantom"), 128)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK_CAPTURE(preview, phantom_256, std::string("phantom"), 256)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(full, phantom, std::string("phantom"))->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(refine, phantom, std::string("phantom"))->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace incise

BENCHMARK_MAIN();
