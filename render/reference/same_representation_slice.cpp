#include "render/reference/same_representation_slice.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "render/common/feature_key.h"
#include "render/feature_matrix.h"
#include "render/optical_model.h"
#include "render/reference/gl_texture.h"
#include "render/slice/slice_stack.h"

namespace incise {

namespace {

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// The slice renderer's clip texture (render/slice/voxel.cpp, shaders/slice/clip_voxel.glsl):
// ClipVolume::binary() sampled nearest (1 inside) or the signed distance trilinearly.
struct SliceClipTexture {
  GridTexture tex;
  glm::dmat4 worldToTex{1.0};
  glm::dmat3 worldToTexLinear{1.0};
  double poseScale = 1.0;
  bool binary = false, cut = false;
  double fadeWidth = 0.0;

  glm::dvec3 tc(const glm::dvec3& p) const { return glm::dvec3(worldToTex * glm::dvec4(p, 1.0)); }
  // voxelWeight: the weight of the part probe / cut keeps (or, `removed`, the clipped-away part).
  double weight(const glm::dvec3& world, bool removed) const {
    const glm::dvec3 c = tc(world);
    bool outsideGrid = false;
    for (int a = 0; a < 3; ++a) outsideGrid = outsideGrid || c[a] < 0.0 || c[a] > 1.0;
    const double v = binary ? tex.nearest(c) : tex.linear(c);
    if (!binary && fadeWidth > 0.0 && !outsideGrid) {
      const double visible = smoothstep(-0.5 * fadeWidth, 0.5 * fadeWidth, cut ? v : -v);
      return removed ? 1.0 - visible : visible;
    }
    const bool inside = !outsideGrid && (binary ? v > 0.5 : v < 0.0);
    return ((inside != cut) != removed) ? 1.0 : 0.0;
  }
  // clipDistance and clipDistanceNormal (common/clip_volume_normal.glsl).
  double distance(const glm::dvec3& p) const { return poseScale * tex.linear(tc(p)); }
  glm::dvec3 normal(const glm::dvec3& p) const {
    const glm::dvec3 c = tc(p);
    glm::dvec3 gt;
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 h(0.0);
      h[a] = 1.0 / tex.dims[a];
      gt[a] = (tex.linear(c + h) - tex.linear(c - h)) / (2.0 * h[a]);
    }
    const glm::dvec3 g = glm::transpose(worldToTexLinear) * gt;
    const double len = glm::length(g);
    return len > 0.0 ? g / len : glm::dvec3(0.0, 0.0, 1.0);
  }
};

// One clip face a pixel's ray crosses, as GL rasterizes it at the pixel centre: its window
// depth (depth-clamped to [0, 1]; 1 is also "no face", the cleared depth image), the object,
// front (+1) or back (-1), the ray parameter and the face normal.
struct Face {
  double z = 1.0;
  int object = 0, sign = 0;
  double t = 0.0;
  glm::dvec3 n{0.0, 0.0, 1.0};
};
struct Pair {
  double z0 = 1.0, z1 = 1.0;
  int startLayer = -1;  // the peeled layer it starts on, -1: the near plane (or empty)
};
// What a pixel's depth images hold.
struct PixelClip {
  Face front, back;          // the nearest front and back faces
  double closed = 1.0;       // z_front closed by the near plane (slice/close_near_plane.frag)
  double shiftedBack = 1.0;  // depth shift: the back faces' clamp(z - closed, 0, 1), nearest
  std::vector<Face> layers;  // multipass: the peeled layers, front to back, capped
  std::vector<Pair> pairs;   // multipass: the visible depth pairs (slice/multipass_pairs.frag)
};

struct Sample {
  glm::dvec3 colour{0.0};
  double tau = 0.0;
};

// The impregnation layer of clip meshes at one fragment (has: the fragment lies in one).
struct MeshLayer {
  bool has = false;
  double distance = 0.0;
  glm::dvec3 normal{0.0, 0.0, 1.0};
};

class SliceReference {
 public:
  SliceReference(const Scene& scene, const VolumeData& data, const ClipResources& res)
      : s_(scene), data_(data), cam_(slice::sliceCamera(scene, data)), stack_(slice::sliceStack(scene, data)) {
    fr_ = cam_.frame();
    ortho_ = cam_.projection == Projection::Orthographic;
    tech_ = scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None;
    cut_ = scene.clip.mode == ClipMode::Cut;
    const Shading& sh = scene.shading;
    lit_ = sh.enabled;
    const ClipSurfaceModel model = lit_ && tech_ != ClipTechnique::None ? sh.clipSurface : ClipSurfaceModel::None;
    surfaceModel_ = model == ClipSurfaceModel::Surface;
    skinModel_ = model == ClipSurfaceModel::Skin;
    impregnation_ = model == ClipSurfaceModel::Impregnation && tech_ != ClipTechnique::VoxelBinary;
    tagged_ = !scene.segments.empty() && data.labels.has_value();
    smooth_ = tagged_ && scene.smoothSegmentBoundaries && !data.distanceLabels.empty();
    gradientOpacity_ = lit_ && sh.gradientOpacityModulation;
    mark_ = sh.markClipSurface ? 0.25 * sh.ambient : 0.0;
    const glm::vec3 off(scene.clip.explodeOffsetMm);  // float, as the SliceParams block
    explode_ = glm::dvec3(off);
    exploded_ = scene.clip.exploded();
    // The transfer tables GL uploads (the scene's and each segment's own).
    tables_.emplace_back(&scene.tf, scene.tf.table(kReferenceTransferTableSize));
    for (const auto& st : scene.segments)
      if (st.tf) tables_.emplace_back(&*st.tf, st.tf->table(kReferenceTransferTableSize));
    if (lit_ && sh.precomputedGradients) {
      const glm::ivec3 n = data.grid.dims;
      for (auto& g : gradient_) g.resize(data.grid.voxelCount());
      for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
          for (int i = 0; i < n.x; ++i) {
            const glm::dvec3 g = data.gradient(glm::dvec3(i, j, k));
            const size_t at = data.grid.linearIndex(i, j, k);
            for (int a = 0; a < 3; ++a) gradient_[a][at] = float(g[a]);
          }
    }
    if (isVoxelTechnique(tech_)) {
      if (!res.gl.volume) throw std::invalid_argument("clip: voxel clipping needs a clip volume");
      const ClipVolume& v = *res.gl.volume;
      auto ct = std::make_unique<SliceClipTexture>();
      ct->binary = tech_ == ClipTechnique::VoxelBinary;
      ct->tex.dims = v.grid.dims;
      ct->tex.v = ct->binary ? v.binary() : v.distance;
      ct->worldToTex = v.worldToTexture();
      ct->worldToTexLinear = glm::dmat3(ct->worldToTex);
      ct->poseScale = std::cbrt(std::abs(glm::determinant(glm::dmat3(v.pose))));
      ct->cut = cut_;
      ct->fadeWidth = double(float(scene.clip.fadeWidthMm));
      voxel_ = std::move(ct);
    } else if (tech_ != ClipTechnique::None) {
      if (res.gl.meshes.empty()) throw std::invalid_argument("clip: no clip mesh given");
      rasterize(res.gl);
    }
  }

  ImageRGBA render(int threads) {
    const int w = s_.render.width, h = s_.render.height;
    ImageRGBA img;
    img.width = w;
    img.height = h;
    img.rgba.assign(size_t(w) * h * 4, 0.0f);
    std::vector<PixelClip> clip(size_t(w) * h);
    const bool multipass = tech_ == ClipTechnique::Multipass;
    auto parallelRows = [&](auto&& perPixel) {
      std::atomic<int> next{0};
      auto worker = [&] {
        for (int y; (y = next.fetch_add(1)) < h;)
          for (int x = 0; x < w; ++x) perPixel(x, y);
      };
      std::vector<std::thread> pool;
      for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
      for (auto& t : pool) t.join();
    };
    if (!faces_.empty()) parallelRows([&](int x, int y) { clip[size_t(y) * w + x] = pixelClip(x, y); });
    // Multipass forms as many pairs per pixel as the frame's layer count allows (Multipass::prepare).
    pairSweeps_ = 1;
    if (multipass) {
      int layers = 0;
      for (const auto& c : clip) layers = std::max(layers, int(c.layers.size()));
      pairSweeps_ = std::max(1, cut_ ? layers / 2 + 1 : (layers + 1) / 2);
      for (auto& c : clip)
        if (int(c.pairs.size()) > pairSweeps_) c.pairs.resize(size_t(pairSweeps_));
    }
    merged_ = !(surfaceModel_ || skinModel_);
    std::atomic<long> nonFinite{0};
    parallelRows([&](int x, int y) {
      const glm::dvec3 c = integrate(x, y, clip[size_t(y) * w + x]);
      float* px = img.at(x, y);
      for (int k = 0; k < 3; ++k) {
        px[k] = float(c[k]);
        if (!std::isfinite(c[k])) nonFinite.fetch_add(1);
      }
      px[3] = 1.0f;
    });
    nonFinite_ = nonFinite;
    return img;
  }
  long nonFinite() const { return nonFinite_; }

 private:
  void ray(int x, int y, glm::dvec3& o, glm::dvec3& d) const {
    cam_.ray(x, y, s_.render.width, s_.render.height, o, d);
  }

  // The clip meshes' fragments, as GL rasterizes them (FacePass, DepthLayers): every
  // triangle, posed as GL poses it, in window coordinates snapped to GL's sub-pixel grid
  // (GL_SUBPIXEL_BITS, 8 on llvmpipe and most GPUs), covering a pixel where its centre lies
  // inside the snapped triangle (edge functions in exact integers, the top-left rule on ties),
  // front-facing by its window-space winding (clockwise for a mirroring pose, as glFrontFace),
  // at its window depth interpolated there and depth-clamped to [0, 1] (perspective: only
  // what lies in front of the eye). Exact ray/triangle intersection would differ where a
  // pixel centre is within a sub-pixel step of a silhouette: a grazing ray meets the surface
  // twice within a hair, and GL's snapped triangles may miss it (measured: one pixel of the
  // matrix, 0.16 off, with a 0.0002 px margin).
  static constexpr int kSubpixelBits = 8;
  void rasterize(const GlClipGeometry& geo) {
    const int w = s_.render.width, h = s_.render.height;
    faces_.assign(size_t(w) * h, {});
    const glm::dmat4 vp = cam_.projectionMatrix(double(w) / h) * cam_.view();
    const double one = double(1 << kSubpixelBits);
    objects_ = int(geo.meshes.size());
    for (size_t i = 0; i < geo.meshes.size(); ++i) {
      const TriangleMesh& m = geo.meshes[i];
      const glm::dmat4 pose = geo.poses.at(i);
      const bool mirrored = glm::determinant(glm::dmat3(pose)) < 0.0;
      for (const auto& tri : m.triangles) {
        glm::dvec3 p[3];
        glm::dvec4 c[3];
        bool behind = false;
        for (int k = 0; k < 3; ++k) {
          p[k] = glm::dvec3(pose * glm::dvec4(glm::dvec3(m.vertices[tri[size_t(k)]]), 1.0));
          c[k] = vp * glm::dvec4(p[k], 1.0);
          behind = behind || !(c[k].w > 1e-9 * std::abs(c[k].z) + 1e-12);
        }
        glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double nl = glm::length(n);
        if (!(nl > 0.0)) continue;
        n /= nl;
        if (behind) {
          if (!ortho_) rasterizeCrossingTheEye(p, n, mirrored, int(i));
          continue;
        }
        long long X[3], Y[3];
        double Z[3];
        bool huge = false;
        for (int k = 0; k < 3; ++k) {
          const double x = (c[k].x / c[k].w * 0.5 + 0.5) * w, y = (c[k].y / c[k].w * 0.5 + 0.5) * h;
          huge = huge || !(std::abs(x) < 1e12 && std::abs(y) < 1e12);
          X[k] = std::llround(x * one);
          Y[k] = std::llround(y * one);
          Z[k] = c[k].z / c[k].w * 0.5 + 0.5;
        }
        if (huge) {
          if (!ortho_) rasterizeCrossingTheEye(p, n, mirrored, int(i));
          continue;
        }
        long long area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
        if (area == 0) continue;  // degenerate in the window: no fragment
        const bool ccw = area > 0;
        const bool front = ccw != mirrored;
        int a0 = 0, a1 = 1, a2 = 2;  // counter-clockwise order for the edge functions
        if (!ccw) {
          std::swap(a1, a2);
          area = -area;
        }
        const int v[3] = {a0, a1, a2};
        const long long half = 1LL << (kSubpixelBits - 1);
        const long long xMin = std::min({X[0], X[1], X[2]}), xMax = std::max({X[0], X[1], X[2]});
        const long long yMin = std::min({Y[0], Y[1], Y[2]}), yMax = std::max({Y[0], Y[1], Y[2]});
        const int px0 = int(std::max<long long>(0, (xMin - half) >> kSubpixelBits));
        const int px1 = int(std::min<long long>(w - 1, (xMax - half) >> kSubpixelBits) + 1);
        const int py0 = int(std::max<long long>(0, (yMin - half) >> kSubpixelBits));
        const int py1 = int(std::min<long long>(h - 1, (yMax - half) >> kSubpixelBits) + 1);
        for (int py = py0; py <= std::min(py1, h - 1); ++py)
          for (int px = px0; px <= std::min(px1, w - 1); ++px) {
            const long long cx = (static_cast<long long>(px) << kSubpixelBits) + half;
            const long long cy = (static_cast<long long>(py) << kSubpixelBits) + half;
            long long e[3];
            bool in = true;
            for (int k = 0; k < 3 && in; ++k) {
              const int a = v[k], b = v[(k + 1) % 3];
              const long long dx = X[b] - X[a], dy = Y[b] - Y[a];
              e[k] = dx * (cy - Y[a]) - dy * (cx - X[a]);  // > 0: inside (left of a -> b)
              // Ties: the left edges (going down) and the top edges (horizontal, going left) own the pixel.
              in = e[k] > 0 || (e[k] == 0 && (dy < 0 || (dy == 0 && dx < 0)));
            }
            if (!in) continue;
            // The depth: the triangle's own plane at the pixel centre (the rasterizer's depth
            // plane comes from the unsnapped vertices); edge-on, the snapped barycentrics
            // (e[k] is the edge opposite vertex v[(k + 2) % 3]).
            glm::dvec3 o, d;
            ray(px, h - 1 - py, o, d);
            const double dn = glm::dot(d, n);
            double z = 0.0, t = 0.0;
            if (dn != 0.0) {
              t = glm::dot(p[0] - o, n) / dn;
              z = cam_.windowDepth(ortho_ ? t : t * glm::dot(d, fr_.forward));
            } else {
              for (int k = 0; k < 3; ++k) z += double(e[k]) / double(area) * Z[v[(k + 2) % 3]];
            }
            Face f;
            f.z = std::clamp(z, 0.0, 1.0);
            f.object = int(i);
            f.sign = front ? 1 : -1;
            f.t = t;
            f.n = n;
            faces_[size_t(h - 1 - py) * w + px].push_back(f);
          }
      }
    }
  }
  // A triangle reaching behind a perspective eye (GL clips it there): each pixel-centre ray's
  // exact hit in front of the eye.
  void rasterizeCrossingTheEye(const glm::dvec3 p[3], const glm::dvec3& n, bool mirrored, int object) {
    const int w = s_.render.width, h = s_.render.height;
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        glm::dvec3 o, d;
        ray(x, y, o, d);
        const glm::dvec3 q = glm::cross(d, e2);
        const double det = glm::dot(e1, q);
        if (det == 0.0) continue;
        const glm::dvec3 r = o - p[0];
        const double u = glm::dot(r, q) / det;
        const glm::dvec3 sv = glm::cross(r, e1);
        const double vv = glm::dot(d, sv) / det;
        if (u < 0.0 || vv < 0.0 || u + vv > 1.0) continue;
        const double t = glm::dot(e2, sv) / det;
        if (!(t > 0.0)) continue;
        Face f;
        f.z = std::clamp(cam_.windowDepth(t * glm::dot(d, fr_.forward)), 0.0, 1.0);
        f.object = object;
        f.sign = (glm::dot(n, d) < 0.0) != mirrored ? 1 : -1;  // counter-clockwise as seen: front
        f.t = t;
        f.n = n;
        faces_[size_t(y) * w + x].push_back(f);
      }
  }

  // The depth images of pixel (x, y) from its fragments.
  PixelClip pixelClip(int x, int y) const {
    PixelClip pc;
    std::vector<Face> all = faces_[size_t(y) * s_.render.width + x];
    std::stable_sort(all.begin(), all.end(), [](const Face& a, const Face& b) {
      return a.z != b.z ? a.z < b.z : a.object != b.object ? a.object < b.object : a.t < b.t;
    });
    for (const Face& f : all) {
      Face& nearest = f.sign > 0 ? pc.front : pc.back;
      if (f.z < nearest.z) nearest = f;
    }
    // slice/close_near_plane.frag: a back face but no front face: z_front = 0.
    pc.closed = (pc.front.z >= 1.0 && pc.back.z < 1.0) ? 0.0 : pc.front.z;
    for (const Face& f : all)
      if (f.sign < 0) pc.shiftedBack = std::min(pc.shiftedBack, std::clamp(f.z - pc.closed, 0.0, 1.0));
    if (tech_ != ClipTechnique::Multipass) return pc;
    pc.layers = all;
    if (int(pc.layers.size()) > s_.clip.maxPeelLayers) pc.layers.resize(size_t(std::max(0, s_.clip.maxPeelLayers)));
    // slice/multipass_pairs.frag: winding counts per object, w(near) = #back - #front.
    const int objects = objects_;
    const bool intersection = s_.clip.combine == ClipCombine::Intersection;
    std::vector<int> wind(size_t(objects), 0);
    auto insideOf = [&] {
      bool acc = intersection;
      for (int k = 0; k < objects; ++k)
        acc = intersection ? (acc && wind[size_t(k)] != 0) : (acc || wind[size_t(k)] != 0);
      return acc;
    };
    for (const Face& f : pc.layers) wind[size_t(f.object)] += f.sign < 0 ? 1 : -1;
    bool visible = insideOf() != cut_;
    double start = 0.0;
    int startLayer = -1;
    for (size_t i = 0; i < pc.layers.size(); ++i) {
      const Face& f = pc.layers[i];
      wind[size_t(f.object)] += f.sign > 0 ? 1 : -1;
      const bool now = insideOf() != cut_;
      if (now && !visible) {
        start = f.z;
        startLayer = int(i);
      }
      if (!now && visible) pc.pairs.push_back({start, f.z, startLayer});
      visible = now;
    }
    if (visible) pc.pairs.push_back({start, 1.0, startLayer});
    return pc;
  }

  // The transfer table GL samples for `f` at physical value v.
  Sample table(const TransferFunction& f, double v) const {
    for (const auto& entry : tables_) {
      if (entry.first != &f) continue;
      const auto& t = entry.second;
      const int n = kReferenceTransferTableSize;
      const double u = std::clamp((v - (f.level - 0.5 * f.window)) / f.window, 0.0, 1.0);
      const double x = u * (n - 1);
      const int i0 = std::min(int(std::floor(x)), n - 1), i1 = std::min(i0 + 1, n - 1);
      const double wt = x - i0;
      auto at = [&](int c) { return double(t[size_t(i0) * 4 + c]) * (1.0 - wt) + double(t[size_t(i1) * 4 + c]) * wt; };
      return {glm::dvec3(at(0), at(1), at(2)), at(3)};
    }
    const auto s = f.at(v);
    return {s.colour, s.tau};
  }
  // classify (common/classify_tf.glsl, common/classify_tagged.glsl).
  Sample classify(const glm::dvec3& idx) const {
    const double v = data_.sample(idx);
    Sample s = table(s_.tf, v);
    if (!tagged_) return s;
    const SegmentStyle* st = s_.styleOf(smooth_ ? data_.smoothLabelAt(idx) : data_.labelAt(idx));
    if (!st) return s;
    if (st->tf) s = table(*st->tf, v);
    if (st->colour) s.colour = *st->colour;
    if (st->visibility == SegmentVisibility::Clipped)
      s.tau = 0.0;
    else if (st->visibility == SegmentVisibility::Ghosted)
      s.tau *= st->ghostOpacity;
    return s;
  }
  glm::dvec3 gradient(const glm::dvec3& idx) const {
    if (gradient_[0].empty()) return data_.gradient(idx);
    return {data_.sampleArray(gradient_[0], idx), data_.sampleArray(gradient_[1], idx),
            data_.sampleArray(gradient_[2], idx)};
  }
  bool insideVolume(const glm::dvec3& idx) const {
    for (int a = 0; a < 3; ++a)
      if (!(idx[a] >= -0.5 && idx[a] <= data_.grid.dims[a] - 0.5)) return false;
    return true;
  }
  // The ray parameter (mm) from index point `idx` to the volume's exit along `dIdx` (index units
  // per mm): slice/clip_surface_layer.frag's volumeExit.
  double volumeExit(const glm::dvec3& idx, const glm::dvec3& dIdx) const {
    double t = 3.0e38;
    for (int a = 0; a < 3; ++a) {
      if (dIdx[a] > 0.0) t = std::min(t, (data_.grid.dims[a] - 0.5 - idx[a]) / dIdx[a]);
      if (dIdx[a] < 0.0) t = std::min(t, (-0.5 - idx[a]) / dIdx[a]);
    }
    return std::max(t, 0.0);
  }
  glm::dvec3 phong(const glm::dvec3& c, const glm::dvec3& n, const glm::dvec3& d, double confidence) const {
    return optics::blinnPhong(s_.shading, c, n, -d, fr_.forward, confidence);
  }
  // The impregnation layer of the clip meshes at a fragment (slice/clip_layer_distance.glsl):
  // the distance along the ray from the clip surface its interval starts on, projected on
  // that surface's normal.
  MeshLayer meshLayer(const PixelClip& pc, int sweep, double z, const glm::dvec3& o, const glm::dvec3& d,
                      const glm::dvec3& p) const {
    const Face* face = nullptr;
    double zs = 1.0;
    if (tech_ == ClipTechnique::Multipass) {
      // pairOfFragment: the sweep's pair, or (every pair in one sweep) the pair holding z.
      Pair iv;
      if (!merged_) {
        iv = pairOf(pc, sweep);
      } else {
        for (int k = 0; k < pairSweeps_; ++k) {
          const Pair c = pairOf(pc, k);
          if (z < c.z0 || c.z0 >= 1.0) break;
          if (z <= c.z1) {
            iv = c;
            break;
          }
        }
      }
      if (iv.startLayer < 0) return {};
      face = &pc.layers[size_t(iv.startLayer)];
      zs = iv.z0;
    } else {
      face = sweepFace(pc, sweep);
      if (!face) return {};
      zs = face->z;
    }
    if (!(zs > 0.0 && zs < 1.0) || !(zs <= z)) return {};
    const glm::dvec3 x0 = o + face->t * d;
    if (!insideVolume(data_.grid.toIndex(x0))) return {};
    return {true, std::abs(glm::dot(p - x0, face->n)), face->n};
  }

  // shadeSample (common/shade_phong.glsl and the clip_surface hook).
  glm::dvec3 shade(const glm::dvec3& p, const glm::dvec3& idx, const glm::dvec3& colour, const glm::dvec3& d, bool skin,
                   const glm::dvec3& clipNormal, const MeshLayer& layer = {}) const {
    if (!lit_) return colour;
    const Shading& sh = s_.shading;
    const glm::dvec3 g = gradient(idx);
    const double len = glm::length(g);
    const glm::dvec3 n = len > 0.0 ? g / len : glm::dvec3(0.0, 0.0, 1.0);
    const glm::dvec3 lit = phong(colour, n, d, optics::gradientConfidence(len, 1e-3 * s_.tf.window));
    if (impregnation_) {
      // clip_surface_impregnation.glsl: the voxel technique's distance field, or the mesh layer.
      if (!voxel_ && !layer.has) return lit;
      const double dist = voxel_ ? (cut_ ? 1.0 : -1.0) * voxel_->distance(p) : layer.distance;
      const double w = optics::layerWeight(sh.weight, std::max(0.0, dist), sh.layerThicknessMm);
      if (!(w > 0.0)) return lit;
      return w * phong(colour, voxel_ ? voxel_->normal(p) : layer.normal, d, 1.0) + (1.0 - w) * lit;
    }
    if (skinModel_ && skin) return phong(colour, clipNormal, d, 1.0) + glm::dvec3(mark_);
    return lit;
  }

  // The face sweep `sweep`'s intervals start on (the surface model's layer and the skin), or
  // nullptr (bindClipSurface false).
  const Face* sweepFace(const PixelClip& pc, int sweep) const {
    switch (tech_) {
      case ClipTechnique::SingleBoundary:
        return cut_ ? nullptr : &pc.front;
      case ClipTechnique::TwoPass:
        return sweep == 1 ? &pc.back : nullptr;
      case ClipTechnique::DepthShift:
        return &pc.front;
      case ClipTechnique::InverseZ:
        return &pc.back;
      case ClipTechnique::ShadowTest:
        return cut_ ? &pc.back : &pc.front;
      default:
        return nullptr;
    }
  }
  Pair pairOf(const PixelClip& pc, int k) const { return k < int(pc.pairs.size()) ? pc.pairs[size_t(k)] : Pair{}; }

  // Whether the fragment of sweep `sweep` at window depth z passes the technique's test (its
  // clip_test snippet and fixed-function depth test); voxel techniques weigh in clipWeight.
  bool passes(const PixelClip& pc, int sweep, double z) const {
    switch (tech_) {
      case ClipTechnique::SingleBoundary:
        return cut_ ? z < pc.front.z : z > pc.front.z;
      case ClipTechnique::TwoPass:
        return sweep == 0 ? z < pc.closed : z > pc.back.z;
      case ClipTechnique::DepthShift: {
        const double shifted = z - pc.closed;
        if (shifted < 0.0 || shifted > 1.0) return false;
        return shifted <= pc.shiftedBack;
      }
      case ClipTechnique::InverseZ: {
        const double f = pc.closed, b = pc.back.z;
        const double mid = b > f ? 0.5 * (f + b) : 1.0, scale = b > f ? 0.5 * (b - f) : 0.0;
        if (scale <= 0.0) return true;
        const double denom = z - mid;
        if (denom == 0.0) return false;
        const double g = 0.5 * scale / denom + 0.5;
        return g >= 0.0 && g <= 1.0;
      }
      case ClipTechnique::ShadowTest: {
        const bool inFront = z <= pc.closed, beforeBack = z <= pc.back.z;
        const bool probe = !inFront && beforeBack;
        return cut_ ? !probe : probe;
      }
      case ClipTechnique::Multipass: {
        if (!merged_) {
          const Pair iv = pairOf(pc, sweep);
          return z >= iv.z0 && z <= iv.z1;
        }
        for (int k = 0; k < pairSweeps_; ++k) {
          const Pair iv = pairOf(pc, k);
          if (z < iv.z0 || iv.z0 >= 1.0) return false;
          if (z <= iv.z1) return true;
        }
        return false;
      }
      default:
        return true;
    }
  }

  glm::dvec3 integrate(int x, int y, const PixelClip& pc) const {
    glm::dvec3 o, d;
    ray(x, y, o, d);
    const double cosA = glm::dot(d, fr_.forward);
    const double dx = stack_.dx;
    const double ds = ortho_ ? dx : dx / cosA;
    const Shading& sh = s_.shading;
    glm::dvec3 C(0.0);
    double T = 1.0;
    auto composite = [&](const glm::dvec3& c, double alpha) {
      C += T * alpha * c;
      T *= 1.0 - alpha;
    };
    const bool voxel = bool(voxel_);
    const int sweeps = tech_ == ClipTechnique::TwoPass                 ? 2
                       : tech_ == ClipTechnique::Multipass && !merged_ ? pairSweeps_
                                                                       : 1;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      // The face (or multipass pair start) this sweep's intervals start on.
      bool hasStart = false;
      double zs = 1.0, ts = 0.0, ze = 1.0;  // ze: the pair's end (window depth), 1: none before the far plane
      glm::dvec3 ns(0.0, 0.0, 1.0);
      if (tech_ == ClipTechnique::Multipass) {
        const Pair iv = pairOf(pc, sweep);
        if (!merged_ && iv.startLayer >= 0) {
          const Face& f = pc.layers[size_t(iv.startLayer)];
          hasStart = true;
          zs = iv.z0;
          ze = iv.z1;
          ts = f.t;
          ns = f.n;
        }
      } else if (const Face* f = sweepFace(pc, sweep)) {
        hasStart = true;
        zs = f->z;
        ts = f->t;
        ns = f->n;
      }
      const bool startOnSurface = hasStart && zs > 0.0 && zs < 1.0;
      // The surface model's lit layer before the sweep's slices (slice/clip_surface_layer.frag).
      if (surfaceModel_ && startOnSurface) {
        const glm::dvec3 p = o + ts * d;
        const glm::dvec3 idx = data_.grid.toIndex(p);
        if (insideVolume(idx)) {
          const Sample sm = classify(idx);
          // Its thickness min(dx_srf, len): len to the volume's exit and the pair's end.
          double len = volumeExit(idx, data_.grid.toIndex(p + d) - idx);
          if (ze < 1.0) {
            const double zEye = cam_.eyeDepth(ze);
            len = std::min(len, (ortho_ ? zEye : zEye / cosA) - ts);
          }
          const double h = optics::surfaceLayerThickness(sh.layerThicknessMm, len);
          double alpha = optics::surfaceAlpha(sm.tau, h);
          glm::dvec3 c = alpha * phong(sm.colour, ns, d, 1.0);  // premultiplied
          if (sh.markClipSurface)
            optics::addSurfaceMark(c, alpha, h / sh.layerThicknessMm);  // the mark's dark-gray surface under it
          C += T * c;
          T *= 1.0 - alpha;
        }
      }
      for (int k = 0; k < stack_.slices; ++k) {
        const double zEye = double(float(stack_.zMin + (k + 0.5) * dx));  // the float uniform zEye
        const double t = ortho_ ? zEye : zEye / cosA;
        const glm::dvec3 p = o + t * d;
        const glm::dvec3 idx = data_.grid.toIndex(p);
        const double z = cam_.windowDepth(zEye);
        double w = 0.0;
        if (insideVolume(idx)) w = voxel ? voxel_->weight(p, false) : passes(pc, sweep, z) ? 1.0 : 0.0;
        double wRemoved = 0.0;
        const glm::dvec3 source = p - explode_;
        const glm::dvec3 idxRemoved = data_.grid.toIndex(source);
        if (exploded_ && voxel && insideVolume(idxRemoved)) wRemoved = voxel_->weight(source, true);
        if (!(w > 0.0) && !(wRemoved > 0.0)) continue;
        Sample a = w > 0.0 ? classify(idx) : Sample{};
        Sample b = wRemoved > 0.0 ? classify(idxRemoved) : Sample{};
        if (gradientOpacity_) {
          auto weight = [&](const glm::dvec3& i) {
            return optics::gradientOpacityWeight(glm::length(gradient(i)), s_.tf.window, sh.gradientOpacityScaleMm);
          };
          if (w > 0.0) a.tau *= weight(idx);
          if (wRemoved > 0.0) b.tau *= weight(idxRemoved);
        }
        bool skin = false;
        glm::dvec3 skinNormal(0.0);
        if (skinModel_ && w > 0.0) {
          const double previousDepth = cam_.windowDepth(zEye - dx);
          if (voxel) {
            const glm::dvec3 previous = p - d * ds;
            if (!voxel_->binary && voxel_->weight(previous, false) < 0.5 && voxel_->weight(p, false) >= 0.5 &&
                insideVolume(data_.grid.toIndex(previous))) {
              skin = true;
              skinNormal = voxel_->normal(p);
            }
          } else if (startOnSurface && previousDepth < zs && zs <= z) {
            skin = true;
            skinNormal = ns;
          }
        }
        const MeshLayer layer = impregnation_ && !voxel && w > 0.0 ? meshLayer(pc, sweep, z, o, d, p) : MeshLayer{};
        const glm::dvec3 ca = w > 0.0 ? shade(p, idx, a.colour, d, skin, skinNormal, layer) : glm::dvec3(0.0);
        const glm::dvec3 cb =
            wRemoved > 0.0 ? shade(source, idxRemoved, b.colour, d, false, glm::dvec3(0.0)) : glm::dvec3(0.0);
        const double tau = a.tau * w + b.tau * wRemoved;
        const glm::dvec3 colour = tau > 0.0 ? (ca * a.tau * w + cb * b.tau * wRemoved) / tau : glm::dvec3(0.0);
        composite(colour, optics::stepAlpha(tau, ds));
      }
    }
    return C + T * s_.render.background;
  }

  const Scene& s_;
  const VolumeData& data_;
  Camera cam_;
  Camera::Frame fr_;
  slice::SliceStack stack_;
  bool ortho_ = false;
  ClipTechnique tech_ = ClipTechnique::None;
  bool cut_ = false, lit_ = false, surfaceModel_ = false, skinModel_ = false, impregnation_ = false;
  bool tagged_ = false, smooth_ = false, gradientOpacity_ = false, exploded_ = false, merged_ = true;
  double mark_ = 0.0;
  glm::dvec3 explode_{0.0};
  std::vector<std::pair<const TransferFunction*, std::vector<float>>> tables_;
  std::vector<float> gradient_[3];
  std::unique_ptr<SliceClipTexture> voxel_;
  std::vector<std::vector<Face>> faces_;  // per pixel (row 0 at the top): the clip meshes' fragments
  int objects_ = 0;
  int pairSweeps_ = 1;
  long nonFinite_ = 0;
};

}  // namespace

ImageRGBA renderSliceSameRepresentation(const Scene& scene, const VolumeData& data, const ClipResources& res,
                                        RenderReport* report, int threads) {
  // What SliceRenderer::variantFor refuses besides the feature matrix, with its messages.
  refuseBeyondSliceCapacity(scene);
  const auto start = std::chrono::steady_clock::now();
  const int n = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  SliceReference ref(scene, data, res);
  ImageRGBA img = ref.render(n);
  if (report) {
    report->backend = "cpu-reference";
    report->device = "cpu (" + std::to_string(n) + " threads)";
    report->technique = scene.clip.enabled() ? "same representation as the GL slice renderer" : "none";
    report->frameMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    report->nonFinitePixels = ref.nonFinite();
  }
  return img;
}

}  // namespace incise
