// The ray caster's clip parts: analytic shapes, depth layers of clip meshes, clip volumes
// (render/ray_parts.h); each binds what its snippet in render/shaders/ declares.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include <glm/gtc/type_ptr.hpp>

#include "render/gl/gl_util.h"
#include "render/ray_parts.h"

namespace incise::ray {

namespace {

void putMat(float* dst, const glm::dmat4& m) {
  const glm::mat4 f(m);
  std::copy(glm::value_ptr(f), glm::value_ptr(f) + 16, dst);
}

// std140 mirrors of clip_analytic.glsl.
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

int modeCode(ClipMode m) { return m == ClipMode::Probe ? 0 : 1; }
int combineCode(ClipCombine c) { return c == ClipCombine::Union ? 0 : 1; }

}  // namespace

void bindTexture(GLuint unit, GLenum target, GLuint texture) {
  const auto& g = gl::fn();
  g.glActiveTexture(GL_TEXTURE0 + unit);
  g.glBindTexture(target, texture);
  g.glActiveTexture(GL_TEXTURE0);
}

void AnalyticClip::check(const ClipSettings& clip) {
  if (int(clip.objects.size()) > kMaxClipShapes)
    throw std::invalid_argument("clip.objects: analytic clipping takes at most " + std::to_string(kMaxClipShapes) +
                                " shapes, got " + std::to_string(clip.objects.size()));
  for (size_t i = 0; i < clip.objects.size(); ++i) {
    const auto& o = clip.objects[i];
    const std::string where = "clip.objects[" + std::to_string(i) + "]";
    if (!o.shape) throw std::invalid_argument(where + ": analytic clipping needs a procedural shape");
    if (!(o.shape->scale > 0.0)) throw std::invalid_argument(where + ": expected scale > 0");
    if (!posedShape(o))
      throw std::invalid_argument(where + ".transform: a procedural shape takes only rotation, uniform scale and translation");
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
  c.info[1] = combineCode(f.scene.clip.combine);
  c.info[2] = modeCode(f.scene.clip.mode);
  uploadBlock(ubo_, 1, c);
}

void DepthClip::check(const ClipSettings& clip, const ClipResources& res) {
  const size_t n = res.gl.meshes.size();
  if (n == 0) throw std::invalid_argument("clip: ray-depth clipping needs clip meshes (resolveClipResources gave none)");
  if (int(n) > kMaxDepthObjects)
    throw std::invalid_argument("clip.objects: ray-depth clipping takes at most " + std::to_string(kMaxDepthObjects) +
                                " objects, got " + std::to_string(n));
  if (res.gl.poses.size() != n)
    throw std::invalid_argument("clip: " + std::to_string(n) + " clip meshes but " + std::to_string(res.gl.poses.size()) +
                                " poses");
  if (clip.maxPeelLayers < 1) throw std::invalid_argument("clip.max_peel_layers: expected >= 1");
}

void DepthClip::prepare(const Frame& f) {
  if (!layers_) layers_ = std::make_unique<DepthLayers>();
  if (uploadedId_ != f.clip.gl.id) {
    meshes_.clear();
    for (const auto& m : f.clip.gl.meshes) meshes_.push_back(std::make_unique<GpuMesh>(m));
    uploadedId_ = f.clip.gl.id;
  }
  std::vector<ClipMeshInstance> instances;
  for (size_t i = 0; i < meshes_.size(); ++i) instances.push_back({meshes_[i].get(), f.clip.gl.poses[i]});
  const bool normals = f.key.has(Feature::ClipSurface) || f.key.has(Feature::ClipSkin);
  layers_->build(instances, f.scene.camera, f.width, f.height, f.scene.clip.maxPeelLayers, normals);
}

void DepthClip::bind(const Frame& f) {
  const auto& g = gl::fn();
  bindTexture(3, GL_TEXTURE_2D_ARRAY, layers_->texture());
  bindTexture(4, GL_TEXTURE_2D_ARRAY, layers_->normals());
  g.glUniform4i(f.program.uniform("uDepthClip"), layers_->layerCount(), int(meshes_.size()),
                combineCode(f.scene.clip.combine), modeCode(f.scene.clip.mode));
  g.glUniform2f(f.program.uniform("uDepthRange"), float(f.scene.camera.nearMm), float(f.scene.camera.farMm));
}

void DepthClip::report(const Frame& f, RenderReport& r) const {
  r.peelLayers = layers_->layerCount();
  r.capHitPixels = layers_->capHitPixels();
  if (r.capHitPixels > 0)
    r.warnings.push_back("depth peeling hit its cap of " + std::to_string(f.scene.clip.maxPeelLayers) + " layers at " +
                         std::to_string(r.capHitPixels) + " pixels; clipping there is incomplete");
}

void VoxelClip::check(const ClipResources& res) {
  if (!res.gl.volume) throw std::invalid_argument("clip: voxel clipping needs a clip volume (resolveClipResources gave none)");
  const ClipVolume& v = *res.gl.volume;
  if (v.distance.size() != v.grid.voxelCount())
    throw std::invalid_argument("clip volume: expected " + std::to_string(v.grid.voxelCount()) + " distances, got " +
                                std::to_string(v.distance.size()));
}

void VoxelClip::bind(const Frame& f) {
  const auto& g = gl::fn();
  const ClipVolume& v = *f.clip.gl.volume;
  const bool binary = f.key.has(Feature::ClipVoxelBinary);
  if (!texture_ || uploadedId_ != f.clip.gl.id || binary_ != binary) {
    texture_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_3D, texture_.id());
    const glm::ivec3 d = v.grid.dims;
    const std::vector<float> mask = binary ? v.binary() : std::vector<float>{};
    g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, d.x, d.y, d.z, 0, GL_RED, GL_FLOAT,
                   binary ? mask.data() : v.distance.data());
    const GLint filter = binary ? GL_NEAREST : GL_LINEAR;
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
    g.glBindTexture(GL_TEXTURE_3D, 0);
    gl::checkGlError("uploading the clip volume (R32F 3D)");
    uploadedId_ = f.clip.gl.id;
    binary_ = binary;
  }
  bindTexture(5, GL_TEXTURE_3D, texture_.id());
  const glm::mat4 w2t(v.worldToTexture());
  g.glUniformMatrix4fv(f.program.uniform("uClipWorldToTex"), 1, GL_FALSE, glm::value_ptr(w2t));
  const double scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(v.pose))));
  g.glUniform4f(f.program.uniform("uClipVoxel"), float(1.0 / v.grid.dims.x), float(1.0 / v.grid.dims.y),
                float(1.0 / v.grid.dims.z), float(scale));
  g.glUniform1i(f.program.uniform("uClipCut"), modeCode(f.scene.clip.mode));
}

}  // namespace incise::ray
