// Paper 3.6, multipass clipping (concave, depth peeling), in the slice renderer (GLSL:
// render/shaders/slice/clip_multipass.glsl, multipass_pairs.frag).
#include <algorithm>
#include <cmath>
#include <optional>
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
    const bool cut = f.clip->mode == ClipMode::Cut;
    // The peeled layers and the pairs depend only on these: a frame where none changed
    // (transfer function, shading, window / level) reuses them, as the ray caster's ray-depth
    // reuses its peel (render/ray/depth_clip.cpp).
    Key key;
    key.viewProj = f.camera->projectionMatrix(double(f.width) / f.height) * f.camera->view();
    for (const auto& m : *f.meshes) key.models.push_back(m.model);
    key.clipId = f.clipId;
    key.width = f.width;
    key.height = f.height;
    key.maxLayers = f.clip->maxPeelLayers;
    key.normals = f.clipSurfaceNormals;
    key.cut = cut;
    key.intersection = f.clip->combine == ClipCombine::Intersection;
    key.tile = f.tile;
    merged_ = f.mergeSweeps;
    if (f.reuseClipData && built_ && *built_ == key) {
      g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
      return merged_ ? 1 : pairs_;
    }
    built_.reset();
    normals_ = f.clipSurfaceNormals;
    layers_.build(*f.meshes, *f.camera, f.width, f.height, f.clip->maxPeelLayers, normals_);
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
    if (f.tile > 0) tileDepths(f);
    built_ = std::move(key);
    // One sweep tests every pair: a pixel's pairs are disjoint and front to back, so its
    // fragments blend in the same order as in one sweep per pair (the paper's passes),
    // at a 1/pairs of the fragments. The surface model draws a layer before each pair's
    // slices and the skin lights each pair's first slice: the renderer keeps the sweep per
    // pair for them (mergeSweeps false); the impregnation layer finds each fragment's pair.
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
  const SliceTileDepths* keptDepths(int sweep, int& first, int& n) const override {
    if (tiles_.count != pairs_ || tiles_.ranges.empty()) return nullptr;
    first = merged_ ? 0 : sweep;
    n = merged_ ? pairs_ : 1;
    return &tiles_;
  }
  int peelLayers() const override { return layers_.layerCount(); }
  long capHitPixels() const override { return layers_.capHitPixels(); }

 private:
  struct Key {
    glm::dmat4 viewProj{0.0};
    std::vector<glm::dmat4> models;
    uint64_t clipId = 0;
    int width = 0, height = 0, maxLayers = 0, tile = 0;
    bool normals = false, cut = false, intersection = false;
    bool operator==(const Key&) const = default;
  };
  // Per tile and pair, the smallest start and largest end of the pair over the tile's
  // pixels, from the pairs read back (a pixel without the pair holds (1, 1), kept as such:
  // one sweep per pair would keep a fragment at depth 1 there).
  void tileDepths(const SliceClipFrame& f) {
    const auto& g = gl::fn();
    if (!readFbo_) readFbo_ = gl::Framebuffer::create();
    std::vector<float> px(size_t(f.width) * f.height * 2);  // one pair's (z_start, z_end) at a time
    g.glBindFramebuffer(GL_FRAMEBUFFER, readFbo_.id());
    g.glReadBuffer(GL_COLOR_ATTACHMENT0);
    g.glPixelStorei(GL_PACK_ALIGNMENT, 4);
    const int t = f.tile;
    tiles_.tilesX = (f.width + t - 1) / t;
    tiles_.tilesY = (f.height + t - 1) / t;
    tiles_.count = pairs_;
    tiles_.ranges.assign(size_t(tiles_.tilesX) * tiles_.tilesY * size_t(pairs_), glm::vec2(2.0f, -1.0f));
    for (int k = 0; k < pairs_; ++k) {
      g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, pairTex_.id(), 0, k);
      g.glReadPixels(0, 0, f.width, f.height, GL_RG, GL_FLOAT, px.data());
      for (int y = 0; y < f.height; ++y) {
        const float* row = &px[size_t(y) * f.width * 2];
        glm::vec2* tileRow = &tiles_.ranges[size_t(y / t) * tiles_.tilesX * pairs_];
        for (int x = 0; x < f.width; ++x) {
          // No pair k here: (1, 1), which one sweep per pair keeps at depth 1 only.
          const float zs = row[x * 2], ze = row[x * 2 + 1];
          glm::vec2& r = tileRow[size_t(x / t) * pairs_ + size_t(k)];
          r.x = std::min(r.x, zs);
          r.y = std::max(r.y, ze);
        }
      }
    }
    g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, 0, 0, 0);
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
  }
  std::optional<Key> built_;  // what layers_, pairTex_ and tiles_ hold
  SliceTileDepths tiles_;
  gl::Framebuffer readFbo_;  // tileDepths: one pair layer at a time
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
