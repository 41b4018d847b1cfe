// The sweep of `incise study`: settings, timing, the two references, the Pareto front.
#include "app/study/study.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "io/error.h"
#include "render/common/feature_key.h"
#include "render/common/volume_textures.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"
#include "render/feature_matrix.h"
#include "render/reference/reference_renderer.h"
#include "render/reference/same_representation.h"
#include "render/slice/slice_renderer.h"

namespace incise::study {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

bool usesPeelCap(ClipTechnique t) { return t == ClipTechnique::RayDepth || t == ClipTechnique::Multipass; }

// Every clip technique the scene model knows (clipTechniqueName answers "?" past the last).
std::vector<ClipTechnique> knownTechniques() {
  std::vector<ClipTechnique> v;
  for (int i = 0; i < 64; ++i) {
    const auto t = ClipTechnique(i);
    if (std::string(clipTechniqueName(t)) == "?") break;
    v.push_back(t);
  }
  return v;
}

double dataSpacing(const VolumeData& data) {
  return std::min({data.grid.spacing.x, data.grid.spacing.y, data.grid.spacing.z});
}

// Progress bar on stderr (a terminal only).
class Progress {
 public:
  explicit Progress(bool on) : on_(on && isatty(2)), lines_(on && !on_) {}
  void show(size_t done, size_t total, const std::string& what) {
    if (lines_ && total > 0 && done * 10 / total != lastDecile_) {  // not a terminal: a line every 10 %
      lastDecile_ = done * 10 / total;
      std::fprintf(stderr, "incise study: %zu/%zu %s\n", done, total, what.c_str());
    }
    if (!on_) return;
    const int width = 30;
    const int filled = total ? int(double(done) / double(total) * width) : 0;
    std::string bar(size_t(filled), '#');
    bar.resize(width, '.');
    std::string w = what.substr(0, 48);
    std::fprintf(stderr, "\r[%s] %3zu/%zu %-48s", bar.c_str(), done, total, w.c_str());
    std::fflush(stderr);
  }
  void done() {
    if (on_) std::fprintf(stderr, "\r%100s\r", "");
  }

 private:
  bool on_, lines_;
  size_t lastDecile_ = size_t(-1);
};

// Texture memory the variant allocates, from the textures the renderers create for it
// (render/volume_textures, ray parts, depth_layers, the render target). The ray caster uploads
// integer data in native types (RayRenderer::setNativeTextures): a 2-byte volume, 8-byte gradients
// (RGBA16F, or value and gradient packed in 16-bit channels), labels in 1 or 2 bytes by their range.
double textureMiB(const Scene& s, const VolumeData& data, VariantKey key, const ClipResources& res) {
  const double voxels = double(data.grid.voxelCount());
  const double px = double(s.render.width) * s.render.height;
  bool integers = !data.values.empty();
  float vlo = 0.0f, vhi = 0.0f;
  for (float v : data.values) {
    integers = integers && v == std::nearbyint(v);
    vlo = std::min(vlo, v);
    vhi = std::max(vhi, v);
  }
  const bool native = s.render.renderer != RendererChoice::Slice && integers &&
                      ((vlo >= -32767.0f && vhi <= 32767.0f) || (vlo >= 0.0f && vhi <= 65535.0f));
  double labelBytes = 4.0;
  if (native && data.labels && !data.labels->labels.empty()) {
    const auto [lo, hi] = std::minmax_element(data.labels->labels.begin(), data.labels->labels.end());
    labelBytes = *lo >= -128 && *hi <= 127 ? 1.0 : (*lo >= -32768 && *hi <= 32767 ? 2.0 : 4.0);
  }
  double bytes = voxels * (native ? 2.0 : 4.0) + kTransferTableSize * 16.0;  // R16 / R32F volume, RGBA32F table
  if (key.has(Feature::Tagging)) bytes += voxels * labelBytes;               // R8I / R16I / R32I labels
  if (key.has(Feature::Shading) && key.has(Feature::GradientTexture))
    bytes += voxels * (native ? 8.0 : 16.0);                     // RGBA16F or packed RGBA16 / RGBA32F gradients
  if (key.has(Feature::SmoothSegments)) bytes += voxels * 32.0;  // two RGBA32F distance textures
  if (res.gl.volume) bytes += double(res.gl.volume->grid.voxelCount()) * 4.0;  // R32F clip volume
  bytes += px * (16.0 + 4.0);                                                  // RGBA32F colour + 32F depth target
  if (usesPeelCap(s.clip.technique) && s.clip.enabled())
    bytes += px * (8.0 + 16.0) * s.clip.maxPeelLayers + px * 20.0;  // RG32F + RGBA32F layer arrays, scratch
  return bytes / (1024.0 * 1024.0);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// One renderer of either kind behind one call.
struct Drawer {
  std::unique_ptr<RayRenderer> ray;
  std::unique_ptr<SliceRenderer> slice;
  ImageRGBA draw(const Scene& s, const VolumeData& data, const ClipResources& res, RenderReport& rep) {
    rep = RenderReport{};
    if (s.render.renderer == RendererChoice::Slice) {
      if (!slice) slice = std::make_unique<SliceRenderer>();
      return slice->render(s, data, res.gl, &rep);
    }
    if (!ray) ray = std::make_unique<RayRenderer>();
    return ray->render(s, data, res, &rep);
  }
};

VariantKey variantOf(const Scene& s, const VolumeData& data) {
  if (s.render.renderer == RendererChoice::Slice) return SliceRenderer::variantFor(s).key;
  return RayRenderer::variantFor(s, &data);
}

struct Timed {
  ImageRGBA image;
  RenderReport first, last;
  std::vector<double> ms;
};

Timed timeFrames(Drawer& d, const Scene& s, const VolumeData& data, const ClipResources& res, int frames) {
  Timed t;
  t.image = d.draw(s, data, res, t.first);  // warm-up: uploads, program builds
  for (int i = 0; i < frames; ++i) {
    t.image = d.draw(s, data, res, t.last);
    t.ms.push_back(t.last.frameMs);
  }
  if (frames == 0) t.last = t.first;
  return t;
}

// The scene edit that switches one feature bit off (nullptr: none known).
using Edit = std::function<void(Scene&)>;
struct FeatureEdit {
  Feature f;
  const char* what;
  Edit edit;
};
const std::vector<FeatureEdit>& featureEdits() {
  static const std::vector<FeatureEdit> e = {
      {Feature::Orthographic, "camera.projection: perspective",
       [](Scene& s) { s.camera.projection = Projection::Perspective; }},
      {Feature::Clip, "clip.technique: none", [](Scene& s) { s.clip.technique = ClipTechnique::None; }},
      {Feature::ClipAnalytic, "clip.technique: none", [](Scene& s) { s.clip.technique = ClipTechnique::None; }},
      {Feature::ClipDepth, "clip.technique: none", [](Scene& s) { s.clip.technique = ClipTechnique::None; }},
      {Feature::ClipVoxelBinary, "clip.technique: none", [](Scene& s) { s.clip.technique = ClipTechnique::None; }},
      {Feature::ClipVoxelDistance, "clip.technique: none", [](Scene& s) { s.clip.technique = ClipTechnique::None; }},
      {Feature::ClipFade, "clip.fade_width_mm: 0", [](Scene& s) { s.clip.fadeWidthMm = 0.0; }},
      {Feature::ClipExplode, "clip.explode_offset_mm: [0, 0, 0]",
       [](Scene& s) { s.clip.explodeOffsetMm = glm::dvec3(0.0); }},
      {Feature::Shading, "shading.enabled: false", [](Scene& s) { s.shading.enabled = false; }},
      {Feature::GradientTexture, "shading.precomputed_gradients: false (on the fly)",
       [](Scene& s) { s.shading.precomputedGradients = false; }},
      {Feature::ClipSkin, "shading.clip_surface: none",
       [](Scene& s) { s.shading.clipSurface = ClipSurfaceModel::None; }},
      {Feature::ClipImpregnation, "shading.clip_surface: none",
       [](Scene& s) { s.shading.clipSurface = ClipSurfaceModel::None; }},
      {Feature::ClipSurface, "shading.clip_surface: none",
       [](Scene& s) { s.shading.clipSurface = ClipSurfaceModel::None; }},
      {Feature::Tagging, "segments: none",
       [](Scene& s) {
         s.segments.clear();
         s.smoothSegmentBoundaries = false;
       }},
      {Feature::SmoothSegments, "smooth_segment_boundaries: false",
       [](Scene& s) { s.smoothSegmentBoundaries = false; }},
      {Feature::GradientOpacity, "shading.gradient_opacity_modulation: false",
       [](Scene& s) { s.shading.gradientOpacityModulation = false; }},
      {Feature::ShadingLights, "shading.lights: the first only", [](Scene& s) { s.shading.lights.resize(1); }},
  };
  return e;
}

std::string bitsNamed(uint32_t bits) {
  std::string out;
  for (Feature f : allFeatures())
    if (bits & uint32_t(f)) out += (out.empty() ? "" : "+") + std::string(featureName(f));
  return out;
}

// The exact geometry of the scene's clip objects (shapes in closed form, meshes and
// segment meshes as given), resolved once.
ClipResources exactResources(const Scene& scene, const VolumeData& data, const std::filesystem::path& cacheDir) {
  Scene e = scene;
  if (e.clip.enabled()) e.clip.technique = ClipTechnique::Analytic;
  return resolveClipResources(e, data, 96, cacheDir);
}

}  // namespace

std::string Setting::label() const {
  std::string s = renderer == RendererChoice::Slice ? "slice " : "ray ";
  s += clipTechniqueName(technique);
  s += " dx=" + num(stepMm);
  if (sdfSpacingMm > 0) s += " tex=" + num(sdfSpacingMm) + "mm";
  if (maxPeelLayers > 0) s += " peel=" + std::to_string(maxPeelLayers);
  if (shading) {
    s += precomputedGradients ? " grad=texture" : " grad=fly";
    if (technique != ClipTechnique::None) s += std::string(" ") + enumName(clipSurface);
  }
  s += " " + std::to_string(width) + "x" + std::to_string(height);
  return s;
}

Scene applySetting(const Scene& base, const Setting& st) {
  Scene s = base;
  s.render.renderer = st.renderer;
  s.clip.technique = st.technique;
  s.render.stepMm = st.stepMm;
  if (st.sdfSpacingMm > 0)
    for (auto& o : s.clip.objects) o.sdfSpacingMm = st.sdfSpacingMm;
  if (st.maxPeelLayers > 0) s.clip.maxPeelLayers = st.maxPeelLayers;
  s.shading.enabled = st.shading;
  s.shading.precomputedGradients = st.precomputedGradients;
  s.shading.clipSurface = st.clipSurface;
  s.render.width = st.width;
  s.render.height = st.height;
  return s;
}

Setting sceneSetting(const Scene& scene, const VolumeData& data) {
  Setting st;
  st.technique = scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None;
  // Fading and exploded views too: the ray caster draws them wherever the slice renderer does.
  bool ray = RayRenderer::rendersTechnique(st.technique);
  if (scene.render.renderer == RendererChoice::Ray) ray = true;
  if (scene.render.renderer == RendererChoice::Slice) ray = false;
  st.renderer = ray ? RendererChoice::Ray : RendererChoice::Slice;
  st.stepMm = scene.render.stepMm;
  if (isVoxelTechnique(st.technique)) {
    const double sp = scene.clip.objects.front().sdfSpacingMm;
    st.sdfSpacingMm = sp > 0 ? sp : dataSpacing(data);
  }
  if (usesPeelCap(st.technique)) st.maxPeelLayers = scene.clip.maxPeelLayers;
  st.shading = scene.shading.enabled;
  st.precomputedGradients = scene.shading.precomputedGradients;
  st.clipSurface = scene.shading.clipSurface;
  st.width = scene.render.width;
  st.height = scene.render.height;
  return st;
}

ImplementationReference sameRepresentationReference(const Scene& scene, const VolumeData& data,
                                                    const ClipResources& clip) {
  ImplementationReference r;
  try {
    // The clip texture, tessellated meshes, transfer table and gradient texture GL drew
    // with, at its step and early termination, or the slice renderer's slices
    // (render/reference/same_representation.h, same_representation_slice.h).
    r.image = renderReference(scene, data, clip, ReferenceMode::SameRepresentation);
  } catch (const std::invalid_argument& e) {
    r.unavailable = std::string("n/a (") + e.what() + ")";
  }
  return r;
}

std::vector<size_t> paretoFront(const std::vector<Row>& rows) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i].drawn && rows[i].sceneLook && std::isfinite(rows[i].total.rmse)) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    if (rows[a].medianMs != rows[b].medianMs) return rows[a].medianMs < rows[b].medianMs;
    return rows[a].total.rmse < rows[b].total.rmse;
  });
  std::vector<size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i : idx)
    if (rows[i].total.rmse < best) {
      best = rows[i].total.rmse;
      front.push_back(i);
    }
  return front;
}

std::string recommendationLine(const std::vector<Row>& rows, double targetError, double budgetMs) {
  const Row* fastest = nullptr;
  const Row* accurate = nullptr;
  const Row* mostAccurate = nullptr;
  for (const Row& r : rows) {
    if (!r.drawn || !r.sceneLook) continue;
    // Ties go to the faster (more accurate) setting.
    auto moreAccurate = [&](const Row* o) {
      return !o || r.total.rmse < o->total.rmse || (r.total.rmse == o->total.rmse && r.medianMs < o->medianMs);
    };
    auto faster = [&](const Row* o) {
      return !o || r.medianMs < o->medianMs || (r.medianMs == o->medianMs && r.total.rmse < o->total.rmse);
    };
    if (moreAccurate(mostAccurate)) mostAccurate = &r;
    if (r.total.rmse <= targetError && faster(fastest)) fastest = &r;
    if (r.medianMs <= budgetMs && moreAccurate(accurate)) accurate = &r;
  }
  char b[512];
  std::string out;
  if (fastest) {
    std::snprintf(b, sizeof b, "for RMSE <= %g, the fastest setting is %s (%.3g ms, RMSE %.3g)", targetError,
                  fastest->label.c_str(), fastest->medianMs, fastest->total.rmse);
  } else if (mostAccurate) {
    std::snprintf(b, sizeof b, "no setting reaches RMSE <= %g (the most accurate is %s: %.3g ms, RMSE %.3g)",
                  targetError, mostAccurate->label.c_str(), mostAccurate->medianMs, mostAccurate->total.rmse);
  } else {
    return "no setting could be drawn";
  }
  out = b;
  if (accurate) {
    std::snprintf(b, sizeof b, "; within %.3g ms, the most accurate is %s (%.3g ms, RMSE %.3g)", budgetMs,
                  accurate->label.c_str(), accurate->medianMs, accurate->total.rmse);
  } else {
    std::snprintf(b, sizeof b, "; no setting renders within %.3g ms", budgetMs);
  }
  return out + b;
}

StudyResult runStudy(const Scene& scene, const VolumeData& data, const std::string& sceneName,
                     const StudyOptions& opt) {
  const auto wall = Clock::now();
  StudyResult result;
  result.sceneName = sceneName;
  const int frames = opt.frames > 0 ? opt.frames : (opt.quick ? 3 : 5);
  result.timing = "median of " + std::to_string(frames) +
                  " frames after one warm-up frame, each timed by the renderer (glFinish, then the CPU clock "
                  "around the draw, glFinish again); spread = min..max";
  result.setupNote = opt.quick ? "warm: one renderer of each kind for the whole sweep, so a row's setup is its clip "
                                 "resources plus the program builds and uploads its first frame needed that earlier "
                                 "rows had not made"
                               : "cold: a fresh renderer per combination (clip resources, texture uploads, gradient "
                                 "precomputation, program builds of the first frame)";

  gl::Backend backend;
  try {
    backend = gl::backendFromName(opt.context);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--context: ") + e.what());
  }
  auto ctx = gl::createContext(backend, 16, 16);
  result.device = ctx->renderer();

  // --- the sweep: axes around the scene's own setting --------------------------------
  const Setting base = sceneSetting(scene, data);
  result.scene = base;
  const bool clipped = scene.clip.enabled();
  std::vector<double> steps = {base.stepMm * 2, base.stepMm};
  if (!opt.quick) steps.push_back(base.stepMm / 2);
  const double baseSpacing = clipped && scene.clip.objects.front().sdfSpacingMm > 0
                                 ? scene.clip.objects.front().sdfSpacingMm
                                 : dataSpacing(data);
  std::vector<double> spacings = {baseSpacing};
  if (!opt.quick) spacings = {baseSpacing * 2, baseSpacing};
  std::vector<int> caps = {scene.clip.maxPeelLayers};
  if (!opt.quick)
    for (int c : {1, 2})
      if (c < scene.clip.maxPeelLayers) caps.insert(caps.begin() + (caps.size() - 1), c);
  std::vector<bool> gradients = {base.precomputedGradients};
  if (!opt.quick && scene.shading.enabled) gradients = {true, false};
  std::vector<ClipSurfaceModel> models = {base.clipSurface};
  if (!opt.quick && scene.shading.enabled && clipped)
    models = {ClipSurfaceModel::None, ClipSurfaceModel::Skin, ClipSurfaceModel::Impregnation,
              ClipSurfaceModel::Surface};
  std::vector<std::pair<int, int>> sizes = {{base.width, base.height}};
  if (!opt.quick && base.width >= 32 && base.height >= 32) sizes.push_back({base.width / 2, base.height / 2});

  std::vector<Setting> pairs;  // renderer x technique at the base settings
  for (RendererChoice r : {RendererChoice::Ray, RendererChoice::Slice})
    for (ClipTechnique t : knownTechniques()) {
      if (clipped == (t == ClipTechnique::None)) continue;
      Setting s = base;
      s.renderer = r;
      s.technique = t;
      s.sdfSpacingMm = isVoxelTechnique(t) ? baseSpacing : 0.0;
      s.maxPeelLayers = usesPeelCap(t) ? scene.clip.maxPeelLayers : 0;
      pairs.push_back(s);
    }
  auto sameSetting = [](const Setting& a, const Setting& b) { return a.label() == b.label(); };
  std::vector<std::vector<Setting>> perPair;
  for (const Setting& p : pairs) {
    std::vector<Setting> v;
    auto add = [&](Setting s) {
      for (const auto& e : v)
        if (sameSetting(e, s)) return;
      v.push_back(s);
    };
    add(p);  // first: decides whether the pair draws at all
    for (double dx : steps) {
      Setting s = p;
      s.stepMm = dx;
      add(s);
    }
    if (isVoxelTechnique(p.technique))
      for (double sp : spacings) {
        Setting s = p;
        s.sdfSpacingMm = sp;
        add(s);
      }
    if (usesPeelCap(p.technique))
      for (int c : caps) {
        Setting s = p;
        s.maxPeelLayers = c;
        add(s);
      }
    if (scene.shading.enabled)
      for (bool g : gradients) {
        Setting s = p;
        s.precomputedGradients = g;
        add(s);
      }
    for (ClipSurfaceModel m : models) {
      Setting s = p;
      s.clipSurface = m;
      add(s);
    }
    for (auto [w, h] : sizes) {
      Setting s = p;
      s.width = w;
      s.height = h;
      add(s);
    }
    perPair.push_back(v);
  }
  size_t total = 0;
  for (const auto& v : perPair) total += v.size();

  // --- references -----------------------------------------------------------------------
  const double minStep = *std::min_element(steps.begin(), steps.end());
  result.fineStepMm = minStep / (opt.quick ? 2.0 : 4.0);
  const auto exactStart = Clock::now();
  const ClipResources exact = exactResources(scene, data, opt.cacheDir);
  result.resolveSeconds += msSince(exactStart) / 1000.0;
  std::map<std::string, ImageRGBA> exactRefs;  // by look
  auto lookKey = [](const Setting& s) { return std::string(s.shading ? "lit:" : "unlit:") + enumName(s.clipSurface); };
  auto exactReference = [&](const Setting& s) -> const ImageRGBA& {
    const std::string k = lookKey(s);
    auto it = exactRefs.find(k);
    if (it == exactRefs.end()) {
      Scene r = applySetting(scene, s);
      r.render.width = base.width;
      r.render.height = base.height;
      if (r.clip.enabled()) r.clip.technique = ClipTechnique::Analytic;
      ReferenceOptions ro;
      ro.stepMm = result.fineStepMm;
      const auto t0 = Clock::now();
      it = exactRefs.emplace(k, ReferenceRenderer(ro).render(r, data, nullptr, exact.exact)).first;
      result.referenceSeconds += msSince(t0) / 1000.0;
    }
    return it->second;
  };
  std::map<std::string, ImplementationReference> implRefs;

  // Clip resources per representation (meshes for depth techniques, one clip volume per
  // spacing), resolved once; their time is part of every row's setup.
  struct Resolved {
    ClipResources res;
    double ms = 0;
  };
  std::map<std::string, Resolved> resolved;
  auto resources = [&](const Scene& s) -> const Resolved& {
    const ClipTechnique t = s.clip.enabled() ? s.clip.technique : ClipTechnique::None;
    std::string key = isDepthTechnique(t) ? "depth" : "other";
    if (isVoxelTechnique(t)) key = "voxel:" + num(s.clip.objects.front().sdfSpacingMm);
    auto it = resolved.find(key);
    if (it == resolved.end()) {
      const auto t0 = Clock::now();
      Resolved r{resolveClipResources(s, data, 96, opt.cacheDir), 0};
      r.ms = msSince(t0);
      result.resolveSeconds += r.ms / 1000.0;
      it = resolved.emplace(key, std::move(r)).first;
    }
    return it->second;
  };

  Progress progress(opt.progress);
  size_t done = 0;
  Drawer shared;
  for (const auto& v : perPair) {
    std::string pairRefusal;  // the base setting's refusal: later rows refused alike are not repeated
    for (const Setting& st : v) {
      progress.show(done, total, st.label());
      ++done;
      Row row;
      row.setting = st;
      row.label = st.label();
      row.sceneLook = st.shading == base.shading && st.clipSurface == base.clipSurface;
      row.sceneSetting = sameSetting(st, base);
      const Scene s = applySetting(scene, st);
      if (st.renderer == RendererChoice::Ray && !RayRenderer::rendersTechnique(st.technique)) {
        row.refusal = std::string("the ray caster does not render '") + clipTechniqueName(st.technique) +
                      "' (RayRenderer::rendersTechnique: one of the paper's slice techniques)";
        result.rows.push_back(std::move(row));
        break;  // one row says so for the pair
      }
      try {
        const Resolved& r = resources(s);
        // Full sweep: a fresh renderer per combination, so its setup is the cold one (uploads,
        // gradients, program builds). Quick: one renderer of each kind for the whole sweep.
        Drawer fresh;
        Drawer& drawer = opt.quick ? shared : fresh;
        Timed t = timeFrames(drawer, s, data, r.res, frames);
        row.drawn = true;
        row.frames = frames;
        row.medianMs = median(t.ms);
        row.minMs = *std::min_element(t.ms.begin(), t.ms.end());
        row.maxMs = *std::max_element(t.ms.begin(), t.ms.end());
        row.setupMs = r.ms + t.first.setupMs;
        row.variant = t.last.variant;
        row.peelLayers = t.last.peelLayers;
        row.capHitPixels = t.last.capHitPixels;
        row.textureMiB = textureMiB(s, data, variantOf(s, data), r.res);
        if (result.device.empty()) result.device = t.last.device;
        row.image = std::move(t.image);
        const ImageRGBA& ref = exactReference(st);
        row.total = compareImages(resample(row.image, ref.width, ref.height), ref);
        // Implementation error: the reference at the same settings and representation.
        auto it = implRefs.find(row.label);
        if (it == implRefs.end()) {
          const auto t0 = Clock::now();
          it = implRefs.emplace(row.label, opt.implementationReference(s, data, r.res)).first;
          result.referenceSeconds += msSince(t0) / 1000.0;
        }
        if (it->second.image)
          row.implementation = compareImages(row.image, *it->second.image);
        else
          row.implementationNote = it->second.unavailable;
      } catch (const std::invalid_argument& e) {
        row.refusal = e.what();
      } catch (const InputError& e) {
        row.refusal = e.what();
      }
      if (!row.drawn) {
        if (sameSetting(st, v.front()))
          pairRefusal = row.refusal;
        else if (row.refusal == pairRefusal)
          continue;
      }
      result.rows.push_back(std::move(row));
    }
  }
  progress.done();

  // --- what each feature costs at the scene's own setting --------------------------------
  const auto featureStart = Clock::now();
  {
    const Scene s = applySetting(scene, base);
    try {
      const VariantKey key = variantOf(s, data);
      result.baseVariant = key.name();
      Drawer fresh;
      Drawer& drawer = opt.quick ? shared : fresh;
      const int featureFrames = opt.quick ? 2 : frames;
      const ClipResources& r = resources(s).res;
      timeFrames(drawer, s, data, r, 0);  // warm-up
      for (Feature f : allFeatures()) {
        if (!key.has(f)) continue;
        FeatureCost fc;
        fc.feature = featureName(f);
        const FeatureEdit* fe = nullptr;
        for (const auto& e : featureEdits())
          if (e.f == f) fe = &e;
        if (!fe) {
          fc.note = "no single scene edit switches this bit off";
          result.featureCosts.push_back(fc);
          continue;
        }
        fc.edit = fe->what;
        Scene off = s;
        fe->edit(off);
        try {
          const VariantKey k2 = variantOf(off, data);
          if (k2.has(f)) {
            fc.note = "the edit leaves the bit on";
          } else {
            const uint32_t alsoDropped = key.bits & ~k2.bits & ~uint32_t(f);
            if (alsoDropped) fc.note = "also drops " + bitsNamed(alsoDropped);
            // With and without alternate frame by frame, so a change in the machine's load
            // between them does not pass for a cost.
            const ClipResources& r2 = resources(off).res;
            RenderReport rep;
            drawer.draw(off, data, r2, rep);  // warm-up of the variant without the bit
            std::vector<double> on, offMs;
            for (int i = 0; i < featureFrames; ++i) {
              drawer.draw(s, data, r, rep);
              on.push_back(rep.frameMs);
              drawer.draw(off, data, r2, rep);
              offMs.push_back(rep.frameMs);
            }
            fc.withMs = median(on);
            fc.withoutMs = median(offMs);
            fc.measured = true;
          }
        } catch (const std::exception& e) {
          fc.note = std::string("without it the scene is refused: ") + e.what();
        }
        result.featureCosts.push_back(fc);
      }
    } catch (const std::exception& e) {
      FeatureCost fc;
      fc.feature = "(all)";
      fc.note = std::string("the scene's own setting is refused: ") + e.what();
      result.featureCosts.push_back(fc);
    }
  }

  result.featureSeconds = msSince(featureStart) / 1000.0;
  result.front = paretoFront(result.rows);
  result.targetError = opt.targetError.value_or(0.01);
  double ownMs = 0;
  for (const Row& r : result.rows)
    if (r.sceneSetting && r.drawn) ownMs = r.medianMs;
  if (ownMs <= 0)
    for (size_t i : result.front) ownMs = std::max(ownMs, result.rows[i].medianMs);
  result.budgetMs = opt.budgetMs.value_or(ownMs);
  result.recommendation = recommendationLine(result.rows, result.targetError, result.budgetMs);
  result.exactReference = exactReference(base);
  result.wallSeconds = msSince(wall) / 1000.0;
  return result;
}

std::vector<ConvergencePoint> runConvergence(const Scene& scene, const VolumeData& data,
                                             const std::vector<double>& steps, const std::string& context,
                                             bool progressOn) {
  if (steps.empty()) throw std::invalid_argument("convergence: no steps");
  auto ctx = gl::createContext(gl::backendFromName(context), 16, 16);
  const double fine = *std::min_element(steps.begin(), steps.end()) / 4.0;
  const ClipResources exact = exactResources(scene, data, {});
  std::vector<ConvergencePoint> out;
  Progress progress(progressOn);
  const ClipSurfaceModel models[] = {ClipSurfaceModel::None, ClipSurfaceModel::Skin, ClipSurfaceModel::Impregnation,
                                     ClipSurfaceModel::Surface};
  size_t done = 0;
  for (ClipSurfaceModel m : models) {
    Scene s = scene;
    s.shading.enabled = true;
    if (s.shading.lights.empty()) s.shading.lights = {Light{}};
    s.shading.precomputedGradients = false;  // the reference's gradient (central differences)
    s.shading.clipSurface = m;
    s.render.renderer = RendererChoice::Ray;
    if (s.clip.enabled()) {
      bool shapes = true;
      for (const auto& o : s.clip.objects) shapes = shapes && o.shape.has_value();
      s.clip.technique = shapes ? ClipTechnique::Analytic : ClipTechnique::RayDepth;
    }
    const ClipResources res = resolveClipResources(s, data, 96, {});
    ReferenceOptions ro;
    ro.stepMm = fine;
    Scene r = s;
    if (r.clip.enabled()) r.clip.technique = ClipTechnique::Analytic;
    const ImageRGBA truth = ReferenceRenderer(ro).render(r, data, nullptr, exact.exact);
    RayRenderer ray;
    for (double dx : steps) {
      progress.show(done++, 4 * steps.size(), std::string(enumName(m)) + " dx=" + num(dx));
      s.render.stepMm = dx;
      r.render.stepMm = dx;
      ReferenceOptions at;
      at.stepMm = dx;
      const ImageRGBA cpu = ReferenceRenderer(at).render(r, data, nullptr, exact.exact);
      const ImageRGBA gl = ray.render(s, data, res, nullptr);
      out.push_back({enumName(m), dx, compareImages(gl, truth).rmse, compareImages(cpu, truth).rmse});
    }
  }
  progress.done();
  return out;
}

}  // namespace incise::study
