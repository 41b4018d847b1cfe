#pragma once
// The ray caster's feature parts (internal to render/ray_renderer.cpp): each binds the
// uniforms and textures of one snippet of render/shaders/ (the hooks of raycast.frag) and
// is used only when the variant key has its bit. Texture units and UBO bindings are the
// ones the snippets declare.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/clip/clip_resources.h"
#include "render/depth_layers.h"
#include "render/features.h"
#include "render/gl/handles.h"
#include "render/gl/program.h"
#include "render/gpu_mesh.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"
#include "render/volume_textures.h"

namespace incise::ray {

// What a part sees of the frame being drawn.
struct Frame {
  const Scene& scene;
  const VolumeData& data;
  const ClipResources& clip;
  VariantKey key;
  const gl::Program& program;
  int width, height;
};

template <class T>
void uploadBlock(const gl::Buffer& ubo, GLuint binding, const T& block) {
  const auto& g = gl::fn();
  g.glBindBuffer(GL_UNIFORM_BUFFER, ubo.id());
  g.glBufferData(GL_UNIFORM_BUFFER, sizeof(T), &block, GL_DYNAMIC_DRAW);
  g.glBindBufferBase(GL_UNIFORM_BUFFER, binding, ubo.id());
  g.glBindBuffer(GL_UNIFORM_BUFFER, 0);
}

void bindTexture(GLuint unit, GLenum target, GLuint texture);

// ClipTechnique::Analytic (clip_analytic.glsl): the posed shapes in a std140 block.
// Throws std::invalid_argument for what it cannot pose or draw.
class AnalyticClip {
 public:
  static void check(const ClipSettings& clip);
  void bind(const Frame& f);

 private:
  gl::Buffer ubo_ = gl::Buffer::create();
};

// ClipTechnique::RayDepth (clip_depth.glsl): meshes uploaded once per geometry id, peeled
// every frame at the image resolution (with face normals when a clip surface is lit).
class DepthClip {
 public:
  static void check(const ClipSettings& clip, const ClipResources& res);
  void prepare(const Frame& f);  // before the draw: peels (counted in the frame time)
  void bind(const Frame& f);
  void report(const Frame& f, RenderReport& r) const;

 private:
  std::unique_ptr<DepthLayers> layers_;
  std::vector<std::unique_ptr<GpuMesh>> meshes_;
  uint64_t uploadedId_ = 0;
};

// ClipTechnique::VoxelBinary / VoxelDistance (clip_voxel_ray.glsl): the clip volume as an
// R32F 3D texture (mask nearest, distance linear), uploaded once per geometry id.
class VoxelClip {
 public:
  static void check(const ClipResources& res);
  void bind(const Frame& f);

 private:
  gl::Texture texture_;
  uint64_t uploadedId_ = 0;
  bool binary_ = false;
};

// Shading (optical_model.glsl and the gradient / clip_surface snippets): the Shading block
// and, with precomputed gradients, the gradient texture.
class ShadingPart {
 public:
  void bind(const Frame& f, VolumeTextures& textures);

 private:
  gl::Buffer ubo_ = gl::Buffer::create();
};

// Volume tagging (classify_tagged.glsl): the style table and the segment tf array.
class TaggingPart {
 public:
  static void check(const Scene& scene);
  void bind(const Frame& f, VolumeTextures& textures);

 private:
  void bindDistances(const Frame& f);
  gl::Buffer ubo_ = gl::Buffer::create();
  gl::Texture tfArray_;
  std::vector<float> tables_;
  gl::Texture distances_[2];
  const float* distanceSource_ = nullptr;  // what distances_ hold
};

}  // namespace incise::ray
