// Interaction frame time of the viewer (`incise view`): the TotalSegmentator CT of
// ../shared/data with a concave segment (the colon) as the cut and shading on, rendered
// as the viewer renders while the user drags the clip object (only its pose changes per
// frame; data, textures, meshes and programs stay resident) and once the mouse stops:
//   preview  256x256 (the viewer's preview scale 0.5 of a 512x512 pane), step x 2
//   full     512x512, the scene's step
//   preview_128 / preview_64: the smaller previews the viewer falls back to when the
//            256x256 one takes more than about 50 ms
// Figures per frame: wall_ms (render + readback, what the window waits for, plus the
// texture upload it does next is not included) and gpu_ms (RenderReport::frameMs).
// The first render of each configuration (uploads, program builds) is done before timing.
// Run: build/bench/incise_bench_viewer (OSMesa llvmpipe here; the window uses GLX on the
// same llvmpipe, so the figures carry over).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>

#include "app/scene_data.h"
#include "app/viewer/view_math.h"
#include "render/clip/clip_resources.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"

namespace incise {
namespace {

const std::string kCt = std::string(INCISE_SHARED_DATA) + "/totalsegmentator-ct-mr-examples/ct/example_ct.nii.gz";
const std::string kSeg = std::string(INCISE_SHARED_DATA) + "/totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz";
constexpr int kColon = 20;

struct Fixture {
  std::unique_ptr<gl::GlContext> ctx = gl::createContext(gl::Backend::OSMesa, 16, 16);
  Scene scene;
  VolumeData data;
  RayRenderer renderer;
  std::map<ClipTechnique, ClipResources> clip;
  bool ok = false;
  Fixture() {
    if (!std::filesystem::exists(kCt) || !std::filesystem::exists(kSeg)) return;
    scene.volume.path = kCt;
    scene.volume.labelsPath = kSeg;
    const auto t0 = std::chrono::steady_clock::now();
    data = std::move(loadSceneData(scene).data);
    scene.camera =
        viewer::fitCamera(Camera::framing(data.grid.centre(), data.grid.diagonal(), 30.0, 20.0), data.grid, 1.0);
    scene.render.width = scene.render.height = 512;
    scene.shading.enabled = true;
    scene.shading.lights = {Light{}};
    scene.shading.clipSurface = ClipSurfaceModel::Skin;
    ClipObject colon;
    colon.labels = {kColon};
    scene.clip.objects = {colon};
    scene.clip.mode = ClipMode::Cut;
    for (ClipTechnique t : {ClipTechnique::RayDepth, ClipTechnique::VoxelDistance}) {
      Scene s = scene;
      s.clip.technique = t;
      const auto r0 = std::chrono::steady_clock::now();
      clip[t] = resolveClipResources(s, data);
      std::cout << "clip preparation (" << clipTechniqueName(t) << ", the viewer's worker thread): "
                << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count() << " ms\n";
    }
    std::cout << "load: " << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()
              << " ms total, " << data.grid.dims.x << "x" << data.grid.dims.y << "x" << data.grid.dims.z << " voxels\n";
    ok = true;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void interaction(benchmark::State& state, ClipTechnique t, bool preview, int previewSize = 256) {
  Fixture& f = fixture();
  if (!f.ok) {
    state.SkipWithError("the TotalSegmentator CT is not in ../shared/data");
    return;
  }
  Scene s = f.scene;
  s.clip.technique = t;
  if (preview) {
    s.render.width = s.render.height = previewSize;
    s.render.stepMm *= 2.0;
  }
  ClipResources& clip = f.clip[t];
  RenderReport warm;
  f.renderer.render(s, f.data, clip, &warm);  // uploads and the program build: before timing
  double wall = 0.0, gpu = 0.0;
  int frames = 0, layers = 0;
  for (auto _ : state) {
    // A drag step: the clip object moves 1 mm; only its pose changes.
    const double dx = (frames % 20) - 10.0;
    s.clip.objects[0].transform = glm::translate(glm::dmat4(1.0), glm::dvec3(dx, 0.0, 0.0));
    clip.gl.poses[0] = s.clip.objects[0].transform;
    if (clip.gl.volume) clip.gl.volume->pose = s.clip.objects[0].transform;
    RenderReport rep;
    const auto t0 = std::chrono::steady_clock::now();
    const ImageRGBA img = f.renderer.render(s, f.data, clip, &rep);
    benchmark::DoNotOptimize(img.rgba.data());
    wall += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    gpu += rep.frameMs;
    layers = std::max(layers, rep.peelLayers);
    ++frames;
  }
  state.counters["wall_ms"] = wall / std::max(1, frames);
  state.counters["gpu_ms"] = gpu / std::max(1, frames);
  state.counters["setup_ms"] = warm.setupMs;
  state.counters["peel_layers"] = layers;
  state.counters["size"] = s.render.width;
}

BENCHMARK_CAPTURE(interaction, ray_depth_preview, ClipTechnique::RayDepth, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(interaction, ray_depth_full, ClipTechnique::RayDepth, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
// The viewer lowers the preview's resolution until a preview frame takes about 50 ms
// (down to 1/8 of the pane): what the smaller previews cost.
BENCHMARK_CAPTURE(interaction, ray_depth_preview_128, ClipTechnique::RayDepth, true, 128)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(interaction, ray_depth_preview_64, ClipTechnique::RayDepth, true, 64)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(interaction, voxel_distance_preview, ClipTechnique::VoxelDistance, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(interaction, voxel_distance_full, ClipTechnique::VoxelDistance, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace incise

BENCHMARK_MAIN();
