// Ray caster benchmarks: the frame time (glFinish + CPU clock, RenderReport::frameMs) of
// the plain render of defaultScene()'s data (fig9 128^3, dx 0.5 mm) at 256x256 vs each
// feature enabled, and the ratio to the plain render as a counter. "plain, features
// compiled out" renders a scene whose disabled features leave the variant key (and so the
// program) unchanged: a disabled feature costs nothing.
// Run: build-ray/bench/incise_bench_render (llvmpipe; one OSMesa context).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

#include "render/clip/clip_resources.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"
#include "segmentation/phantoms.h"

namespace incise {
namespace {

struct Fixture {
  std::unique_ptr<gl::GlContext> ctx = gl::createContext(gl::Backend::OSMesa, 16, 16);
  VolumeData data;
  RayRenderer renderer;
  double plainMs = 0.0;
  Fixture() {
    Phantom p = makePhantom("fig9", 128);
    data = VolumeData::fromVolume(p.volume, std::move(p.labels));
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

Scene baseScene(const VolumeData& data) {
  Scene s = defaultScene();
  s.render.width = s.render.height = 256;
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 35.0, 25.0);
  s.clip.objects.clear();
  s.clip.technique = ClipTechnique::None;
  return s;
}

Scene withFeature(const VolumeData& data, const std::string& feature) {
  Scene s = baseScene(data);
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  ClipObject sphere;
  sphere.shape = ClipShape::sphere(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.9 * r);
  auto clip = [&](ClipTechnique t) {
    s.clip.technique = t;
    s.clip.mode = ClipMode::Cut;
    s.clip.objects = {sphere};
  };
  if (feature == "disabled") {  // everything present but switched off: same key as plain
    s.shading.enabled = false;
    s.shading.lights = {Light{}};
    s.shading.clipSurface = ClipSurfaceModel::Surface;
    s.clip.objects = {sphere};  // technique None: not enabled
  } else if (feature == "shading-on-the-fly" || feature == "shading-precomputed") {
    s.shading.enabled = true;
    s.shading.lights = {Light{}};
    s.shading.precomputedGradients = feature == "shading-precomputed";
  } else if (feature == "clip-analytic") {
    clip(ClipTechnique::Analytic);
  } else if (feature == "clip-ray-depth") {
    clip(ClipTechnique::RayDepth);
  } else if (feature == "clip-voxel-distance") {
    clip(ClipTechnique::VoxelDistance);
  } else if (feature == "clip-voxel-binary") {
    clip(ClipTechnique::VoxelBinary);
  }
  return s;
}

const char* const kFeatures[] = {"plain",         "disabled",       "shading-on-the-fly", "shading-precomputed",
                                 "clip-analytic", "clip-ray-depth", "clip-voxel-binary",  "clip-voxel-distance"};

void BM_RayFrame(benchmark::State& state) {
  Fixture& f = fixture();
  const std::string feature = kFeatures[state.range(0)];
  const Scene scene = withFeature(f.data, feature);
  const ClipResources clip = resolveClipResources(scene, f.data);
  RenderReport warm;
  f.renderer.render(scene, f.data, clip, &warm);  // compile, upload
  double total = 0.0;
  for (auto _ : state) {
    RenderReport r;
    f.renderer.render(scene, f.data, clip, &r);
    state.SetIterationTime(r.frameMs * 1e-3);
    total += r.frameMs;
  }
  const double ms = total / double(state.iterations());
  if (feature == "plain") f.plainMs = ms;
  state.counters["frame_ms"] = ms;
  if (f.plainMs > 0.0) state.counters["x_plain"] = ms / f.plainMs;
  state.SetLabel(feature + " [" + warm.variant + "]");
}
BENCHMARK(BM_RayFrame)->DenseRange(0, 7)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
}  // namespace incise

BENCHMARK_MAIN();
