// The optical model in the ray caster (paper 5.1-5.5): Blinn-Phong with the data gradient
// (shaders/common/shade_phong.glsl, gradient_central.glsl, gradient_texture.glsl or, with the
// fast paths, ray/gradient_packed.glsl) and the clip surface models
// (common/clip_surface_{skin,impregnation,layer}.glsl). Binds the ShadingBlock both GL
// renderers share (render/common/shading_block.h).
//
// Packed gradients (the fast path for precomputed gradients, RayRenderer::setFastPaths): one
// RGBA 3D texture holds the volume's texel value in r, exactly as the volume texture holds it
// (R32F -> RGBA32F, R16_SNORM -> RGBA16_SNORM, R16 -> RGBA16), and the world gradient
// (VolumeData::gradient at the voxel centres) in gba, in float or scaled into the normalized
// range by the largest component (decoded in the shader: g = gba * scale + bias). It is bound
// as the volume (unit::Volume), so classification reads the same values and a lit sample
// takes one 3D fetch instead of two (the driver merges the two identical fetches).
// With INCISE_PACKED_RGBA8 in the program (opt-in) 8-bit data get RGBA8 instead of RGBA16:
// faster on llvmpipe, less exact (ray/gradient_packed.glsl).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "render/common/shading_block.h"
#include "render/gl/gl_util.h"
#include "render/ray/techniques.h"

namespace incise::ray {

namespace {

// Runs body(k) for k in [0, n) on both cores.
template <typename Body>
void parallelSlices(int n, Body body) {
  std::thread other([&] {
    for (int k = 0; k < n / 2; ++k) body(k);
  });
  for (int k = n / 2; k < n; ++k) body(k);
  other.join();
}

class PackedGradients {
 public:
  // Re-made when the volume or its texture format changes.
  void update(const VolumeData& data, const VolumeTextures& textures, bool eightBit);
  GLuint texture() const { return texture_.id(); }
  float scale() const { return scale_; }
  float bias() const { return bias_; }
  uint64_t bytes() const { return bytes_; }

 private:
  gl::Texture texture_;
  const float* data_ = nullptr;
  std::string format_;
  bool eight_ = false;
  float scale_ = 1.0f, bias_ = 0.0f;
  uint64_t bytes_ = 0;
};

void PackedGradients::update(const VolumeData& data, const VolumeTextures& textures, bool eightBit) {
  const std::string& vf = textures.volumeFormat();
  eightBit = eightBit && vf == "R16 (8-bit data)";
  if (texture_ && data_ == data.values.data() && format_ == vf && eight_ == eightBit) return;
  const glm::ivec3 d = data.grid.dims;
  const size_t slice = size_t(d.x) * size_t(d.y);
  const bool isFloat = vf == "R32F", isSnorm = vf == "R16_SNORM";
  // The largest gradient component: the normalized formats' full range.
  double gmax = 0.0;
  if (!isFloat) {
    std::vector<double> part(size_t(d.z), 0.0);
    parallelSlices(d.z, [&](int k) {
      double m = 0.0;
      for (int j = 0; j < d.y; ++j)
        for (int i = 0; i < d.x; ++i) {
          const glm::dvec3 g = data.voxelGradient(i, j, k);
          m = std::max({m, std::abs(g.x), std::abs(g.y), std::abs(g.z)});
        }
      part[size_t(k)] = m;
    });
    for (double m : part) gmax = std::max(gmax, m);
    if (!(gmax > 0.0)) gmax = 1.0;
  }
  // Texel value exactly as VolumeTextures stores it (physical = texel * scale + offset there).
  const double vscale = textures.valueScale(), voffset = textures.valueOffset();
  const auto& g = gl::fn();
  texture_.reset();
  texture_ = gl::Texture::create();
  g.glBindTexture(GL_TEXTURE_3D, texture_.id());
  const GLenum internal = isFloat ? GL_RGBA32F : (isSnorm ? GL_RGBA16_SNORM : (eightBit ? GL_RGBA8 : GL_RGBA16));
  const GLenum type = isFloat ? GL_FLOAT : (isSnorm ? GL_SHORT : (eightBit ? GL_UNSIGNED_BYTE : GL_UNSIGNED_SHORT));
  const std::string what =
      "uploading the packed value + gradient texture (" +
      std::string(isFloat ? "RGBA32F" : (isSnorm ? "RGBA16_SNORM" : (eightBit ? "RGBA8" : "RGBA16"))) + " 3D)";
  g.glTexImage3D(GL_TEXTURE_3D, 0, GLint(internal), d.x, d.y, d.z, 0, GL_RGBA, type, nullptr);
  gl::checkGlError(what);
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const size_t texelBytes = isFloat ? 16 : (eightBit ? 4 : 8);
  const int slab = int(std::max<size_t>(1, (size_t(32) << 20) / (slice * texelBytes)));
  std::vector<float> bufF;
  std::vector<int16_t> bufS;
  std::vector<uint16_t> bufU;
  std::vector<uint8_t> buf8;
  for (int z0 = 0; z0 < d.z; z0 += slab) {
    const int nz = std::min(slab, d.z - z0);
    const size_t n = slice * size_t(nz) * 4;
    if (isFloat)
      bufF.resize(n);
    else if (isSnorm)
      bufS.resize(n);
    else if (eightBit)
      buf8.resize(n);
    else
      bufU.resize(n);
    parallelSlices(nz, [&](int kk) {
      const int k = z0 + kk;
      size_t o = size_t(kk) * slice * 4;
      for (int j = 0; j < d.y; ++j)
        for (int i = 0; i < d.x; ++i, o += 4) {
          const float v = data.values[data.grid.linearIndex(i, j, k)];
          const glm::dvec3 gw = data.voxelGradient(i, j, k);
          if (isFloat) {
            bufF[o] = v;
            bufF[o + 1] = float(gw.x);
            bufF[o + 2] = float(gw.y);
            bufF[o + 3] = float(gw.z);
          } else if (isSnorm) {
            bufS[o] = int16_t(std::lround((double(v) - voffset) / vscale * 32767.0));
            for (int c = 0; c < 3; ++c) bufS[o + 1 + c] = int16_t(std::lround(gw[c] / gmax * 32767.0));
          } else if (eightBit) {
            buf8[o] = uint8_t(std::lround((double(v) - voffset) / vscale * 255.0));
            for (int c = 0; c < 3; ++c) buf8[o + 1 + c] = uint8_t(std::lround((gw[c] / gmax * 0.5 + 0.5) * 255.0));
          } else {
            bufU[o] = uint16_t(std::lround((double(v) - voffset) / vscale * 65535.0));
            // 32767 + g / gmax x 32767: a zero gradient (flat data) is a texel, as in SNORM.
            for (int c = 0; c < 3; ++c) bufU[o + 1 + c] = uint16_t(32767 + std::lround(gw[c] / gmax * 32767.0));
          }
        }
    });
    const void* px =
        isFloat
            ? static_cast<const void*>(bufF.data())
            : (isSnorm ? static_cast<const void*>(bufS.data())
                       : (eightBit ? static_cast<const void*>(buf8.data()) : static_cast<const void*>(bufU.data())));
    g.glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, z0, d.x, d.y, nz, GL_RGBA, type, px);
  }
  g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
  g.glBindTexture(GL_TEXTURE_3D, 0);
  gl::checkGlError(what);
  // Decode: float as is; SNORM texel t = g / gmax; RGBA16 t = (32767 + g / gmax x 32767) / 65535 (a
  // zero gradient decodes to 0 up to float rounding: with t = (g / gmax + 1) / 2 it was gmax / 65535 per
  // component, which lit flat regions of 8-bit data RMSE 9e-4 off the reference); RGBA8 t = (g / gmax + 1) / 2.
  scale_ = isFloat ? 1.0f : float(isSnorm ? gmax : (eightBit ? 2.0 * gmax : gmax * 65535.0 / 32767.0));
  bias_ = isFloat || isSnorm ? 0.0f : float(-gmax);
  bytes_ = data.grid.voxelCount() * texelBytes;
  data_ = data.values.data();
  format_ = vf;
  eight_ = eightBit;
}

class ShadingPart final : public RayPart {
 public:
  void bind(const Frame& f) override {
    const bool packed = f.fastPaths && !f.textures.bricks().bricked() && f.key.has(Feature::GradientTexture);
    block_.bind(f.scene, f.data, packed ? f.key.without(Feature::GradientTexture) : f.key, f.program, f.textures);
    if (!packed) return;
    // A program with INCISE_PACKED_RGBA8 (ray/gradient_packed.glsl) decodes uPackedGradient8: it asks
    // for RGBA8 where the data are 8-bit (an accuracy-for-speed choice, off by default).
    const GLint eightLoc = f.program.uniform("uPackedGradient8");
    packed_.update(f.data, f.textures, eightLoc >= 0);
    bindTexture(unit::Volume, GL_TEXTURE_3D, packed_.texture());
    // The transparent prefix (INCISE_LIT_PREFIX, ray/gradient_packed.glsl) classifies from the
    // one-channel volume texture, bound at the gradient unit (the packed path binds no other there).
    if (f.program.uniform("uVolumeScalar") >= 0) bindTexture(unit::Gradient, GL_TEXTURE_3D, f.textures.volume());
    gl::fn().glUniform2f(eightLoc >= 0 ? eightLoc : f.program.uniform("uPackedGradient"), packed_.scale(),
                         packed_.bias());
  }
  void report(const Frame& f, RenderReport& r) const override {
    if (f.fastPaths && !f.textures.bricks().bricked() && f.key.has(Feature::GradientTexture))
      r.textureBytes += packed_.bytes();
  }

 private:
  ShadingBlock block_;
  PackedGradients packed_;
};

}  // namespace

std::unique_ptr<RayPart> makeShading() { return std::make_unique<ShadingPart>(); }

}  // namespace incise::ray
