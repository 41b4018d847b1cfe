// ClipTechnique::Analytic in the ray caster (shaders/ray/clip_analytic.glsl): the posed
// procedural shapes in the std140 ClipParams block, intersected in closed form per ray.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include <glm/gtc/type_ptr.hpp>

#include "render/gl/gl_util.h"
#include "render/ray/techniques.h"

namespace incise::ray {

namespace {

void putMat(float* dst, const glm::dmat4& m) {
  const glm::mat4 f(m);
  std::copy(glm::value_ptr(f), glm::value_ptr(f) + 16, dst);
}

// std140 mirrors of ray/clip_analytic.glsl.
struct ClipShapeGpu {
  float worldToLocal[16];
  float params[4];       // radius, half height, scale, kind
  float halfExtents[4];  // xyz, w: torus minor radius
};
struct ClipParamsGpu {
  ClipShapeGpu shapes[kMaxClipShapes];
  int32_t info[4];  // count, combine (0 union, 1 intersection), mode (0 probe, 1 cut)
};
static_assert(sizeof(ClipShapeGpu) == 96, "ClipShapeGpu: std140 array stride");
static_assert(sizeof(ClipParamsGpu) == 96 * kMaxClipShapes + 16, "ClipParams: std140 size");
static_assert(offsetof(ClipParamsGpu, info) == 96 * kMaxClipShapes, "ClipParams: std140 offsets");

// A similarity transform (rotation, uniform scale, translation) folded into the shape's
// own placement, exactly as resolveClipResources does for the reference's exact geometry.
std::optional<ClipShape> posedShape(const ClipObject& o) {
  ClipShape s = *o.shape;
  const glm::dmat3 a(o.transform);
  const double det = glm::determinant(a);
  const double scale = std::cbrt(std::abs(det));
  if (!(scale > 0.0) || det < 0.0) return std::nullopt;
  const glm::dmat3 r = a / scale;
  const glm::dmat3 g = glm::transpose(r) * r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(g[i][j] - (i == j ? 1.0 : 0.0)) > 1e-6) return std::nullopt;
  s.centre = glm::dvec3(o.transform * glm::dvec4(s.centre, 1.0));
  s.rotation = r * s.rotation;
  s.scale *= scale;
  return s;
}

class AnalyticClip final : public RayPart {
 public:
  void bind(const Frame& f) override;

 private:
  gl::Buffer ubo_ = gl::Buffer::create();
};

}  // namespace

void checkAnalyticClip(const Scene& scene, const ClipResources&) {
  const ClipSettings& clip = scene.clip;
  if (int(clip.objects.size()) > kMaxClipShapes)
    throw std::invalid_argument("clip.objects: analytic clipping takes at most " + std::to_string(kMaxClipShapes) +
                                " shapes, got " + std::to_string(clip.objects.size()));
  for (size_t i = 0; i < clip.objects.size(); ++i) {
    const auto& o = clip.objects[i];
    const std::string where = "clip.objects[" + std::to_string(i) + "]";
    if (!o.shape) throw std::invalid_argument(where + ": analytic clipping needs a procedural shape");
    if (!(o.shape->scale > 0.0)) throw std::invalid_argument(where + ": expected scale > 0");
    if (!posedShape(o))
      throw std::invalid_argument(where +
                                  ".transform: a procedural shape takes only rotation, uniform scale and translation");
  }
}

void AnalyticClip::bind(const Frame& f) {
  ClipParamsGpu c{};
  int n = 0;
  for (const auto& obj : f.scene.clip.objects) {
    const ClipShape s = *posedShape(obj);
    ClipShapeGpu& g = c.shapes[n++];
    // local = R^T (world - centre) / scale (ClipShape::toLocal).
    const glm::dmat3 rt = glm::transpose(s.rotation) / s.scale;
    glm::dmat4 m(rt);
    m[3] = glm::dvec4(-(rt * s.centre), 1.0);
    putMat(g.worldToLocal, m);
    g.params[0] = float(s.radius);
    g.params[1] = float(s.halfHeight);
    g.params[2] = float(s.scale);
    g.params[3] = float(int(s.kind));
    g.halfExtents[0] = float(s.halfExtents.x);
    g.halfExtents[1] = float(s.halfExtents.y);
    g.halfExtents[2] = float(s.halfExtents.z);
    g.halfExtents[3] = float(s.minorRadius);
  }
  c.info[0] = n;
  c.info[1] = clipCombineCode(f.scene.clip.combine);
  c.info[2] = clipModeCode(f.scene.clip.mode);
  uploadBlock(ubo_, block::ClipShapes, c);
}

bool analyticShapeBounds(const ClipObject& o, glm::dvec3 corners[8]) {
  if (!o.shape) return false;
  const std::optional<ClipShape> posed = posedShape(o);
  if (!posed) return false;
  const ClipShape& s = *posed;
  glm::dvec3 h;  // local half extents (before scale) of a box holding the shape
  switch (s.kind) {
    case ShapeKind::Sphere:
      h = glm::dvec3(s.radius);
      break;
    case ShapeKind::Box:
      h = s.halfExtents;
      break;
    case ShapeKind::Cylinder:
      h = glm::dvec3(s.radius, s.radius, s.halfHeight);
      break;
    case ShapeKind::Torus:
      h = glm::dvec3(s.radius + s.minorRadius, s.radius + s.minorRadius, s.minorRadius);
      break;
    default:
      return false;  // a half-space: unbounded
  }
  h = glm::abs(h) * 1.001 + 1.0e-4;  // room for the snippet's float rounding
  if (!std::isfinite(h.x + h.y + h.z)) return false;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 local((c & 1) ? h.x : -h.x, (c & 2) ? h.y : -h.y, (c & 4) ? h.z : -h.z);
    corners[c] = s.centre + s.rotation * (local * s.scale);  // inverse of worldToLocal in bind
  }
  return true;
}

std::unique_ptr<RayPart> makeAnalyticClip() { return std::make_unique<AnalyticClip>(); }

}  // namespace incise::ray
