#pragma once
// The data on the GPU, shared by the GL renderers: the volume as an R32F 3D texture of
// physical values (GL_LINEAR, CLAMP_TO_EDGE, texcoord = (index + 0.5) / dims), the
// transfer function as a 4096-entry RGBA32F table of (colour, tau), and the label map as
// an R32I 3D texture (nearest). Each is re-uploaded only when its input changes.
#include <vector>

#include "render/gl/handles.h"
#include "render/transfer_function.h"
#include "render/volume_data.h"

namespace incise {

inline constexpr int kTransferTableSize = 4096;

class VolumeTextures {
 public:
  void update(const VolumeData& data, const TransferFunction& tf, bool needLabels);
  // The data gradient (world, value per mm, VolumeData::gradient) at every voxel centre as
  // an RGBA32F 3D texture (GL_LINEAR, clamp to edge), computed once per volume.
  void updateGradients(const VolumeData& data);
  GLuint gradients() const { return gradients_.id(); }
  GLuint volume() const { return volume_.id(); }
  GLuint transfer() const { return transfer_.id(); }
  GLuint labels() const { return labels_.id(); }
  double uploadMs() const { return uploadMs_; }  // time of the last update that uploaded

 private:
  gl::Texture volume_, transfer_, labels_, gradients_;
  const float* gradientData_ = nullptr;
  const float* volumeData_ = nullptr;
  const void* labelData_ = nullptr;
  glm::ivec3 dims_{0};
  std::vector<float> table_;
  double uploadMs_ = 0.0;
};

}  // namespace incise
