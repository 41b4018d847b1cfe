#pragma once
// What the slice techniques (one .cpp each: single_boundary, two_pass, depth_shift, inverse_z,
// shadow_test, multipass, voxel) share: the clip-face depth passes and a fullscreen pass into
// a float texture, and each technique's factory for the registry in techniques.cpp.
#include <memory>
#include <algorithm>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "render/common/units.h"
#include "render/gl/gl_util.h"
#include "render/slice/techniques.h"

namespace incise::slice {

// Binds `tex` to unit `u` (unit::X) for `target` and points sampler uniform `name` of `p` at it.
void bindPassTexture(GLenum target, GLuint u, GLuint tex, const gl::Program& p, const char* name);

// Renders the front or back faces of the clip meshes into a depth buffer.
class FacePass {
 public:
  FacePass() {
    plain_ = gl::Program::build(slicePassProgram("clip-faces"));
    shifted_ = gl::Program::build(slicePassProgram("clip-faces-shifted"));
    close_ = gl::Program::build(slicePassProgram("close-near-plane"));
    normals_ = gl::Program::build(slicePassProgram("clip-face-normals"));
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
  // The surface model (5.5): the nearest front or back faces' depth and unit normals (world)
  // into surfaceDepth() and an RGBA32F texture, for slice/clip_surface_layer.frag.
  void surface(const SliceClipFrame& f, bool backFaces) {
    const auto& g = gl::fn();
    ensureDepthTexture(surfDepth_, sw_, sh_, f.width, f.height);
    if (!surfNormals_ || nw_ != f.width || nh_ != f.height) {
      surfNormals_ = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_2D, surfNormals_.id());
      g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, f.width, f.height);
      g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      nw_ = f.width;
      nh_ = f.height;
    }
    g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, surfNormals_.id(), 0);
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, surfDepth_.id(), 0);
    g.glDrawBuffer(GL_COLOR_ATTACHMENT0);
    gl::checkFramebuffer("clip surface normals");
    const float zero[4] = {0, 0, 1, 0};
    g.glClearBufferfv(GL_COLOR, 0, zero);
    draw(f, fbo_.id(), backFaces, 0, true);
    g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, 0, 0);
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
  }
  // Binds surface()'s textures as uFaceDepth and uFaceNormals of `p` (INCISE_SLICE_FACE_SURFACE).
  void bindSurface(const gl::Program& p) const {
    bindPassTexture(GL_TEXTURE_2D, unit::SliceFaceDepth, surfDepth_.id(), p, "uFaceDepth");
    bindPassTexture(GL_TEXTURE_2D, unit::SliceFaceNormals, surfNormals_.id(), p, "uFaceNormals");
  }
  GLuint closedFront() const { return closed_.id(); }
  GLuint back() const { return back_.id(); }
  // Into the depth attachment of `fbo` (cleared to 1 first). `shiftBy`: a z_front
  // texture for the shifted pass of 3.3, or 0.
  // `withNormals`: also the faces' normals into colour attachment 0 (slice/clip_face_normals.frag).
  void draw(const SliceClipFrame& f, GLuint fbo, bool backFaces, GLuint shiftBy = 0, bool withNormals = false) {
    const auto& g = gl::fn();
    g.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl::ScopedViewport vp(0, 0, f.width, f.height);
    if (!withNormals) g.glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    g.glDepthMask(GL_TRUE);
    const float one = 1.0f;
    g.glClearBufferfv(GL_DEPTH, 0, &one);
    gl::ScopedEnable depth(GL_DEPTH_TEST, true);
    gl::ScopedEnable cull(GL_CULL_FACE, true);
    gl::ScopedEnable blend(GL_BLEND, false);
    gl::ScopedEnable depthClamp(GL_DEPTH_CLAMP, true);  // faces beyond far / before near still count
    g.glDepthFunc(GL_LESS);
    g.glCullFace(backFaces ? GL_FRONT : GL_BACK);
    const gl::Program& p = withNormals ? normals_ : shiftBy ? shifted_ : plain_;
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
      if (withNormals) {
        const glm::mat4 model(m.model);
        g.glUniformMatrix4fv(p.uniform("model"), 1, GL_FALSE, glm::value_ptr(model));
      }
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
    bindPassTexture(GL_TEXTURE_2D, unit::SlicePass0, front_.id(), close_, "uZFront");
    bindPassTexture(GL_TEXTURE_2D, unit::SlicePass1, back_.id(), close_, "uZBack");
    g.glBindVertexArray(vao_.id());
    g.glDrawArrays(GL_TRIANGLES, 0, 3);
    g.glBindVertexArray(0);
    g.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    g.glDepthFunc(GL_LESS);
    gl::checkGlError("closing z_front at the near plane");
  }
  gl::Program plain_, shifted_, close_, normals_;
  gl::Framebuffer fbo_, closeFbo_;
  gl::VertexArray vao_;
  gl::Texture front_, back_, closed_, surfDepth_, surfNormals_;
  int fw_ = 0, fh_ = 0, bw_ = 0, bh_ = 0, sw_ = 0, sh_ = 0, nw_ = 0, nh_ = 0;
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
    if (layer >= 0)
      g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, tex, 0, layer);
    else
      g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, tex, 0);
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

// SliceClipFrame::tile (a speed lever): a depth texture or the depth buffer of `fbo`, read
// back as w x h window depths from the window's bottom left.
inline std::vector<float> readDepthTexture(GLuint tex, int w, int h) {
  std::vector<float> z(size_t(w) * h);
  const auto& g = gl::fn();
  g.glBindTexture(GL_TEXTURE_2D, tex);
  g.glPixelStorei(GL_PACK_ALIGNMENT, 4);
  g.glGetTexImage(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, GL_FLOAT, z.data());
  return z;
}
inline std::vector<float> readDepthBuffer(GLuint fbo, int w, int h) {
  std::vector<float> z(size_t(w) * h);
  const auto& g = gl::fn();
  g.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  g.glPixelStorei(GL_PACK_ALIGNMENT, 4);
  g.glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, z.data());
  return z;
}
// Range i of `t` (of `count` per tile, SliceClipFrame::tile pixels a tile): per tile the
// smallest of the pixels' `lo` and the largest of their `hi` (nullptr: unbounded; `hiAdd`,
// if given, is added to hi pixel by pixel: depth shift's z_front + (z_back - z_front)).
inline void tileRanges(SliceTileDepths& t, int count, int i, const SliceClipFrame& f, const std::vector<float>* lo,
                       const std::vector<float>* hi, const std::vector<float>* hiAdd = nullptr) {
  const int tile = f.tile;
  if (i == 0) {
    t.tilesX = (f.width + tile - 1) / tile;
    t.tilesY = (f.height + tile - 1) / tile;
    t.count = count;
    t.ranges.assign(size_t(t.tilesX) * t.tilesY * size_t(count), glm::vec2(3.0f, -3.0f));
  }
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const size_t p = size_t(y) * f.width + x;
      glm::vec2& r = t.ranges[(size_t(y / tile) * t.tilesX + size_t(x / tile)) * size_t(count) + size_t(i)];
      r.x = std::min(r.x, lo ? (*lo)[p] : -2.0f);
      r.y = std::max(r.y, hi ? (*hi)[p] + (hiAdd ? (*hiAdd)[p] : 0.0f) : 2.0f);
    }
}

// The techniques, one file each (paper 3.1-3.6 and section 4).
std::unique_ptr<SliceClipTechnique> makeSingleBoundary(ClipMode mode);      // single_boundary.cpp
std::unique_ptr<SliceClipTechnique> makeTwoPass();                          // two_pass.cpp
std::unique_ptr<SliceClipTechnique> makeDepthShift();                       // depth_shift.cpp
std::unique_ptr<SliceClipTechnique> makeInverseZ();                         // inverse_z.cpp
std::unique_ptr<SliceClipTechnique> makeShadowTest(ClipMode mode);          // shadow_test.cpp
std::unique_ptr<SliceClipTechnique> makeMultipass();                        // multipass.cpp
std::unique_ptr<SliceClipTechnique> makeVoxel(bool binary, ClipMode mode);  // voxel.cpp

}  // namespace incise::slice
