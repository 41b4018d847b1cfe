// What accuracy costs in time: every clipping technique and setting on one scene, its
// frame time (glFinish + CPU clock, llvmpipe here) against its error versus the CPU
// reference (exact clip, dx/4). Counters: rmse, max_err, over01 (fraction of pixels off by
// more than 0.1), layers. Run: build/bench/incise_bench_clipping
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "render/clip/clip_resources.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/reference_renderer.h"
#include "render/slice/slice_renderer.h"
#include "segmentation/phantoms.h"

namespace incise {
namespace {

constexpr int kSize = 256;

struct Fixture {
  std::unique_ptr<gl::GlContext> ctx = gl::createContext(gl::Backend::OSMesa, 16, 16);
  VolumeData data = VolumeData::fromVolume(makePhantom("fig9", 128).volume);
  std::unique_ptr<SliceRenderer> slice = std::make_unique<SliceRenderer>();
  std::unique_ptr<RayRenderer> ray = std::make_unique<RayRenderer>();
  std::map<std::string, ImageRGBA> references;
};
Fixture& fixture() {
  static Fixture f;
  return f;
}

Scene sceneFor(ClipTechnique t, ClipMode mode, double dx, double sdfSpacing, bool concave) {
  const Fixture& f = fixture();
  Scene s;
  s.tf = TransferFunction::preset("fig9");
  s.render.width = s.render.height = kSize;
  s.render.stepMm = dx;
  s.camera = Camera::framing(f.data.grid.centre(), f.data.grid.diagonal(), concave ? 0.0 : 35.0, concave ? 0.0 : 25.0);
  s.clip.technique = t;
  s.clip.mode = mode;
  ClipObject o;
  o.shape = concave ? ClipShape::torus(glm::dvec3(0), 40.0, 14.0) : ClipShape::sphere(glm::dvec3(40, -40, 40), 55.0);
  o.sdfSpacingMm = sdfSpacing;
  s.clip.objects = {o};
  return s;
}

const ImageRGBA& reference(const Scene& s, const std::string& key) {
  Fixture& f = fixture();
  auto it = f.references.find(key);
  if (it == f.references.end()) {
    Scene r = s;
    r.clip.technique = ClipTechnique::Analytic;
    it = f.references.emplace(key, ReferenceRenderer({0.125, 0.0, 0}).render(r, f.data)).first;
  }
  return it->second;
}

void errors(const ImageRGBA& a, const ImageRGBA& b, benchmark::State& state) {
  double sum = 0, mx = 0;
  size_t over = 0;
  for (size_t p = 0; p < size_t(a.width) * a.height; ++p) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(double(a.rgba[p * 4 + c]) - b.rgba[p * 4 + c]);
      sum += d * d;
      worst = std::max(worst, d);
    }
    mx = std::max(mx, worst);
    over += worst > 0.1;
  }
  state.counters["rmse"] = std::sqrt(sum / (3.0 * a.width * a.height));
  state.counters["max_err"] = mx;
  state.counters["over01"] = double(over) / (double(a.width) * a.height);
}

// Args: technique, mode (0 probe, 1 cut), dx in 1/100 mm, sdf spacing in 1/10 mm, concave.
void BM_Clip(benchmark::State& state) {
  Fixture& f = fixture();
  const auto t = ClipTechnique(state.range(0));
  const auto mode = state.range(1) ? ClipMode::Cut : ClipMode::Probe;
  const double dx = state.range(2) / 100.0, spacing = state.range(3) / 10.0;
  const bool concave = state.range(4) != 0;
  const Scene s = sceneFor(t, mode, dx, spacing, concave);
  const ClipResources res = resolveClipResources(s, f.data, 128);
  const bool ray = t == ClipTechnique::Analytic || t == ClipTechnique::None;
  ImageRGBA img;
  RenderReport rep;
  auto draw = [&] { return ray ? f.ray->render(s, f.data, &rep) : f.slice->render(s, f.data, res.gl, &rep); };
  img = draw();  // warm-up: programs, uploads
  double total = 0;
  for (auto _ : state) {
    img = draw();
    total += rep.frameMs;
    state.SetIterationTime(rep.frameMs / 1000.0);
  }
  errors(img, reference(s, std::to_string(int(mode)) + (concave ? "torus" : "sphere")), state);
  state.counters["frame_ms"] = total / double(state.iterations());
  state.counters["layers"] = rep.peelLayers;
  state.SetLabel(std::string(clipTechniqueName(t)) + (mode == ClipMode::Cut ? " cut" : " probe") +
                 (concave ? " torus" : " sphere") + " dx=" + std::to_string(dx).substr(0, 4) +
                 (spacing > 0 ? " sdf=" + std::to_string(spacing).substr(0, 3) + "mm" : ""));
}

void techniques(benchmark::internal::Benchmark* b) {
  auto T = [](ClipTechnique t) { return long(t); };
  for (long dx : {100, 50, 25}) {
    b->Args({T(ClipTechnique::Analytic), 1, dx, 0, 0});
    b->Args({T(ClipTechnique::TwoPass), 1, dx, 0, 0});
    b->Args({T(ClipTechnique::InverseZ), 1, dx, 0, 0});
    b->Args({T(ClipTechnique::ShadowTest), 1, dx, 0, 0});
    b->Args({T(ClipTechnique::Multipass), 1, dx, 0, 0});
    b->Args({T(ClipTechnique::DepthShift), 0, dx, 0, 0});
  }
  b->Args({T(ClipTechnique::SingleBoundary), 1, 50, 0, 0});
  for (long sp : {40, 20, 10}) {
    b->Args({T(ClipTechnique::VoxelBinary), 1, 50, sp, 0});
    b->Args({T(ClipTechnique::VoxelDistance), 1, 50, sp, 0});
  }
  b->Args({T(ClipTechnique::Multipass), 1, 50, 0, 1});
  b->Args({T(ClipTechnique::Multipass), 0, 50, 0, 1});
}

BENCHMARK(BM_Clip)->Apply(techniques)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace incise

BENCHMARK_MAIN();
