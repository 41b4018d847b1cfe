#pragma once
// Volume tagging on the GPU (paper sections 2 and 4), shared by both GL renderers: the
// std140 SegmentStyles block of shaders/common/classify_tagged.glsl (binding
// block::SegmentStyles, one visibility and material per styled label), the label map
// (unit::Labels), the segments' transfer tables as a 1D array (unit::TagTransfer) and, for
// smooth boundaries (Feature::SmoothSegments), the segments' distance fields
// (unit::SegmentDistance0/1 and the uDistanceLabels uniforms of `program`).
#include <vector>

#include "render/common/feature_key.h"
#include "render/common/volume_textures.h"
#include "render/gl/handles.h"
#include "render/gl/program.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise {

class TaggingBlock {
 public:
  // `program` is bound; `textures` hold the label map (VolumeTextures::update with labels).
  // Throws std::invalid_argument for more smooth segments than the shaders take.
  void bind(const Scene& scene, const VolumeData& data, VariantKey key, const gl::Program& program,
            VolumeTextures& textures);
  // The transfer functions a tagged frame classifies with (the scene's and the segments'
  // own), for VolumeTextures::updateOccupancy.
  static std::vector<const TransferFunction*> transferFunctions(const Scene& scene);

 private:
  void bindDistances(const VolumeData& data, const gl::Program& program);
  gl::Buffer ubo_ = gl::Buffer::create();
  gl::Texture tfArray_;
  std::vector<float> tables_;
  gl::Texture distances_[2];
  const float* distanceSource_ = nullptr;  // what distances_ hold
};

}  // namespace incise
