#include "render/reference/reference_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "render/optical_model.h"
#include "render/ray_integration.h"
#include "render/reference/mesh_intervals.h"

namespace incise {

bool intersectVolume(const Grid& grid, const glm::dvec3& o, const glm::dvec3& d, double& t0, double& t1) {
  // The index map is affine, so t along the world ray is t along the index-space ray.
  const glm::dvec3 oi = grid.toIndex(o);
  const glm::dvec3 di = grid.toIndex(o + d) - oi;
  return intersectAabb(oi, di, glm::dvec3(-0.5), glm::dvec3(grid.dims) - 0.5, t0, t1);
}

ClipGeometry exactClipGeometry(const ClipSettings& clip, const std::vector<TriangleMesh>& meshes) {
  std::vector<ClipShape> shapes;
  for (const auto& obj : clip.objects)
    if (obj.shape) shapes.push_back(*obj.shape);
  std::vector<std::shared_ptr<const MeshIntervals>> mis;
  for (const auto& m : meshes) mis.push_back(std::make_shared<const MeshIntervals>(m));
  const ClipCombine combine = clip.combine;
  ClipGeometry g;
  g.inside = [shapes, mis, combine](const glm::dvec3& o, const glm::dvec3& d, double t0, double t1) {
    std::vector<ClipInterval> acc;
    bool first = true;
    auto add = [&](std::vector<ClipInterval> iv) {
      if (first) acc = std::move(iv);
      else acc = combine == ClipCombine::Union ? intervalUnion(acc, iv) : intervalIntersection(acc, iv);
      first = false;
    };
    for (const auto& s : shapes) add(s.intersect(o, d, t0, t1));
    for (const auto& m : mis) add(m->intervals(o, d, t0, t1));
    return acc;
  };
  if (mis.empty() && !shapes.empty()) {
    // Union: min of the distances; intersection: max (exact outside / inside the
    // combination respectively, a bound elsewhere; both renderers use the same).
    g.distance = [shapes, combine](const glm::dvec3& p) {
      double d = shapes[0].sdf(p);
      for (size_t i = 1; i < shapes.size(); ++i)
        d = combine == ClipCombine::Union ? std::min(d, shapes[i].sdf(p)) : std::max(d, shapes[i].sdf(p));
      return d;
    };
  }
  return g;
}

namespace {

// Unit gradient of a distance function by central differences (the clip normal inside
// the impregnation layer: the parallel-transported surface normal, paper Fig. 8).
glm::dvec3 distanceGradient(const std::function<double(const glm::dvec3&)>& f, const glm::dvec3& p) {
  const double h = 1e-3;
  const glm::dvec3 g(f(p + glm::dvec3(h, 0, 0)) - f(p - glm::dvec3(h, 0, 0)),
                     f(p + glm::dvec3(0, h, 0)) - f(p - glm::dvec3(0, h, 0)),
                     f(p + glm::dvec3(0, 0, h)) - f(p - glm::dvec3(0, 0, h)));
  const double len = glm::length(g);
  return len > 0.0 ? g / len : glm::dvec3(0.0, 0.0, 1.0);
}

// Volume tagging: the nearest label's style changes the material or hides the sample.
void applySegmentStyle(const Scene& scene, const VolumeData& data, const glm::dvec3& idx,
                       TransferFunction::Sample& s) {
  const SegmentStyle* st = scene.styleOf(data.labelAt(idx));
  if (!st) return;
  if (st->tf) s = st->tf->at(data.sample(idx));
  if (st->colour) s.colour = *st->colour;
  if (st->visibility == SegmentVisibility::Clipped) s.tau = 0.0;
  else if (st->visibility == SegmentVisibility::Ghosted) s.tau *= st->ghostOpacity;
}

}  // namespace

ReferenceRenderer::RayResult ReferenceRenderer::traceRay(const Scene& scene, const VolumeData& data,
                                                         const glm::dvec3& o, const glm::dvec3& d,
                                                         double tStart, const ClipGeometry& clip) const {
  RayResult r;
  double a, b;
  if (!intersectVolume(data.grid, o, d, a, b)) return r;
  a = std::max(a, tStart);
  if (!(b > a)) return r;
  std::vector<ClipInterval> visible{{a, b}};
  if (clip) {
    const auto inside = clip.inside(o, d, a, b);
    visible = scene.clip.mode == ClipMode::Probe ? intervalIntersection(visible, inside)
                                                 : intervalComplement(inside, a, b);
  }
  const double dx = options_.stepMm > 0.0            ? options_.stepMm
                    : scene.render.referenceStepMm > 0.0 ? scene.render.referenceStepMm
                                                         : scene.render.stepMm * 0.25;
  const double stopT = options_.earlyTermination;
  const Shading& sh = scene.shading;
  const bool lit = sh.enabled;
  const glm::dvec3 toEye = -d;
  const glm::dvec3 forward = scene.camera.frame().forward;
  const double gradEps = 1e-3 * scene.tf.window;
  // Visible-side distance to the clip surface (>= 0 in the visible region).
  const double side = scene.clip.mode == ClipMode::Cut ? 1.0 : -1.0;
  const bool impregnation = lit && sh.clipSurface == ClipSurfaceModel::Impregnation && clip.distance;

  auto volumeColour = [&](const glm::dvec3& p, const glm::dvec3& idx, const glm::dvec3& c,
                          const glm::dvec3* clipNormal) -> glm::dvec3 {
    if (!lit) return c;
    const glm::dvec3 g = data.gradient(idx);
    const double gl = glm::length(g);
    const glm::dvec3 n = gl > 0.0 ? g / gl : glm::dvec3(0, 0, 1);
    const glm::dvec3 vol = optics::blinnPhong(sh, c, n, toEye, forward, optics::gradientConfidence(gl, gradEps));
    if (clipNormal) return optics::blinnPhong(sh, c, *clipNormal, toEye, forward, 1.0);
    if (impregnation) {
      const double dist = side * clip.distance(p);
      const double w = optics::layerWeight(sh.weight, std::max(0.0, dist), sh.layerThicknessMm);
      if (w > 0.0) {
        const glm::dvec3 srf = optics::blinnPhong(sh, c, distanceGradient(clip.distance, p), toEye, forward, 1.0);
        return w * srf + (1.0 - w) * vol;
      }
    }
    return vol;
  };

  const bool tagged = !scene.segments.empty() && data.labels.has_value();
  for (const auto& iv : visible) {
    const bool onSurface = clip && iv.startsOnSurface();
    if (lit && onSurface && sh.clipSurface == ClipSurfaceModel::Surface) {
      // The clip surface as a lit 2D surface with virtual thickness dx_srf (5.5).
      const glm::dvec3 p = o + iv.t0 * d;
      const glm::dvec3 idx = data.grid.toIndex(p);
      const auto s = scene.tf.at(data.sample(idx));
      glm::dvec3 c = optics::blinnPhong(sh, s.colour, iv.n0, toEye, forward, 1.0);
      if (sh.markClipSurface) c += glm::dvec3(0.25) * sh.ambient;
      const double alpha = optics::surfaceAlpha(s.tau, sh.layerThicknessMm);
      r.colour += r.transmittance * alpha * c;
      r.transmittance *= 1.0 - alpha;
    }
    bool go = r.transmittance > stopT;
    bool firstStep = true;
    if (go)
      forEachStep(iv.t0, iv.t1, dx, [&](double t, double ds) {
        const glm::dvec3 p = o + t * d;
        const glm::dvec3 idx = data.grid.toIndex(p);
        auto s = scene.tf.at(data.sample(idx));
        if (tagged) applySegmentStyle(scene, data, idx, s);
        const bool skin = lit && firstStep && onSurface && sh.clipSurface == ClipSurfaceModel::Skin;
        glm::dvec3 c = volumeColour(p, idx, s.colour, skin ? &iv.n0 : nullptr);
        if (skin && sh.markClipSurface) c += glm::dvec3(0.25) * sh.ambient;
        firstStep = false;
        const double alpha = 1.0 - std::exp(-s.tau * ds);
        r.colour += r.transmittance * alpha * c;
        r.transmittance *= 1.0 - alpha;
        go = r.transmittance > stopT;
        return go;
      });
    if (!go) break;
  }
  return r;
}

ImageRGBA ReferenceRenderer::render(const Scene& scene, const VolumeData& data, RenderReport* report,
                                    ClipGeometry clip) const {
  const auto start = std::chrono::steady_clock::now();
  if (!clip && scene.clip.enabled()) clip = exactClipGeometry(scene.clip);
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
        const double tNear = scene.camera.nearT(d);  // the near plane, either projection
        const RayResult r = traceRay(scene, data, o, d, tNear, clip);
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
  const int n = options_.threads > 0 ? options_.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < n; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (report) {
    report->backend = "cpu-reference";
    report->device = "cpu (" + std::to_string(n) + " threads)";
    report->technique = scene.clip.enabled() ? "exact clip geometry" : "none";
    report->frameMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    report->nonFinitePixels = nonFinite;
  }
  return img;
}

}  // namespace incise
