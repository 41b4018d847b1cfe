#include "render/common/volume_textures.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>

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

// A new 3D texture of `internalFormat`, filled slab by slab: fill(z0, nz, T* out) writes
// `components` values per voxel of slices z0 .. z0+nz-1. No full-size staging copy.
template <typename T, typename Fill>
gl::Texture uploadSlabs(glm::ivec3 d, GLenum internalFormat, GLenum format, GLenum type, int components, GLint filter,
                        const std::string& what, Fill fill) {
  const auto& g = gl::fn();
  gl::Texture tex = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_3D, tex.id());
  g.glTexImage3D(GL_TEXTURE_3D, 0, GLint(internalFormat), d.x, d.y, d.z, 0, format, type, nullptr);
  gl::checkGlError(what);
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const size_t slice = size_t(d.x) * size_t(d.y) * size_t(components);
  const int slab = int(std::max<size_t>(1, (size_t(32) << 20) / (slice * sizeof(T))));
  std::vector<T> buf;
  for (int z0 = 0; z0 < d.z; z0 += slab) {
    const int nz = std::min(slab, d.z - z0);
    buf.resize(slice * size_t(nz));
    fill(z0, nz, buf.data());
    g.glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, z0, d.x, d.y, nz, format, type, buf.data());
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

}  // namespace

void VolumeTextures::update(const VolumeData& data, const TransferFunction& tf, bool needLabels, bool compact) {
  const auto start = Clock::now();
  const auto& g = gl::fn();
  bool uploaded = false;
  const glm::ivec3 d = data.grid.dims;
  if (!volume_ || volumeData_ != data.values.data() || dims_ != d || compact_ != compact) {
    volume_.reset();
    gradients_.reset();
    double lo = 0.0, hi = 0.0;
    const bool integers = compact && integerRange(data.values, lo, hi);
    const float* src = data.values.data();
    const size_t slice = size_t(d.x) * size_t(d.y);
    if (integers && lo >= 0.0 && hi <= 255.0) {
      // uint8 data in R16 (v * 257 / 65535 = v / 255): llvmpipe filters 8-bit formats with
      // 8-bit weights (RMSE 4e-3 against the reference on the engine), 16-bit ones in float.
      volume_ = uploadSlabs<uint16_t>(d, GL_R16, GL_RED, GL_UNSIGNED_SHORT, 1, GL_LINEAR,
                                      "uploading the volume (R16 3D)", [&](int z0, int nz, uint16_t* out) {
                                        const float* in = src + size_t(z0) * slice;
                                        for (size_t i = 0; i < size_t(nz) * slice; ++i)
                                          out[i] = uint16_t(in[i] * 257.0f);
                                      });
      valueScale_ = 255.0;
      volumeFormat_ = "R16 (8-bit data)";
    } else if (integers && lo >= -32767.0 && hi <= 32767.0) {
      volume_ = uploadSlabs<int16_t>(d, GL_R16_SNORM, GL_RED, GL_SHORT, 1, GL_LINEAR,
                                     "uploading the volume (R16_SNORM 3D)", [&](int z0, int nz, int16_t* out) {
                                       const float* in = src + size_t(z0) * slice;
                                       for (size_t i = 0; i < size_t(nz) * slice; ++i) out[i] = int16_t(in[i]);
                                     });
      valueScale_ = 32767.0;
      volumeFormat_ = "R16_SNORM";
    } else if (integers && lo >= 0.0 && hi <= 65535.0) {
      volume_ = uploadSlabs<uint16_t>(d, GL_R16, GL_RED, GL_UNSIGNED_SHORT, 1, GL_LINEAR,
                                      "uploading the volume (R16 3D)", [&](int z0, int nz, uint16_t* out) {
                                        const float* in = src + size_t(z0) * slice;
                                        for (size_t i = 0; i < size_t(nz) * slice; ++i) out[i] = uint16_t(in[i]);
                                      });
      valueScale_ = 65535.0;
      volumeFormat_ = "R16";
    } else {
      volume_ = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_3D, volume_.id());
      g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, d.x, d.y, d.z, 0, GL_RED, GL_FLOAT, data.values.data());
      linearClampParams(GL_LINEAR);
      gl::checkGlError("uploading the volume (R32F 3D)");
      valueScale_ = 1.0;
      volumeFormat_ = "R32F";
    }
    valueOffset_ = 0.0;
    volumeBytes_ = data.grid.voxelCount() * (volumeFormat_ == "R32F" ? 4 : 2);
    labelBytes_ = gradientBytes_ = 0;
    volumeData_ = data.values.data();
    dims_ = d;
    compact_ = compact;
    labels_.reset();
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
    const size_t slice = size_t(d.x) * size_t(d.y);
    if (compact && lo >= -128 && hi <= 127) {
      labels_ = uploadSlabs<int8_t>(d, GL_R8I, GL_RED_INTEGER, GL_BYTE, 1, GL_NEAREST,
                                    "uploading the label map (R8I 3D)", [&](int z0, int nz, int8_t* out) {
                                      for (size_t i = 0; i < size_t(nz) * slice; ++i)
                                        out[i] = int8_t(lab[size_t(z0) * slice + i]);
                                    });
      labelBytes_ = data.grid.voxelCount();
    } else if (compact && lo >= -32768 && hi <= 32767) {
      labels_ = uploadSlabs<int16_t>(d, GL_R16I, GL_RED_INTEGER, GL_SHORT, 1, GL_NEAREST,
                                     "uploading the label map (R16I 3D)", [&](int z0, int nz, int16_t* out) {
                                       for (size_t i = 0; i < size_t(nz) * slice; ++i)
                                         out[i] = int16_t(lab[size_t(z0) * slice + i]);
                                     });
      labelBytes_ = data.grid.voxelCount() * 2;
    } else {
      labels_ = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_3D, labels_.id());
      g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32I, d.x, d.y, d.z, 0, GL_RED_INTEGER, GL_INT, lab.data());
      linearClampParams(GL_NEAREST);
      gl::checkGlError("uploading the label map (R32I 3D)");
      labelBytes_ = data.grid.voxelCount() * 4;
    }
    labelData_ = lab.data();
    uploaded = true;
  }
  if (uploaded) uploadMs_ = msSince(start);
}

void VolumeTextures::updateGradients(const VolumeData& data) {
  if (gradients_ && gradientData_ == data.values.data()) return;
  const auto start = Clock::now();
  const glm::ivec3 d = data.grid.dims;
  const GLenum format = compact_ ? GL_RGBA16F : GL_RGBA32F;
  gradients_.reset();
  gradients_ = uploadSlabs<float>(
      d, format, GL_RGBA, GL_FLOAT, 4, GL_LINEAR,
      compact_ ? "uploading the gradient texture (RGBA16F 3D)" : "uploading the gradient texture (RGBA32F 3D)",
      [&](int z0, int nz, float* out) {
        parallelSlices(nz, [&](int kk) {
          const int k = z0 + kk;
          float* px = out + size_t(kk) * size_t(d.x) * size_t(d.y) * 4;
          for (int j = 0; j < d.y; ++j)
            for (int i = 0; i < d.x; ++i, px += 4) {
              const glm::dvec3 gw = data.gradient(glm::dvec3(i, j, k));
              px[0] = float(gw.x);
              px[1] = float(gw.y);
              px[2] = float(gw.z);
              px[3] = 0.0f;
            }
        });
      });
  gradientData_ = data.values.data();
  gradientBytes_ = data.grid.voxelCount() * (compact_ ? 8 : 16);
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
