#include "render/common/volume_textures.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <thread>

#include "render/feature_matrix.h"
#include "render/gl/gl_util.h"

namespace incise {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

void linearClampParams(GLint filter) {
  const auto& g = gl::fn();
  g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
  g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
}

// Runs body(k) for k in [0, n) on both cores.
template <typename Body>
void parallelSlices(int n, Body body) {
  std::thread other([&] {
    for (int k = 0; k < n / 2; ++k) body(k);
  });
  for (int k = n / 2; k < n; ++k) body(k);
  other.join();
}

// A new 3D texture of `internalFormat` holding the voxels [origin, origin + size) of a volume
// of `dims`, filled slab by slab: texel(i, j, k, T* out) writes `components` values for voxel
// (i, j, k) of the volume. No full-size staging copy.
template <typename T, typename Texel>
gl::Texture uploadBox(glm::ivec3 origin, glm::ivec3 size, GLenum internalFormat, GLenum format, GLenum type,
                      int components, GLint filter, const std::string& what, bool parallel, Texel texel) {
  const auto& g = gl::fn();
  gl::Texture tex = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_3D, tex.id());
  g.glTexImage3D(GL_TEXTURE_3D, 0, GLint(internalFormat), size.x, size.y, size.z, 0, format, type, nullptr);
  gl::checkGlError(what);
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const size_t slice = size_t(size.x) * size_t(size.y) * size_t(components);
  const int slab = int(std::max<size_t>(1, (size_t(32) << 20) / (slice * sizeof(T))));
  std::vector<T> buf;
  for (int z0 = 0; z0 < size.z; z0 += slab) {
    const int nz = std::min(slab, size.z - z0);
    buf.resize(slice * size_t(nz));
    auto fillSlice = [&](int kk) {
      T* out = buf.data() + size_t(kk) * slice;
      const int k = origin.z + z0 + kk;
      for (int j = 0; j < size.y; ++j)
        for (int i = 0; i < size.x; ++i, out += components) texel(origin.x + i, origin.y + j, k, out);
    };
    if (parallel)
      parallelSlices(nz, fillSlice);
    else
      for (int kk = 0; kk < nz; ++kk) fillSlice(kk);
    g.glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, z0, size.x, size.y, nz, format, type, buf.data());
  }
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  linearClampParams(filter);
  g.glBindTexture(GL_TEXTURE_3D, 0);
  gl::checkGlError(what);
  return tex;
}

// The integer range of `v`, or false when some value is not an integer.
bool integerRange(const std::vector<float>& v, double& lo, double& hi) {
  float mn = std::numeric_limits<float>::max(), mx = std::numeric_limits<float>::lowest();
  for (float x : v) {
    if (!(std::nearbyint(x) == x)) return false;  // also false for NaN / Inf
    mn = std::min(mn, x);
    mx = std::max(mx, x);
  }
  lo = mn;
  hi = mx;
  return !v.empty();
}

std::string brickSuffix(const BrickLayout& l, size_t b) {
  if (!l.bricked()) return "";
  const Brick& k = l.bricks[b];
  return ", brick " + std::to_string(b + 1) + " of " + std::to_string(l.bricks.size()) + " (" +
         std::to_string(k.size.x) + "x" + std::to_string(k.size.y) + "x" + std::to_string(k.size.z) + ")";
}

}  // namespace

int textureLimitForBytes(glm::ivec3 dims, int axisLimit, int bytesPerTexel, uint64_t maxBytes) {
  if (bytesPerTexel <= 0) return axisLimit;
  int limit = axisLimit;
  while (limit > 2 * kBrickMargin + 1) {
    // The largest brick of the layout is the first one (the others are remainders of it).
    const glm::ivec3 size = BrickLayout::make(dims, limit).bricks.front().size;
    if (uint64_t(size.x) * uint64_t(size.y) * uint64_t(size.z) * uint64_t(bytesPerTexel) <= maxBytes) return limit;
    limit = std::min(limit - 1, int(0.8 * std::max({size.x, size.y, size.z})));
  }
  return 2 * kBrickMargin + 1;
}

bool VolumeTextures::integerData(const VolumeData& data) const {
  if (integerData_ != data.values.data() || integerDataSize_ != data.values.size()) {
    double lo = 0.0, hi = 0.0;
    integerDataValue_ = integerRange(data.values, lo, hi);
    integerData_ = data.values.data();
    integerDataSize_ = data.values.size();
  }
  return integerDataValue_;
}

int VolumeTextures::maxTextureSize() const {
  if (maxTextureSizeOverride_ > 0) return maxTextureSizeOverride_;
  return driverMaxTextureSize();
}

int VolumeTextures::driverMaxTextureSize() const {
  if (driverMaxTextureSize_ == 0) {
    GLint n = 0;
    gl::fn().glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &n);
    driverMaxTextureSize_ = n > 0 ? int(n) : 256;  // 256: the least GL 4.5 guarantees
  }
  return driverMaxTextureSize_;
}

void VolumeTextures::update(const VolumeData& data, const TransferFunction& tf, bool needLabels, bool compact,
                            bool bricks) {
  const auto start = Clock::now();
  const auto& g = gl::fn();
  bool uploaded = false;
  const glm::ivec3 d = data.grid.dims;
  const int limit = limitFor(d);
  if (!bricks) {
    if (const auto refusal = textureLimitRefusal(Scene{}, FeatureRenderer::Slice, d, limit))
      throw std::invalid_argument(*refusal);
  }
  BrickLayout layout = BrickLayout::make(d, limit);
  if (volume_.empty() || volumeData_ != data.values.data() || dims_ != d || compact_ != compact ||
      layout.core != layout_.core || layout.count != layout_.count) {
    volume_.clear();
    gradients_.clear();
    labels_.clear();
    layout_ = std::move(layout);
    double lo = 0.0, hi = 0.0;
    const bool integers = compact && integerRange(data.values, lo, hi);
    const float* src = data.values.data();
    auto at = [&](int i, int j, int k) { return src[data.grid.linearIndex(i, j, k)]; };
    for (size_t b = 0; b < layout_.bricks.size(); ++b) {
      const Brick& br = layout_.bricks[b];
      const std::string suffix = brickSuffix(layout_, b);
      if (integers && lo >= 0.0 && hi <= 255.0) {
        // uint8 data in R16 (v * 257 / 65535 = v / 255): llvmpipe filters 8-bit formats with
        // 8-bit weights (RMSE 4e-3 against the reference on the engine), 16-bit ones in float.
        volume_.push_back(
            uploadBox<uint16_t>(br.origin, br.size, GL_R16, GL_RED, GL_UNSIGNED_SHORT, 1, GL_LINEAR,
                                "uploading the volume (R16 3D" + suffix + ")", true,
                                [&](int i, int j, int k, uint16_t* out) { *out = uint16_t(at(i, j, k) * 257.0f); }));
        valueScale_ = 255.0;
        volumeFormat_ = "R16 (8-bit data)";
      } else if (integers && lo >= -32767.0 && hi <= 32767.0) {
        volume_.push_back(uploadBox<int16_t>(br.origin, br.size, GL_R16_SNORM, GL_RED, GL_SHORT, 1, GL_LINEAR,
                                             "uploading the volume (R16_SNORM 3D" + suffix + ")", true,
                                             [&](int i, int j, int k, int16_t* out) { *out = int16_t(at(i, j, k)); }));
        valueScale_ = 32767.0;
        volumeFormat_ = "R16_SNORM";
      } else if (integers && lo >= 0.0 && hi <= 65535.0) {
        volume_.push_back(
            uploadBox<uint16_t>(br.origin, br.size, GL_R16, GL_RED, GL_UNSIGNED_SHORT, 1, GL_LINEAR,
                                "uploading the volume (R16 3D" + suffix + ")", true,
                                [&](int i, int j, int k, uint16_t* out) { *out = uint16_t(at(i, j, k)); }));
        valueScale_ = 65535.0;
        volumeFormat_ = "R16";
      } else if (!layout_.bricked()) {
        gl::Texture t = gl::Texture::create();
        g.glBindTexture(GL_TEXTURE_3D, t.id());
        g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, d.x, d.y, d.z, 0, GL_RED, GL_FLOAT, data.values.data());
        linearClampParams(GL_LINEAR);
        gl::checkGlError("uploading the volume (R32F 3D)");
        volume_.push_back(std::move(t));
        valueScale_ = 1.0;
        volumeFormat_ = "R32F";
      } else {
        volume_.push_back(uploadBox<float>(br.origin, br.size, GL_R32F, GL_RED, GL_FLOAT, 1, GL_LINEAR,
                                           "uploading the volume (R32F 3D" + suffix + ")", true,
                                           [&](int i, int j, int k, float* out) { *out = at(i, j, k); }));
        valueScale_ = 1.0;
        volumeFormat_ = "R32F";
      }
    }
    valueOffset_ = 0.0;
    volumeBytes_ = layout_.voxels() * (volumeFormat_ == "R32F" ? 4 : 2);
    labelBytes_ = gradientBytes_ = 0;
    volumeData_ = data.values.data();
    dims_ = d;
    compact_ = compact;
    labelData_ = nullptr;
    gradientData_ = nullptr;
    uploaded = true;
  }
  std::vector<float> table = tf.table(kTransferTableSize);
  if (!transfer_ || table != table_) {
    if (!transfer_) transfer_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_1D, transfer_.id());
    g.glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA32F, kTransferTableSize, 0, GL_RGBA, GL_FLOAT, table.data());
    g.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    g.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    g.glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl::checkGlError("uploading the transfer function (RGBA32F 1D)");
    table_ = std::move(table);
    uploaded = true;
  }
  if (needLabels && data.labels && labelData_ != data.labels->labels.data()) {
    const std::vector<int32_t>& lab = data.labels->labels;
    int32_t lo = 0, hi = 0;
    if (!lab.empty()) {
      const auto [mn, mx] = std::minmax_element(lab.begin(), lab.end());
      lo = *mn;
      hi = *mx;
    }
    auto at = [&](int i, int j, int k) { return lab[data.grid.linearIndex(i, j, k)]; };
    labels_.clear();
    int bytesPerLabel = 4;
    for (size_t b = 0; b < layout_.bricks.size(); ++b) {
      const Brick& br = layout_.bricks[b];
      const std::string suffix = brickSuffix(layout_, b);
      if (compact && lo >= -128 && hi <= 127) {
        labels_.push_back(uploadBox<int8_t>(br.origin, br.size, GL_R8I, GL_RED_INTEGER, GL_BYTE, 1, GL_NEAREST,
                                            "uploading the label map (R8I 3D" + suffix + ")", true,
                                            [&](int i, int j, int k, int8_t* out) { *out = int8_t(at(i, j, k)); }));
        bytesPerLabel = 1;
      } else if (compact && lo >= -32768 && hi <= 32767) {
        labels_.push_back(uploadBox<int16_t>(br.origin, br.size, GL_R16I, GL_RED_INTEGER, GL_SHORT, 1, GL_NEAREST,
                                             "uploading the label map (R16I 3D" + suffix + ")", true,
                                             [&](int i, int j, int k, int16_t* out) { *out = int16_t(at(i, j, k)); }));
        bytesPerLabel = 2;
      } else if (!layout_.bricked()) {
        gl::Texture t = gl::Texture::create();
        g.glBindTexture(GL_TEXTURE_3D, t.id());
        g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32I, d.x, d.y, d.z, 0, GL_RED_INTEGER, GL_INT, lab.data());
        linearClampParams(GL_NEAREST);
        gl::checkGlError("uploading the label map (R32I 3D)");
        labels_.push_back(std::move(t));
      } else {
        labels_.push_back(uploadBox<int32_t>(br.origin, br.size, GL_R32I, GL_RED_INTEGER, GL_INT, 1, GL_NEAREST,
                                             "uploading the label map (R32I 3D" + suffix + ")", true,
                                             [&](int i, int j, int k, int32_t* out) { *out = at(i, j, k); }));
      }
    }
    labelBytes_ = layout_.voxels() * size_t(bytesPerLabel);
    labelData_ = lab.data();
    uploaded = true;
  }
  if (uploaded) uploadMs_ = msSince(start);
}

void VolumeTextures::updateGradients(const VolumeData& data) {
  if (!gradients_.empty() && gradientData_ == data.values.data()) return;
  const auto start = Clock::now();
  const GLenum format = compact_ ? GL_RGBA16F : GL_RGBA32F;
  const std::string what =
      compact_ ? "uploading the gradient texture (RGBA16F 3D" : "uploading the gradient texture (RGBA32F 3D";
  gradients_.clear();
  for (size_t b = 0; b < layout_.bricks.size(); ++b) {
    const Brick& br = layout_.bricks[b];
    gradients_.push_back(uploadBox<float>(br.origin, br.size, format, GL_RGBA, GL_FLOAT, 4, GL_LINEAR,
                                          what + brickSuffix(layout_, b) + ")", true,
                                          [&](int i, int j, int k, float* px) {
                                            const glm::dvec3 gw = data.voxelGradient(i, j, k);
                                            px[0] = float(gw.x);
                                            px[1] = float(gw.y);
                                            px[2] = float(gw.z);
                                            px[3] = 0.0f;
                                          }));
  }
  gradientData_ = data.values.data();
  gradientBytes_ = layout_.voxels() * (compact_ ? 8 : 16);
  uploadMs_ = msSince(start);
}

void VolumeTextures::updateOccupancy(const VolumeData& data, const std::vector<const TransferFunction*>& tfs) {
  const glm::ivec3 d = data.grid.dims;
  const glm::ivec3 nb = (d + kBrickSize - 1) / kBrickSize;
  if (brickData_ != data.values.data() || brickDims_ != nb) {
    // Min / max over the voxels a trilinear sample in brick b can read: [B b - 1, B b + B],
    // clamped; separable, one axis at a time.
    const float inf = std::numeric_limits<float>::infinity();
    auto range = [&](int b, int n, int& lo, int& hi) {
      lo = std::max(0, b * kBrickSize - 1);
      hi = std::min(n - 1, b * kBrickSize + kBrickSize);
    };
    // x: (nb.x, d.y, d.z)
    std::vector<float> ax(size_t(nb.x) * d.y * d.z * 2);
    parallelSlices(d.z, [&](int k) {
      for (int j = 0; j < d.y; ++j) {
        const float* row = &data.values[data.grid.linearIndex(0, j, k)];
        for (int b = 0; b < nb.x; ++b) {
          int lo, hi;
          range(b, d.x, lo, hi);
          float mn = inf, mx = -inf;
          for (int i = lo; i <= hi; ++i) {
            mn = std::min(mn, row[i]);
            mx = std::max(mx, row[i]);
          }
          float* o = &ax[((size_t(k) * d.y + j) * nb.x + b) * 2];
          o[0] = mn;
          o[1] = mx;
        }
      }
    });
    // y: (nb.x, nb.y, d.z)
    std::vector<float> ay(size_t(nb.x) * nb.y * d.z * 2);
    parallelSlices(d.z, [&](int k) {
      for (int by = 0; by < nb.y; ++by) {
        int lo, hi;
        range(by, d.y, lo, hi);
        for (int bx = 0; bx < nb.x; ++bx) {
          float mn = inf, mx = -inf;
          for (int j = lo; j <= hi; ++j) {
            const float* s = &ax[((size_t(k) * d.y + j) * nb.x + bx) * 2];
            mn = std::min(mn, s[0]);
            mx = std::max(mx, s[1]);
          }
          float* o = &ay[((size_t(k) * nb.y + by) * nb.x + bx) * 2];
          o[0] = mn;
          o[1] = mx;
        }
      }
    });
    brickMin_.assign(size_t(nb.x) * nb.y * nb.z, inf);
    brickMax_.assign(size_t(nb.x) * nb.y * nb.z, -inf);
    for (int bz = 0; bz < nb.z; ++bz) {
      int lo, hi;
      range(bz, d.z, lo, hi);
      for (int k = lo; k <= hi; ++k)
        for (int by = 0; by < nb.y; ++by)
          for (int bx = 0; bx < nb.x; ++bx) {
            const float* s = &ay[((size_t(k) * nb.y + by) * nb.x + bx) * 2];
            const size_t o = (size_t(bz) * nb.y + by) * nb.x + bx;
            brickMin_[o] = std::min(brickMin_[o], s[0]);
            brickMax_[o] = std::max(brickMax_[o], s[1]);
          }
    }
    brickData_ = data.values.data();
    brickDims_ = nb;
    occupancy_.reset();
  }
  std::vector<float> key;
  std::vector<std::vector<int>> prefix;  // per tf: entries with tau > 0 before index i
  for (const TransferFunction* tf : tfs) {
    std::vector<float> t = tf->table(kTransferTableSize);
    std::vector<int> p(kTransferTableSize + 1, 0);
    for (int i = 0; i < kTransferTableSize; ++i) p[i + 1] = p[i] + (t[size_t(i) * 4 + 3] > 0.0f ? 1 : 0);
    prefix.push_back(std::move(p));
    key.insert(key.end(), t.begin(), t.end());
    key.push_back(float(tf->level));
    key.push_back(float(tf->window));
  }
  if (occupancy_ && key == occupancyTables_) return;
  const int limit = driverMaxTextureSize();
  if (nb.x > limit || nb.y > limit || nb.z > limit) {  // beyond 8 times the limit: no skipping
    occupancy_.reset();
    occupancyBytes_ = 0;
    return;
  }
  std::vector<uint8_t> occ(brickMin_.size(), 0);
  const int n = kTransferTableSize;
  for (size_t b = 0; b < occ.size(); ++b) {
    for (size_t t = 0; t < tfs.size() && !occ[b]; ++t) {
      const TransferFunction& tf = *tfs[t];
      const double lo = tf.level - 0.5 * tf.window;
      const double u0 = std::clamp((double(brickMin_[b]) - lo) / tf.window, 0.0, 1.0);
      const double u1 = std::clamp((double(brickMax_[b]) - lo) / tf.window, 0.0, 1.0);
      const int i0 = std::max(0, int(std::floor(u0 * (n - 1))) - 1);
      const int i1 = std::min(n - 1, int(std::ceil(u1 * (n - 1))) + 1);
      if (prefix[t][size_t(i1) + 1] - prefix[t][size_t(i0)] > 0) occ[b] = 255;
    }
  }
  const auto& g = gl::fn();
  if (!occupancy_) occupancy_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_3D, occupancy_.id());
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R8, brickDims_.x, brickDims_.y, brickDims_.z, 0, GL_RED, GL_UNSIGNED_BYTE,
                 occ.data());
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  linearClampParams(GL_NEAREST);
  g.glBindTexture(GL_TEXTURE_3D, 0);
  gl::checkGlError("uploading the brick occupancy (R8 3D)");
  occupancyBytes_ = occ.size();
  occupancyTables_ = std::move(key);
}

}  // namespace incise
