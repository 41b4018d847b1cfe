#include "render/reference/reference_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

#include "render/optical_model.h"
#include "render/step_scheme.h"
#include "render/reference/layer_distance.h"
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
      if (first)
        acc = std::move(iv);
      else
        acc = combine == ClipCombine::Union ? intervalUnion(acc, iv) : intervalIntersection(acc, iv);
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

}  // namespace

struct ReferenceRenderer::Samplers {
  // SameRepresentation: the transfer tables GL uploads (one per transfer function of the
  // scene) and the precomputed gradient texture (world gradients at the voxel centres, as
  // float, trilinear); empty: the closed forms.
  std::vector<std::pair<const TransferFunction*, std::vector<float>>> tables;
  std::vector<float> gradient[3];

  Samplers() = default;
  Samplers(const Scene& scene, const VolumeData& data, ReferenceMode mode) {
    if (mode != ReferenceMode::SameRepresentation) return;
    tables.emplace_back(&scene.tf, scene.tf.table(kReferenceTransferTableSize));
    for (const auto& st : scene.segments)
      if (st.tf) tables.emplace_back(&*st.tf, st.tf->table(kReferenceTransferTableSize));
    if (scene.shading.enabled && scene.shading.precomputedGradients) {
      const glm::ivec3 n = data.grid.dims;
      for (auto& g : gradient) g.resize(data.grid.voxelCount());
      for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
          for (int i = 0; i < n.x; ++i) {
            const glm::dvec3 g = data.gradient(glm::dvec3(i, j, k));
            const size_t at = data.grid.linearIndex(i, j, k);
            for (int a = 0; a < 3; ++a) gradient[a][at] = float(g[a]);
          }
    }
  }

  TransferFunction::Sample tf(const TransferFunction& f, double v) const {
    for (const auto& entry : tables) {
      if (entry.first != &f) continue;
      const auto& t = entry.second;  // a named reference: clang 14 cannot capture a structured binding
      // GL: u = clamp((v - low) / window), texture coordinate (u (n - 1) + 0.5) / n, linear.
      const int n = kReferenceTransferTableSize;
      const double u = std::clamp((v - (f.level - 0.5 * f.window)) / f.window, 0.0, 1.0);
      const double x = u * (n - 1);
      const int i0 = std::min(int(std::floor(x)), n - 1), i1 = std::min(i0 + 1, n - 1);
      const double w = x - i0;
      auto at = [&](int c) { return double(t[size_t(i0) * 4 + c]) * (1.0 - w) + double(t[size_t(i1) * 4 + c]) * w; };
      return {glm::dvec3(at(0), at(1), at(2)), at(3)};
    }
    return f.at(v);
  }
  glm::dvec3 grad(const VolumeData& data, const glm::dvec3& idx) const {
    if (gradient[0].empty()) return data.gradient(idx);
    return {data.sampleArray(gradient[0], idx), data.sampleArray(gradient[1], idx), data.sampleArray(gradient[2], idx)};
  }
};

namespace {

// Volume tagging: the nearest label's style changes the material or hides the sample. The
// value is read at idx, the label at styleIdx (the surface model's layer takes the style
// just behind the clip surface, docs/conventions.md; everywhere else both are the sample's).
void applySegmentStyle(const Scene& scene, const VolumeData& data, const glm::dvec3& idx, const glm::dvec3& styleIdx,
                       TransferFunction::Sample& s, const ReferenceRenderer::Samplers& smp) {
  const bool smooth = scene.smoothSegmentBoundaries && !data.distanceLabels.empty();
  const SegmentStyle* st = scene.styleOf(smooth ? data.smoothLabelAt(styleIdx) : data.labelAt(styleIdx));
  if (!st) return;
  if (st->tf) s = smp.tf(*st->tf, data.sample(idx));
  if (st->colour) s.colour = *st->colour;
  if (st->visibility == SegmentVisibility::Clipped)
    s.tau = 0.0;
  else if (st->visibility == SegmentVisibility::Ghosted)
    s.tau *= st->ghostOpacity;
}

}  // namespace

ReferenceRenderer::RayResult ReferenceRenderer::traceRay(const Scene& scene, const VolumeData& data,
                                                         const glm::dvec3& o, const glm::dvec3& d, double tStart,
                                                         const ClipGeometry& clip) const {
  return trace(scene, data, o, d, tStart, clip, Samplers(scene, data, options_.mode));
}

ReferenceRenderer::RayResult ReferenceRenderer::trace(const Scene& scene, const VolumeData& data, const glm::dvec3& o,
                                                      const glm::dvec3& d, double tStart, const ClipGeometry& clip,
                                                      const Samplers& smp) const {
  // A clip without a distance (a binary mask) cannot fade: the clip is hard, as in GL (the
  // feature matrix warns).
  const bool fades = scene.clip.fadeWidthMm > 0.0 && bool(clip.distance);
  if (clip && (fades || scene.clip.exploded())) return traceFadedOrExploded(scene, data, o, d, tStart, clip, smp);
  RayResult r;
  double a, b;
  if (!intersectVolume(data.grid, o, d, a, b)) return r;
  a = std::max(a, tStart);
  if (!(b > a)) return r;
  std::vector<ClipInterval> visible{{a, b}};
  if (clip) {
    const auto inside = clip.inside(o, d, a, b);
    visible =
        scene.clip.mode == ClipMode::Probe ? intervalIntersection(visible, inside) : intervalComplement(inside, a, b);
  }
  const double dx = options_.stepMm > 0.0                ? options_.stepMm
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
  // The impregnation layer's distance: the clip geometry's distance field, or where it has
  // none (clip meshes) and for the depth techniques (ray-depth and the slice renderer's
  // 3.1-3.6, which see the clip surface as depth images), the distance along the ray from the
  // boundary the visible interval starts on (render/reference/layer_distance.h).
  const ClipTechnique tech = scene.clip.technique;
  const bool depthTechnique = tech != ClipTechnique::None && tech != ClipTechnique::Analytic &&
                              tech != ClipTechnique::VoxelDistance && tech != ClipTechnique::VoxelBinary;
  const bool layerAlongRay = clip && (!clip.distance || depthTechnique);
  const bool impregnation = lit && sh.clipSurface == ClipSurfaceModel::Impregnation && clip;
  const ClipInterval* current = nullptr;  // the visible interval being integrated

  auto volumeColour = [&](const glm::dvec3& p, const glm::dvec3& idx, const glm::dvec3& c,
                          const glm::dvec3* clipNormal) -> glm::dvec3 {
    if (!lit) return c;
    const glm::dvec3 g = smp.grad(data, idx);
    const double gl = glm::length(g);
    const glm::dvec3 n = gl > 0.0 ? g / gl : glm::dvec3(0, 0, 1);
    const glm::dvec3 vol = optics::blinnPhong(sh, c, n, toEye, forward, optics::gradientConfidence(gl, gradEps));
    if (clipNormal) return optics::blinnPhong(sh, c, *clipNormal, toEye, forward, 1.0);
    if (impregnation && layerAlongRay) {
      const auto layer = layerDistanceAlongRay(*current, d, glm::dot(p - o, d));
      const double w = layer ? optics::layerWeight(sh.weight, layer->distance, sh.layerThicknessMm) : 0.0;
      if (w > 0.0) return w * optics::blinnPhong(sh, c, layer->normal, toEye, forward, 1.0) + (1.0 - w) * vol;
    } else if (impregnation) {
      const double dist = side * clip.distance(p);
      const double w = optics::layerWeight(sh.weight, std::max(0.0, dist), sh.layerThicknessMm);
      if (w > 0.0) {
        const glm::dvec3 cn = clip.distanceNormal ? clip.distanceNormal(p) : distanceGradient(clip.distance, p);
        const glm::dvec3 srf = optics::blinnPhong(sh, c, cn, toEye, forward, 1.0);
        return w * srf + (1.0 - w) * vol;
      }
    }
    return vol;
  };

  const bool tagged = !scene.segments.empty() && data.labels.has_value();
  for (const auto& iv : visible) {
    current = &iv;
    const bool onSurface = clip && iv.startsOnSurface();
    if (lit && onSurface && sh.clipSurface == ClipSurfaceModel::Surface) {
      // The clip surface as a lit 2D surface with virtual thickness dx_srf (5.5).
      const glm::dvec3 p = o + iv.t0 * d;
      const glm::dvec3 idx = data.grid.toIndex(p);
      auto s = smp.tf(scene.tf, data.sample(idx));
      // The layer is classified as the volume is, its segment style that of the label at the
      // midpoint of the interval's first step (GL's step dx: the same point in both modes).
      const double behind = iv.t0 + 0.5 * std::min(scene.render.stepMm, iv.t1 - iv.t0);
      if (tagged) applySegmentStyle(scene, data, idx, data.grid.toIndex(o + behind * d), s, smp);
      const double h = optics::surfaceLayerThickness(sh.layerThicknessMm, iv.t1 - iv.t0);
      double alpha = optics::surfaceAlpha(s.tau, h);
      glm::dvec3 c = alpha * optics::blinnPhong(sh, s.colour, iv.n0, toEye, forward, 1.0);  // premultiplied
      if (sh.markClipSurface) optics::addSurfaceMark(c, alpha, h / sh.layerThicknessMm);
      r.colour += r.transmittance * c;
      r.transmittance *= 1.0 - alpha;
    }
    bool go = r.transmittance > stopT;
    bool firstStep = true;
    if (go)
      forEachStep(iv.t0, iv.t1, dx, [&](double t, double ds) {
        const glm::dvec3 p = o + t * d;
        const glm::dvec3 idx = data.grid.toIndex(p);
        auto s = smp.tf(scene.tf, data.sample(idx));
        if (tagged) applySegmentStyle(scene, data, idx, idx, s, smp);
        if (lit && sh.gradientOpacityModulation)
          s.tau *= optics::gradientOpacityWeight(glm::length(smp.grad(data, idx)), scene.tf.window,
                                                 sh.gradientOpacityScaleMm);
        const bool skin = lit && firstStep && onSurface && sh.clipSurface == ClipSurfaceModel::Skin;
        glm::dvec3 c = volumeColour(p, idx, s.colour, skin ? &iv.n0 : nullptr);
        if (skin && sh.markClipSurface) c += glm::dvec3(0.25) * sh.ambient;
        firstStep = false;
        const double alpha = optics::stepAlpha(s.tau, ds);
        r.colour += r.transmittance * alpha * c;
        r.transmittance *= 1.0 - alpha;
        go = r.transmittance > stopT;
        return go;
      });
    if (!go) break;
  }
  return r;
}

namespace {
double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
}  // namespace

ReferenceRenderer::RayResult ReferenceRenderer::traceFadedOrExploded(const Scene& scene, const VolumeData& data,
                                                                     const glm::dvec3& o, const glm::dvec3& d,
                                                                     double tStart, const ClipGeometry& clip,
                                                                     const Samplers& smp) const {
  // Two parts along the ray: A, the volume as clipped (weight 1 inside its visible
  // intervals, or the fade weight v), and B, the clipped-away part displaced by the
  // explode offset (weight 1 - v, sampled at p - offset). Where both overlap their media
  // add: tau = tau_A + tau_B, colour weighted by extinction. Elementary intervals between
  // all interval ends keep the partial steps exact.
  const ClipSettings& cs = scene.clip;
  const double fade = clip.distance ? cs.fadeWidthMm : 0.0;  // no distance: a hard clip
  const double side = cs.mode == ClipMode::Cut ? 1.0 : -1.0;
  auto visibleWeight = [&](const glm::dvec3& p) {
    return smoothstep(-0.5 * fade, 0.5 * fade, side * clip.distance(p));
  };
  struct Part {
    glm::dvec3 shift{0.0};
    bool removed = false;  // the clipped-away part
    std::vector<ClipInterval> intervals;
  };
  auto partIntervals = [&](const glm::dvec3& shift, bool removed) {
    Part part{shift, removed, {}};
    const glm::dvec3 os = o - shift;
    double a, b;
    if (!intersectVolume(data.grid, os, d, a, b)) return part;
    a = std::max(a, tStart);
    if (!(b > a)) return part;
    if (fade > 0.0) {
      part.intervals = {{a, b}};
      return part;
    }
    const auto inside = clip.inside(os, d, a, b);
    const bool keepInside = (cs.mode == ClipMode::Probe) != removed;
    part.intervals = keepInside ? intervalIntersection({{a, b}}, inside) : intervalComplement(inside, a, b);
    return part;
  };
  std::vector<Part> parts{partIntervals(glm::dvec3(0.0), false)};
  if (cs.exploded()) parts.push_back(partIntervals(cs.explodeOffsetMm, true));
  std::vector<double> ends;
  for (const auto& part : parts)
    for (const auto& iv : part.intervals) {
      ends.push_back(iv.t0);
      ends.push_back(iv.t1);
    }
  std::sort(ends.begin(), ends.end());
  auto covers = [](const Part& part, double t) {
    for (const auto& iv : part.intervals)
      if (t > iv.t0 && t < iv.t1) return true;
    return false;
  };
  const double dx = options_.stepMm > 0.0                ? options_.stepMm
                    : scene.render.referenceStepMm > 0.0 ? scene.render.referenceStepMm
                                                         : scene.render.stepMm * 0.25;
  const Shading& sh = scene.shading;
  const glm::dvec3 forward = scene.camera.frame().forward;
  const bool tagged = !scene.segments.empty() && data.labels.has_value();
  RayResult r;
  bool go = true;
  for (size_t e = 0; e + 1 < ends.size() && go; ++e) {
    const double t0 = ends[e], t1 = ends[e + 1];
    if (!(t1 > t0)) continue;
    bool in[2] = {false, false};
    for (size_t k = 0; k < parts.size(); ++k) in[k] = covers(parts[k], 0.5 * (t0 + t1));
    if (!in[0] && !in[1]) continue;
    forEachStep(t0, t1, dx, [&](double t, double ds) {
      double tau = 0.0;
      glm::dvec3 weighted(0.0);
      for (size_t k = 0; k < parts.size(); ++k) {
        if (!in[k]) continue;
        const glm::dvec3 p = o + t * d - parts[k].shift;
        const glm::dvec3 idx = data.grid.toIndex(p);
        auto sample = smp.tf(scene.tf, data.sample(idx));
        if (tagged) applySegmentStyle(scene, data, idx, idx, sample, smp);
        if (fade > 0.0) sample.tau *= parts[k].removed ? 1.0 - visibleWeight(p) : visibleWeight(p);
        if (sh.enabled && sh.gradientOpacityModulation)
          sample.tau *= optics::gradientOpacityWeight(glm::length(smp.grad(data, idx)), scene.tf.window,
                                                      sh.gradientOpacityScaleMm);
        glm::dvec3 c = sample.colour;
        if (sh.enabled) {
          const glm::dvec3 g = smp.grad(data, idx);
          const double gl = glm::length(g);
          c = optics::blinnPhong(sh, c, gl > 0.0 ? g / gl : glm::dvec3(0, 0, 1), -d, forward,
                                 optics::gradientConfidence(gl, 1e-3 * scene.tf.window));
        }
        tau += sample.tau;
        weighted += sample.tau * c;
      }
      if (tau > 0.0) {
        const double alpha = optics::stepAlpha(tau, ds);
        r.colour += r.transmittance * alpha * (weighted / tau);
        r.transmittance *= 1.0 - alpha;
      }
      go = r.transmittance > options_.earlyTermination;
      return go;
    });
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
  const Samplers smp(scene, data, options_.mode);
  std::atomic<int> nextRow{0};
  std::atomic<long> nonFinite{0};
  auto worker = [&] {
    for (int y; (y = nextRow.fetch_add(1)) < h;) {
      for (int x = 0; x < w; ++x) {
        glm::dvec3 o, d;
        scene.camera.ray(x, y, w, h, o, d);
        const double tNear = scene.camera.nearT(d);  // the near plane, either projection
        const RayResult r = trace(scene, data, o, d, tNear, clip, smp);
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
    report->technique = !scene.clip.enabled()                                ? "none"
                        : options_.mode == ReferenceMode::SameRepresentation ? "same representation as GL"
                                                                             : "exact clip geometry";
    report->frameMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    report->nonFinitePixels = nonFinite;
  }
  return img;
}

}  // namespace incise
