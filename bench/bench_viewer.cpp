// Interaction frame times of the viewer (`incise view`) in a 512x512 3D pane, rendered as
// the viewer renders (one long-lived RayRenderer: data, textures, meshes and programs stay
// resident; a drag changes only the clip object's pose):
//   ct        the TotalSegmentator CT of ../shared/data, the colon (label 20, concave) cut
//             by ray-depth clipping, light and the skin clip-surface model
//   phantom   the segmentation phantom, the liver (label 2) cut the same way
// Benchmarks (wall time per frame, readback included; <case> is ct or phantom):
//   preview/pose_<case>_<size>          the preview of a clip-object drag at size x size,
//                                       step x 2 (x 4 at 64: the viewer's preview step; the
//                                       viewer upscales it to the pane), the pose moved 1 mm a
//                                       frame, the exact mesh peeled every frame
//   preview/pose_waiting_<case>_<size>  the same, every peel layer waiting for its occlusion
//                                       query (DepthLayers::setSpeculation(false): as before)
//   preview/simplified_<case>_<size>    the same with the simplified preview mesh
//                                       (app/viewer/preview_clip.h): what the viewer peels now
//                                       while the camera or a clip object moves
//   preview/window_level_<case>_<size>  a window / level drag (the transfer function changes
//                                       every frame, camera and pose stay): the peel is reused
//   full/<case>                         the full-quality 512x512 frame as one call (exact mesh)
//   refine/<case>_<how>_<budget>        the refinement after a pose drag: beginFrame (the
//                                       exact peel at 512), then bands of about <budget> ms
//                                       (app/viewer/refine.h), sized by the last band alone
//                                       (last_band: before) or by the last preview's row
//                                       coverage (weighted: the viewer now); to_full_ms is the
//                                       time from the mouse stopping to the last band (the
//                                       viewer's settling delay included), max_band_ms the
//                                       longest the input waits, bands per frame.
// Counters: peel_ms (beginFrame and a glFinish the viewer does not do, so the peel's own
// time is separate from the cast: setup and depth peeling), cast_ms (ray casting and
// readback), peels (depth peels per frame: DepthLayers::totalBuilds), cpu_ms (the process's
// CPU time per frame, every thread: the work, whatever the load).
// The first render of each configuration (uploads, program builds) is done before timing.
// Run: build/bench/incise_bench_viewer --benchmark_filter=ct (OSMesa llvmpipe here; the
// window uses GLX on the same llvmpipe, so the figures carry over).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "app/scene_data.h"
#include "app/viewer/preview_clip.h"
#include "app/viewer/refine.h"
#include "app/viewer/view_math.h"
#include "render/clip/clip_resources.h"
#include "render/common/depth_layers.h"
#include "render/gl/context.h"
#include "render/gl/gl_util.h"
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
constexpr double kSettleMs = viewer::kSettleSeconds * 1000.0;  // the viewer refines this long after the last input

struct Case {
  Scene scene;
  VolumeData data;
  ClipResources clip;
  std::optional<viewer::PreviewClip> preview;  // the simplified preview mesh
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
    // Full quality's step: the viewer's for a case opened without a scene (half the smallest
    // voxel spacing, at least 0.5 mm: 1.5 mm for the 3 mm CT) unless INCISE_BENCH_STEP_MM
    // says otherwise; the previews scale it as the viewer does.
    s.render.stepMm = viewer::caseStepMm(c.data.grid, s.render.stepMm);
    if (const char* e = std::getenv("INCISE_BENCH_STEP_MM")) s.render.stepMm = std::stod(e);
    std::cout << name << ": full-quality step " << s.render.stepMm << " mm\n";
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
    const auto p0 = Clock::now();
    c.preview = viewer::makePreviewClip(c.clip, viewer::kPreviewClipTriangles);
    if (c.preview)
      std::cout << name << ": simplified preview mesh " << c.preview->previewTriangles << " triangles in "
                << msSince(p0) << " ms (worker thread)\n";
    c.ok = true;
    return c;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// A drag step: the clip object moves 1 mm; only its pose changes.
void movePose(ClipResources& clip, Scene& s, int frame) {
  const double dx = (frame % 20) - 10.0;
  s.clip.objects[0].transform = glm::translate(glm::dmat4(1.0), glm::dvec3(dx, 0.0, 0.0));
  clip.gl.poses[0] = s.clip.objects[0].transform;
}

enum class Drag { Pose, PoseWaiting, PoseSimplified, WindowLevel };

void preview(benchmark::State& state, const std::string& name, int size, Drag drag) {
  Fixture& f = fixture();
  Case& c = f.get(name);
  if (!c.ok) {
    state.SkipWithError("the TotalSegmentator CT is not in ../shared/data");
    return;
  }
  if (drag == Drag::PoseSimplified && !c.preview) {
    state.SkipWithError("the clip mesh is below the preview budget: no simplified mesh");
    return;
  }
  ClipResources& clip = drag == Drag::PoseSimplified ? c.preview->resources : c.clip;
  Scene s = c.scene;
  s.render.width = s.render.height = size;
  // The viewer's preview step: x 2, growing to x 4 at an eighth of the pane.
  s.render.stepMm *= std::max(2.0, std::min(4.0, 0.5 * kPane / size));
  DepthLayers::setSpeculation(drag != Drag::PoseWaiting);
  RenderReport warm;
  f.renderer.render(s, c.data, clip, &warm);  // uploads and the program build: before timing
  const TransferFunction tf0 = s.tf;
  double wall = 0.0, peel = 0.0, cast = 0.0;
  int frames = 0, layers = 0;
  const long builds0 = DepthLayers::totalBuilds();
  const double cpu0 = processCpuMs();
  for (auto _ : state) {
    if (drag == Drag::WindowLevel) {
      s.tf.window = tf0.window * (1.0 + 0.01 * (frames % 10 + 1));  // what a right drag does
      s.tf.level = tf0.level + 0.002 * tf0.window * (frames % 10);
    } else {
      movePose(clip, s, frames);
    }
    RenderReport rep;
    const auto t0 = Clock::now();
    f.renderer.beginFrame(s, c.data, clip);
    gl::fn().glFinish();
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
  const int n = std::max(1, frames);
  state.counters["wall_ms"] = wall / n;
  state.counters["peel_ms"] = peel / n;
  state.counters["cast_ms"] = cast / n;
  state.counters["cpu_ms"] = (processCpuMs() - cpu0) / n;
  state.counters["peel_layers"] = layers;
  state.counters["peels"] = double(DepthLayers::totalBuilds() - builds0) / n;
  DepthLayers::setSpeculation(true);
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
    movePose(c.clip, s, frames);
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

// The viewer's refinement after a pose drag: the last preview (64x64, the simplified mesh
// at the same pose) gives the row weights, then beginFrame and the bands. `weighted`: the
// bands are sized by the preview's coverage (what the viewer does now) with the ms per
// weight carried from the frame before; otherwise by the last band alone (before).
void refine(benchmark::State& state, const std::string& name, double budgetMs, bool weighted) {
  Fixture& f = fixture();
  Case& c = f.get(name);
  if (!c.ok) {
    state.SkipWithError("the TotalSegmentator CT is not in ../shared/data");
    return;
  }
  Scene s = c.scene;
  f.renderer.render(s, c.data, c.clip);
  Scene p = s;
  p.render.width = p.render.height = 64;
  p.render.stepMm *= 4.0;
  ClipResources& pc = c.preview ? c.preview->resources : c.clip;
  double toFull = 0.0, begin = 0.0, maxBand = 0.0, msPerWeight = 0.0;
  int frames = 0, bands = 0;
  std::ostringstream last;
  const double cpu0 = processCpuMs();
  for (auto _ : state) {
    state.PauseTiming();
    movePose(c.clip, s, frames);
    movePose(pc, p, frames);
    const ImageRGBA shown = f.renderer.render(p, c.data, pc);  // the drag's last preview (not timed)
    state.ResumeTiming();
    const auto t0 = Clock::now();
    f.renderer.beginFrame(s, c.data, c.clip);
    begin += msSince(t0);
    viewer::BandSchedule schedule =
        weighted ? viewer::BandSchedule(kPane, budgetMs,
                                        viewer::rowWeightsFromPreview(shown, kPane, s.render.background), msPerWeight)
                 : viewer::BandSchedule(kPane, budgetMs);
    last.str("");
    while (!schedule.done()) {
      const viewer::Band b = schedule.next();
      const auto b0 = Clock::now();
      const ImageRGBA tile = f.renderer.castTile(0, b.row, kPane, b.rows);
      benchmark::DoNotOptimize(tile.rgba.data());
      const double ms = msSince(b0);
      schedule.finished(b, ms);
      maxBand = std::max(maxBand, ms);
      last << " " << b.rows << ":" << std::lround(ms);
    }
    f.renderer.endFrame();
    msPerWeight = schedule.msPerWeight();
    toFull += kSettleMs + msSince(t0);
    bands += schedule.bands();
    ++frames;
  }
  std::cout << "refine/" << name << " budget " << budgetMs << " ms" << (weighted ? " weighted" : "")
            << ", the last frame's bands (rows:ms):" << last.str() << "\n";
  const int n = std::max(1, frames);
  state.counters["to_full_ms"] = toFull / n;
  state.counters["begin_ms"] = begin / n;
  state.counters["max_band_ms"] = maxBand;
  state.counters["bands"] = double(bands) / n;
  state.counters["cpu_ms"] = (processCpuMs() - cpu0) / n;
}

#define INCISE_PREVIEW_ROWS(kind, drag, c)                                 \
  BENCHMARK_CAPTURE(preview, kind##_##c##_64, std::string(#c), 64, drag)   \
      ->Unit(benchmark::kMillisecond)                                      \
      ->Iterations(10);                                                    \
  BENCHMARK_CAPTURE(preview, kind##_##c##_128, std::string(#c), 128, drag) \
      ->Unit(benchmark::kMillisecond)                                      \
      ->Iterations(10);                                                    \
  BENCHMARK_CAPTURE(preview, kind##_##c##_256, std::string(#c), 256, drag) \
      ->Unit(benchmark::kMillisecond)                                      \
      ->Iterations(5);

INCISE_PREVIEW_ROWS(pose_waiting, Drag::PoseWaiting, ct)
INCISE_PREVIEW_ROWS(pose, Drag::Pose, ct)
INCISE_PREVIEW_ROWS(simplified, Drag::PoseSimplified, ct)
INCISE_PREVIEW_ROWS(window_level, Drag::WindowLevel, ct)
BENCHMARK_CAPTURE(full, ct, std::string("ct"))->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(refine, ct_last_band_40, std::string("ct"), 40.0, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(refine, ct_weighted_40, std::string("ct"), 40.0, true)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(refine, ct_weighted_80, std::string("ct"), 80.0, true)->Unit(benchmark::kMillisecond)->Iterations(3);
INCISE_PREVIEW_ROWS(pose, Drag::Pose, phantom)
INCISE_PREVIEW_ROWS(simplified, Drag::PoseSimplified, phantom)
INCISE_PREVIEW_ROWS(window_level, Drag::WindowLevel, phantom)
BENCHMARK_CAPTURE(full, phantom, std::string("phantom"))->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(refine, phantom_weighted_40, std::string("phantom"), 40.0, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace
}  // namespace incise

BENCHMARK_MAIN();
