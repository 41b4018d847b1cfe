#pragma once
// The data on the GPU, shared by the GL renderers: the volume as a 3D texture of physical
// values (GL_LINEAR, CLAMP_TO_EDGE, texcoord = (index + 0.5) / dims), the transfer function
// as a 4096-entry RGBA32F table of (colour, tau), the label map as a signed-integer 3D
// texture (nearest) and, for lit scenes, the precomputed gradients. Each is re-uploaded
// only when its input changes.
//
// Compact (native-type) textures, asked for by the ray caster: a volume whose values are
// all integers is stored in 2 bytes a voxel in a normalized 16-bit type, physical =
// texel * valueScale() + valueOffset(): R16_SNORM for -32767..32767 (int16 CT in HU), R16
// for 0..65535 and for 0..255 (uint8 data: R8 would halve that, but llvmpipe filters 8-bit
// textures with 8-bit weights, 4e-3 RMSE off the reference); anything else stays R32F.
// Labels take R8I / R16I / R32I by their range; precomputed gradients RGBA16F instead of RGBA32F. So a
// lit int16 CT needs 2 bytes a voxel with on-the-fly gradients (+1 or 2 for tagging), 10
// with precomputed ones. Uploads go slab by slab: no full-size staging copy.
//
// Empty-space skipping: the volume's bricks (kBrickSize^3 voxels) carry the min and max of
// the values a trilinear sample inside them can see (the brick and one voxel around it);
// occupancy() is an R8 3D texture, one texel a brick, 1 where some transfer function of
// the frame gives a non-zero extinction anywhere in the brick's value range (one table
// entry of margin each side), rebuilt when those tables change.
#include <cstdint>
#include <string>
#include <vector>

#include "render/gl/handles.h"
#include "render/transfer_function.h"
#include "render/volume_data.h"

namespace incise {

inline constexpr int kTransferTableSize = 4096;
inline constexpr int kBrickSize = 8;

class VolumeTextures {
 public:
  // `compact`: native-type textures where the data allows (see above).
  void update(const VolumeData& data, const TransferFunction& tf, bool needLabels, bool compact = false);
  // The data gradient (world, value per mm, VolumeData::gradient) at every voxel centre as
  // an RGBA32F (compact: RGBA16F) 3D texture (GL_LINEAR, clamp to edge), computed once per volume.
  void updateGradients(const VolumeData& data);
  // The occupancy of the bricks for these transfer functions (the scene's and its segments').
  void updateOccupancy(const VolumeData& data, const std::vector<const TransferFunction*>& tfs);
  GLuint gradients() const { return gradients_.id(); }
  GLuint volume() const { return volume_.id(); }
  GLuint transfer() const { return transfer_.id(); }
  GLuint labels() const { return labels_.id(); }
  GLuint occupancy() const { return occupancy_.id(); }
  glm::ivec3 brickDims() const { return brickDims_; }
  // physical value = texel value * valueScale() + valueOffset()
  double valueScale() const { return valueScale_; }
  double valueOffset() const { return valueOffset_; }
  const std::string& volumeFormat() const { return volumeFormat_; }  // "R32F", "R16_SNORM", ...
  double uploadMs() const { return uploadMs_; }                      // time of the last update that uploaded
  // GPU bytes of the 3D textures held (volume, labels, gradients, occupancy).
  uint64_t bytes() const { return volumeBytes_ + labelBytes_ + gradientBytes_ + occupancyBytes_; }

 private:
  gl::Texture volume_, transfer_, labels_, gradients_, occupancy_;
  const float* gradientData_ = nullptr;
  const float* volumeData_ = nullptr;
  const void* labelData_ = nullptr;
  const float* brickData_ = nullptr;  // the volume brickMin_/brickMax_ describe
  glm::ivec3 dims_{0};
  bool compact_ = false;
  std::vector<float> table_;
  std::vector<float> brickMin_, brickMax_;
  glm::ivec3 brickDims_{0};
  std::vector<float> occupancyTables_;  // the tables (and windows) occupancy_ was built for
  double valueScale_ = 1.0, valueOffset_ = 0.0;
  std::string volumeFormat_ = "R32F";
  double uploadMs_ = 0.0;
  uint64_t volumeBytes_ = 0, labelBytes_ = 0, gradientBytes_ = 0, occupancyBytes_ = 0;
};

}  // namespace incise
