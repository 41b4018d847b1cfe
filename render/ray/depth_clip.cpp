// ClipTechnique::RayDepth in the ray caster (shaders/ray/clip_depth_layers.glsl): clip
// meshes uploaded once per geometry id, peeled at the image resolution (with face normals
// when a clip surface is lit or has an impregnation layer); the ray integrates between the
// layers. The layers depend only on the meshes, their poses, the peel camera, the image
// size and the layer cap: a frame where none of them changed (window / level, transfer
// function, shading, highlight, clip-surface model) reuses the last peel. The two most
// recent geometry ids keep their meshes, each with the layers of its two most recent image
// sizes (the viewer alternates a simplified preview mesh with the exact one, and previews
// with full-quality frames: none is re-uploaded or re-peeled for nothing).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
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

  // What the layers of a peel depend on.
  struct PeelKey {
    glm::dmat4 viewProj{0.0};
    std::vector<glm::dmat4> models;
    int width = 0, height = 0, maxLayers = 0;
    bool normals = false;
    bool satisfies(const PeelKey& want) const {
      return viewProj == want.viewProj && models == want.models && width == want.width && height == want.height &&
             maxLayers == want.maxLayers && (normals || !want.normals);
    }
  };
  struct Peel {
    std::unique_ptr<DepthLayers> layers;
    std::optional<PeelKey> peeled;  // what `layers` hold (none: nothing valid)
  };
  struct Uploaded {
    uint64_t id = 0;
    std::vector<std::unique_ptr<GpuMesh>> meshes;
    // One per image size, most recent first (the viewer's preview size and the pane's:
    // a window / level drag between two full-quality frames re-peels neither).
    std::vector<std::pair<glm::ivec2, Peel>> peels;
  };

 private:
  std::vector<Uploaded> sets_;  // most recent first, at most kKeptSets
  const DepthLayers* current_ = nullptr;
  int currentMeshes_ = 0;
  static constexpr size_t kKeptSets = 2, kKeptSizes = 2;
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
  auto it = std::find_if(sets_.begin(), sets_.end(), [&](const Uploaded& u) { return u.id == f.clip.gl.id; });
  if (it == sets_.end()) {
    Uploaded u;
    u.id = f.clip.gl.id;
    for (const auto& m : f.clip.gl.meshes) u.meshes.push_back(std::make_unique<GpuMesh>(m));
    sets_.insert(sets_.begin(), std::move(u));
    if (sets_.size() > kKeptSets) sets_.pop_back();
  } else if (it != sets_.begin()) {
    std::rotate(sets_.begin(), it, it + 1);
  }
  Uploaded& set = sets_.front();
  const glm::ivec2 size(f.width, f.height);
  auto p = std::find_if(set.peels.begin(), set.peels.end(), [&](const auto& e) { return e.first == size; });
  if (p == set.peels.end()) {
    Peel fresh;
    fresh.layers = std::make_unique<DepthLayers>();
    set.peels.insert(set.peels.begin(), {size, std::move(fresh)});
    if (set.peels.size() > kKeptSizes) set.peels.pop_back();
  } else if (p != set.peels.begin()) {
    std::rotate(set.peels.begin(), p, p + 1);
  }
  Peel& peel = set.peels.front().second;
  current_ = peel.layers.get();
  currentMeshes_ = int(set.meshes.size());
  PeelKey key;
  const Camera camera = peelCamera(f);
  key.viewProj = camera.projectionMatrix(double(f.width) / f.height) * camera.view();
  key.models.assign(f.clip.gl.poses.begin(), f.clip.gl.poses.begin() + ptrdiff_t(set.meshes.size()));
  key.width = f.width;
  key.height = f.height;
  key.maxLayers = f.scene.clip.maxPeelLayers;
  // Face normals light the clip surface (skin, surface) and orient the impregnation layer.
  key.normals = f.key.has(Feature::ClipSurface) || f.key.has(Feature::ClipSkin) || f.key.has(Feature::ClipImpregnation);
  if (peel.peeled && peel.peeled->satisfies(key)) return;  // the layers of the last peel still hold
  std::vector<ClipMeshInstance> instances;
  for (size_t i = 0; i < set.meshes.size(); ++i) instances.push_back({set.meshes[i].get(), f.clip.gl.poses[i]});
  peel.peeled.reset();  // a build that throws leaves no valid layers
  peel.layers->build(instances, camera, f.width, f.height, key.maxLayers, key.normals);
  peel.peeled = std::move(key);
}

void DepthClip::bind(const Frame& f) {
  const auto& g = gl::fn();
  const DepthLayers& layers = *current_;
  bindTexture(unit::RayClipLayers, GL_TEXTURE_2D_ARRAY, layers.texture());
  bindTexture(unit::RayClipNormals, GL_TEXTURE_2D_ARRAY, layers.normals());
  g.glUniform4i(f.program.uniform("uDepthClip"), layers.layerCount(), currentMeshes_,
                clipCombineCode(f.scene.clip.combine), clipModeCode(f.scene.clip.mode));
  const Camera peel = peelCamera(f);
  g.glUniform2f(f.program.uniform("uDepthRange"), float(peel.nearMm), float(peel.farMm));
}

void DepthClip::report(const Frame& f, RenderReport& r) const {
  r.peelLayers = current_->layerCount();
  r.capHitPixels = current_->capHitPixels();
  if (r.capHitPixels > 0)
    r.warnings.push_back("depth peeling hit its cap of " + std::to_string(f.scene.clip.maxPeelLayers) + " layers at " +
                         std::to_string(r.capHitPixels) + " pixels; clipping there is incomplete");
}

std::unique_ptr<RayPart> makeDepthClip() { return std::make_unique<DepthClip>(); }

}  // namespace incise::ray
