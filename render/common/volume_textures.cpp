#include "render/common/volume_textures.h"

#include <chrono>
#include <thread>

#include "render/gl/gl_util.h"

namespace incise {

void VolumeTextures::update(const VolumeData& data, const TransferFunction& tf, bool needLabels) {
  const auto start = std::chrono::steady_clock::now();
  const auto& g = gl::fn();
  bool uploaded = false;
  const glm::ivec3 d = data.grid.dims;
  if (!volume_ || volumeData_ != data.values.data() || dims_ != d) {
    volume_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_3D, volume_.id());
    g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, d.x, d.y, d.z, 0, GL_RED, GL_FLOAT, data.values.data());
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
    gl::checkGlError("uploading the volume (R32F 3D)");
    volumeData_ = data.values.data();
    dims_ = d;
    labels_.reset();
    labelData_ = nullptr;
    gradients_.reset();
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
    labels_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_3D, labels_.id());
    g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32I, d.x, d.y, d.z, 0, GL_RED_INTEGER, GL_INT, data.labels->labels.data());
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
    gl::checkGlError("uploading the label map (R32I 3D)");
    labelData_ = data.labels->labels.data();
    uploaded = true;
  }
  if (uploaded) uploadMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace incise

namespace incise {

void VolumeTextures::updateGradients(const VolumeData& data) {
  if (gradients_ && gradientData_ == data.values.data()) return;
  const auto start = std::chrono::steady_clock::now();
  const glm::ivec3 d = data.grid.dims;
  std::vector<float> rgba(data.grid.voxelCount() * 4);
  auto work = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < d.y; ++j)
        for (int i = 0; i < d.x; ++i) {
          const glm::dvec3 gw = data.gradient(glm::dvec3(i, j, k));
          float* px = &rgba[data.grid.linearIndex(i, j, k) * 4];
          px[0] = float(gw.x);
          px[1] = float(gw.y);
          px[2] = float(gw.z);
          px[3] = 0.0f;
        }
  };
  std::thread half(work, 0, d.z / 2);
  work(d.z / 2, d.z);
  half.join();
  const auto& g = gl::fn();
  gradients_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_3D, gradients_.id());
  g.glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA32F, d.x, d.y, d.z, 0, GL_RGBA, GL_FLOAT, rgba.data());
  g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
  gl::checkGlError("uploading the gradient texture (RGBA32F 3D)");
  gradientData_ = data.values.data();
  uploadMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace incise
