#include "render/slice/slice_renderer.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/type_ptr.hpp>

#include "render/common/gl_binding.h"
#include "render/common/units.h"
#include "render/feature_matrix.h"
#include "render/slice/slice_params.h"

namespace incise {

namespace {
using Clock = std::chrono::steady_clock;

// The volume (unit::Volume) and its transfer function (unit::Transfer), as the slice and
// clip-surface programs both read them (the window mapping is in the SliceParams block).
void bindVolumeAndTransfer(const VolumeTextures& textures) {
  bindTexture(unit::Volume, GL_TEXTURE_3D, textures.volume());
  bindTexture(unit::Transfer, GL_TEXTURE_1D, textures.transfer());
}
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The slices span the volume's extent in eye depth (and the exploded part's), from the near
// plane on, dx apart. Throws for a step that would need more than 100000 slices.
slice::SliceStack sliceStack(const Scene& scene, const VolumeData& data, const Camera::Frame& fr) {
  double zMin = 1e300, zMax = -1e300;
  auto extend = [&](const glm::dvec3& offset) {
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 idx((c & 1) ? data.grid.dims.x - 0.5 : -0.5, (c & 2) ? data.grid.dims.y - 0.5 : -0.5,
                           (c & 4) ? data.grid.dims.z - 0.5 : -0.5);
      const double z = glm::dot(data.grid.toWorld(idx) + offset - fr.eye, fr.forward);
      zMin = std::min(zMin, z);
      zMax = std::max(zMax, z);
    }
  };
  extend(glm::dvec3(0.0));
  if (scene.clip.exploded()) extend(scene.clip.explodeOffsetMm);
  zMin = std::max(zMin, scene.camera.nearMm);
  zMax = std::min(zMax, scene.camera.farMm);
  slice::SliceStack r;
  r.zMin = zMin;
  r.dx = scene.render.stepMm;
  r.slices = zMax > zMin ? int(std::ceil((zMax - zMin) / r.dx)) : 0;
  if (r.slices > 100000)
    throw std::invalid_argument("render.step_mm: " + std::to_string(r.slices) + " slices; expected a coarser step");
  return r;
}

// The composited slices (premultiplied, transmittance in 1 - alpha) over the background;
// returns the number of non-finite colour values.
long compositeBackground(ImageRGBA& img, const glm::dvec3& background) {
  long nonFinite = 0;
  for (size_t p = 0; p < size_t(img.width) * img.height; ++p) {
    float* px = &img.rgba[p * 4];
    const float T = 1.0f - px[3];
    for (int c = 0; c < 3; ++c) {
      px[c] += T * float(background[c]);
      if (!std::isfinite(px[c])) ++nonFinite;
    }
    px[3] = 1.0f;
  }
  return nonFinite;
}

gl::ProgramDesc sliceProgramDesc(const SliceVariant& v) {
  const VariantKey k = v.key;
  const bool lit = k.has(Feature::Shading);
  gl::ProgramDesc d;
  d.vertex = "slice/slice.vert";
  d.fragment = "slice/slice.frag";
  d.defines = variantDefines(k);
  d.hooks["clip_test"] = v.snippet;
  d.hooks["gradient"] = !lit                              ? "common/gradient_none.glsl"
                        : k.has(Feature::GradientTexture) ? "common/gradient_texture.glsl"
                                                          : "common/gradient_central.glsl";
  d.hooks["clip_surface"] =
      k.has(Feature::ClipImpregnation) ? "common/clip_surface_impregnation.glsl" : "common/clip_surface_none.glsl";
  d.hooks["shade"] = lit ? "common/shade_phong.glsl" : "common/shade_none.glsl";
  d.label = v.name();
  return d;
}

}  // namespace

std::string SliceVariant::name() const {
  std::string n = "slice+" + snippet;
  if (key.bits) n.append("+").append(key.name());
  return n;
}

SliceVariant SliceRenderer::variantFor(const Scene& scene) {
  const ClipTechnique tech = scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None;
  // The combinations the slice renderer does not draw: one table (render/feature_matrix.h).
  refuseUnsupported(scene, FeatureRenderer::Slice);
  SliceVariant v;
  if (tech != ClipTechnique::None) {
    const char* snippet = sliceClipSnippet(tech);
    if (!snippet)
      throw std::invalid_argument(std::string("clip: technique '") + clipTechniqueName(tech) +
                                  "' is not a slice-renderer technique");
    v.snippet = snippet;
  }
  // The shading bits of the scene's key; the clip bits are the snippet's business.
  const VariantKey all = variantKeyFor(scene);
  for (Feature f : {Feature::Shading, Feature::GradientTexture, Feature::GradientOpacity, Feature::ClipImpregnation,
                    Feature::ClipSurface})
    if (all.has(f)) v.key = v.key.with(f);
  return v;
}

gl::ProgramDesc SliceRenderer::surfaceProgramDesc(VariantKey key) {
  gl::ProgramDesc d;
  d.fragment = "slice/clip_surface_layer.frag";
  d.defines = variantDefines(key);
  d.label = "slice-clip-surface";
  return d;
}

std::vector<SliceVariant> SliceRenderer::supportedVariants() {
  // Generated from the slice technique list: no clip with every lighting (central or
  // precomputed gradients, gradient opacity), every technique unlit and lit, plus the clip surface models
  // that the slice renderer draws (impregnation with voxel-distance, surface with multipass).
  const VariantKey lit = VariantKey{}.with(Feature::Shading);
  const VariantKey lightings[] = {VariantKey{}, lit, lit.with(Feature::GradientTexture),
                                  lit.with(Feature::GradientOpacity)};
  std::vector<SliceVariant> v;
  std::vector<ClipTechnique> techniques{ClipTechnique::None};
  for (ClipTechnique t : sliceClipTechniques()) techniques.push_back(t);
  for (ClipTechnique t : techniques) {
    const std::string snippet = t == ClipTechnique::None ? SliceVariant{}.snippet : sliceClipSnippet(t);
    for (VariantKey k : lightings)
      if (t == ClipTechnique::None || k == VariantKey{} || k.has(Feature::GradientTexture))
        v.push_back({snippet, k});  // every lighting once without a clip, unlit and lit with one
    if (t == ClipTechnique::VoxelDistance) v.push_back({snippet, lit.with(Feature::ClipImpregnation)});
    if (t == ClipTechnique::Multipass) v.push_back({snippet, lit.with(Feature::ClipSurface)});
  }
  // Keep one entry per program.
  std::vector<SliceVariant> unique;
  for (const auto& s : v) {
    bool seen = false;
    for (const auto& u : unique) seen = seen || u.name() == s.name();
    if (!seen) unique.push_back(s);
  }
  return unique;
}

gl::ProgramSources SliceRenderer::sources(const SliceVariant& variant) {
  return gl::composeProgram(sliceProgramDesc(variant));
}

GlClipGeometry proceduralClipGeometry(const Scene& scene, const VolumeData& data, int detail) {
  for (const auto& o : scene.clip.objects)
    if (!o.shape) throw std::invalid_argument("clip: this path takes procedural clip shapes only");
  return resolveClipResources(scene, data, detail).gl;
}

SliceRenderer::SliceRenderer() {
  fbo_ = gl::Framebuffer::create();
  vao_ = gl::VertexArray::create();
}

SliceRenderer::~SliceRenderer() = default;

const gl::Program& SliceRenderer::program(const SliceVariant& variant) {
  const std::string name = variant.name();
  auto it = programs_.find(name);
  if (it != programs_.end()) return it->second;
  return programs_.emplace(name, gl::Program::build(sliceProgramDesc(variant))).first->second;
}

void SliceRenderer::ensureTarget(int w, int h) {
  if (w == width_ && h == height_) return;
  const auto& g = gl::fn();
  colour_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, colour_.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, w, h);
  depth_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, depth_.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, w, h);
  g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, colour_.id(), 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depth_.id(), 0);
  gl::checkFramebuffer("slice compositing target");
  width_ = w;
  height_ = h;
}

SliceClipTechnique* SliceRenderer::technique(const Scene& scene) {
  const ClipTechnique tech = scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None;
  if (tech == ClipTechnique::None) return nullptr;
  auto& slot = techniques_[tech];
  if (!slot) slot = makeSliceClipTechnique(tech, scene.clip.mode);
  return slot.get();
}

std::vector<ClipMeshInstance> SliceRenderer::clipInstances(const Scene& scene, const GlClipGeometry& clip) {
  const ClipTechnique tech = scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None;
  const bool depthBased = isDepthTechnique(tech) && tech != ClipTechnique::RayDepth;
  if (!depthBased) return {};
  // Clip meshes are uploaded once per geometry; their poses are per frame.
  if (uploadedId_ != clip.id) {
    meshes_.clear();
    for (const auto& m : clip.meshes) meshes_.push_back(std::make_unique<GpuMesh>(m));
    uploadedId_ = clip.id;
  }
  std::vector<ClipMeshInstance> instances;
  for (size_t i = 0; i < meshes_.size(); ++i) instances.push_back({meshes_[i].get(), clip.poses.at(i)});
  if (instances.empty()) throw std::invalid_argument("clip: no clip mesh given");
  if (tech != ClipTechnique::Multipass && instances.size() > 1)
    throw std::invalid_argument(std::string("clip: ") + clipTechniqueName(tech) +
                                " takes one convex clip object; use multipass to combine several");
  return instances;
}

void SliceRenderer::clearTarget(int /*w*/, int /*h*/) {
  const auto& g = gl::fn();
  g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  g.glDrawBuffer(GL_COLOR_ATTACHMENT0);
  const float clearColour[4] = {0, 0, 0, 0};
  g.glClearBufferfv(GL_COLOR, 0, clearColour);
  const float one = 1.0f;
  g.glClearBufferfv(GL_DEPTH, 0, &one);
}

void SliceRenderer::bindUnder() {
  const auto& g = gl::fn();
  g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  g.glDrawBuffer(GL_COLOR_ATTACHMENT0);
  g.glEnable(GL_BLEND);
  g.glBlendFuncSeparate(GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);  // front-to-back "under"
  g.glBindVertexArray(vao_.id());
}

void SliceRenderer::drawClipSurface(SliceClipTechnique& technique, int sweep, VariantKey key) {
  if (!surface_) surface_ = gl::Program::build(surfaceProgramDesc(key));
  if (!technique.bindClipSurface(sweep, surface_))
    throw std::logic_error(std::string("clip: '") + technique.snippet() + "' cannot separate the clip surface");
  bindVolumeAndTransfer(textures_);
  bindUnder();
  gl::fn().glDisable(GL_DEPTH_TEST);
  gl::fn().glDrawArrays(GL_TRIANGLES, 0, 3);
}

void SliceRenderer::drawSlices(const gl::Program& prog, const slice::SliceStack& stack) {
  const auto& g = gl::fn();
  bindUnder();
  prog.use();
  bindVolumeAndTransfer(textures_);
  const GLint zLoc = prog.uniform("zEye");
  for (int k = 0; k < stack.slices; ++k) {
    g.glUniform1f(zLoc, float(stack.zMin + (k + 0.5) * stack.dx));
    g.glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
}

void SliceRenderer::resetState() {
  const auto& g = gl::fn();
  g.glBindVertexArray(0);
  for (GLuint u : {unit::SliceClip0, unit::SliceClip1, unit::SlicePass0, unit::SlicePass1})
    g.glBindSampler(u, 0);  // techniques' shadow samplers
  g.glDisable(GL_BLEND);
  g.glDisable(GL_DEPTH_TEST);
  g.glDepthMask(GL_TRUE);
  gl::checkGlError("slice rendering");
}

ImageRGBA SliceRenderer::render(const Scene& scene, const VolumeData& data, const GlClipGeometry& clip,
                                RenderReport* report) {
  const auto setupStart = Clock::now();
  const int w = scene.render.width, h = scene.render.height;
  textures_.update(data, scene.tf, false);
  ensureTarget(w, h);
  const SliceVariant variant = variantFor(scene);  // throws for what this renderer cannot draw
  SliceClipTechnique* tech = technique(scene);
  std::vector<ClipMeshInstance> instances = clipInstances(scene, clip);
  const gl::Program& prog = program(variant);
  const double setupMs = msSince(setupStart);

  const auto frameStart = Clock::now();
  const slice::SliceStack stack = sliceStack(scene, data, scene.camera.frame());
  gl::ScopedViewport viewport(0, 0, w, h);
  clearTarget(w, h);
  const bool surfaceModel = variant.key.has(Feature::ClipSurface);
  SliceClipFrame frame{&scene.clip, &instances,  clip.volume ? &*clip.volume : nullptr, &scene.camera, w, h,
                       fbo_.id(),   surfaceModel};
  const int sweeps = tech ? tech->prepare(frame) : 1;
  uploadBlock(params_, block::SliceParams, slice::sliceParams(scene, data, stack.dx));
  if (variant.key.has(Feature::Shading)) {
    prog.use();
    shading_.bind(scene, data, variant.key, prog, textures_);  // block::Shading and the gradient texture
  }
  for (int s = 0; s < sweeps; ++s) {
    // A technique may draw its clip faces here, so the slices' state is set after it.
    if (tech)
      tech->beginSweep(s, prog, frame);
    else
      gl::fn().glDisable(GL_DEPTH_TEST);
    // The surface model (5.5): the clip surface at the start of pair s, a lit layer
    // composited "under" what is in front of it and before that pair's slices.
    if (surfaceModel) drawClipSurface(*tech, s, variant.key);
    drawSlices(prog, stack);
  }
  resetState();
  ImageRGBA img = gl::readColor(fbo_.id(), w, h);  // glReadPixels waits for the GPU
  const double frameMs = msSince(frameStart);
  const long nonFinite = compositeBackground(img, scene.render.background);
  if (report) fillReport(*report, scene, variant, tech, setupMs, frameMs, nonFinite);
  return img;
}

void SliceRenderer::fillReport(RenderReport& report, const Scene& scene, const SliceVariant& variant,
                               const SliceClipTechnique* tech, double setupMs, double frameMs, long nonFinite) {
  report.backend = "gl-slice";
  report.technique = clipTechniqueName(scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None);
  report.variant = variant.name();
  report.setupMs = setupMs + textures_.uploadMs();
  report.frameMs = frameMs;
  report.peelLayers = tech ? tech->peelLayers() : 0;
  report.capHitPixels = tech ? tech->capHitPixels() : 0;
  report.nonFinitePixels = nonFinite;
  if (report.capHitPixels > 0)
    report.warnings.push_back("depth peeling hit its cap of " + std::to_string(scene.clip.maxPeelLayers) +
                              " layers at " + std::to_string(report.capHitPixels) +
                              " pixels; clipping there is incomplete");
  const char* renderer = reinterpret_cast<const char*>(gl::fn().glGetString(GL_RENDERER));
  report.device = renderer ? renderer : "?";
}

}  // namespace incise
