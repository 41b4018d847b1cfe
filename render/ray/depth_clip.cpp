// ClipTechnique::RayDepth in the ray caster (shaders/ray/clip_depth_layers.glsl): clip
// meshes uploaded once per geometry id, peeled every frame at the image resolution (with
// face normals when a clip surface is lit or has an impregnation layer); the ray integrates between the layers.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include <glm/gtc/type_ptr.hpp>

#include "render/gl/gl_util.h"
#include "render/common/depth_layers.h"
#include "render/common/gpu_mesh.h"
#include "render/ray/techniques.h"

namespace incise::ray {

namespace {

class DepthClip final : public RayPart {
 public:
  void prepare(const Frame& f) override;
  void bind(const Frame& f) override;
  void report(const Frame& f, RenderReport& r) const override;

 private:
  std::unique_ptr<DepthLayers> layers_;
  std::vector<std::unique_ptr<GpuMesh>> meshes_;
  uint64_t uploadedId_ = 0;
};

// The camera the clip meshes are peeled with: the scene's, with the far plane moved behind
// the volume when it cuts it. Rays march the whole volume whatever the far plane (as the
// reference does), so a clip face beyond it must keep its depth: clamped to the far plane,
// a box reaching past it would end there and flip the rest of the ray (issue 11).
Camera peelCamera(const Frame& f) {
  Camera c = f.scene.camera;
  const Camera::Frame fr = c.frame();
  const Grid& g = f.data.grid;
  double zMax = 0.0;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 idx((k & 1) ? g.dims.x - 0.5 : -0.5, (k & 2) ? g.dims.y - 0.5 : -0.5,
                         (k & 4) ? g.dims.z - 0.5 : -0.5);
    zMax = std::max(zMax, glm::dot(g.toWorld(idx) - fr.eye, fr.forward));
  }
  if (zMax >= c.farMm) c.farMm = 1.01 * zMax + 1.0;
  return c;
}

}  // namespace

void checkDepthClip(const Scene& scene, const ClipResources& res) {
  const ClipSettings& clip = scene.clip;
  const size_t n = res.gl.meshes.size();
  if (n == 0)
    throw std::invalid_argument("clip: ray-depth clipping needs clip meshes (resolveClipResources gave none)");
  if (int(n) > kMaxDepthObjects)
    throw std::invalid_argument("clip.objects: ray-depth clipping takes at most " + std::to_string(kMaxDepthObjects) +
                                " objects, got " + std::to_string(n));
  if (res.gl.poses.size() != n)
    throw std::invalid_argument("clip: " + std::to_string(n) + " clip meshes but " +
                                std::to_string(res.gl.poses.size()) + " poses");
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
  // Face normals light the clip surface (skin, surface) and orient the impregnation layer.
  const bool normals =
      f.key.has(Feature::ClipSurface) || f.key.has(Feature::ClipSkin) || f.key.has(Feature::ClipImpregnation);
  layers_->build(instances, peelCamera(f), f.width, f.height, f.scene.clip.maxPeelLayers, normals);
}

void DepthClip::bind(const Frame& f) {
  const auto& g = gl::fn();
  bindTexture(unit::RayClipLayers, GL_TEXTURE_2D_ARRAY, layers_->texture());
  bindTexture(unit::RayClipNormals, GL_TEXTURE_2D_ARRAY, layers_->normals());
  g.glUniform4i(f.program.uniform("uDepthClip"), layers_->layerCount(), int(meshes_.size()),
                clipCombineCode(f.scene.clip.combine), clipModeCode(f.scene.clip.mode));
  const Camera peel = peelCamera(f);
  g.glUniform2f(f.program.uniform("uDepthRange"), float(peel.nearMm), float(peel.farMm));
}

void DepthClip::report(const Frame& f, RenderReport& r) const {
  r.peelLayers = layers_->layerCount();
  r.capHitPixels = layers_->capHitPixels();
  if (r.capHitPixels > 0)
    r.warnings.push_back("depth peeling hit its cap of " + std::to_string(f.scene.clip.maxPeelLayers) + " layers at " +
                         std::to_string(r.capHitPixels) + " pixels; clipping there is incomplete");
}

std::unique_ptr<RayPart> makeDepthClip() { return std::make_unique<DepthClip>(); }

}  // namespace incise::ray
