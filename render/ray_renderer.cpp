#include "render/ray_renderer.h"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/gl/gl_util.h"
#include "render/gl/program.h"

namespace incise {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr int kTransferTableSize = 4096;

// std140 mirrors of render/shaders/ray_params.glsl and clip_analytic.glsl.
struct RayParamsGpu {
  float worldToTex[16];
  float eye[4], forward[4], right[4], up[4];
  float projection[4];  // tan(fovY/2), aspect, ortho height, near
  float viewport[4];    // width, height, dx, early-termination transmittance
  float background[4];
  float transfer[4];    // window low, 1 / window, table size
};
static_assert(sizeof(RayParamsGpu) == 64 + 8 * 16, "RayParams: std140 size");
static_assert(offsetof(RayParamsGpu, eye) == 64 && offsetof(RayParamsGpu, transfer) == 64 + 7 * 16,
              "RayParams: std140 offsets");

struct ClipShapeGpu {
  float worldToLocal[16];
  float params[4];       // radius, half height, scale, kind
  float halfExtents[4];
};
struct ClipParamsGpu {
  ClipShapeGpu shapes[kMaxClipShapes];
  int32_t info[4];  // count, combine (0 union, 1 intersection), mode (0 probe, 1 cut)
};
static_assert(sizeof(ClipShapeGpu) == 96, "ClipShapeGpu: std140 array stride");
static_assert(sizeof(ClipParamsGpu) == 96 * kMaxClipShapes + 16, "ClipParams: std140 size");

void put3(float* dst, const glm::dvec3& v, double w = 0.0) {
  dst[0] = float(v.x);
  dst[1] = float(v.y);
  dst[2] = float(v.z);
  dst[3] = float(w);
}
void putMat(float* dst, const glm::dmat4& m) {
  const glm::mat4 f(m);
  std::copy(glm::value_ptr(f), glm::value_ptr(f) + 16, dst);
}

// The snippets that fill raycast.frag's hooks for a variant.
gl::HookMap hooksFor(VariantKey key) {
  gl::HookMap hooks;
  hooks["classify"] = "classify_tf.glsl";
  hooks["clip_intervals"] = key.has(Feature::ClipAnalytic) ? "clip_analytic.glsl" : "clip_none.glsl";
  return hooks;
}

gl::ProgramDesc programDesc(VariantKey key) {
  gl::ProgramDesc d;
  d.vertex = "fullscreen.vert";
  d.fragment = "raycast.frag";
  d.defines = variantDefines(key);
  d.hooks = hooksFor(key);
  d.label = key.name();
  return d;
}

// Throws std::invalid_argument for what the GL ray caster cannot render faithfully.
void checkSupported(const Scene& scene, const VolumeData& data) {
  const auto& r = scene.render;
  if (r.width <= 0 || r.height <= 0)
    throw std::invalid_argument("render.width/height: expected > 0, got " + std::to_string(r.width) + "x" +
                                std::to_string(r.height));
  if (!(r.stepMm > 0.0) || !std::isfinite(r.stepMm))
    throw std::invalid_argument("render.stepMm: expected a finite step > 0 mm, got " + std::to_string(r.stepMm));
  if (data.grid.voxelCount() == 0 || data.values.size() != data.grid.voxelCount())
    throw std::invalid_argument("volume: expected " + std::to_string(data.grid.voxelCount()) + " values, got " +
                                std::to_string(data.values.size()));
  if (!scene.clip.enabled()) return;
  if (scene.clip.technique != ClipTechnique::Analytic)
    throw std::invalid_argument(std::string("clip.technique: the GL ray caster renders 'none' and 'analytic', got '") +
                                clipTechniqueName(scene.clip.technique) + "'");
  if (int(scene.clip.objects.size()) > kMaxClipShapes)
    throw std::invalid_argument("clip.objects: analytic clipping takes at most " + std::to_string(kMaxClipShapes) +
                                " shapes, got " + std::to_string(scene.clip.objects.size()));
  for (size_t i = 0; i < scene.clip.objects.size(); ++i) {
    const auto& o = scene.clip.objects[i];
    const std::string where = "clip.objects[" + std::to_string(i) + "]";
    if (!o.shape) throw std::invalid_argument(where + ": analytic clipping needs a procedural shape");
    if (o.shape->kind == ShapeKind::Torus)
      throw std::invalid_argument(where + ": the GL ray caster has no closed form for a torus");
    if (!(o.shape->scale > 0.0)) throw std::invalid_argument(where + ": expected scale > 0");
  }
}

RayParamsGpu rayParams(const Scene& scene, const VolumeData& data) {
  RayParamsGpu p{};
  const Grid& g = data.grid;
  const glm::dmat4 indexToTex = glm::scale(glm::dmat4(1.0), 1.0 / glm::dvec3(g.dims)) *
                                glm::translate(glm::dmat4(1.0), glm::dvec3(0.5));
  putMat(p.worldToTex, indexToTex * g.worldToIndex());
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
  p.transfer[0] = float(scene.tf.level - 0.5 * scene.tf.window);
  p.transfer[1] = float(1.0 / scene.tf.window);
  p.transfer[2] = float(kTransferTableSize);
  return p;
}

ClipParamsGpu clipParams(const ClipSettings& clip) {
  ClipParamsGpu c{};
  int n = 0;
  for (const auto& obj : clip.objects) {
    const ClipShape& s = *obj.shape;
    ClipShapeGpu& g = c.shapes[n++];
    // local = R^T (world - centre) / scale (ClipShape::toLocal).
    const glm::dmat3 rt = glm::transpose(s.rotation) / s.scale;
    glm::dmat4 m(rt);
    m[3] = glm::dvec4(-(rt * s.centre), 1.0);
    putMat(g.worldToLocal, m);
    g.params[0] = float(s.radius);
    g.params[1] = float(s.halfHeight);
    g.params[2] = float(s.scale);
    g.params[3] = float(int(s.kind));
    put3(g.halfExtents, s.halfExtents);
  }
  c.info[0] = n;
  c.info[1] = clip.combine == ClipCombine::Union ? 0 : 1;
  c.info[2] = clip.mode == ClipMode::Probe ? 0 : 1;
  return c;
}

}  // namespace

struct RayRenderer::Impl {
  std::map<VariantKey, gl::Program> programs;
  std::set<VariantKey> warmed;  // programs drawn once (driver compile done)
  gl::VertexArray emptyVao = gl::VertexArray::create();
  gl::Buffer rayUbo = gl::Buffer::create();
  gl::Buffer clipUbo = gl::Buffer::create();
  gl::Texture volume, transfer;
  const float* volumeData = nullptr;  // what `volume` holds (data pointer and dims)
  glm::ivec3 volumeDims{0};
  std::vector<float> transferTable;
  gl::ColorTarget target;

  const gl::Program& program(VariantKey key) {
    auto it = programs.find(key);
    if (it == programs.end()) it = programs.emplace(key, gl::Program::build(programDesc(key))).first;
    return it->second;
  }

  void uploadVolume(const VolumeData& data) {
    if (volume && volumeData == data.values.data() && volumeDims == data.grid.dims) return;
    const auto& g = gl::fn();
    volume = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_3D, volume.id());
    g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    const glm::ivec3 d = data.grid.dims;
    g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, d.x, d.y, d.z, 0, GL_RED, GL_FLOAT, data.values.data());
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
    g.glBindTexture(GL_TEXTURE_3D, 0);
    gl::checkGlError("uploading the " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" +
                     std::to_string(d.z) + " R32F volume");
    volumeData = data.values.data();
    volumeDims = d;
  }

  void uploadTransfer(const TransferFunction& tf) {
    std::vector<float> table = tf.table(kTransferTableSize);
    if (transfer && table == transferTable) return;
    const auto& g = gl::fn();
    if (!transfer) transfer = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_1D, transfer.id());
    g.glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA32F, kTransferTableSize, 0, GL_RGBA, GL_FLOAT, table.data());
    g.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    g.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    g.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.glBindTexture(GL_TEXTURE_1D, 0);
    gl::checkGlError("uploading the transfer-function table");
    transferTable = std::move(table);
  }

  template <class T>
  void uploadBlock(const gl::Buffer& ubo, GLuint binding, const T& block) {
    const auto& g = gl::fn();
    g.glBindBuffer(GL_UNIFORM_BUFFER, ubo.id());
    g.glBufferData(GL_UNIFORM_BUFFER, sizeof(T), &block, GL_DYNAMIC_DRAW);
    g.glBindBufferBase(GL_UNIFORM_BUFFER, binding, ubo.id());
    g.glBindBuffer(GL_UNIFORM_BUFFER, 0);
  }
};

RayRenderer::RayRenderer() : impl_(std::make_unique<Impl>()) {}
RayRenderer::~RayRenderer() = default;

VariantKey RayRenderer::variantFor(const Scene& scene) {
  return variantKeyFor(scene).without(Feature::Shading);
}

RayRenderer::Sources RayRenderer::sources(VariantKey key) {
  const gl::ProgramSources p = gl::composeProgram(programDesc(key));
  return {p.vertex.text, p.fragment.text};
}

std::vector<VariantKey> RayRenderer::supportedVariants() {
  const VariantKey clip = VariantKey{}.with(Feature::Clip).with(Feature::ClipAnalytic);
  return {VariantKey{}, VariantKey{}.with(Feature::Orthographic), clip, clip.with(Feature::Orthographic)};
}

int RayRenderer::cachedPrograms() const { return int(impl_->programs.size()); }

ImageRGBA RayRenderer::render(const Scene& scene, const VolumeData& data, RenderReport* report) {
  const auto setupStart = Clock::now();
  checkSupported(scene, data);
  const VariantKey key = variantFor(scene);
  Impl& im = *impl_;
  const auto& g = gl::fn();
  const gl::Program& prog = im.program(key);
  im.uploadVolume(data);
  im.uploadTransfer(scene.tf);
  const int w = scene.render.width, h = scene.render.height;
  if (!im.target.fbo || im.target.width != w || im.target.height != h) im.target = gl::makeColorTarget(w, h);
  im.uploadBlock(im.rayUbo, 0, rayParams(scene, data));
  if (key.has(Feature::ClipAnalytic)) im.uploadBlock(im.clipUbo, 1, clipParams(scene.clip));
  gl::checkGlError("ray caster setup (variant " + key.name() + ")");

  // One draw with everything bound; `vw` x `vh` is the viewport.
  auto draw = [&](int vw, int vh) {
    gl::ScopedFramebuffer bindTarget(im.target.fbo.id());
    gl::ScopedViewport viewport(0, 0, vw, vh);
    gl::ScopedEnable noDepth(GL_DEPTH_TEST, false);
    gl::ScopedEnable noBlend(GL_BLEND, false);
    gl::ScopedEnable noCull(GL_CULL_FACE, false);
    prog.use();
    g.glActiveTexture(GL_TEXTURE0);
    g.glBindTexture(GL_TEXTURE_3D, im.volume.id());
    g.glActiveTexture(GL_TEXTURE1);
    g.glBindTexture(GL_TEXTURE_1D, im.transfer.id());
    g.glBindVertexArray(im.emptyVao.id());
    g.glDrawArrays(GL_TRIANGLES, 0, 3);
    g.glBindVertexArray(0);
    g.glBindTexture(GL_TEXTURE_1D, 0);
    g.glActiveTexture(GL_TEXTURE0);
    g.glBindTexture(GL_TEXTURE_3D, 0);
    g.glUseProgram(0);
  };
  if (im.warmed.insert(key).second) {
    // Drivers (llvmpipe) compile a program's machine code at its first draw, which can
    // take seconds: a one-pixel draw moves that into the setup time.
    draw(1, 1);
    g.glFinish();
  }
  const double setupMs = msSince(setupStart);

  g.glFinish();  // GL_TIME_ELAPSED reads far too low on llvmpipe: time with the CPU clock
  const auto frameStart = Clock::now();
  draw(w, h);
  g.glFinish();
  const double frameMs = msSince(frameStart);
  gl::checkGlError("ray casting " + std::to_string(w) + "x" + std::to_string(h) + " (variant " + key.name() + ")");
  ImageRGBA img = gl::readColor(im.target);

  if (report) {
    long nonFinite = 0;
    for (size_t i = 0; i < img.rgba.size(); ++i)
      if (i % 4 != 3 && !std::isfinite(img.rgba[i])) ++nonFinite;
    report->backend = "gl-ray";
    report->device = reinterpret_cast<const char*>(g.glGetString(GL_RENDERER));
    report->technique = scene.clip.enabled() ? clipTechniqueName(scene.clip.technique) : "none";
    report->variant = key.name();
    report->setupMs = setupMs;
    report->frameMs = frameMs;
    report->nonFinitePixels = nonFinite;
    if (scene.shading.enabled)
      report->warnings.push_back("shading is not implemented in the GL ray caster yet: the image is unshaded");
    if (!scene.segments.empty() && data.labels)
      report->warnings.push_back("volume tagging (scene.segments) is not implemented in the GL ray caster yet");
    for (const auto& o : scene.clip.objects)
      if (scene.clip.enabled() && o.transform != glm::dmat4(1.0)) {
        report->warnings.push_back("clip object transform ignored for procedural shapes (as the CPU reference)");
        break;
      }
  }
  return img;
}

}  // namespace incise
