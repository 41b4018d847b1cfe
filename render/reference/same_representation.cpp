#include "render/reference/same_representation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "render/feature_matrix.h"
#include "render/reference/gl_texture.h"
#include "render/reference/same_representation_slice.h"

namespace incise {

namespace {

// The clip texture as GL samples it: texture coordinate tc = worldToTexture p, texel space
// tc dims - 0.5, GL_CLAMP_TO_EDGE; trilinear (distance) or nearest (binary mask).
struct ClipTexture {
  glm::ivec3 dims;
  std::vector<float> distance;
  glm::dmat4 worldToTex;
  glm::dmat3 worldToTexLinear;
  double poseScale;
  bool binary;

  size_t at(int i, int j, int k) const { return texelIndex(dims, i, j, k); }
  double trilinear(const glm::dvec3& tc) const { return sampleLinear(dims, distance, tc); }
  bool maskInside(const glm::dvec3& tc) const {
    const glm::ivec3 i = nearestTexel(dims, tc);
    return distance[at(i.x, i.y, i.z)] < 0.0f;  // ClipVolume::binary(): 1 inside
  }
  // < 0 inside, as clipFieldAt.
  double field(const glm::dvec3& tc) const {
    return binary ? (maskInside(tc) ? -0.5 : 0.5) : poseScale * trilinear(tc);
  }
  glm::dvec3 tex(const glm::dvec3& p) const { return glm::dvec3(worldToTex * glm::dvec4(p, 1.0)); }
  // clipVolumeNormal: central differences of one clip voxel in texture space, chain rule to world.
  glm::dvec3 normal(const glm::dvec3& p) const {
    const glm::dvec3 tc = tex(p);
    glm::dvec3 gt;
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 h(0.0);
      h[a] = 1.0 / dims[a];
      gt[a] = (trilinear(tc + h) - trilinear(tc - h)) / (2.0 * h[a]);
    }
    const glm::dvec3 g = glm::transpose(worldToTexLinear) * gt;
    const double len = glm::length(g);
    return len > 0.0 ? g / len : glm::dvec3(0.0, 0.0, 1.0);
  }
};

// The inside intervals of the binary mask on [a, b] as clip_voxel.glsl walks them: voxel by
// voxel (3D DDA in voxel index space, each voxel's mask by its index, the edge voxel outside
// the grid), a change only at a voxel face, t = a + (face - g0) / gD.
std::vector<ClipInterval> binaryMaskInside(const ClipTexture& ct, const glm::dvec3& o, const glm::dvec3& d, double a,
                                           double b) {
  std::vector<ClipInterval> out;
  if (!(b > a)) return out;
  const glm::dvec3 dims(ct.dims);
  const glm::dvec3 gD = (ct.worldToTexLinear * d) * dims;
  const glm::dvec3 g0 = ct.tex(o + a * d) * dims;
  glm::ivec3 cell(int(std::floor(g0.x)), int(std::floor(g0.y)), int(std::floor(g0.z)));
  glm::ivec3 stepDir(0);
  glm::dvec3 tFace(std::numeric_limits<double>::infinity());
  auto faceT = [&](int k) { return a + (double(cell[k] + (gD[k] > 0.0 ? 1 : 0)) - g0[k]) / gD[k]; };
  for (int k = 0; k < 3; ++k)
    if (gD[k] != 0.0) {
      stepDir[k] = gD[k] > 0.0 ? 1 : -1;
      tFace[k] = faceT(k);
    }
  auto insideCell = [&] {
    glm::ivec3 c;
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(cell[k], 0, ct.dims[k] - 1);
    return ct.distance[ct.at(c.x, c.y, c.z)] < 0.0f;  // as ClipTexture::maskInside
  };
  const long maxSteps = long(glm::dot(glm::abs(gD), glm::dvec3(b - a))) + 4;
  bool state = insideCell();
  double start = a;
  for (long s = 0; s < maxSteps; ++s) {
    const int k = tFace.x <= tFace.y ? (tFace.x <= tFace.z ? 0 : 2) : (tFace.y <= tFace.z ? 1 : 2);
    const double t = tFace[k];
    if (!(t < b)) break;
    cell[k] += stepDir[k];
    tFace[k] = faceT(k);
    const bool now = insideCell();
    if (now == state) continue;
    if (now)
      start = t;
    else if (t > start)
      out.push_back({start, t, glm::dvec3(0.0), glm::dvec3(0.0)});
    state = now;
  }
  if (state && b > start) out.push_back({start, b, glm::dvec3(0.0), glm::dvec3(0.0)});
  return out;
}

// The inside intervals clip_voxel.glsl finds on [a, b] in the distance field: probes every
// min(dx, half a clip voxel along the ray), each change bisected (here to double precision).
std::vector<ClipInterval> voxelInside(const ClipTexture& ct, double dx, const glm::dvec3& o, const glm::dvec3& d,
                                      double a, double b) {
  std::vector<ClipInterval> out;
  if (!(b > a)) return out;
  const glm::dvec3 tcO = ct.tex(o), tcD = ct.worldToTexLinear * d;
  auto inside = [&](double t) { return ct.field(tcO + t * tcD) < 0.0; };
  const glm::dvec3 perAxis = glm::abs(tcD) * glm::dvec3(ct.dims);
  const double h = std::min(dx, 0.5 / std::max({perAxis.x, perAxis.y, perAxis.z, 1.0e-6}));
  const long n = std::max(1L, long(std::ceil((b - a) / h - 1.0e-5)));
  auto normalAt = [&](double t) { return ct.binary ? glm::dvec3(0.0) : ct.normal(o + t * d); };
  bool state = inside(a);
  double tPrev = a, start = a;
  glm::dvec3 startNormal(0.0);
  for (long s = 1; s <= n; ++s) {
    const double t = s == n ? b : a + double(s) * h;
    const bool now = inside(t);
    if (now != state) {
      double t0 = tPrev, t1 = t;
      for (int k = 0; k < 40; ++k) {
        const double tm = 0.5 * (t0 + t1);
        if (inside(tm) == state)
          t0 = tm;
        else
          t1 = tm;
      }
      const double tc = 0.5 * (t0 + t1);
      if (now) {
        start = tc;
        startNormal = normalAt(tc);
      } else if (tc > start) {
        out.push_back({start, tc, startNormal, normalAt(tc)});
      }
      state = now;
    }
    tPrev = t;
  }
  if (state && b > start) out.push_back({start, b, startNormal, glm::dvec3(0.0)});
  return out;
}

}  // namespace

ClipGeometry peeledMeshClipGeometry(const Scene& scene, const ClipResources& res) {
  std::vector<TriangleMesh> world;
  for (size_t i = 0; i < res.gl.meshes.size(); ++i) {
    TriangleMesh m = res.gl.meshes[i];
    m.transform(res.gl.poses.at(i));
    world.push_back(std::move(m));
  }
  ClipSettings meshesOnly = scene.clip;
  meshesOnly.objects.clear();
  return exactClipGeometry(meshesOnly, world);
}

ClipGeometry sameRepresentationClipGeometry(const Scene& scene, const ClipResources& res) {
  if (!scene.clip.enabled()) return {};
  const ClipTechnique t = scene.clip.technique;
  if (t == ClipTechnique::Analytic) return res.exact;  // closed form in GL too
  if (isDepthTechnique(t)) return peeledMeshClipGeometry(scene, res);
  if (isVoxelTechnique(t)) {
    if (!res.gl.volume) throw std::invalid_argument("clip: voxel clipping needs a clip volume (none was resolved)");
    const ClipVolume& v = *res.gl.volume;
    auto ct = std::make_shared<ClipTexture>();
    ct->dims = v.grid.dims;
    ct->distance = v.distance;
    ct->worldToTex = v.worldToTexture();
    ct->worldToTexLinear = glm::dmat3(ct->worldToTex);
    ct->poseScale = std::cbrt(std::abs(glm::determinant(glm::dmat3(v.pose))));
    ct->binary = t == ClipTechnique::VoxelBinary;
    const double dx = scene.render.stepMm;
    ClipGeometry g;
    g.inside = [ct, dx](const glm::dvec3& o, const glm::dvec3& d, double a, double b) {
      return ct->binary ? binaryMaskInside(*ct, o, d, a, b) : voxelInside(*ct, dx, o, d, a, b);
    };
    if (!ct->binary) {
      g.distance = [ct](const glm::dvec3& p) { return ct->field(ct->tex(p)); };
      g.distanceNormal = [ct](const glm::dvec3& p) { return ct->normal(p); };
    }
    return g;
  }
  throw std::invalid_argument(std::string("clip.technique: '") + clipTechniqueName(t) +
                              "' has no same-representation reference");
}

ImageRGBA renderReference(const Scene& scene, const VolumeData& data, const ClipResources& res, ReferenceMode mode,
                          RenderReport* report, ReferenceOptions options) {
  options.mode = mode;
  if (mode == ReferenceMode::Exact) return ReferenceRenderer(options).render(scene, data, report, res.exact);
  const FeatureRenderer r = featureRendererFor(scene);
  if (const auto refusal = featureRefusal(scene, r)) throw std::invalid_argument(refusal->message);
  if (r == FeatureRenderer::Slice)
    return renderSliceSameRepresentation(scene, data, res, report, options.threads);  // same_representation_slice.h
  // GL's step and early termination: the same samples, not a finer judge.
  options.stepMm = scene.render.stepMm;
  options.earlyTermination = scene.render.earlyTermination;
  ImageRGBA img = ReferenceRenderer(options).render(scene, data, report, sameRepresentationClipGeometry(scene, res));
  return img;
}

}  // namespace incise
