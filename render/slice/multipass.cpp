// Paper 3.6, multipass clipping (concave, depth peeling), in the slice renderer (GLSL:
// render/shaders/slice/clip_multipass.glsl, multipass_pairs.frag).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "render/slice/passes.h"

namespace incise::slice {

namespace {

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
    bindPassTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip0, layers_.texture(), p, "uLayers");
    g.glUniform1i(p.uniform("uLayerCount"), layers_.layerCount());
    g.glUniform1i(p.uniform("uObjects"), int(f.meshes->size()));
    g.glUniform1i(p.uniform("uIntersection"), f.clip->combine == ClipCombine::Intersection ? 1 : 0);
    g.glUniform1i(p.uniform("uCut"), cut ? 1 : 0);
    for (int k = 0; k < pairs_; ++k) {
      g.glUniform1i(p.uniform("uInterval"), k);
      intervals_.run(pairTex_.id(), k, f.width, f.height);
    }
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
    // One sweep tests every pair: a pixel's pairs are disjoint and front to back, so its
    // fragments blend in the same order as in one sweep per pair (the paper's passes),
    // at a 1/pairs of the fragments. The surface model draws a layer before each pair's
    // slices and the skin lights each pair's first slice: the renderer keeps the sweep per
    // pair for them (mergeSweeps false); the impregnation layer finds each fragment's pair.
    merged_ = f.mergeSweeps;
    return merged_ ? 1 : pairs_;
  }
  void beginSweep(int sweep, const gl::Program& p, const SliceClipFrame&) override {
    p.use();
    bindPassTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip0, pairTex_.id(), p, "uIntervals");
    gl::fn().glUniform1i(p.uniform("uInterval"), merged_ ? -1 : sweep);
    gl::fn().glUniform1i(p.uniform("uPairCount"), pairs_);
    gl::fn().glDisable(GL_DEPTH_TEST);
  }
  bool bindClipSurface(int sweep, const gl::Program& p) override {
    if (!normals_) return false;
    p.use();
    bindPassTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip0, pairTex_.id(), p, "uIntervals");
    bindPassTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip1, layers_.normals(), p, "uLayerNormals");
    gl::fn().glUniform1i(p.uniform("uInterval"), merged_ ? -1 : sweep);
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
  bool merged_ = false;  // every pair in one sweep
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeMultipass() { return std::make_unique<Multipass>(); }

}  // namespace incise::slice
