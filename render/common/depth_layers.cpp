#include "render/common/depth_layers.h"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "render/common/units.h"
#include "render/gl/gl_util.h"

namespace incise {

gl::ProgramDesc DepthLayers::programDesc() {
  gl::ProgramDesc desc;
  desc.vertex = "common/depth_peel.vert";
  desc.fragment = "common/depth_peel.frag";
  desc.label = "depth-peel";
  return desc;
}

gl::ProgramDesc DepthLayers::fragmentProgramDesc(bool leanDraw, bool normals) {
  gl::ProgramDesc desc;
  if (!leanDraw) desc.defines = "#define INCISE_PEEL_ROW_STATS 1\n";
  if (leanDraw && !normals) desc.defines = "#define INCISE_PEEL_NO_NORMALS 1\n";
  desc.vertex = "common/depth_peel.vert";
  desc.fragment = "common/depth_fragments.frag";
  desc.label = "depth-fragments";
  return desc;
}

gl::ProgramDesc DepthLayers::resolveProgramDesc(bool leanDraw) {
  gl::ProgramDesc desc;
  if (!leanDraw) desc.defines = "#define INCISE_PEEL_ROW_STATS 1\n";
  desc.vertex = "common/fullscreen.vert";
  desc.fragment = "common/depth_resolve.frag";
  desc.label = "depth-resolve";
  return desc;
}

namespace {
std::atomic<long> gBuilds{0};
std::atomic<bool> gSpeculate{true};
std::atomic<bool> gSinglePass{true};
std::atomic<bool> gLeanDraw{true};
std::atomic<double> gFragmentListLimit{512.0 * 1024 * 1024};
}  // namespace

long DepthLayers::totalBuilds() { return gBuilds.load(); }
void DepthLayers::setSpeculation(bool on) { gSpeculate = on; }
void DepthLayers::setSinglePass(bool on) { gSinglePass = on; }
bool DepthLayers::singlePass() { return gSinglePass.load(); }
void DepthLayers::setLeanDraw(bool on) { gLeanDraw = on; }
bool DepthLayers::leanDraw() { return gLeanDraw.load(); }
void DepthLayers::setFragmentListLimit(double bytes) { gFragmentListLimit = bytes; }
double DepthLayers::fragmentListLimit() { return gFragmentListLimit.load(); }

DepthLayers::DepthLayers() {
  program_ = gl::Program::build(programDesc());
  fbo_ = gl::Framebuffer::create();
}

namespace {
void setupFloatTexture2D(const gl::Texture& t, GLenum format, int w, int h) {
  const auto& g = gl::fn();
  g.glBindTexture(GL_TEXTURE_2D, t.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, format, w, h);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}
}  // namespace

void DepthLayers::allocate(int w, int h, int maxLayers) {
  if (w == width_ && h == height_ && maxLayers <= capacity_) return;
  const auto& g = gl::fn();
  width_ = w;
  height_ = h;
  capacity_ = maxLayers;
  layers_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D_ARRAY, layers_.id());
  g.glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RG32F, w, h, maxLayers);
  g.glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  g.glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  normals_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D_ARRAY, normals_.id());
  g.glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RGBA32F, w, h, maxLayers);
  g.glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  g.glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  depth_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, depth_.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, w, h);
  keyDepth_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, keyDepth_.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, w, h);
  for (auto& p : prev_) {
    p = gl::Texture::create();
    setupFloatTexture2D(p, GL_RG32F, w, h);
  }
  nearest_ = gl::Texture::create();
  setupFloatTexture2D(nearest_, GL_R32F, w, h);
  scratch_ = gl::Texture::create();
  setupFloatTexture2D(scratch_, GL_RG32F, w, h);
  for (auto& c : counts_) {
    c = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_2D, c.id());
    g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32UI, w, h);
  }
  stats_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, stats_.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32UI, kStatsColumns, h);
  slots_ = gl::Texture();
  slotNormals_ = gl::Texture();
  slotCount_ = slotNormalCount_ = 0;
  writtenValid_ = false;  // new layers: cleared whole by the next single-pass build
  gl::checkGlError("allocate depth layers");
}

void DepthLayers::allocateSlots(int slots, bool normals) {
  const auto& g = gl::fn();
  auto make = [&](gl::Texture& t) {
    t = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_2D_ARRAY, t.id());
    g.glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RGBA32F, width_, height_, slots);
  };
  if (slots > slotCount_) {
    make(slots_);
    slotCount_ = slots;
  }
  if (normals && slotNormalCount_ < slotCount_) {
    make(slotNormals_);
    slotNormalCount_ = slotCount_;
  }
  gl::checkGlError("allocate depth fragment lists");
}

void DepthLayers::clearColor(GLuint texture, int layer, const GLuint* uvalue, const float* fvalue) {
  const auto& g = gl::fn();
  if (layer < 0)
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, texture, 0);
  else
    g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, texture, 0, layer);
  const GLenum buf = GL_COLOR_ATTACHMENT0;
  g.glDrawBuffers(1, &buf);
  if (uvalue) g.glClearBufferuiv(GL_COLOR, 0, uvalue);
  if (fvalue) g.glClearBufferfv(GL_COLOR, 0, fvalue);
}

void DepthLayers::drawMeshes(const gl::Program& program, const std::vector<ClipMeshInstance>& meshes,
                             const glm::dmat4& viewProj) const {
  const auto& g = gl::fn();
  double base = 0.0;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const glm::mat4 mvp(viewProj * meshes[i].model);
    g.glUniformMatrix4fv(program.uniform("modelViewProjection"), 1, GL_FALSE, glm::value_ptr(mvp));
    const glm::mat4 model(meshes[i].model);
    g.glUniformMatrix4fv(program.uniform("model"), 1, GL_FALSE, glm::value_ptr(model));
    g.glUniform1f(program.uniform("objectCode"), float(i + 1));
    g.glUniform1f(program.uniform("primitiveBase"), float(base));
    // A mirroring pose flips the winding: keep "front" meaning "outside".
    g.glFrontFace(glm::determinant(glm::dmat3(meshes[i].model)) < 0.0 ? GL_CW : GL_CCW);
    meshes[i].mesh->draw();
    base += meshes[i].mesh->indexCount() / 3;
  }
  g.glFrontFace(GL_CCW);
}

bool DepthLayers::peel(const std::vector<ClipMeshInstance>& meshes, const glm::dmat4& viewProj, int pass, bool wait) {
  const auto& g = gl::fn();
  while (int(queries_.size()) <= pass) queries_.push_back(gl::Query::create());
  const GLuint query = queries_[size_t(pass)].id();
  program_.use();
  g.glUniform1i(program_.uniform("firstPass"), pass == 0 ? 1 : 0);
  g.glActiveTexture(GL_TEXTURE0 + unit::PeelPrevious);
  g.glBindTexture(GL_TEXTURE_2D, prev_[(pass + 1) % 2].id());
  g.glUniform1i(program_.uniform("previousDepth"), unit::PeelPrevious);
  const auto drawAll = [&] { drawMeshes(program_, meshes, viewProj); };

  // Pass 1: the nearest depth after the previous layer, into `nearest_`.
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, nearest_.id(), 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, 0, 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, 0, 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depth_.id(), 0);
  const GLenum bufs[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  g.glDrawBuffers(1, bufs);
  gl::checkFramebuffer("depth peel pass " + std::to_string(pass));
  const float farDepth[4] = {1.0f, 0.0f, 0.0f, 0.0f};
  const float one = 1.0f;
  g.glClearBufferfv(GL_COLOR, 0, farDepth);
  g.glClearBufferfv(GL_DEPTH, 0, &one);
  g.glUniform1i(program_.uniform("keyPass"), 0);
  g.glDepthFunc(GL_LEQUAL);  // a face clamped to the far plane (depth 1) must still beat the clear value
  g.glBeginQuery(GL_ANY_SAMPLES_PASSED, query);
  drawAll();
  g.glEndQuery(GL_ANY_SAMPLES_PASSED);
  GLuint any = 1;  // not waited for: the second pass is drawn (it writes nothing if the first found nothing)
  if (wait) g.glGetQueryObjectuiv(query, GL_QUERY_RESULT, &any);

  // Pass 2: at that depth, the fragment with the smallest key writes the layer.
  // Layer `pass` (or the scratch texture past the cap) and the ping-pong (depth, key).
  if (pass < maxLayers_)
    g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, layers_.id(), 0, pass);
  else
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, scratch_.id(), 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, prev_[pass % 2].id(), 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, keyDepth_.id(), 0);
  const bool normals = withNormals_ && pass < maxLayers_;
  if (normals) g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, normals_.id(), 0, pass);
  g.glDrawBuffers(normals ? 3 : 2, bufs);
  gl::checkFramebuffer("depth peel key pass " + std::to_string(pass));
  const float emptyLayer[4] = {1.0f, 0.0f, 0.0f, 0.0f};
  g.glClearBufferfv(GL_COLOR, 0, emptyLayer);
  g.glClearBufferfv(GL_COLOR, 1, farDepth);
  g.glClearBufferfv(GL_DEPTH, 0, &one);
  if (any != 0) {
    g.glActiveTexture(GL_TEXTURE0 + unit::PeelNearest);
    g.glBindTexture(GL_TEXTURE_2D, nearest_.id());
    g.glUniform1i(program_.uniform("nearestDepth"), unit::PeelNearest);
    g.glUniform1i(program_.uniform("keyPass"), 1);
    g.glDepthFunc(GL_LESS);  // keys are unique and below 1
    drawAll();
    g.glDepthFunc(GL_LEQUAL);
  }
  return any != 0;
}

void DepthLayers::build(const std::vector<ClipMeshInstance>& meshes, const Camera& camera, int w, int h, int maxLayers,
                        bool withNormals) {
  const auto& g = gl::fn();
  allocate(w, h, maxLayers);
  withNormals_ = withNormals;
  maxLayers_ = maxLayers;  // a layer past it peels into the scratch texture (cap-hit count)
  const glm::dmat4 viewProj = camera.projectionMatrix(double(w) / h) * camera.view();
  double triangles = 0.0;
  for (const auto& m : meshes) triangles += m.mesh->indexCount() / 3;
  if (triangles >= kMaxPeelTriangles)
    throw std::invalid_argument("clip: depth peeling orders coincident faces by triangle number and takes fewer than " +
                                std::to_string(long(kMaxPeelTriangles)) + " triangles in all; the clip meshes have " +
                                std::to_string(long(triangles)));
  g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  gl::ScopedViewport viewport(0, 0, w, h);
  gl::ScopedEnable depthTest(GL_DEPTH_TEST, true);
  gl::ScopedEnable cull(GL_CULL_FACE, false);
  gl::ScopedEnable blend(GL_BLEND, false);
  gl::ScopedEnable noScissor(GL_SCISSOR_TEST, false);  // the one-draw build scissors its own passes
  GLint scissorBox[4] = {0, 0, 0, 0};
  g.glGetIntegerv(GL_SCISSOR_BOX, scissorBox);
  // Clip geometry beyond the far plane (a half-space's box) or before the near plane must
  // still count in the winding: depth clamping keeps it, at depth 1 or 0, instead of
  // clipping it away. A front face before the near plane then opens an interval there.
  gl::ScopedEnable depthClamp(GL_DEPTH_CLAMP, true);
  g.glDepthMask(GL_TRUE);
  ++gBuilds;
  capHit_ = 0;
  fragmentDraws_ = 0;
  lastSingle_ = gSinglePass && buildSinglePass(meshes, viewProj);
  if (!lastSingle_) buildByPeeling(meshes, viewProj, maxLayers);
  g.glScissor(scissorBox[0], scissorBox[1], scissorBox[2], scissorBox[3]);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, 0, 0);
  g.glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::checkGlError("build depth layers");
}

DepthLayers::Rect DepthLayers::meshRect(const std::vector<ClipMeshInstance>& meshes, const glm::dmat4& viewProj) const {
  const Rect whole{0, 0, width_, height_};
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  bool any = false;
  for (const auto& m : meshes) {
    const glm::dmat4 mvp = viewProj * m.model;
    for (const glm::vec3& v : m.mesh->positions()) {
      const glm::dvec4 p = mvp * glm::dvec4(glm::dvec3(v), 1.0);
      // At or behind the eye plane (or so close to it that float rounding of the GPU's own
      // projection could move a vertex by a pixel): the mesh's projection is unbounded.
      if (!(p.w > 1.0e-4 * std::max({1.0, std::abs(p.x), std::abs(p.y)}))) return whole;
      x0 = std::min(x0, p.x / p.w);
      x1 = std::max(x1, p.x / p.w);
      y0 = std::min(y0, p.y / p.w);
      y1 = std::max(y1, p.y / p.w);
      any = true;
    }
  }
  if (!any) return Rect{};
  // Window x = (ndc + 1) w / 2; pixel i's centre is at i + 0.5. Two pixels of margin cover the
  // float rounding of the GPU's transform many times over.
  const auto lower = [](double ndc, int size) {
    return int(std::clamp(std::floor(0.5 * (ndc + 1.0) * size) - 2.0, 0.0, double(size)));
  };
  const auto upper = [](double ndc, int size) {
    return int(std::clamp(std::ceil(0.5 * (ndc + 1.0) * size) + 2.0, 0.0, double(size)));
  };
  Rect r{lower(x0, width_), lower(y0, height_), upper(x1, width_), upper(y1, height_)};
  return r.empty() ? Rect{} : r;
}

bool DepthLayers::buildSinglePass(const std::vector<ClipMeshInstance>& meshes, const glm::dmat4& viewProj) {
  const auto& g = gl::fn();
  const bool lean = gLeanDraw.load();
  const int mode = lean ? 1 : 0, fmode = lean && !withNormals_ ? 2 : mode;
  if (!fragmentProgram_[fmode]) fragmentProgram_[fmode] = gl::Program::build(fragmentProgramDesc(lean, fmode != 2));
  if (!resolveProgram_[mode]) resolveProgram_[mode] = gl::Program::build(resolveProgramDesc(lean));
  if (!emptyVao_) emptyVao_ = gl::VertexArray::create();
  const gl::Program& fragmentProgram = fragmentProgram_[fmode];
  const gl::Program& resolveProgram = resolveProgram_[mode];
  GLint maxArrayLayers = 0;
  g.glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxArrayLayers);
  const auto fits = [&](long slots) {
    const double bytes = double(width_) * height_ * double(slots) * 16.0 * (withNormals_ ? 2.0 : 1.0);
    return slots <= maxArrayLayers && bytes <= gFragmentListLimit.load();
  };
  if (!fits(std::max(slotCount_, 8))) return false;
  allocateSlots(std::max(slotCount_, 8), withNormals_);
  gl::ScopedEnable noDepth(GL_DEPTH_TEST, false);  // every fragment counts; depth clamping stays on (build)
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, 0, 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, 0, 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, 0, 0);
  const float emptyLayer[4] = {1.0f, 0.0f, 0.0f, 0.0f};
  if (!writtenValid_) {  // what the layers hold is not known per pixel: clear them all once
    for (int i = 0; i < capacity_; ++i) clearColor(layers_.id(), i, nullptr, emptyLayer);
    for (auto& r : countRect_) r = Rect{0, 0, width_, height_};  // and the counts wherever they are
  }
  const int cur = 1 - currentCounts_;  // counts_[currentCounts_]: the layers the last build wrote per pixel
  const GLuint zero[4] = {0, 0, 0, 0};
  std::vector<GLuint> stats(size_t(kStatsColumns) * height_);
  const auto readStats = [&] {
    g.glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT);
    g.glBindTexture(GL_TEXTURE_2D, stats_.id());
    g.glGetTexImage(GL_TEXTURE_2D, 0, GL_RED_INTEGER, GL_UNSIGNED_INT, stats.data());
  };
  const auto unbindImages = [&] {
    for (GLuint u : {image::PeelCount, image::PeelWritten, image::PeelFragments, image::PeelFragmentNormals,
                     image::PeelLayers, image::PeelLayerNormals, image::PeelStats})
      g.glBindImageTexture(u, 0, 0, GL_FALSE, 0, GL_READ_ONLY, GL_R32UI);
  };
  const Rect box = lean ? meshRect(meshes, viewProj) : Rect{};
  long maxN = 0, capHit = 0;
  for (;;) {
    {
      // counts_[cur] is 0 outside countRect_[cur] (the rectangle of the build that wrote it).
      gl::ScopedEnable scissor(GL_SCISSOR_TEST, true);
      const Rect& r = countRect_[cur];
      g.glScissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
      if (!r.empty()) clearColor(counts_[cur].id(), -1, zero, nullptr);
    }
    clearColor(stats_.id(), -1, zero, nullptr);
    // No colour output: the passes write images only (the attachment gives the size).
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, nearest_.id(), 0);
    const GLenum none = GL_NONE;
    g.glDrawBuffers(1, &none);
    gl::checkFramebuffer("depth fragment lists");
    const GLuint normalSlots = withNormals_ ? slotNormals_.id() : slots_.id();  // bound, not written
    g.glBindImageTexture(image::PeelCount, counts_[cur].id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
    g.glBindImageTexture(image::PeelFragments, slots_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
    g.glBindImageTexture(image::PeelFragmentNormals, normalSlots, 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
    g.glBindImageTexture(image::PeelStats, stats_.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
    fragmentProgram.use();
    g.glUniform1i(fragmentProgram.uniform("slots"), slotCount_);
    g.glUniform1i(fragmentProgram.uniform("withNormals"), withNormals_ ? 1 : 0);
    g.glUniform1i(fragmentProgram.uniform("width"), width_);
    drawMeshes(fragmentProgram, meshes, viewProj);
    ++fragmentDraws_;
    Rect rect;  // the pixels with a fragment (lean: the pixels the meshes can cover)
    if (lean) {
      rect = box;
    } else {
      readStats();
      maxN = 0;
      rect = Rect{width_, height_, 0, 0};
      for (int y = 0; y < height_; ++y) {
        const GLuint* row = &stats[size_t(y) * kStatsColumns];
        maxN = std::max(maxN, long(row[0]));
        if (row[2] == 0) continue;
        rect.x0 = std::min(rect.x0, width_ - int(row[1]));
        rect.x1 = std::max(rect.x1, int(row[2]));
        rect.y0 = std::min(rect.y0, y);
        rect.y1 = y + 1;
      }
    }
    countRect_[cur] = rect.empty() ? Rect{} : rect;
    if (lean || maxN <= slotCount_) {
      g.glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
      // The resolve, on the pixels with a fragment now and those the previous build wrote.
      const Rect& before = countRect_[1 - cur];
      const Rect all = rect.empty()     ? before
                       : before.empty() ? rect
                                        : Rect{std::min(rect.x0, before.x0), std::min(rect.y0, before.y0),
                                               std::max(rect.x1, before.x1), std::max(rect.y1, before.y1)};
      capHit = 0;
      if (lean) maxN = 0;  // no pixel resolved, no fragment: the meshes are off the image
      if (!all.empty()) {
        g.glBindImageTexture(image::PeelWritten, counts_[1 - cur].id(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_R32UI);
        g.glBindImageTexture(image::PeelLayers, layers_.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RG32F);
        g.glBindImageTexture(image::PeelLayerNormals, normals_.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA32F);
        resolveProgram.use();
        g.glUniform1i(resolveProgram.uniform("slots"), slotCount_);
        g.glUniform1i(resolveProgram.uniform("maxLayers"), maxLayers_);
        g.glUniform1i(resolveProgram.uniform("withNormals"), withNormals_ ? 1 : 0);
        g.glUniform1i(resolveProgram.uniform("previousValid"), writtenValid_ ? 1 : 0);
        gl::ScopedEnable scissor(GL_SCISSOR_TEST, true);
        g.glScissor(all.x0, all.y0, all.x1 - all.x0, all.y1 - all.y0);
        g.glBindVertexArray(emptyVao_.id());
        g.glDrawArrays(GL_TRIANGLES, 0, 3);
        g.glBindVertexArray(0);
        if (lean || maxN > maxLayers_) {  // lean: the longest list; the cap hit: the pixels past it
          readStats();
          for (int y = 0; y < height_; ++y) {
            if (lean) maxN = std::max(maxN, long(stats[size_t(y) * kStatsColumns]));
            capHit += long(stats[size_t(y) * kStatsColumns + 3]);
          }
        }
      }
      if (maxN <= slotCount_) break;
      // Lean: a list overflowed, and its pixel resolved nothing (the others resolved what they
      // will resolve again): draw and resolve again with room for the longest one.
    }
    // A list overflowed: again, with room for the longest one (or peel when it does not fit).
    if (fragmentDraws_ > 1) throw std::logic_error("depth layers: the fragment count changed between two draws");
    countRect_[cur] = Rect{0, 0, width_, height_};
    if (!fits(maxN)) {
      writtenValid_ = false;  // the peel writes every layer
      unbindImages();
      return false;
    }
    allocateSlots(int(maxN), withNormals_);
  }
  // The readers sample the layers; readLayer / readNormals read them back.
  g.glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
  unbindImages();
  g.glUseProgram(0);
  // The layers written per pixel are in counts_[cur] now, inside countRect_[cur].
  currentCounts_ = cur;
  writtenValid_ = true;
  count_ = int(std::min<long>(maxN, maxLayers_));
  capHit_ = capHit;
  speculated_ = 0;
  maxFragments_ = maxN;
  return true;
}

void DepthLayers::buildByPeeling(const std::vector<ClipMeshInstance>& meshes, const glm::dmat4& viewProj,
                                 int maxLayers) {
  const auto& g = gl::fn();
  const int w = width_, h = height_;
  writtenValid_ = false;
  maxFragments_ = -1;
  // The speculative batch: the previous build's count plus one, issued without a wait.
  // An empty pass writes nothing, so the first pass whose query found nothing ends the
  // layers; the passes after it (peeled against an empty layer) are cleared below.
  speculated_ = gSpeculate ? std::min(maxLayers, count_ + 1) : 1;
  for (int pass = 0; pass < speculated_; ++pass) peel(meshes, viewProj, pass, false);
  int found = 0;
  for (; found < speculated_; ++found) {
    GLuint any = 0;
    g.glGetQueryObjectuiv(queries_[size_t(found)].id(), GL_QUERY_RESULT, &any);
    if (any == 0) break;
  }
  count_ = found;
  // Every speculated layer had fragments: there may be more, peeled one by one.
  if (found == speculated_)
    for (int pass = speculated_; pass < maxLayers; ++pass) {
      if (!peel(meshes, viewProj, pass)) break;
      count_ = pass + 1;
    }
  // Layers past the last one found stay cleared (depth 1, code 0) for the readers.
  const float emptyLayer[4] = {1.0f, 0.0f, 0.0f, 0.0f};
  for (int i = count_; i < capacity_; ++i) {
    g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, layers_.id(), 0, i);
    g.glClearBufferfv(GL_COLOR, 0, emptyLayer);
  }
  if (count_ == maxLayers && peel(meshes, viewProj, maxLayers)) {
    // The cap was hit: count the pixels that still had a surface.
    std::vector<float> rg(size_t(w) * h * 2);
    g.glBindTexture(GL_TEXTURE_2D, scratch_.id());
    g.glGetTexImage(GL_TEXTURE_2D, 0, GL_RG, GL_FLOAT, rg.data());
    for (size_t p = 0; p < size_t(w) * h; ++p)
      if (rg[p * 2] < 1.0f) ++capHit_;
  }
}

std::vector<glm::vec2> DepthLayers::readLayer(int i) const {
  const auto& g = gl::fn();
  std::vector<glm::vec2> all(size_t(width_) * height_ * capacity_);
  g.glBindTexture(GL_TEXTURE_2D_ARRAY, layers_.id());
  g.glGetTexImage(GL_TEXTURE_2D_ARRAY, 0, GL_RG, GL_FLOAT, all.data());
  const size_t n = size_t(width_) * height_;
  return std::vector<glm::vec2>(all.begin() + ptrdiff_t(n * i), all.begin() + ptrdiff_t(n * (i + 1)));
}

std::vector<glm::vec4> DepthLayers::readNormals(int i) const {
  const auto& g = gl::fn();
  std::vector<glm::vec4> all(size_t(width_) * height_ * capacity_);
  g.glBindTexture(GL_TEXTURE_2D_ARRAY, normals_.id());
  g.glGetTexImage(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA, GL_FLOAT, all.data());
  const size_t n = size_t(width_) * height_;
  return std::vector<glm::vec4>(all.begin() + ptrdiff_t(n * i), all.begin() + ptrdiff_t(n * (i + 1)));
}

}  // namespace incise
