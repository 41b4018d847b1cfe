#include "render/slice/slice_renderer.h"

#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

#include "render/common/gl_binding.h"
#include "render/common/tagging_block.h"
#include "render/common/units.h"
#include "render/feature_matrix.h"
#include "render/slice/slice_params.h"
#include "render/slice/slice_stack.h"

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

// The pixels slice k can touch: the slice plane's intersection with the volume's box (and
// the exploded part's) in window coordinates, covered by up to kScissorBands scissor boxes,
// one per band of rows (disjoint: no pixel is drawn twice), each the polygon's extent in its
// rows with one pixel of margin. Fragments outside sample outside the volume and are
// discarded, so the boxes change no pixel: they only spare llvmpipe their shading (the slice
// quad covers the viewport; an oblique slice through a flat CT is a thin diagonal band).
constexpr int kScissorBands = 8;
}  // namespace

struct SliceScissors {
  std::vector<glm::ivec4> rects;            // x, y, w, h
  std::vector<std::pair<int, int>> ranges;  // per slice: first rect, count (0: the slice misses the volume)
};

namespace {

SliceScissors sliceScissors(const Scene& scene, const VolumeData& data, const slice::SliceStack& stack) {
  const int w = scene.render.width, h = scene.render.height;
  const glm::dmat4 view = scene.camera.view();
  const glm::dmat4 proj = scene.camera.projectionMatrix(double(w) / h);
  std::vector<std::array<glm::dvec3, 8>> boxes;  // eye-space corners
  auto addBox = [&](const glm::dvec3& offset) {
    std::array<glm::dvec3, 8> c;
    for (int i = 0; i < 8; ++i) {
      const glm::dvec3 idx((i & 1) ? data.grid.dims.x - 0.5 : -0.5, (i & 2) ? data.grid.dims.y - 0.5 : -0.5,
                           (i & 4) ? data.grid.dims.z - 0.5 : -0.5);
      c[size_t(i)] = glm::dvec3(view * glm::dvec4(data.grid.toWorld(idx) + offset, 1.0));
    }
    boxes.push_back(c);
  };
  addBox(glm::dvec3(0.0));
  if (scene.clip.exploded()) addBox(scene.clip.explodeOffsetMm);
  static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                        {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  SliceScissors out;
  out.ranges.assign(size_t(stack.slices), {0, 0});
  std::vector<std::vector<glm::dvec2>> polygons;  // window-space vertices of each box's cross-section
  for (int k = 0; k < stack.slices; ++k) {
    const double ze = -(stack.zMin + (k + 0.5) * stack.dx);  // eye z of the slice plane
    polygons.clear();
    double y0 = 1e300, y1 = -1e300;
    for (const auto& c : boxes) {
      std::vector<glm::dvec2> poly;
      auto addPoint = [&](const glm::dvec3& e) {
        const glm::dvec4 q = proj * glm::dvec4(e, 1.0);
        if (!(q.w > 0.0)) return;
        poly.emplace_back((q.x / q.w * 0.5 + 0.5) * w, (q.y / q.w * 0.5 + 0.5) * h);
        y0 = std::min(y0, poly.back().y);
        y1 = std::max(y1, poly.back().y);
      };
      for (const auto& e : kEdges) {
        const glm::dvec3 a = c[size_t(e[0])], b = c[size_t(e[1])];
        if ((a.z - ze) * (b.z - ze) > 0.0) continue;  // the edge does not cross the plane
        if (a.z == b.z) {
          addPoint(a);
          addPoint(b);
        } else {
          addPoint(a + (ze - a.z) / (b.z - a.z) * (b - a));
        }
      }
      if (!poly.empty()) polygons.push_back(std::move(poly));
    }
    if (polygons.empty()) continue;
    const int r0 = std::max(0, int(std::floor(y0)) - 1), r1 = std::min(h, int(std::ceil(y1)) + 1);
    if (r1 <= r0) continue;
    // The polygons' x extent over rows [ya, yb]: their vertices there and, as every chord of
    // a convex polygon lies inside it and its edges are among the chords, the chords' crossings
    // of ya and yb.
    auto extent = [&](double ya, double yb, double& xa, double& xb) {
      xa = 1e300;
      xb = -1e300;
      for (const auto& poly : polygons)
        for (size_t i = 0; i < poly.size(); ++i) {
          if (poly[i].y >= ya && poly[i].y <= yb) {
            xa = std::min(xa, poly[i].x);
            xb = std::max(xb, poly[i].x);
          }
          for (size_t j = i + 1; j < poly.size(); ++j)
            for (double yc : {ya, yb}) {
              const glm::dvec2 p = poly[i], q = poly[j];
              if ((p.y - yc) * (q.y - yc) > 0.0 || p.y == q.y) continue;
              const double x = p.x + (yc - p.y) / (q.y - p.y) * (q.x - p.x);
              xa = std::min(xa, x);
              xb = std::max(xb, x);
            }
        }
    };
    const int first = int(out.rects.size());
    const int bands = std::min(kScissorBands, r1 - r0);
    for (int b = 0; b < bands; ++b) {
      const int ra = r0 + (r1 - r0) * b / bands, rb = r0 + (r1 - r0) * (b + 1) / bands;
      double xa, xb;
      extent(ra - 1.0, rb + 1.0, xa, xb);
      if (!(xb >= xa)) continue;
      const int ix0 = std::max(0, int(std::floor(xa)) - 1), ix1 = std::min(w, int(std::ceil(xb)) + 1);
      if (ix1 > ix0 && rb > ra) out.rects.emplace_back(ix0, ra, ix1 - ix0, rb - ra);
    }
    out.ranges[size_t(k)] = {first, int(out.rects.size()) - first};
  }
  return out;
}

// levers_.tiles: masks of kTile x kTile pixel tiles per slice (row-major from the window's
// bottom left, as gl_FragCoord and the scissor), merged into scissor boxes. A draw call
// costs llvmpipe about as much as rasterizing 4-16 tiles of fragments that are then
// discarded (the CT of bench_table1, loaded: ~100 us a draw with its scissor change, ~26 ns
// a discarded fragment; 8 row bands per slice were slower than 1), so boxes are merged
// where that leaves out fewer than kTilesPerDraw tiles.
constexpr int kTile = 16;
constexpr int kTilesPerDraw = 8;

struct TileGrid {
  int tilesX = 0, tilesY = 0;
  size_t perSlice() const { return size_t(tilesX) * tilesY; }
};
TileGrid tileGrid(int w, int h) { return {(w + kTile - 1) / kTile, (h + kTile - 1) / kTile}; }

// The window depth of slice k's fragments: the slice is a plane of constant eye depth, drawn
// at the float zEye the renderer passes (drawSlices).
double sliceWindowDepth(const glm::dmat4& proj, const slice::SliceStack& stack, int k) {
  const double ze = double(float(stack.zMin + (k + 0.5) * stack.dx));
  const glm::dvec4 c = proj * glm::dvec4(0.0, 0.0, -ze, 1.0);
  return 0.5 * c.z / c.w + 0.5;
}

// Disjoint scissor boxes covering the marked tiles of each slice (`mask`: slices x tiles):
// per tile row the marked runs (gaps of up to kTilesPerDraw tiles bridged), single runs of
// consecutive rows merged into one box while that adds at most kTilesPerDraw tiles.
SliceScissors scissorsFromTiles(const std::vector<uint8_t>& mask, const TileGrid& g, int slices, int w, int h) {
  SliceScissors out;
  out.ranges.assign(size_t(slices), {0, 0});
  auto emit = [&](int tx0, int tx1, int ty0, int ty1) {  // tiles [tx0, tx1] x [ty0, ty1]
    const int x = tx0 * kTile, y = ty0 * kTile;
    out.rects.emplace_back(x, y, std::min(w, (tx1 + 1) * kTile) - x, std::min(h, (ty1 + 1) * kTile) - y);
  };
  std::vector<std::pair<int, int>> runs;
  for (int k = 0; k < slices; ++k) {
    const uint8_t* m = &mask[size_t(k) * g.perSlice()];
    const int first = int(out.rects.size());
    bool open = false;
    int cx0 = 0, cx1 = 0, cy0 = 0, cy1 = 0;
    long covered = 0;  // marked-or-bridged tiles of the open box's rows
    for (int ty = 0; ty < g.tilesY; ++ty) {
      runs.clear();
      for (int tx = 0; tx < g.tilesX; ++tx) {
        if (!m[size_t(ty) * g.tilesX + tx]) continue;
        if (!runs.empty() && tx - runs.back().second - 1 <= kTilesPerDraw)
          runs.back().second = tx;
        else
          runs.emplace_back(tx, tx);
      }
      if (runs.size() == 1) {
        const auto [a, b] = runs.front();
        if (open) {
          const int ux0 = std::min(cx0, a), ux1 = std::max(cx1, b);
          const long merged = long(ux1 - ux0 + 1) * (ty - cy0 + 1);
          if (merged - (covered + (b - a + 1)) <= kTilesPerDraw) {
            cx0 = ux0;
            cx1 = ux1;
            cy1 = ty;
            covered += b - a + 1;
            continue;
          }
          emit(cx0, cx1, cy0, cy1);
        }
        open = true;
        cx0 = a;
        cx1 = b;
        cy0 = cy1 = ty;
        covered = b - a + 1;
        continue;
      }
      if (open) emit(cx0, cx1, cy0, cy1);
      open = false;
      for (const auto& [a, b] : runs) emit(a, b, ty, ty);
    }
    if (open) emit(cx0, cx1, cy0, cy1);
    out.ranges[size_t(k)] = {first, int(out.rects.size()) - first};
  }
  return out;
}

// Marks in `mask` (slices x tiles) the tiles that the cross-section of a box (`world`: its 8
// corners, a box in index space) covers on each slice, with a pixel of margin. A slice plane
// has one eye depth, so its projection is a scaled copy: the projected cross-section's bounding
// box holds every pixel whose fragment samples inside the box.
void markBox(std::vector<uint8_t>& mask, const TileGrid& g, const slice::SliceStack& stack, const glm::dmat4& view,
             const glm::dmat4& proj, int w, int h, const std::array<glm::dvec3, 8>& world) {
  std::array<glm::dvec3, 8> c;
  double d0 = 1e300, d1 = -1e300;
  for (size_t i = 0; i < 8; ++i) {
    c[i] = glm::dvec3(view * glm::dvec4(world[i], 1.0));
    d0 = std::min(d0, -c[i].z);
    d1 = std::max(d1, -c[i].z);
  }
  const int k0 = std::max(0, int(std::ceil((d0 - stack.zMin) / stack.dx - 0.5)));
  const int k1 = std::min(stack.slices - 1, int(std::floor((d1 - stack.zMin) / stack.dx - 0.5)));
  static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                        {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int k = k0; k <= k1; ++k) {
    const double ze = -double(float(stack.zMin + (k + 0.5) * stack.dx));
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    auto addPoint = [&](const glm::dvec3& e) {
      const glm::dvec4 q = proj * glm::dvec4(e, 1.0);
      if (!(q.w > 0.0)) return;
      const double x = (q.x / q.w * 0.5 + 0.5) * w, y = (q.y / q.w * 0.5 + 0.5) * h;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    };
    for (const auto& e : kEdges) {
      const glm::dvec3 a = c[size_t(e[0])], b = c[size_t(e[1])];
      if ((a.z - ze) * (b.z - ze) > 0.0) continue;
      if (a.z == b.z) {
        addPoint(a);
        addPoint(b);
      } else {
        addPoint(a + (ze - a.z) / (b.z - a.z) * (b - a));
      }
    }
    if (!(x1 >= x0)) continue;
    const int tx0 = std::max(0, int(std::floor((x0 - 1.0) / kTile)));
    const int tx1 = std::min(g.tilesX - 1, int(std::floor((x1 + 1.0) / kTile)));
    const int ty0 = std::max(0, int(std::floor((y0 - 1.0) / kTile)));
    const int ty1 = std::min(g.tilesY - 1, int(std::floor((y1 + 1.0) / kTile)));
    uint8_t* m = &mask[size_t(k) * g.perSlice()];
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) m[size_t(ty) * g.tilesX + tx] = 1;
  }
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
  d.hooks["clip_surface"] = k.has(Feature::ClipImpregnation) ? "common/clip_surface_impregnation.glsl"
                            : k.has(Feature::ClipSkin)       ? "common/clip_surface_skin.glsl"
                                                             : "common/clip_surface_none.glsl";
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
  refuseBeyondSliceCapacity(scene);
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
                    Feature::ClipSurface, Feature::ClipSkin, Feature::Tagging, Feature::SmoothSegments})
    if (all.has(f)) v.key = v.key.with(f);
  return v;
}

gl::ProgramDesc SliceRenderer::surfaceProgramDesc(VariantKey key, bool faces) {
  gl::ProgramDesc d;
  d.fragment = "slice/clip_surface_layer.frag";
  d.defines = variantDefines(key) + (faces ? "#define INCISE_SLICE_FACE_SURFACE\n" : "");
  d.label = faces ? "slice-clip-surface-faces" : "slice-clip-surface";
  return d;
}

gl::ProgramDesc SliceRenderer::sweepSurfaceProgramDesc(VariantKey key) {
  gl::ProgramDesc d = surfaceProgramDesc(key, false);
  d.vertex = "slice/slice.vert";
  d.defines += "#define INCISE_SLICE_LAYER_IN_SWEEP\n";
  d.label = "slice-clip-surface-in-sweep";
  return d;
}

std::vector<SliceVariant> SliceRenderer::supportedVariants() {
  // Generated from the slice technique list: no clip with every lighting (central or
  // precomputed gradients, gradient opacity), every technique unlit and lit, plus the clip surface models
  // that the slice renderer draws (impregnation but with voxel-binary, the surface model with the techniques
  // that sweep the interval a clip surface starts in on its own, skin with every technique).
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
    if (t != ClipTechnique::None && t != ClipTechnique::VoxelBinary)  // a binary mask has no distance
      v.push_back({snippet, lit.with(Feature::ClipImpregnation)});
    if (t == ClipTechnique::Multipass || t == ClipTechnique::TwoPass || t == ClipTechnique::DepthShift ||
        t == ClipTechnique::SingleBoundary || t == ClipTechnique::ShadowTest)
      v.push_back({snippet, lit.with(Feature::ClipSurface)});
    if (t != ClipTechnique::None) v.push_back({snippet, lit.with(Feature::ClipSkin)});  // skin needs a clip
  }
  // Volume tagging (plain, smooth boundaries, lit) without a clip and with a voxel clip.
  const VariantKey tagged = VariantKey{}.with(Feature::Tagging);
  for (const char* snippet : {"slice/clip_none.glsl", "slice/clip_voxel.glsl"})
    for (VariantKey k : {tagged, tagged.with(Feature::SmoothSegments), tagged.with(Feature::Shading)})
      v.push_back({snippet, k});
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

void SliceRenderer::ensureTarget(int w, int h, bool stencil) {
  stencil = stencil || stencil_;
  if (w == width_ && h == height_ && stencil == stencil_) return;
  const auto& g = gl::fn();
  colour_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, colour_.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, w, h);
  depth_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_2D, depth_.id());
  g.glTexStorage2D(GL_TEXTURE_2D, 1, stencil ? GL_DEPTH32F_STENCIL8 : GL_DEPTH_COMPONENT32F, w, h);
  g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, colour_.id(), 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, 0, 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, 0, 0);
  g.glFramebufferTexture(GL_FRAMEBUFFER, stencil ? GL_DEPTH_STENCIL_ATTACHMENT : GL_DEPTH_ATTACHMENT, depth_.id(), 0);
  stencil_ = stencil;
  gl::checkFramebuffer("slice compositing target");
  width_ = w;
  height_ = h;
}

SliceClipTechnique* SliceRenderer::technique(const Scene& scene) {
  const ClipTechnique tech = scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None;
  if (tech == ClipTechnique::None) return nullptr;
  auto& slot = techniques_[{tech, scene.clip.mode}];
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
    meshBounds_.clear();
    for (const auto& m : clip.meshes) {
      meshes_.push_back(std::make_unique<GpuMesh>(m));
      std::array<glm::dvec3, 2> b{glm::dvec3(0.0), glm::dvec3(0.0)};
      if (!m.vertices.empty()) m.bounds(b[0], b[1]);
      meshBounds_.push_back(b);
    }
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
  if (stencil_) {
    const GLint zero = 0;
    g.glStencilMask(0xFF);
    g.glClearBufferiv(GL_STENCIL, 0, &zero);
  }
}

void SliceRenderer::bindUnder() {
  const auto& g = gl::fn();
  g.glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  g.glDrawBuffer(GL_COLOR_ATTACHMENT0);
  g.glEnable(GL_BLEND);
  g.glBlendFuncSeparate(GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);  // front-to-back "under"
  g.glBindVertexArray(vao_.id());
}

void SliceRenderer::drawClipSurface(SliceClipTechnique& technique, int sweep, VariantKey key, const Scene& scene,
                                    const VolumeData& data) {
  const bool faces = scene.clip.technique != ClipTechnique::Multipass;
  const uint64_t id = uint64_t(key.bits) * 2 + (faces ? 1 : 0);
  auto it = surfaces_.find(id);
  if (it == surfaces_.end()) it = surfaces_.emplace(id, gl::Program::build(surfaceProgramDesc(key, faces))).first;
  const gl::Program& surface = it->second;
  surface.use();
  if (key.has(Feature::SmoothSegments)) tagging_.bind(scene, data, key, surface, textures_);  // its uniforms
  if (!technique.bindClipSurface(sweep, surface)) return;  // no interval of this sweep starts on a clip surface
  bindVolumeAndTransfer(textures_);
  bindUnder();
  const auto& g = gl::fn();
  g.glDisable(GL_DEPTH_TEST);
  // levers_.clipRect: outside the clip meshes' rectangle no pair starts on a clip surface, so
  // every fragment there is discarded.
  const SliceRect* r = levers_.clipRect ? technique.clipRect() : nullptr;
  if (r && r->empty()) return;
  if (r) {
    g.glEnable(GL_SCISSOR_TEST);
    g.glScissor(r->x0, r->y0, r->x1 - r->x0, r->y1 - r->y0);
  }
  g.glDrawArrays(GL_TRIANGLES, 0, 3);
  if (r) g.glDisable(GL_SCISSOR_TEST);
}

void SliceRenderer::drawSlicesWithSurfaceLayers(const gl::Program& prog, const slice::SliceStack& stack,
                                                const SliceScissors* scissors, SliceClipTechnique& technique,
                                                VariantKey key, const Scene& scene, const VolumeData& data,
                                                const std::vector<SliceScissors>& layers,
                                                const std::vector<std::vector<glm::ivec4>>& final) {
  const auto& g = gl::fn();
  auto it = sweepSurfaces_.find(key.bits);
  if (it == sweepSurfaces_.end())
    it = sweepSurfaces_.emplace(key.bits, gl::Program::build(sweepSurfaceProgramDesc(key))).first;
  const gl::Program& surface = it->second;
  surface.use();
  if (key.has(Feature::SmoothSegments)) tagging_.bind(scene, data, key, surface, textures_);  // its uniforms
  technique.bindClipSurface(0, surface);  // the pairs and the layers' normals (the slices' units too)
  const GLint layerZ = surface.uniform("zEye"), layerPair = surface.uniform("uInterval");
  const GLint layerFinal = surface.uniform("uFinal");
  g.glUniform1i(layerFinal, 0);
  bindUnder();
  prog.use();
  bindVolumeAndTransfer(textures_);
  bindTexture(unit::Occupancy, GL_TEXTURE_3D, textures_.occupancy());
  const GLint zLoc = prog.uniform("zEye");
  // Pair k's layer at a pixel is drawn once (stencil bit k), at the first slice whose fragment
  // there lies at or behind the pair's start (slice/clip_surface_layer.frag compares with the
  // fragment's own depth): after every fragment of the pairs before k (all in front of that
  // start) and before every fragment of pair k, as in one sweep per pair.
  auto drawLayer = [&](int k, const glm::ivec4& b) {
    g.glStencilFunc(GL_NOTEQUAL, 0xFF, 1u << k);
    g.glStencilMask(1u << k);
    g.glScissor(b.x, b.y, b.z, b.w);
    g.glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  };
  g.glEnable(GL_SCISSOR_TEST);
  g.glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  const int pairs = int(layers.size());
  for (int j = 0; j < stack.slices; ++j) {
    const float zEye = float(stack.zMin + (j + 0.5) * stack.dx);
    bool any = false;
    for (int k = 0; k < pairs && !any; ++k) any = layers[size_t(k)].ranges[size_t(j)].second > 0;
    if (any) {
      surface.use();
      g.glUniform1f(layerZ, zEye);
      g.glEnable(GL_STENCIL_TEST);
      for (int k = 0; k < pairs; ++k) {
        const auto [first, count] = layers[size_t(k)].ranges[size_t(j)];
        if (count == 0) continue;
        g.glUniform1i(layerPair, k);
        for (int r = first; r < first + count; ++r) drawLayer(k, layers[size_t(k)].rects[size_t(r)]);
      }
      g.glDisable(GL_STENCIL_TEST);
      prog.use();
    }
    if (scissors && scissors->ranges[size_t(j)].second == 0) continue;
    g.glUniform1f(zLoc, zEye);
    if (!scissors) {
      g.glScissor(0, 0, width_, height_);
      g.glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      continue;
    }
    const auto [first, count] = scissors->ranges[size_t(j)];
    for (int r = first; r < first + count; ++r) {
      const glm::ivec4& b = scissors->rects[size_t(r)];
      g.glScissor(b.x, b.y, b.z, b.w);
      g.glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    }
  }
  // The layers no slice reached (behind the last slice): in pair order, every one not drawn.
  surface.use();
  g.glUniform1i(layerFinal, 1);
  g.glUniform1f(layerZ, float(stack.zMin + (std::max(stack.slices, 1) - 0.5) * stack.dx));
  g.glEnable(GL_STENCIL_TEST);
  for (int k = 0; k < pairs; ++k) {
    g.glUniform1i(layerPair, k);
    for (const glm::ivec4& b : final[size_t(k)]) drawLayer(k, b);
  }
  g.glDisable(GL_STENCIL_TEST);
  g.glStencilMask(0xFF);
  g.glStencilFunc(GL_ALWAYS, 0, 0xFF);
  g.glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  g.glDisable(GL_SCISSOR_TEST);
}

void SliceRenderer::drawSlices(const gl::Program& prog, const slice::SliceStack& stack, const SliceScissors* scissors) {
  const auto& g = gl::fn();
  bindUnder();
  prog.use();
  bindVolumeAndTransfer(textures_);
  bindTexture(unit::Occupancy, GL_TEXTURE_3D, textures_.occupancy());
  const GLint zLoc = prog.uniform("zEye");
  if (scissors) g.glEnable(GL_SCISSOR_TEST);
  for (int k = 0; k < stack.slices; ++k) {
    if (scissors && scissors->ranges[size_t(k)].second == 0) continue;  // the slice misses the volume
    g.glUniform1f(zLoc, float(stack.zMin + (k + 0.5) * stack.dx));
    if (!scissors) {
      g.glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      continue;
    }
    const auto [first, count] = scissors->ranges[size_t(k)];
    for (int r = first; r < first + count; ++r) {
      const glm::ivec4& b = scissors->rects[size_t(r)];
      g.glScissor(b.x, b.y, b.z, b.w);
      g.glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    }
  }
  if (scissors) g.glDisable(GL_SCISSOR_TEST);
}

std::vector<uint8_t> SliceRenderer::occupiedTiles(const Scene& scene, const VolumeData& data,
                                                  const slice::SliceStack& stack, bool occupancy) {
  const int w = scene.render.width, h = scene.render.height;
  const TileGrid g = tileGrid(w, h);
  std::vector<uint8_t> mask(g.perSlice() * size_t(stack.slices), 0);
  const glm::dmat4 view = scene.camera.view();
  const glm::dmat4 proj = scene.camera.projectionMatrix(double(w) / h);
  const glm::ivec3 d = data.grid.dims;
  // Cells of S^3 bricks (at most ~24 a side, so that the CPU work stays bounded for large
  // volumes): a cell is marked if one of its bricks is occupied; without occupancy the one
  // cell is the volume box. Each cell's box in index space, with 0.05 voxel of margin (the
  // fragments' interpolated positions are float), clamped to the volume's [-0.5, dims - 0.5].
  glm::ivec3 nb(1), cell = d + 1;
  int S = 1;
  if (occupancy) {
    const glm::ivec3 bricks = textures_.brickDims();
    occupied_.assign(size_t(bricks.x) * bricks.y * bricks.z, 0);
    const auto& gf = gl::fn();
    gf.glBindTexture(GL_TEXTURE_3D, textures_.occupancy());
    gf.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    gf.glGetTexImage(GL_TEXTURE_3D, 0, GL_RED, GL_UNSIGNED_BYTE, occupied_.data());
    gf.glPixelStorei(GL_PACK_ALIGNMENT, 4);  // the default again
    S = std::max(1, (std::max({bricks.x, bricks.y, bricks.z}) + 23) / 24);
    nb = (bricks + S - 1) / S;
    cell = glm::ivec3(S * kBrickSize);
    std::vector<uint8_t> cells(size_t(nb.x) * nb.y * nb.z, 0);
    for (int z = 0; z < bricks.z; ++z)
      for (int y = 0; y < bricks.y; ++y)
        for (int x = 0; x < bricks.x; ++x)
          if (occupied_[(size_t(z) * bricks.y + y) * bricks.x + x])
            cells[(size_t(z / S) * nb.y + y / S) * nb.x + x / S] = 1;
    occupied_ = std::move(cells);
  } else {
    occupied_.assign(1, 1);
  }
  const double margin = 0.05;
  std::vector<glm::dvec3> offsets{glm::dvec3(0.0)};
  if (scene.clip.exploded()) offsets.push_back(scene.clip.explodeOffsetMm);
  for (int z = 0; z < nb.z; ++z)
    for (int y = 0; y < nb.y; ++y)
      for (int x = 0; x < nb.x; ++x) {
        if (!occupied_[(size_t(z) * nb.y + y) * nb.x + x]) continue;
        const glm::dvec3 c(x, y, z);
        const glm::dvec3 lo = glm::max(glm::dvec3(-0.5 - margin), c * glm::dvec3(cell) - 0.5 - margin);
        const glm::dvec3 hi = glm::min(glm::dvec3(d) - 0.5 + margin, (c + 1.0) * glm::dvec3(cell) - 0.5 + margin);
        for (const glm::dvec3& off : offsets) {
          std::array<glm::dvec3, 8> world;
          for (int i = 0; i < 8; ++i)
            world[size_t(i)] =
                data.grid.toWorld(glm::dvec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z)) +
                off;
          markBox(mask, g, stack, view, proj, w, h, world);
        }
      }
  return mask;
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

ImageRGBA SliceRenderer::render(const Scene& given, const VolumeData& data, const GlClipGeometry& clip,
                                RenderReport* report) {
  const auto setupStart = Clock::now();
  // The far plane bounds no ray (docs/conventions.md): drawn with it moved behind the volume.
  std::optional<Scene> moved;
  if (const Camera camera = slice::sliceCamera(given, data); camera.farMm != given.camera.farMm) {
    moved = given;
    moved->camera = camera;
  }
  const Scene& scene = moved ? *moved : given;
  const int w = scene.render.width, h = scene.render.height;
  SliceVariant variant = variantFor(scene);  // throws for what this renderer cannot draw
  // As the ray caster: without a label map tagging changes nothing (a warning says so), and
  // smooth boundaries need the segments' distance fields.
  if (!data.labels) variant.key = variant.key.without(Feature::Tagging).without(Feature::SmoothSegments);
  if (data.distanceLabels.empty()) variant.key = variant.key.without(Feature::SmoothSegments);
  const bool tagging = variant.key.has(Feature::Tagging);
  textures_.update(data, scene.tf, tagging);
  if (levers_.emptySpace) textures_.updateOccupancy(data, TaggingBlock::transferFunctions(scene));
  const bool layersInSweep = levers_.surfaceInSweep && levers_.oneSweep && variant.key.has(Feature::ClipSurface) &&
                             scene.clip.enabled() && scene.clip.technique == ClipTechnique::Multipass;
  ensureTarget(w, h, layersInSweep);
  SliceClipTechnique* tech = technique(scene);
  std::vector<ClipMeshInstance> instances = clipInstances(scene, clip);
  const gl::Program& prog = program(variant);
  const double setupMs = msSince(setupStart);

  const auto frameStart = Clock::now();
  const slice::SliceStack stack = slice::sliceStack(scene, data);
  gl::ScopedViewport viewport(0, 0, w, h);
  clearTarget(w, h);
  const bool surfaceModel = variant.key.has(Feature::ClipSurface);
  const bool skinModel = variant.key.has(Feature::ClipSkin);
  // The impregnation layer of clip meshes: the clip surface each interval starts on, like
  // the skin's, but every fragment of the layer reads it, so multipass may merge its sweeps.
  const bool meshLayer = variant.key.has(Feature::ClipImpregnation) && !instances.empty();
  SliceClipFrame frame{&scene.clip,
                       &instances,
                       clip.volume ? &*clip.volume : nullptr,
                       &scene.camera,
                       w,
                       h,
                       fbo_.id(),
                       surfaceModel || skinModel || meshLayer,
                       levers_.oneSweep && !surfaceModel && !skinModel,
                       levers_.reuseClipData,
                       clip.id,
                       levers_.scissors && levers_.tiles && levers_.clipTiles ? kTile : 0};
  frame.meshBounds = &meshBounds_;
  frame.clipRect = levers_.clipRect;
  frame.pairsAtOnce = levers_.pairsAtOnce;
  frame.pairTileRanges = levers_.pairTileRanges;
  frame.surfaceInSweep = layersInSweep;
  frame.surfaceInSweepMinPairs = levers_.surfaceInSweepMinPairs;
  const int sweeps = tech ? tech->prepare(frame) : 1;
  // levers_.surfaceInSweep: the surface model's layers inside multipass's one sweep.
  const SliceSurfaceStarts* starts = surfaceModel && sweeps == 1 && tech ? tech->surfaceStarts() : nullptr;
  stats_ = SliceFrameStats{};
  stats_.sweeps = sweeps;
  if (const SliceRect* r = tech ? tech->clipRect() : nullptr) stats_.clipRect = *r;

  uploadBlock(params_, block::SliceParams, slice::sliceParams(scene, data, stack.dx));
  prog.use();
  if (variant.key.has(Feature::Shading))
    shading_.bind(scene, data, variant.key, prog, textures_);             // block::Shading and the gradient texture
  if (tagging) tagging_.bind(scene, data, variant.key, prog, textures_);  // block::SegmentStyles, labels, tables
  const glm::vec3 bricks(glm::dvec3(data.grid.dims) / double(kBrickSize));
  const bool skipEmpty = levers_.emptySpace && textures_.occupancy();
  gl::fn().glUniform4f(prog.uniform("uBricks"), bricks.x, bricks.y, bricks.z, skipEmpty ? 1.0f : 0.0f);
  const bool tiles = levers_.scissors && levers_.tiles;
  SliceScissors scissors = levers_.scissors && !tiles ? sliceScissors(scene, data, stack) : SliceScissors{};
  const std::vector<uint8_t> occupied = tiles ? occupiedTiles(scene, data, stack, skipEmpty) : std::vector<uint8_t>{};
  const TileGrid grid = tileGrid(w, h);
  // Sweep s's boxes: the occupied tiles, less those whose pixels the clip test discards at
  // the slice's depth (SliceClipTechnique::keptDepths); a window-depth margin of 2e-6 covers
  // the float rounding of the fragments' depth (the pairs' depths are stored floats).
  auto tileScissors = [&](int sweep) {
    int first = 0, n = 0;
    const SliceTileDepths* depths = tech && frame.tile ? tech->keptDepths(sweep, first, n) : nullptr;
    if (depths && (depths->tilesX != grid.tilesX || depths->tilesY != grid.tilesY)) depths = nullptr;
    if (!depths) return scissorsFromTiles(occupied, grid, stack.slices, w, h);
    std::vector<uint8_t> mask = occupied;
    const glm::dmat4 proj = scene.camera.projectionMatrix(double(w) / h);
    for (int k = 0; k < stack.slices; ++k) {
      const double z = sliceWindowDepth(proj, stack, k), eps = 2e-6;
      uint8_t* m = &mask[size_t(k) * grid.perSlice()];
      for (size_t t = 0; t < grid.perSlice(); ++t) {
        if (!m[t]) continue;
        bool kept = false;
        for (int i = first; i < first + n && !kept; ++i) {
          const glm::vec2 r = depths->ranges[t * size_t(depths->count) + size_t(i)];
          kept = double(r.x) - eps <= z && z <= double(r.y) + eps;
        }
        m[t] = kept ? 1 : 0;
      }
    }
    return scissorsFromTiles(mask, grid, stack.slices, w, h);
  };
  // The surface layers in the sweep: per pair k and slice j the tiles where some pixel's pair k
  // may start between slice j - 1 and slice j (the first slice at or behind the start draws
  // the layer there; the 2e-6 window-depth margin covers the fragments' float depth), and the
  // tiles where it may start behind the last slice.
  std::vector<SliceScissors> layerBoxes;
  std::vector<std::vector<glm::ivec4>> finalBoxes;
  if (starts && (starts->tilesX != grid.tilesX || starts->tilesY != grid.tilesY)) starts = nullptr;
  stats_.surfaceInSweep = starts != nullptr;
  if (starts) {
    const glm::dmat4 proj = scene.camera.projectionMatrix(double(w) / h);
    std::vector<double> z(size_t(stack.slices));
    for (int j = 0; j < stack.slices; ++j) z[size_t(j)] = sliceWindowDepth(proj, stack, j);
    const double eps = 2e-6;
    std::vector<uint8_t> mask(grid.perSlice() * size_t(stack.slices));
    for (int k = 0; k < starts->count; ++k) {
      std::fill(mask.begin(), mask.end(), uint8_t(0));
      std::vector<uint8_t> last(grid.perSlice(), 0);
      for (size_t t = 0; t < grid.perSlice(); ++t) {
        const glm::vec2 r = starts->ranges[t * size_t(starts->count) + size_t(k)];
        if (!(r.x <= r.y)) continue;  // no pixel of the tile starts pair k on a clip surface
        for (int j = 0; j < stack.slices; ++j) {
          if (double(r.x) - eps > z[size_t(j)]) continue;               // every start lies behind slice j
          if (j > 0 && !(double(r.y) + eps > z[size_t(j - 1)])) break;  // every start lies before slice j - 1
          mask[size_t(j) * grid.perSlice() + t] = 1;
        }
        last[t] = stack.slices == 0 || double(r.y) + eps > z.back() ? 1 : 0;
      }
      layerBoxes.push_back(scissorsFromTiles(mask, grid, stack.slices, w, h));
      const SliceScissors f = scissorsFromTiles(last, grid, 1, w, h);
      finalBoxes.push_back(f.rects);
    }
  }
  for (int s = 0; s < sweeps; ++s) {
    // The surface model (5.5): the clip surface the intervals of sweep s start on, a lit
    // layer composited "under" what is in front of it and before that sweep's slices.
    if (surfaceModel && !starts) drawClipSurface(*tech, s, variant.key, scene, data);
    // A technique may draw its clip faces here, so the slices' state is set after it.
    if (tech)
      tech->beginSweep(s, prog, frame);
    else
      gl::fn().glDisable(GL_DEPTH_TEST);
    // The skin model (5.2): the slices light the first fragment after the surface that sweep
    // s's intervals start on (the voxel techniques find it themselves). The impregnation
    // layer of clip meshes (5.2-5.4) measures its distance from that surface.
    if (skinModel || meshLayer) {
      prog.use();
      const bool on = tech->bindClipSurface(s, prog);
      gl::fn().glUniform1i(prog.uniform("uEntrySurface"), on ? 1 : 0);  // location -1 (voxels): ignored
      gl::fn().glUniform1f(prog.uniform("uLayerSide"), scene.clip.mode == ClipMode::Cut ? 1.0f : -1.0f);
    }
    if (tiles) scissors = tileScissors(s);
    if (starts)
      drawSlicesWithSurfaceLayers(prog, stack, levers_.scissors ? &scissors : nullptr, *tech, variant.key, scene, data,
                                  layerBoxes, finalBoxes);
    else
      drawSlices(prog, stack, levers_.scissors ? &scissors : nullptr);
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
  if (!scene.segments.empty() && !variant.key.has(Feature::Tagging))
    report.warnings.push_back("scene.segments: the volume has no label map, so volume tagging changes nothing");
  if (report.capHitPixels > 0)
    report.warnings.push_back("depth peeling hit its cap of " + std::to_string(scene.clip.maxPeelLayers) +
                              " layers at " + std::to_string(report.capHitPixels) +
                              " pixels; clipping there is incomplete");
  const char* renderer = reinterpret_cast<const char*>(gl::fn().glGetString(GL_RENDERER));
  report.device = renderer ? renderer : "?";
}

}  // namespace incise
