#include "render/ray/ray_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/feature_matrix.h"
#include "render/gl/gl_util.h"
#include "render/gl/program.h"
#include "render/ray/techniques.h"

namespace incise {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// std140 mirror of render/shaders/ray_params.glsl.
struct RayParamsGpu {
  float worldToTex[16];
  float eye[4], forward[4], right[4], up[4];
  float projection[4];  // tan(fovY/2), aspect, ortho height, near
  float viewport[4];    // width, height, dx, early-termination transmittance
  float background[4];
  float transfer[4];  // window low, 1 / window (texel units), table size
  float bricks[4];    // dims / brick size, skip empty bricks
};
static_assert(sizeof(RayParamsGpu) == 64 + 9 * 16, "RayParams: std140 size");
static_assert(offsetof(RayParamsGpu, eye) == 64 && offsetof(RayParamsGpu, transfer) == 64 + 7 * 16,
              "RayParams: std140 offsets");

void put3(float* dst, const glm::dvec3& v, double w = 0.0) {
  dst[0] = float(v.x);
  dst[1] = float(v.y);
  dst[2] = float(v.z);
  dst[3] = float(w);
}

// `fast`: the fast paths (RayRenderer::setFastPaths): INCISE_FAST_PATHS for the snippets
// that have one, and the packed value + gradient texture for precomputed gradients.
gl::ProgramDesc programDesc(VariantKey key, bool fast) {
  gl::ProgramDesc d;
  d.vertex = "common/fullscreen.vert";
  d.fragment = "ray/raycast.frag";
  d.defines = variantDefines(key);
  d.hooks = ray::hooksFor(key);
  d.label = key.name();
  if (fast) {
    d.defines += "#define INCISE_FAST_PATHS 1\n";
    if (key.has(Feature::GradientTexture)) d.hooks["gradient"] = "ray/gradient_packed.glsl";
    if (key.has(Feature::Shading)) d.hooks["shade"] = "ray/shade_phong.glsl";
  } else {
    d.label += " (no fast paths)";
  }
  return d;
}

// Throws std::invalid_argument for what the GL ray caster cannot render faithfully.
void checkSupported(const Scene& scene, const VolumeData& data, const ClipResources& clip) {
  const auto& r = scene.render;
  if (r.width <= 0 || r.height <= 0)
    throw std::invalid_argument("render.width/height: expected > 0, got " + std::to_string(r.width) + "x" +
                                std::to_string(r.height));
  if (!(r.stepMm > 0.0) || !std::isfinite(r.stepMm))
    throw std::invalid_argument("render.stepMm: expected a finite step > 0 mm, got " + std::to_string(r.stepMm));
  if (data.grid.voxelCount() == 0 || data.values.size() != data.grid.voxelCount())
    throw std::invalid_argument("volume: expected " + std::to_string(data.grid.voxelCount()) + " values, got " +
                                std::to_string(data.values.size()));
  const VariantKey key = variantKeyFor(scene);
  const std::vector<const ray::RayTechnique*> active = ray::activeTechniques(key);  // throws on conflicting bits
  for (const ray::RayTechnique* t : active)
    if (!t->clips && t->check) t->check(scene, clip);
  // The combinations the ray caster does not draw: one table (render/feature_matrix.h).
  refuseUnsupported(scene, FeatureRenderer::Ray);
  if (!scene.clip.enabled()) return;
  for (const ray::RayTechnique* tech : active)
    if (tech->clips && tech->check) tech->check(scene, clip);
}

RayParamsGpu rayParams(const Scene& scene, const VolumeData& data, const VolumeTextures& textures, bool skipEmpty) {
  RayParamsGpu p{};
  const Grid& g = data.grid;
  const glm::dmat4 indexToTex =
      glm::scale(glm::dmat4(1.0), 1.0 / glm::dvec3(g.dims)) * glm::translate(glm::dmat4(1.0), glm::dvec3(0.5));
  const glm::mat4 w2t(indexToTex * g.worldToIndex());
  std::copy(glm::value_ptr(w2t), glm::value_ptr(w2t) + 16, p.worldToTex);
  const Camera& cam = scene.camera;
  const Camera::Frame f = cam.frame();
  put3(p.eye, f.eye);
  put3(p.forward, f.forward);
  put3(p.right, f.right);
  put3(p.up, f.up);
  const double aspect = double(scene.render.width) / double(scene.render.height);
  p.projection[0] = float(std::tan(cam.fovYDeg * 3.14159265358979323846 / 360.0));
  p.projection[1] = float(aspect);
  p.projection[2] = float(cam.orthoHeight);
  p.projection[3] = float(cam.nearMm);
  p.viewport[0] = float(scene.render.width);
  p.viewport[1] = float(scene.render.height);
  p.viewport[2] = float(scene.render.stepMm);
  p.viewport[3] = float(scene.render.earlyTermination);
  put3(p.background, scene.render.background, 1.0);
  // u = (physical - low) / window with physical = texel * scale + offset, in texel units.
  const double scale = textures.valueScale(), offset = textures.valueOffset();
  p.transfer[0] = float((scene.tf.level - 0.5 * scene.tf.window - offset) / scale);
  p.transfer[1] = float(scale / scene.tf.window);
  p.transfer[2] = float(kTransferTableSize);
  put3(p.bricks, glm::dvec3(g.dims) / double(kBrickSize), skipEmpty && textures.occupancy() ? 1.0 : 0.0);
  return p;
}

}  // namespace

// Automatic native-type textures from this many voxels (a 406^3 volume, 256 MiB as R32F, 1.25 GiB
// lit): smaller volumes keep the R32F path, bit for bit the images of before.
constexpr size_t kNativeTexturesFromVoxels = size_t(1) << 26;
constexpr int kUploadUnit = 15;  // above every unit of shaders/common/units.glsl

struct RayRenderer::Impl {
  using ProgramKey = std::pair<VariantKey, bool>;  // the variant, the fast paths
  std::map<ProgramKey, gl::Program> programs;
  std::set<ProgramKey> warmed;  // programs drawn once (driver compile done)
  gl::VertexArray emptyVao = gl::VertexArray::create();
  gl::Buffer rayUbo = gl::Buffer::create();
  gl::Buffer overflowCounter = gl::Buffer::create();  // ATOMIC_RAY_INTERVAL_OVERFLOW
  VolumeTextures textures;
  gl::ColorTarget target;
  std::map<const ray::RayTechnique*, std::unique_ptr<ray::RayPart>> parts;  // made on first use
  bool skipEmpty = true;
  bool fastPaths = true;
  int compact = -1;         // -1: automatic (large volumes only), 0 off, 1 on
  std::string diagnostics;  // setDiagnosticDefines

  // The frame being drawn (beginFrame .. endFrame).
  struct Pending {
    Scene scene;
    const VolumeData* data = nullptr;
    const ClipResources* clip = nullptr;
    VariantKey key;
    const gl::Program* program = nullptr;
    std::vector<ray::RayPart*> parts;
    double setupMs = 0.0, frameMs = 0.0;
    long nonFinite = 0;
  };
  std::optional<Pending> pending;

  ray::RayPart* part(const ray::RayTechnique* t) {
    if (!t->make) return nullptr;
    auto& slot = parts[t];
    if (!slot) slot = t->make();
    return slot.get();
  }

  const gl::Program& program(VariantKey key) {
    const ProgramKey pk{key, fastPaths};
    auto it = programs.find(pk);
    if (it == programs.end()) {
      gl::ProgramDesc desc = programDesc(key, fastPaths);
      desc.defines += diagnostics;
      it = programs.emplace(pk, gl::Program::build(desc)).first;
    }
    return it->second;
  }

  // Uploads what `scene` needs (volume, transfer function, labels, occupancy) and returns
  // the active parts of `key`.
  std::vector<ray::RayPart*> setUp(const Scene& scene, const VolumeData& data, VariantKey key) {
    textures.update(data, scene.tf, key.has(Feature::Tagging),
                    compact == 1 || (compact < 0 && data.grid.voxelCount() >= kNativeTexturesFromVoxels));
    if (skipEmpty) {
      // Empty-space skipping for every transfer function the frame classifies with.
      std::vector<const TransferFunction*> tfs = {&scene.tf};
      if (key.has(Feature::Tagging))
        for (const auto& st : scene.segments)
          if (st.tf) tfs.push_back(&*st.tf);
      textures.updateOccupancy(data, tfs);
    }
    uploadBlock(rayUbo, block::RayParams, rayParams(scene, data, textures, skipEmpty));
    std::vector<ray::RayPart*> active;
    for (const ray::RayTechnique* t : ray::activeTechniques(key))
      if (ray::RayPart* p = part(t)) active.push_back(p);
    return active;
  }

  // Everything bound, then one draw over the target's `scissor` (x, y, w, h in GL's
  // bottom-up pixels); the depth layers are built by prepare() first.
  void draw(const gl::Program& prog, const std::vector<ray::RayPart*>& active, const ray::Frame& frame,
            const int scissor[4]) {
    const auto& g = gl::fn();
    prog.use();
    bindTexture(unit::Volume, GL_TEXTURE_3D, textures.volume());  // a part may bind its own (packed gradients)
    bindTexture(unit::Transfer, GL_TEXTURE_1D, textures.transfer());
    bindTexture(unit::Occupancy, GL_TEXTURE_3D, textures.occupancy());
    // A part that uploads a texture (VoxelClip on a new clip volume) binds it on the active
    // unit to fill it: make that a unit no program samples, so the bindings above stay.
    g.glActiveTexture(GL_TEXTURE0 + kUploadUnit);
    for (ray::RayPart* p : active) p->bind(frame);
    gl::ScopedFramebuffer bindTarget(target.fbo.id());
    gl::ScopedViewport viewport(0, 0, target.width, target.height);
    gl::ScopedEnable noDepth(GL_DEPTH_TEST, false);
    gl::ScopedEnable noBlend(GL_BLEND, false);
    gl::ScopedEnable noCull(GL_CULL_FACE, false);
    gl::ScopedEnable scissorTest(GL_SCISSOR_TEST, true);
    g.glScissor(scissor[0], scissor[1], scissor[2], scissor[3]);
    g.glBindVertexArray(emptyVao.id());
    g.glDrawArrays(GL_TRIANGLES, 0, 3);
    g.glBindVertexArray(0);
    g.glUseProgram(0);
  }
};

RayRenderer::RayRenderer() : impl_(std::make_unique<Impl>()) {}
RayRenderer::~RayRenderer() = default;

bool RayRenderer::rendersTechnique(ClipTechnique t) {
  if (t == ClipTechnique::None) return true;
  for (const auto& r : ray::rayTechniques())
    if (r.clips && r.technique == t) return true;
  return false;
}

VariantKey RayRenderer::variantFor(const Scene& scene, const VolumeData* data) {
  VariantKey k = variantKeyFor(scene);
  if (data && !data->labels) k = k.without(Feature::Tagging).without(Feature::SmoothSegments);
  if (data && data->distanceLabels.empty()) k = k.without(Feature::SmoothSegments);
  // A binary mask has no distance to fade over: a hard clip, as in the slice renderer.
  if (k.has(Feature::ClipVoxelBinary)) k = k.without(Feature::ClipFade);
  return k;
}

RayRenderer::Sources RayRenderer::sources(VariantKey key, bool fastPaths) {
  const gl::ProgramSources p = gl::composeProgram(programDesc(key, fastPaths));
  return {p.vertex.text, p.fragment.text};
}

std::vector<VariantKey> RayRenderer::supportedVariants() {
  // Generated from the registry: the base, every technique with what it needs, and every
  // clip technique paired with every other technique that can meet it in one scene
  // (conflicting pairs, e.g. two clip techniques, are skipped).
  const auto& all = ray::rayTechniques();
  auto complete = [&all](uint32_t bits) {
    for (int round = 0; round < 4; ++round)
      for (const auto& t : all)
        if (bits & uint32_t(t.bit)) {
          bits |= t.needs;
          if (t.needsAny && !(bits & t.needsAny)) bits |= t.needsAny & (~t.needsAny + 1);  // its lowest bit
        }
    return VariantKey{bits};
  };
  std::set<VariantKey> keys{VariantKey{}};
  for (size_t a = 0; a < all.size(); ++a)
    for (size_t b = a; b < all.size(); ++b) {
      if (a != b && !all[a].clips && !all[b].clips) continue;
      const VariantKey k = complete(uint32_t(all[a].bit) | uint32_t(all[b].bit));
      try {
        ray::activeTechniques(k);
      } catch (const std::invalid_argument&) {
        continue;  // two clip techniques, two clip surface models: no scene asks for both
      }
      bool allActive = true;
      for (const auto& t : all)
        if (k.has(t.bit) && !t.activeIn(k)) allActive = false;
      if (allActive) keys.insert(k);
    }
  return {keys.begin(), keys.end()};
}

int RayRenderer::cachedPrograms() const { return int(impl_->programs.size()); }

void RayRenderer::setEmptySpaceSkipping(bool on) { impl_->skipEmpty = on; }
void RayRenderer::setFastPaths(bool on) { impl_->fastPaths = on; }
void RayRenderer::setDiagnosticDefines(const std::string& defines) {
  impl_->diagnostics = defines;
  impl_->programs.clear();
  impl_->warmed.clear();
}
void RayRenderer::setNativeTextures(bool on) { impl_->compact = on ? 1 : 0; }

ImageRGBA RayRenderer::render(const Scene& scene, const VolumeData& data, RenderReport* report) {
  const ClipResources clip = scene.clip.enabled() ? resolveClipResources(scene, data) : ClipResources{};
  return render(scene, data, clip, report);
}

ImageRGBA RayRenderer::render(const Scene& scene, const VolumeData& data, const ClipResources& clip,
                              RenderReport* report) {
  beginFrame(scene, data, clip);
  ImageRGBA img = castTile(0, 0, scene.render.width, scene.render.height);
  endFrame(report);
  return img;
}

bool RayRenderer::frameInProgress() const { return impl_->pending.has_value(); }

void RayRenderer::beginFrame(const Scene& scene, const VolumeData& data, const ClipResources& clip) {
  Impl& im = *impl_;
  im.pending.reset();
  const auto setupStart = Clock::now();
  checkSupported(scene, data, clip);
  const VariantKey key = variantFor(scene, &data);
  const auto& g = gl::fn();
  const gl::Program& prog = im.program(key);
  const std::vector<ray::RayPart*> parts = im.setUp(scene, data, key);
  const int w = scene.render.width, h = scene.render.height;
  if (!im.target.fbo || im.target.width != w || im.target.height != h) im.target = gl::makeColorTarget(w, h);
  const ray::Frame frame{scene, data, clip, key, prog, w, h, im.textures, im.fastPaths};
  gl::checkGlError("ray caster setup (variant " + key.name() + ")");
  if (im.warmed.insert({key, im.fastPaths}).second) {
    // Drivers (llvmpipe) compile a program's machine code at its first draw, which can
    // take seconds: a one-pixel draw moves that into the setup time.
    for (ray::RayPart* p : parts) p->prepare(frame);
    const int onePixel[4] = {0, 0, 1, 1};
    im.draw(prog, parts, frame, onePixel);
    g.glFinish();
  }
  Impl::Pending pend;
  pend.setupMs = msSince(setupStart);

  g.glFinish();  // GL_TIME_ELAPSED reads far too low on llvmpipe: time with the CPU clock
  const auto frameStart = Clock::now();
  for (ray::RayPart* p : parts) p->prepare(frame);  // depth layers are peeled every frame: part of it
  const GLuint zero = 0;
  g.glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, im.overflowCounter.id());
  g.glBufferData(GL_ATOMIC_COUNTER_BUFFER, sizeof(GLuint), &zero, GL_DYNAMIC_READ);
  g.glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, 0);
  // No glFinish here (each one waits for the driver's threads): the first tile's glFinish
  // waits for the peel too, and its time counts there.
  pend.frameMs = msSince(frameStart);
  pend.scene = scene;
  pend.data = &data;
  pend.clip = &clip;
  pend.key = key;
  pend.program = &prog;
  pend.parts = parts;
  im.pending = std::move(pend);
}

ImageRGBA RayRenderer::castTile(int x, int y, int width, int height) {
  Impl& im = *impl_;
  if (!im.pending) throw std::logic_error("RayRenderer::castTile: no frame begun (beginFrame)");
  Impl::Pending& pend = *im.pending;
  const int w = pend.scene.render.width, h = pend.scene.render.height;
  const int x0 = std::clamp(x, 0, w), y0 = std::clamp(y, 0, h);
  const int x1 = std::clamp(x + std::max(0, width), x0, w), y1 = std::clamp(y + std::max(0, height), y0, h);
  ImageRGBA img;
  img.width = x1 - x0;
  img.height = y1 - y0;
  if (img.width == 0 || img.height == 0) return img;
  const auto& g = gl::fn();
  // Whatever the caller drew on this context between tiles (the viewer's window) may have
  // rebound the uniform block: upload it again (the parts bind theirs in draw).
  uploadBlock(im.rayUbo, block::RayParams, rayParams(pend.scene, *pend.data, im.textures, im.skipEmpty));
  const ray::Frame frame{pend.scene, *pend.data, *pend.clip, pend.key, *pend.program, w, h, im.textures, im.fastPaths};
  const auto start = Clock::now();
  g.glBindBufferBase(GL_ATOMIC_COUNTER_BUFFER, block::RayIntervalOverflow, im.overflowCounter.id());
  const int scissor[4] = {x0, h - y1, img.width, img.height};  // GL rows are bottom-up
  im.draw(*pend.program, pend.parts, frame, scissor);
  g.glFinish();
  pend.frameMs += msSince(start);
  gl::checkGlError("ray casting " + std::to_string(img.width) + "x" + std::to_string(img.height) + " of " +
                   std::to_string(w) + "x" + std::to_string(h) + " (variant " + pend.key.name() + ")");
  std::vector<float> rows(size_t(img.width) * img.height * 4);
  GLint prevRead = 0;
  g.glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &prevRead);
  g.glBindFramebuffer(GL_READ_FRAMEBUFFER, im.target.fbo.id());
  g.glReadBuffer(GL_COLOR_ATTACHMENT0);
  g.glPixelStorei(GL_PACK_ALIGNMENT, 4);
  g.glReadPixels(x0, h - y1, img.width, img.height, GL_RGBA, GL_FLOAT, rows.data());
  g.glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(prevRead));
  gl::checkGlError("reading back a " + std::to_string(img.width) + "x" + std::to_string(img.height) + " tile");
  img.rgba.resize(rows.size());
  const size_t rowFloats = size_t(img.width) * 4;
  for (int r = 0; r < img.height; ++r)  // GL row 0 is the bottom
    std::memcpy(&img.rgba[size_t(r) * rowFloats], &rows[size_t(img.height - 1 - r) * rowFloats],
                rowFloats * sizeof(float));
  for (size_t i = 0; i < img.rgba.size(); ++i)
    if (i % 4 != 3 && !std::isfinite(img.rgba[i])) ++pend.nonFinite;
  return img;
}

void RayRenderer::endFrame(RenderReport* report) {
  Impl& im = *impl_;
  if (!im.pending) throw std::logic_error("RayRenderer::endFrame: no frame begun (beginFrame)");
  const Impl::Pending pend = std::move(*im.pending);
  im.pending.reset();
  const auto& g = gl::fn();
  GLuint overflow = 0;
  g.glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, im.overflowCounter.id());
  g.glGetBufferSubData(GL_ATOMIC_COUNTER_BUFFER, 0, sizeof(GLuint), &overflow);
  g.glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, 0);
  if (!report) return;
  const Scene& scene = pend.scene;
  const VolumeData& data = *pend.data;
  const VariantKey key = pend.key;
  const int w = scene.render.width, h = scene.render.height;
  const ray::Frame frame{scene, data, *pend.clip, key, *pend.program, w, h, im.textures, im.fastPaths};
  report->backend = "gl-ray";
  report->device = reinterpret_cast<const char*>(g.glGetString(GL_RENDERER));
  report->technique = scene.clip.enabled() ? clipTechniqueName(scene.clip.technique) : "none";
  report->variant = key.name();
  report->setupMs = pend.setupMs;
  report->frameMs = pend.frameMs;
  report->nonFinitePixels = pend.nonFinite;
  report->textureBytes = im.textures.bytes();
  report->volumeFormat = im.textures.volumeFormat();
  report->intervalOverflowPixels = long(overflow);
  if (overflow > 0)
    report->warnings.push_back("clip: " + std::to_string(overflow) + " pixels have more visible clip intervals than " +
                               "the ray caster keeps (" + std::to_string(maxIntervals(key)) +
                               "); the intervals past it are not drawn there");
  for (ray::RayPart* p : pend.parts) p->report(frame, *report);
  if (!scene.segments.empty() && !data.labels)
    report->warnings.push_back("scene.segments: the volume has no label map, so volume tagging changes nothing");
  for (const std::string& warning : featureWarnings(scene, FeatureRenderer::Ray)) report->warnings.push_back(warning);
}

bool RayRenderer::prepared(const Scene& scene, const VolumeData& data) const {
  return impl_->warmed.count({variantFor(scene, &data), impl_->fastPaths}) > 0;
}

int RayRenderer::prepare(const std::vector<Scene>& scenes, const VolumeData& data, const ClipResources& clip) {
  Impl& im = *impl_;
  im.pending.reset();
  const auto& g = gl::fn();
  int compiled = 0;
  for (const Scene& scene : scenes) {
    const VariantKey key = variantFor(scene, &data);
    if (im.warmed.count({key, im.fastPaths})) continue;
    try {
      checkSupported(scene, data, clip);
    } catch (const std::invalid_argument&) {
      // Not drawable with this clip geometry (another technique's, not resolved yet): its
      // program is still compiled and linked now; the driver's draw-time compile waits.
      try {
        ray::activeTechniques(key);
        if (!im.programs.count({key, im.fastPaths})) {
          im.program(key);
          ++compiled;
        }
      } catch (const std::invalid_argument&) {}
      continue;
    }
    const gl::Program& prog = im.program(key);
    const std::vector<ray::RayPart*> parts = im.setUp(scene, data, key);
    const int w = scene.render.width, h = scene.render.height;
    if (!im.target.fbo || im.target.width != w || im.target.height != h) im.target = gl::makeColorTarget(w, h);
    const ray::Frame frame{scene, data, clip, key, prog, w, h, im.textures, im.fastPaths};
    for (ray::RayPart* p : parts) p->prepare(frame);
    const int onePixel[4] = {0, 0, 1, 1};
    im.draw(prog, parts, frame, onePixel);
    g.glFinish();
    gl::checkGlError("preparing variant " + key.name());
    im.warmed.insert({key, im.fastPaths});
    ++compiled;
  }
  return compiled;
}

}  // namespace incise
