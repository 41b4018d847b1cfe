#include "render/reference/reference_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "render/ray_integration.h"

namespace incise {

bool intersectVolume(const Grid& grid, const glm::dvec3& o, const glm::dvec3& d, double& t0, double& t1) {
  // The index map is affine, so t along the world ray is t along the index-space ray.
  const glm::dvec3 oi = grid.toIndex(o);
  const glm::dvec3 di = grid.toIndex(o + d) - oi;
  return intersectAabb(oi, di, glm::dvec3(-0.5), glm::dvec3(grid.dims) - 0.5, t0, t1);
}

ClipIntervalFn analyticClipIntervals(const ClipSettings& clip) {
  std::vector<ClipShape> shapes;
  for (const auto& obj : clip.objects)
    if (obj.shape) shapes.push_back(*obj.shape);
  const ClipCombine combine = clip.combine;
  return [shapes, combine](const glm::dvec3& o, const glm::dvec3& d, double t0, double t1) {
    std::vector<ClipInterval> acc;
    for (size_t i = 0; i < shapes.size(); ++i) {
      auto iv = shapes[i].intersect(o, d, t0, t1);
      if (i == 0) acc = std::move(iv);
      else acc = combine == ClipCombine::Union ? intervalUnion(acc, iv) : intervalIntersection(acc, iv);
    }
    return acc;
  };
}

ReferenceRenderer::RayResult ReferenceRenderer::traceRay(const Scene& scene, const VolumeData& data,
                                                         const glm::dvec3& o, const glm::dvec3& d,
                                                         double tStart, const ClipIntervalFn& clipFn) const {
  RayResult r;
  double a, b;
  if (!intersectVolume(data.grid, o, d, a, b)) return r;
  a = std::max(a, tStart);
  if (!(b > a)) return r;
  std::vector<ClipInterval> visible{{a, b}};
  if (clipFn) {
    const auto inside = clipFn(o, d, a, b);
    visible = scene.clip.mode == ClipMode::Probe ? intervalIntersection(visible, inside)
                                                 : intervalComplement(inside, a, b);
  }
  const double dx = options_.stepMm > 0.0 ? options_.stepMm : scene.render.stepMm * 0.25;
  const double stopT = options_.earlyTermination;
  for (const auto& iv : visible) {
    bool go = true;
    forEachStep(iv.t0, iv.t1, dx, [&](double t, double ds) {
      const glm::dvec3 idx = data.grid.toIndex(o + t * d);
      const auto s = scene.tf.at(data.sample(idx));
      const double alpha = 1.0 - std::exp(-s.tau * ds);
      r.colour += r.transmittance * alpha * s.colour;
      r.transmittance *= 1.0 - alpha;
      go = r.transmittance > stopT;
      return go;
    });
    if (!go) break;
  }
  return r;
}

ImageRGBA ReferenceRenderer::render(const Scene& scene, const VolumeData& data, RenderReport* report,
                                    ClipIntervalFn clipFn) const {
  const auto start = std::chrono::steady_clock::now();
  if (!clipFn && scene.clip.enabled()) clipFn = analyticClipIntervals(scene.clip);
  const int w = scene.render.width, h = scene.render.height;
  ImageRGBA img;
  img.width = w;
  img.height = h;
  img.rgba.assign(size_t(w) * h * 4, 0.0f);
  std::atomic<int> nextRow{0};
  std::atomic<long> nonFinite{0};
  auto worker = [&] {
    for (int y; (y = nextRow.fetch_add(1)) < h;) {
      for (int x = 0; x < w; ++x) {
        glm::dvec3 o, d;
        scene.camera.ray(x, y, w, h, o, d);
        const double tNear = scene.camera.projection == Projection::Perspective ? scene.camera.nearT(d) : 0.0;
        const RayResult r = traceRay(scene, data, o, d, tNear, clipFn);
        const glm::dvec3 c = r.colour + r.transmittance * scene.render.background;
        float* px = img.at(x, y);
        for (int k = 0; k < 3; ++k) {
          px[k] = float(c[k]);
          if (!std::isfinite(c[k])) nonFinite.fetch_add(1);
        }
        px[3] = 1.0f;
      }
    }
  };
  int n = options_.threads > 0 ? options_.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < n; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (report) {
    report->backend = "cpu-reference";
    report->device = "cpu (" + std::to_string(n) + " threads)";
    report->technique = scene.clip.enabled() ? "exact intervals" : "none";
    report->frameMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    report->nonFinitePixels = nonFinite;
  }
  return img;
}

}  // namespace incise
