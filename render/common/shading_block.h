#pragma once
// The optical model's parameters on the GPU (paper 5.1-5.4), shared by both GL renderers:
// the std140 ShadingParams block of shaders/common/optical_model.glsl (binding
// block::Shading), the precomputed gradient texture (unit::Gradient) when the variant
// reads it, and the gradient-opacity scale.
#include "render/common/feature_key.h"
#include "render/common/volume_textures.h"
#include "render/gl/handles.h"
#include "render/gl/program.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise {

class ShadingBlock {
 public:
  // `program` is bound; `key` says which of its parts the variant reads. Throws
  // std::invalid_argument for more lights than the shaders take.
  void bind(const Scene& scene, const VolumeData& data, VariantKey key, const gl::Program& program,
            VolumeTextures& textures);

 private:
  gl::Buffer ubo_ = gl::Buffer::create();
};

}  // namespace incise
