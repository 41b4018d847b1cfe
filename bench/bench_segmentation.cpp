// Segmentation benchmarks: the label-map EDT at 256^3, mesh extraction + smoothing of a
// 256^3 label, and the narrow-band mesh SDF at 128^3 for a ~70k-triangle mesh.
// Run: build/bench/incise_bench_segmentation (real time, both cores).
#include <benchmark/benchmark.h>

#include <cmath>

#include "segmentation/clip_shapes.h"
#include "segmentation/distance_transform.h"
#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_distance.h"

namespace incise {
namespace {

// A 256^3, 1 mm label map: an organ-like blob (sphere with a box bulge and a torus).
const LabelMap& bigLabels() {
  static const LabelMap lm = [] {
    LabelMap m;
    m.grid.dims = glm::ivec3(256);
    m.grid.origin = glm::dvec3(-127.5);
    m.labels.assign(m.grid.voxelCount(), 0);
    const ClipShape a = ClipShape::sphere({-10, 5, 0}, 80.0);
    const ClipShape b = ClipShape::box({50, -20, 10}, {40, 30, 60});
    const ClipShape c = ClipShape::torus({0, 0, 0}, 95.0, 12.0);
    for (int k = 0; k < 256; ++k)
      for (int j = 0; j < 256; ++j)
        for (int i = 0; i < 256; ++i) {
          const glm::dvec3 w = m.grid.toWorld(glm::dvec3(i, j, k));
          if (a.sdf(w) < 0 || b.sdf(w) < 0 || c.sdf(w) < 0) m.labels[m.grid.linearIndex(i, j, k)] = 1;
        }
    return m;
  }();
  return lm;
}

void BM_LabelEdt256(benchmark::State& state) {
  const LabelMap& lm = bigLabels();
  LabelDistanceOptions o;
  o.threads = int(state.range(0));
  for (auto _ : state) {
    SignedDistanceVolume s = signedDistanceFromLabels(lm, {1}, o);
    benchmark::DoNotOptimize(s.distance.data());
  }
  state.counters["voxels"] = double(lm.grid.voxelCount());
  state.counters["Mvoxel/s"] =
      benchmark::Counter(double(lm.grid.voxelCount()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_LabelEdt256)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_LabelMeshSmooth256(benchmark::State& state) {
  const LabelMap& lm = bigLabels();
  MeshOptions o;
  o.maxTriangles = size_t(state.range(0));
  SegmentMeshReport rep;
  for (auto _ : state) {
    TriangleMesh m = labelToMesh(lm, {1}, o, &rep);
    benchmark::DoNotOptimize(m.vertices.data());
  }
  state.counters["triangles_extracted"] = double(rep.trianglesExtracted);
  state.counters["triangles_final"] = double(rep.trianglesFinal);
  state.counters["volume_ratio"] = rep.meshVolume / rep.voxelVolume;
}
BENCHMARK(BM_LabelMeshSmooth256)->Arg(0)->Arg(70000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_MeshSdf128(benchmark::State& state) {
  // ~70k triangles: the 256^3 label's smoothed surface decimated to the budget.
  static const TriangleMesh mesh = [] {
    MeshOptions o;
    o.maxTriangles = 70000;
    return labelToMesh(bigLabels(), {1}, o);
  }();
  glm::dvec3 lo, hi;
  mesh.bounds(lo, hi);
  const glm::dvec3 ext = hi - lo + 8.0;
  const Grid g = gridAroundMesh(mesh, std::max({ext.x, ext.y, ext.z}) / 127.0, 4.0);  // 128 on the longest axis
  MeshDistanceOptions o;
  o.threads = int(state.range(0));
  MeshDistanceReport rep;
  for (auto _ : state) {
    SignedDistanceVolume s = meshSignedDistance(mesh, g, o, &rep);
    benchmark::DoNotOptimize(s.distance.data());
  }
  state.counters["triangles"] = double(rep.triangles);
  state.counters["band_voxels"] = double(rep.bandVoxels);
  state.counters["voxels"] = double(g.voxelCount());
}
BENCHMARK(BM_MeshSdf128)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace incise

BENCHMARK_MAIN();
