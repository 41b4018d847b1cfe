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
//
// Bricks (issue 13, render/common/bricks.h): a volume with a dimension beyond the 3D texture
// limit (GL_MAX_3D_TEXTURE_SIZE, or setMaxTextureSize for tests) is uploaded as bricks that
// each fit, with kBrickMargin voxels of overlap, where the caller allows it (the ray caster);
// the volume, the labels and the precomputed gradients follow the same layout, each brick
// texture holding exactly the values the one texture would hold there. The occupancy grid
// stays one texture (a texel per kBrickSize^3 voxels: it fits while the volume fits 8 times
// the limit; beyond that updateOccupancy makes none and the ray caster does not skip).
// Without bricks allowed (the slice renderer) update() refuses such a volume with the
// message of textureLimitRefusal (render/feature_matrix.h).
#include <cstdint>
#include <string>
#include <vector>

#include "render/common/bricks.h"
#include "render/gl/handles.h"
#include "render/transfer_function.h"
#include "render/volume_data.h"

namespace incise {

inline constexpr int kTransferTableSize = 4096;
inline constexpr int kBrickSize = 8;
// The most one 3D texture may hold. GL has no query for it: llvmpipe (Mesa 22.3, measured with
// RGBA16_SNORM 512x512xN on OSMesa) allocates 1.56 GiB and refuses 1.76 GiB with
// GL_OUT_OF_MEMORY, while many textures of 0.75 GiB each fit together. A texture that would be
// larger (the precomputed gradients of a 512 x 512 x 1000 CT: 2 GiB) is cut into bricks.
inline constexpr uint64_t kMaxTextureBytes = uint64_t(1) << 30;

// The largest per-axis brick limit <= `axisLimit` whose bricks (BrickLayout::make, margins
// included) each hold at most `maxBytes` at `bytesPerTexel`; `axisLimit` when one texture fits.
int textureLimitForBytes(glm::ivec3 dims, int axisLimit, int bytesPerTexel, uint64_t maxBytes = kMaxTextureBytes);

class VolumeTextures {
 public:
  // `compact`: native-type textures where the data allows (see above). `bricks`: the caller
  // draws bricks (bricks()), else a volume beyond the limit throws std::invalid_argument with
  // the slice renderer's message (textureLimitRefusal).
  void update(const VolumeData& data, const TransferFunction& tf, bool needLabels, bool compact = false,
              bool bricks = false);
  // The 3D texture limit per axis: GL_MAX_3D_TEXTURE_SIZE, or `n` (> 0; 0: the driver's again)
  // to force bricks in tests. The next update re-uploads when the layout changes.
  void setMaxTextureSize(int n) { maxTextureSizeOverride_ = n; }
  int maxTextureSize() const;
  int driverMaxTextureSize() const;  // GL_MAX_3D_TEXTURE_SIZE
  // The bytes per voxel of the largest 3D texture the caller will upload for the volume (the
  // ray caster: its precomputed gradients when lit, else the volume); 0: no byte limit (the
  // slice renderer). With it, update() bricks a volume one of whose textures would exceed
  // kMaxTextureBytes (textureLimitForBytes) as if the axis limit were lower.
  void setLargestTexelBytes(int bytes) { largestTexelBytes_ = bytes; }
  // The per-axis limit the layout is made for: maxTextureSize(), lowered by the byte limit.
  int limitFor(glm::ivec3 dims) const { return textureLimitForBytes(dims, maxTextureSize(), largestTexelBytes_); }
  // Whether every value of `data` is an integer (so native textures hold it exactly): scanned
  // once per volume.
  bool integerData(const VolumeData& data) const;
  // The layout of the volume's textures: one brick when it fits.
  const BrickLayout& bricks() const { return layout_; }
  // Brick b's textures (b < bricks().bricks.size()); with one brick, volume(), labels(), gradients().
  GLuint brickVolume(size_t b) const { return b < volume_.size() ? volume_[b].id() : 0; }
  GLuint brickLabels(size_t b) const { return b < labels_.size() ? labels_[b].id() : 0; }
  GLuint brickGradients(size_t b) const { return b < gradients_.size() ? gradients_[b].id() : 0; }
  // The data gradient (world, value per mm, VolumeData::gradient) at every voxel centre as
  // an RGBA32F (compact: RGBA16F) 3D texture (GL_LINEAR, clamp to edge), computed once per volume.
  void updateGradients(const VolumeData& data);
  // The occupancy of the bricks for these transfer functions (the scene's and its segments').
  void updateOccupancy(const VolumeData& data, const std::vector<const TransferFunction*>& tfs);
  // The one texture of each (0 when the volume is bricked: brickVolume() and so on).
  GLuint gradients() const { return layout_.bricked() ? 0 : brickGradients(0); }
  GLuint volume() const { return layout_.bricked() ? 0 : brickVolume(0); }
  GLuint transfer() const { return transfer_.id(); }
  GLuint labels() const { return layout_.bricked() ? 0 : brickLabels(0); }
  GLuint occupancy() const { return occupancy_.id(); }
  glm::ivec3 brickDims() const { return brickDims_; }
  // physical value = texel value * valueScale() + valueOffset()
  double valueScale() const { return valueScale_; }
  double valueOffset() const { return valueOffset_; }
  const std::string& volumeFormat() const { return volumeFormat_; }  // "R32F", "R16_SNORM", ...
  double uploadMs() const { return uploadMs_; }                      // time of the last update that uploaded
  // GPU bytes of the 3D textures held (volume, labels, gradients, occupancy), every brick
  // with its margins.
  uint64_t bytes() const { return volumeBytes_ + labelBytes_ + gradientBytes_ + occupancyBytes_; }

 private:
  std::vector<gl::Texture> volume_, labels_, gradients_;  // one per brick
  gl::Texture transfer_, occupancy_;
  BrickLayout layout_;
  int maxTextureSizeOverride_ = 0;
  int largestTexelBytes_ = 0;
  mutable const float* integerData_ = nullptr;
  mutable size_t integerDataSize_ = 0;
  mutable bool integerDataValue_ = false;
  mutable int driverMaxTextureSize_ = 0;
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
