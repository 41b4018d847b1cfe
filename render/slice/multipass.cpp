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
    key.rect = f.clipRect;
    key.pairTileRanges = f.pairTileRanges;
    key.surfaceInSweep = f.surfaceInSweep;
    key.merge = f.mergeSweeps;
    key.minPairs = f.surfaceInSweepMinPairs;
    if (f.reuseClipData && built_ && *built_ == key) {
      g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
      merged_ = mergeFor(f);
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
    rect_ = f.clipRect && f.meshBounds ? clipMeshRect(*f.meshes, *f.meshBounds, *f.camera, f.width, f.height)
                                       : SliceRect{0, 0, f.width, f.height};
    if (f.pairsAtOnce)
      pairsAtOnce(f, cut);
    else
      pairByPair(f, cut);
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
    merged_ = mergeFor(f);
    if (f.tile > 0 || merged_) tileDepths(f);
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
    // The surface layers inside one sweep name their pair; the slices of one sweep test every pair.
    gl::fn().glUniform1i(p.uniform("uInterval"), merged_ && !surfaceMerged_ ? -1 : sweep);
    return true;
  }
  const SliceSurfaceStarts* surfaceStarts() const override {
    return surfaceMerged_ && starts_.count == pairs_ ? &starts_ : nullptr;
  }
  const SliceRect* clipRect() const override { return &rect_; }
  const SliceTileDepths* keptDepths(int sweep, int& first, int& n) const override {
    const int per = tileSplit_ ? 2 : 1;
    if (tiles_.count != pairs_ * per || tiles_.ranges.empty()) return nullptr;
    first = merged_ ? 0 : sweep * per;
    n = merged_ ? pairs_ * per : per;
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
    bool rect = false, pairTileRanges = false, surfaceInSweep = false, merge = false;
    int minPairs = 0;
    bool operator==(const Key&) const = default;
  };
  // Every pair in one sweep: the frame allows it (no surface or skin model), or the surface
  // model draws its layers inside the sweep (at most 8 pairs: one stencil bit each).
  bool mergeFor(const SliceClipFrame& f) {
    surfaceMerged_ = !f.mergeSweeps && f.surfaceInSweep && f.clipSurfaceNormals && pairs_ > 1 && pairs_ <= 8 &&
                     pairs_ >= f.surfaceInSweepMinPairs;
    return f.mergeSweeps || surfaceMerged_;
  }
  // The value of pair k at a pixel without layers: the ray is visible from the near plane on
  // in cut mode (pair 0 = [0, 1] from the near plane), in no pair in probe mode.
  static void noLayerPair(bool cut, int k, float v[4]) {
    const bool whole = cut && k == 0;
    v[0] = whole ? 0.0f : 1.0f;
    v[1] = 1.0f;
    v[2] = -1.0f;
    v[3] = 0.0f;
  }
  void bindPairUniforms(const gl::Program& p, const SliceClipFrame& f, bool cut) {
    const auto& g = gl::fn();
    p.use();
    bindPassTexture(GL_TEXTURE_2D_ARRAY, unit::SliceClip0, layers_.texture(), p, "uLayers");
    g.glUniform1i(p.uniform("uLayerCount"), layers_.layerCount());
    g.glUniform1i(p.uniform("uObjects"), int(f.meshes->size()));
    g.glUniform1i(p.uniform("uIntersection"), f.clip->combine == ClipCombine::Intersection ? 1 : 0);
    g.glUniform1i(p.uniform("uCut"), cut ? 1 : 0);
  }
  // The paper's passes: one fullscreen pass per pair (with clipRect, scissored to rect_ after
  // the pair's layer was cleared to what a pixel without layers holds).
  void pairByPair(const SliceClipFrame& f, bool cut) {
    const auto& g = gl::fn();
    const gl::Program& p = intervals_.program();
    bindPairUniforms(p, f, cut);
    const bool scissor = rect_.x0 != 0 || rect_.y0 != 0 || rect_.x1 != f.width || rect_.y1 != f.height;
    for (int k = 0; k < pairs_; ++k) {
      g.glUniform1i(p.uniform("uInterval"), k);
      if (!scissor) {
        intervals_.run(pairTex_.id(), k, f.width, f.height);
        continue;
      }
      clearPair(k, cut);
      if (rect_.empty()) continue;
      g.glEnable(GL_SCISSOR_TEST);
      g.glScissor(rect_.x0, rect_.y0, rect_.x1 - rect_.x0, rect_.y1 - rect_.y0);
      intervals_.run(pairTex_.id(), k, f.width, f.height);
      g.glDisable(GL_SCISSOR_TEST);
    }
  }
  void clearPair(int k, bool cut) {
    const auto& g = gl::fn();
    if (!pairFbo_) pairFbo_ = gl::Framebuffer::create();
    g.glBindFramebuffer(GL_FRAMEBUFFER, pairFbo_.id());
    g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, pairTex_.id(), 0, k);
    for (int i = 1; i < 8; ++i) g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), 0, 0, 0);
    g.glDrawBuffer(GL_COLOR_ATTACHMENT0);
    float v[4];
    noLayerPair(cut, k, v);
    g.glClearBufferfv(GL_COLOR, 0, v);
  }
  // pairsAtOnce: the pairs 8 at a time, each pass into 8 colour attachments (layers of
  // pairTex_), the walk over the layers once per pixel instead of once per pair; scissored to
  // rect_ with clipRect (every pair's layer cleared first to what a pixel without layers holds).
  void pairsAtOnce(const SliceClipFrame& f, bool cut) {
    const auto& g = gl::fn();
    if (!pairsAtOnce_) pairsAtOnce_ = gl::Program::build(slicePassProgram("multipass-pairs-at-once"));
    if (!pairFbo_) pairFbo_ = gl::Framebuffer::create();
    if (!emptyVao_) emptyVao_ = gl::VertexArray::create();
    const bool whole = rect_.x0 == 0 && rect_.y0 == 0 && rect_.x1 == f.width && rect_.y1 == f.height;
    bindPairUniforms(pairsAtOnce_, f, cut);
    gl::ScopedViewport vp(0, 0, f.width, f.height);
    gl::ScopedEnable depth(GL_DEPTH_TEST, false);
    gl::ScopedEnable blend(GL_BLEND, false);
    for (int first = 0; first < pairs_; first += 8) {
      g.glBindFramebuffer(GL_FRAMEBUFFER, pairFbo_.id());
      GLenum buffers[8];
      for (int i = 0; i < 8; ++i) {
        const bool used = first + i < pairs_;
        g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), used ? pairTex_.id() : 0, 0,
                                    used ? first + i : 0);
        buffers[i] = used ? GLenum(GL_COLOR_ATTACHMENT0 + i) : GL_NONE;
      }
      g.glDrawBuffers(8, buffers);
      gl::checkFramebuffer("multipass pairs at once");
      if (!whole)
        for (int i = 0; i < 8 && first + i < pairs_; ++i) {
          float v[4];
          noLayerPair(cut, first + i, v);
          g.glClearBufferfv(GL_COLOR, i, v);
        }
      if (rect_.empty()) continue;
      g.glUniform1i(pairsAtOnce_.uniform("uFirstPair"), first);
      if (!whole) {
        g.glEnable(GL_SCISSOR_TEST);
        g.glScissor(rect_.x0, rect_.y0, rect_.x1 - rect_.x0, rect_.y1 - rect_.y0);
      }
      g.glBindVertexArray(emptyVao_.id());
      g.glDrawArrays(GL_TRIANGLES, 0, 3);
      g.glBindVertexArray(0);
      if (!whole) g.glDisable(GL_SCISSOR_TEST);
    }
    for (int i = 0; i < 8; ++i) g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), 0, 0, 0);
    g.glDrawBuffer(GL_COLOR_ATTACHMENT0);
  }
  // Per tile and pair, the smallest start and largest end of the pair over the tile's
  // pixels, from the pairs read back (a pixel without the pair holds (1, 1), kept as such:
  // one sweep per pair would keep a fragment at depth 1 there). With pairTileRanges, range 2k
  // is pair k's over the pixels that hold it (start < 1) and range 2k + 1 is (1, 1) where some
  // pixel does not hold it ((2, -1): none), so a tile keeps no slice between its pairs merely
  // because one of its pixels lacks one. Only rect_ is read back: outside it every pixel holds
  // what a pixel without layers does (noLayerPair). With surfaceMerged_ also starts_.
  void tileDepths(const SliceClipFrame& f) {
    const auto& g = gl::fn();
    if (!readFbo_) readFbo_ = gl::Framebuffer::create();
    const SliceRect r = rect_;
    const int rw = std::max(0, r.x1 - r.x0), rh = std::max(0, r.y1 - r.y0);
    std::vector<float> px(size_t(rw) * rh * 3);  // one pair's (z_start, z_end, start layer) at a time
    g.glBindFramebuffer(GL_FRAMEBUFFER, readFbo_.id());
    g.glReadBuffer(GL_COLOR_ATTACHMENT0);
    g.glPixelStorei(GL_PACK_ALIGNMENT, 4);
    const int t = f.tile > 0 ? f.tile : 16;
    const bool split = f.pairTileRanges;
    const int per = split ? 2 : 1;
    tiles_.tilesX = (f.width + t - 1) / t;
    tiles_.tilesY = (f.height + t - 1) / t;
    tiles_.count = pairs_ * per;
    tiles_.ranges.assign(size_t(tiles_.tilesX) * tiles_.tilesY * size_t(tiles_.count), glm::vec2(2.0f, -1.0f));
    starts_ = SliceSurfaceStarts{};
    if (surfaceMerged_) {
      starts_.tilesX = tiles_.tilesX;
      starts_.tilesY = tiles_.tilesY;
      starts_.count = pairs_;
      starts_.ranges.assign(size_t(tiles_.tilesX) * tiles_.tilesY * size_t(pairs_), glm::vec2(2.0f, -1.0f));
    }
    const bool cut = f.clip->mode == ClipMode::Cut;
    auto add = [&](glm::vec2* tileRanges, int k, float zs, float ze) {
      glm::vec2& q = tileRanges[size_t(k) * per + (split && !(zs < 1.0f) ? 1 : 0)];
      q.x = std::min(q.x, zs);
      q.y = std::max(q.y, ze);
    };
    for (int k = 0; k < pairs_; ++k) {
      // The pixels outside rect_: the tiles not wholly inside it.
      float none[4];
      noLayerPair(cut, k, none);
      for (int ty = 0; ty < tiles_.tilesY; ++ty)
        for (int tx = 0; tx < tiles_.tilesX; ++tx) {
          const bool inside = tx * t >= r.x0 && std::min((tx + 1) * t, f.width) <= r.x1 && ty * t >= r.y0 &&
                              std::min((ty + 1) * t, f.height) <= r.y1;
          if (!inside)
            add(&tiles_.ranges[(size_t(ty) * tiles_.tilesX + tx) * size_t(tiles_.count)], k, none[0], none[1]);
        }
      if (rw == 0 || rh == 0) continue;
      g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, pairTex_.id(), 0, k);
      g.glReadPixels(r.x0, r.y0, rw, rh, GL_RGB, GL_FLOAT, px.data());
      for (int y = 0; y < rh; ++y) {
        const float* row = &px[size_t(y) * rw * 3];
        const size_t tileRow = size_t((r.y0 + y) / t) * tiles_.tilesX;
        for (int x = 0; x < rw; ++x) {
          const float zs = row[x * 3], ze = row[x * 3 + 1], layer = row[x * 3 + 2];
          const size_t tile = tileRow + size_t((r.x0 + x) / t);
          add(&tiles_.ranges[tile * size_t(tiles_.count)], k, zs, ze);
          if (surfaceMerged_ && layer >= 0.0f && zs > 0.0f && zs < 1.0f) {
            glm::vec2& s = starts_.ranges[tile * size_t(pairs_) + size_t(k)];
            s.x = std::min(s.x, zs);
            s.y = std::max(s.y, zs);
          }
        }
      }
    }
    g.glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, 0, 0, 0);
    g.glBindFramebuffer(GL_FRAMEBUFFER, f.compositeFbo);
    if (f.tile == 0) tiles_ = SliceTileDepths{};  // only the surface starts were asked for
    tileSplit_ = split;
  }
  std::optional<Key> built_;  // what layers_, pairTex_ and tiles_ hold
  SliceTileDepths tiles_;
  gl::Framebuffer readFbo_;  // tileDepths: one pair layer at a time
  DepthLayers layers_;
  FullscreenPass intervals_;
  gl::Texture pairTex_;  // RGBA32F per pair: z_start, z_end, start layer (-1: near plane)
  int pairs_ = 0, pairCap_ = 0, pw_ = 0, ph_ = 0;
  bool normals_ = false;
  bool merged_ = false;         // every pair in one sweep
  bool surfaceMerged_ = false;  // and the surface model's layers drawn inside it (starts_)
  bool tileSplit_ = false;      // tiles_ holds two ranges a pair (pairTileRanges)
  SliceRect rect_;              // where the clip meshes' fragments can be (the whole window without clipRect)
  SliceSurfaceStarts starts_;
  gl::Program pairsAtOnce_;  // slice/multipass_pairs.frag with INCISE_PAIRS_AT_ONCE
  gl::Framebuffer pairFbo_;
  gl::VertexArray emptyVao_;
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeMultipass() { return std::make_unique<Multipass>(); }

}  // namespace incise::slice
