#include "render/slice/techniques.h"

#include <cmath>
#include <optional>
#include <stdexcept>

#include <glm/gtc/type_ptr.hpp>

#include "render/common/units.h"
#include "render/gl/gl_util.h"

namespace incise {

namespace {

void bindTexture(GLenum target, GLuint u, GLuint tex, const gl::Program& p, const char* name) {
  const auto& g = gl::fn();
  g.glActiveTexture(GLenum(GL_TEXTURE0 + u));
  g.glBindTexture(target, tex);
  g.glUniform1i(p.uniform(name), GLint(u));
}

// Renders the front or back faces of the clip meshes into a depth buffer.
class FacePass {
 public:
  FacePass() {
    plain_ = gl::Program::build(slicePassProgram("clip-faces"));
    shifted_ = gl::Program::build(slicePassProgram("clip-faces-shifted"));
    close_ = gl::Program::build(slicePassProgram("close-near-plane"));
    fbo_ = gl::Framebuffer::create();
    closeFbo_ = gl::Framebuffer::create();
    vao_ = gl::VertexArray::create();
  }
  // Front and back faces into own depth textures, then z_front closed by the near plane
  // (slice/close_near_plane.frag) into `closedFront()`; with `intoFbo` also into that FBO's depth.
  void frontAndBack(const SliceClipFrame& f, GLuint intoFbo = 0) {
    toTexture(f, front_, fw_, fh_, false);
    toTexture(f, back_, bw_, bh_, true);
    int cw = fw_, ch = fh_;
    ensureDepthTexture(closed_, cw, ch, f.width, f.height);
    const auto& g = gl::fn();
    g.glBindFramebuffer(GL_FRAMEBUFFER, closeFbo_.id());
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, closed_.id(), 0);
    g.glDrawBuffer(GL_NONE);
    gl::checkFramebuffer("closed z_front");
    closeInto(f, closeFbo_.id());
    if (intoFbo) closeInto(f, intoFbo);
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
  }
  GLuint closedFront() const { return closed_.id(); }
  GLuint back() const { return back_.id(); }
  // Into the depth attachment of `fbo` (cleared to 1 first). `shiftBy`: a z_front
  // texture for the shifted pass of 3.3, or 0.
  void draw(const SliceClipFrame& f, GLuint fbo, bool backFaces, GLuint shiftBy = 0) {
    const auto& g = gl::fn();
    g.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl::ScopedViewport vp(0, 0, f.width, f.height);
    g.glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    g.glDepthMask(GL_TRUE);
    const float one = 1.0f;
    g.glClearBufferfv(GL_DEPTH, 0, &one);
    gl::ScopedEnable depth(GL_DEPTH_TEST, true);
    gl::ScopedEnable cull(GL_CULL_FACE, true);
    gl::ScopedEnable blend(GL_BLEND, false);
    gl::ScopedEnable depthClamp(GL_DEPTH_CLAMP, true);  // faces beyond far / before near still count
    g.glDepthFunc(GL_LESS);
    g.glCullFace(backFaces ? GL_FRONT : GL_BACK);
    const gl::Program& p = shiftBy ? shifted_ : plain_;
    p.use();
    if (shiftBy) {
      g.glActiveTexture(GL_TEXTURE0 + unit::SliceClip0);
      g.glBindTexture(GL_TEXTURE_2D, shiftBy);
      g.glUniform1i(p.uniform("uZFront"), unit::SliceClip0);
    }
    const glm::dmat4 vp2 = f.camera->projectionMatrix(double(f.width) / f.height) * f.camera->view();
    for (const auto& m : *f.meshes) {
      const glm::mat4 mvp(vp2 * m.model);
      g.glUniformMatrix4fv(p.uniform("modelViewProjection"), 1, GL_FALSE, glm::value_ptr(mvp));
      g.glFrontFace(glm::determinant(glm::dmat3(m.model)) < 0.0 ? GL_CW : GL_CCW);
      m.mesh->draw();
    }
    g.glFrontFace(GL_CCW);
    g.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl::checkGlError(backFaces ? "clip back faces" : "clip front faces");
  }
  static void ensureDepthTexture(gl::Texture& tex, int& w, int& h, int width, int height) {
    if (tex && w == width && h == height) return;
    const auto& g = gl::fn();
    tex = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_2D, tex.id());
    g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, width, height);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    w = width;
    h = height;
  }
  // Into an own depth texture of the frame's size; returns it.
  GLuint toTexture(const SliceClipFrame& f, gl::Texture& tex, int& w, int& h, bool backFaces) {
    const auto& g = gl::fn();
    ensureDepthTexture(tex, w, h, f.width, f.height);
    g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, 0, 0);
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, tex.id(), 0);
    g.glDrawBuffer(GL_NONE);
    gl::checkFramebuffer("clip face depth texture");
    draw(f, fbo_.id(), backFaces);
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
    return tex.id();
  }

 private:
  void closeInto(const SliceClipFrame& f, GLuint fbo) {
    const auto& g = gl::fn();
    g.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl::ScopedViewport vp(0, 0, f.width, f.height);
    gl::ScopedEnable depth(GL_DEPTH_TEST, true);
    gl::ScopedEnable blend(GL_BLEND, false);
    g.glDepthFunc(GL_ALWAYS);
    g.glDepthMask(GL_TRUE);
    g.glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    close_.use();
    bindTexture(GL_TEXTURE_2D, unit::SlicePass0, front_.id(), close_, "uZFront");
    bindTexture(GL_TEXTURE_2D, unit::SlicePass1, back_.id(), close_, "uZBack");
    g.glBindVertexArray(vao_.id());
    g.glDrawArrays(GL_TRIANGLES, 0, 3);
    g.glBindVertexArray(0);
    g.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    g.glDepthFunc(GL_LESS);
    gl::checkGlError("closing z_front at the near plane");
  }
  gl::Program plain_, shifted_, close_;
  gl::Framebuffer fbo_, closeFbo_;
  gl::VertexArray vao_;
  gl::Texture front_, back_, closed_;
  int fw_ = 0, fh_ = 0, bw_ = 0, bh_ = 0;
};


// A fullscreen pass into a float colour texture (slice/inverse_z_mid_scale.frag, slice/multipass_pairs.frag).
class FullscreenPass {
 public:
  // `fragment`: the label of a slicePassPrograms() entry.
  explicit FullscreenPass(const char* fragment) {
    program_ = gl::Program::build(slicePassProgram(fragment));
    fbo_ = gl::Framebuffer::create();
    vao_ = gl::VertexArray::create();
  }
  const gl::Program& program() const { return program_; }
  // Renders into `tex` (layer `layer` of an array texture when layer >= 0).
  void run(GLuint tex, int layer, int w, int h) {
    const auto& g = gl::fn();
    g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
    if (layer >= 0) g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, tex, 0, layer);
    else g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, tex, 0);
    g.glDrawBuffer(GL_COLOR_ATTACHMENT0);
    gl::checkFramebuffer(std::string("fullscreen pass ") + program_.sources().fragment.files.back());
    gl::ScopedViewport vp(0, 0, w, h);
    gl::ScopedEnable depth(GL_DEPTH_TEST, false);
    gl::ScopedEnable blend(GL_BLEND, false);
    g.glBindVertexArray(vao_.id());
    g.glDrawArrays(GL_TRIANGLES, 0, 3);
    g.glBindVertexArray(0);
  }

 private:
  gl::Program program_;
  gl::Framebuffer fbo_;
  gl::VertexArray vao_;
};

// 3.1: the clip geometry's front faces in the depth buffer; the depth test keeps the
// volume in front of it (cut) or behind it (probe). View-dependent by design (Fig. 9h).
class SingleBoundary final : public SliceClipTechnique {
 public:
  explicit SingleBoundary(ClipMode mode) : mode_(mode) {}
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::SingleBoundary); }
  int prepare(const SliceClipFrame& f) override {
    faces_.draw(f, f.compositeFbo, false);
    return 1;
  }
  void beginSweep(int, const gl::Program&, const SliceClipFrame&) override {
    const auto& g = gl::fn();
    g.glEnable(GL_DEPTH_TEST);
    g.glDepthMask(GL_FALSE);
    g.glDepthFunc(mode_ == ClipMode::Cut ? GL_LESS : GL_GREATER);
  }

 private:
  ClipMode mode_;
  FacePass faces_;
};

// 3.2: convex cutting in two passes: the part in front of the front faces (depth test
// "less"), then the part behind the back faces ("greater"), composited in that order.
class TwoPass final : public SliceClipTechnique {
 public:
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::TwoPass); }
  int prepare(const SliceClipFrame&) override { return 2; }
  void beginSweep(int sweep, const gl::Program& p, const SliceClipFrame& f) override {
    if (sweep == 0) faces_.frontAndBack(f, f.compositeFbo);  // z_front, closed by the near plane
    else faces_.draw(f, f.compositeFbo, true);               // z_back
    p.use();
    const auto& g = gl::fn();
    g.glEnable(GL_DEPTH_TEST);
    g.glDepthMask(GL_FALSE);
    g.glDepthFunc(sweep == 0 ? GL_LESS : GL_GREATER);
  }

 private:
  FacePass faces_;
};

// 3.3: convex probing in one pass by shifting every depth by -z_front.
class DepthShift final : public SliceClipTechnique {
 public:
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::DepthShift); }
  int prepare(const SliceClipFrame& f) override {
    faces_.frontAndBack(f);
    faces_.draw(f, f.compositeFbo, true, faces_.closedFront());  // z_back - z_front into the depth buffer
    return 1;
  }
  void beginSweep(int, const gl::Program& p, const SliceClipFrame&) override {
    const auto& g = gl::fn();
    p.use();
    bindTexture(GL_TEXTURE_2D, unit::SliceClip0, faces_.closedFront(), p, "uZFront");
    g.glEnable(GL_DEPTH_TEST);
    g.glDepthMask(GL_FALSE);
    g.glDepthFunc(GL_LEQUAL);
  }

 private:
  FacePass faces_;
};

// 3.4: convex cutting in one pass by the 1/z mapping; no depth test at all.
class InverseZ final : public SliceClipTechnique {
 public:
  InverseZ() : midScale_("slice/inverse_z_mid_scale.frag") {}
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::InverseZ); }
  int prepare(const SliceClipFrame& f) override {
    const auto& g = gl::fn();
    faces_.frontAndBack(f);
    if (!ms_ || msW_ != f.width || msH_ != f.height) {
      ms_ = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_2D, ms_.id());
      g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_RG32F, f.width, f.height);
      g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      msW_ = f.width;
      msH_ = f.height;
    }
    midScale_.program().use();
    bindTexture(GL_TEXTURE_2D, unit::SliceClip0, faces_.closedFront(), midScale_.program(), "uZFront");
    bindTexture(GL_TEXTURE_2D, unit::SliceClip1, faces_.back(), midScale_.program(), "uZBack");
    midScale_.run(ms_.id(), -1, f.width, f.height);
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
    return 1;
  }
  void beginSweep(int, const gl::Program& p, const SliceClipFrame&) override {
    p.use();
    bindTexture(GL_TEXTURE_2D, unit::SliceClip0, ms_.id(), p, "uZMidScale");
    gl::fn().glDisable(GL_DEPTH_TEST);
  }

 private:
  FacePass faces_;
  FullscreenPass midScale_;
  gl::Texture ms_;
  int msW_ = 0, msH_ = 0;
};

// 3.5: convex probing or cutting by two shadow tests, result to alpha, alpha test.
class ShadowTest final : public SliceClipTechnique {
 public:
  explicit ShadowTest(ClipMode mode) : mode_(mode) {
    // The depth textures are plain; these samplers make their units shadow lookups.
    shadow_ = gl::Sampler::create();
    const auto& g = gl::fn();
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    g.glSamplerParameteri(shadow_.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  }
  ~ShadowTest() override {
    gl::fn().glBindSampler(unit::SliceClip0, 0);
    gl::fn().glBindSampler(unit::SliceClip1, 0);
  }
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::ShadowTest); }
  int prepare(const SliceClipFrame& f) override {
    faces_.frontAndBack(f);
    return 1;
  }
  void beginSweep(int, const gl::Program& p, const SliceClipFrame&) override {
    p.use();
    bindTexture(GL_TEXTURE_2D, unit::SliceClip0, faces_.closedFront(), p, "uShadowFront");
    bindTexture(GL_TEXTURE_2D, unit::SliceClip1, faces_.back(), p, "uShadowBack");
    gl::fn().glBindSampler(unit::SliceClip0, shadow_.id());
    gl::fn().glBindSampler(unit::SliceClip1, shadow_.id());
    gl::fn().glUniform1i(p.uniform("uCut"), mode_ == ClipMode::Cut ? 1 : 0);
    gl::fn().glDisable(GL_DEPTH_TEST);
  }

 private:
  ClipMode mode_;
  FacePass faces_;
  gl::Sampler shadow_;
};

// 3.6: concave clip objects. The depth structure is peeled, each pixel's visible depth
// pairs are formed (winding count, probe or cut) and the slices are swept once per pair,
// front to back, each sweep a local probe against its two boundaries.
class Multipass final : public SliceClipTechnique {
 public:
  Multipass() : intervals_("slice/multipass_pairs.frag") {}
  const char* snippet() const override { return sliceClipSnippet(ClipTechnique::Multipass); }
  int prepare(const SliceClipFrame& f) override {
    const auto& g = gl::fn();
    if (f.meshes->size() > 4) throw std::invalid_argument("clip: multipass clipping combines at most 4 meshes");
    normals_ = f.clipSurfaceNormals;
    layers_.build(*f.meshes, *f.camera, f.width, f.height, f.clip->maxPeelLayers, normals_);
    const bool cut = f.clip->mode == ClipMode::Cut;
    // Visible pairs from L boundaries: a ray ends outside every (closed) clip object, so it
    // ends invisible in probe mode and visible in cut mode; the visibility changes at most
    // L times. Probe: at most ceil(L/2) pairs (L odd when the camera starts inside, e.g.
    // inside one sphere looking at a second: [near, back 1] and [front 2, back 2]).
    // Cut: at most L/2 + 1 pairs (the unpaired ends).
    const int layerCount = layers_.layerCount();
    pairs_ = cut ? layerCount / 2 + 1 : (layerCount + 1) / 2;
    if (pairs_ == 0) pairs_ = 1;
    if (!pairTex_ || pw_ != f.width || ph_ != f.height || pairCap_ < pairs_) {
      pairTex_ = gl::Texture::create();
      pairCap_ = std::max(pairs_, 4);
      g.glBindTexture(GL_TEXTURE_2D_ARRAY, pairTex_.id());
      g.glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RGBA32F, f.width, f.height, pairCap_);
      g.glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      g.glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      pw_ = f.width;
      ph_ = f.height;
    }
    const gl::Program& p = intervals_.program();
    p.use();
    bindTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip0, layers_.texture(), p, "uLayers");
    g.glUniform1i(p.uniform("uLayerCount"), layers_.layerCount());
    g.glUniform1i(p.uniform("uObjects"), int(f.meshes->size()));
    g.glUniform1i(p.uniform("uIntersection"), f.clip->combine == ClipCombine::Intersection ? 1 : 0);
    g.glUniform1i(p.uniform("uCut"), cut ? 1 : 0);
    for (int k = 0; k < pairs_; ++k) {
      g.glUniform1i(p.uniform("uInterval"), k);
      intervals_.run(pairTex_.id(), k, f.width, f.height);
    }
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
    return pairs_;
  }
  void beginSweep(int sweep, const gl::Program& p, const SliceClipFrame&) override {
    p.use();
    bindTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip0, pairTex_.id(), p, "uIntervals");
    gl::fn().glUniform1i(p.uniform("uInterval"), sweep);
    gl::fn().glDisable(GL_DEPTH_TEST);
  }
  bool bindClipSurface(int sweep, const gl::Program& p) override {
    if (!normals_) return false;
    p.use();
    bindTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip0, pairTex_.id(), p, "uIntervals");
    bindTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip1, layers_.normals(), p, "uLayerNormals");
    gl::fn().glUniform1i(p.uniform("uInterval"), sweep);
    return true;
  }
  int peelLayers() const override { return layers_.layerCount(); }
  long capHitPixels() const override { return layers_.capHitPixels(); }

 private:
  DepthLayers layers_;
  FullscreenPass intervals_;
  gl::Texture pairTex_;  // RGBA32F per pair: z_start, z_end, start layer (-1: near plane)
  int pairs_ = 0, pairCap_ = 0, pw_ = 0, ph_ = 0;
  bool normals_ = false;
};

// Section 4: a voxelized clip object, binary (nearest) or signed distance (trilinear),
// posed through its texture coordinates.
class Voxel final : public SliceClipTechnique {
 public:
  Voxel(bool binary, ClipMode mode) : binary_(binary), mode_(mode) {}
  const char* snippet() const override {
    return sliceClipSnippet(binary_ ? ClipTechnique::VoxelBinary : ClipTechnique::VoxelDistance);
  }
  int prepare(const SliceClipFrame& f) override {
    if (!f.volume) throw std::invalid_argument("clip: voxel clipping needs a clip volume");
    const auto& g = gl::fn();
    if (uploaded_ != f.volume || uploadedDims_ != f.volume->grid.dims) {
      tex_ = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_3D, tex_.id());
      const glm::ivec3 d = f.volume->grid.dims;
      const std::vector<float> data = binary_ ? f.volume->binary() : f.volume->distance;
      g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, d.x, d.y, d.z, 0, GL_RED, GL_FLOAT, data.data());
      const GLint filter = binary_ ? GL_NEAREST : GL_LINEAR;
      g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
      g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
      for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
      gl::checkGlError("uploading the clip volume");
      uploaded_ = f.volume;
      uploadedDims_ = d;
    }
    return 1;
  }
  void beginSweep(int, const gl::Program& p, const SliceClipFrame& f) override {
    const auto& g = gl::fn();
    p.use();
    bindTexture(GL_TEXTURE_3D, unit::SliceClip0, tex_.id(), p, "uClipVolume");
    const glm::mat4 m(f.volume->worldToTexture());
    g.glUniformMatrix4fv(p.uniform("uWorldToClipTex"), 1, GL_FALSE, glm::value_ptr(m));
    g.glUniform1i(p.uniform("uCut"), mode_ == ClipMode::Cut ? 1 : 0);
    g.glUniform1i(p.uniform("uBinary"), binary_ ? 1 : 0);
    g.glUniform1f(p.uniform("uFadeWidth"), float(f.clip->fadeWidthMm));
    const glm::vec3 texel(1.0 / glm::dvec3(f.volume->grid.dims));
    const double scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(f.volume->pose))));
    g.glUniform4f(p.uniform("uClipTexel"), texel.x, texel.y, texel.z, float(scale));  // impregnation variants
    g.glDisable(GL_DEPTH_TEST);
  }

 private:
  bool binary_;
  ClipMode mode_;
  gl::Texture tex_;
  const ClipVolume* uploaded_ = nullptr;
  glm::ivec3 uploadedDims_{0};
};

}  // namespace

namespace {

// The slice techniques, registered once: the scene's technique, the paper's section, the
// clip_test snippet, the one mode it can do (or none) with the refusal otherwise, and
// its factory.
struct SliceTechniqueInfo {
  ClipTechnique technique;
  const char* section;
  const char* snippet;
  std::optional<ClipMode> onlyMode;
  const char* refusal;  // when the scene's mode is not onlyMode
  std::unique_ptr<SliceClipTechnique> (*make)(ClipMode mode);
};

const std::vector<SliceTechniqueInfo>& sliceTechniques() {
  static const std::vector<SliceTechniqueInfo> table = {
      {ClipTechnique::SingleBoundary, "3.1", "slice/clip_depth_test.glsl", std::nullopt, "",
       [](ClipMode m) -> std::unique_ptr<SliceClipTechnique> { return std::make_unique<SingleBoundary>(m); }},
      {ClipTechnique::TwoPass, "3.2", "slice/clip_depth_test.glsl", ClipMode::Cut,
       "clip: two-pass rendering (3.2) is convex cutting; for probing use depth-shift, shadow-test or multipass",
       [](ClipMode) -> std::unique_ptr<SliceClipTechnique> { return std::make_unique<TwoPass>(); }},
      {ClipTechnique::DepthShift, "3.3", "slice/clip_depth_shift.glsl", ClipMode::Probe,
       "clip: depth-shift (3.3) is convex probing; for cutting use inverse-z, two-pass, shadow-test or multipass",
       [](ClipMode) -> std::unique_ptr<SliceClipTechnique> { return std::make_unique<DepthShift>(); }},
      {ClipTechnique::InverseZ, "3.4", "slice/clip_inverse_z.glsl", ClipMode::Cut,
       "clip: the 1/z mapping (3.4) is convex cutting; for probing use depth-shift, shadow-test or multipass",
       [](ClipMode) -> std::unique_ptr<SliceClipTechnique> { return std::make_unique<InverseZ>(); }},
      {ClipTechnique::ShadowTest, "3.5", "slice/clip_shadow_test.glsl", std::nullopt, "",
       [](ClipMode m) -> std::unique_ptr<SliceClipTechnique> { return std::make_unique<ShadowTest>(m); }},
      {ClipTechnique::Multipass, "3.6", "slice/clip_multipass.glsl", std::nullopt, "",
       [](ClipMode) -> std::unique_ptr<SliceClipTechnique> { return std::make_unique<Multipass>(); }},
      {ClipTechnique::VoxelBinary, "4", "slice/clip_voxel.glsl", std::nullopt, "",
       [](ClipMode m) -> std::unique_ptr<SliceClipTechnique> { return std::make_unique<Voxel>(true, m); }},
      {ClipTechnique::VoxelDistance, "4", "slice/clip_voxel.glsl", std::nullopt, "",
       [](ClipMode m) -> std::unique_ptr<SliceClipTechnique> { return std::make_unique<Voxel>(false, m); }},
  };
  return table;
}

const SliceTechniqueInfo* findSliceTechnique(ClipTechnique t) {
  for (const auto& i : sliceTechniques())
    if (i.technique == t) return &i;
  return nullptr;
}

}  // namespace

const char* sliceClipSnippet(ClipTechnique t) {
  const SliceTechniqueInfo* i = findSliceTechnique(t);
  return i ? i->snippet : nullptr;
}

std::vector<ClipTechnique> sliceClipTechniques() {
  std::vector<ClipTechnique> v;
  for (const auto& i : sliceTechniques()) v.push_back(i.technique);
  return v;
}

std::unique_ptr<SliceClipTechnique> makeSliceClipTechnique(ClipTechnique t, ClipMode mode) {
  const SliceTechniqueInfo* i = findSliceTechnique(t);
  if (!i) throw std::invalid_argument(std::string("clip: technique '") + clipTechniqueName(t) + "' is not a slice-renderer technique");
  if (i->onlyMode && *i->onlyMode != mode) throw std::invalid_argument(i->refusal);
  return i->make(mode);
}

gl::ProgramDesc slicePassProgram(const std::string& label) {
  for (const auto& d : slicePassPrograms())
    if (d.label == label) return d;
  throw std::logic_error("slice renderer: no pass program '" + label + "'");
}

std::vector<gl::ProgramDesc> slicePassPrograms() {
  auto desc = [](const char* vertex, const char* fragment, const char* label) {
    gl::ProgramDesc d;
    d.vertex = vertex;
    d.fragment = fragment;
    d.label = label;
    return d;
  };
  return {desc("common/depth_peel.vert", "slice/clip_faces.frag", "clip-faces"),
          desc("common/depth_peel.vert", "slice/clip_faces_shifted.frag", "clip-faces-shifted"),
          desc("common/fullscreen.vert", "slice/close_near_plane.frag", "close-near-plane"),
          desc("common/fullscreen.vert", "slice/inverse_z_mid_scale.frag", "slice/inverse_z_mid_scale.frag"),
          desc("common/fullscreen.vert", "slice/multipass_pairs.frag", "slice/multipass_pairs.frag"),
          DepthLayers::programDesc()};
}

}  // namespace incise
