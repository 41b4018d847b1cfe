// Paper section 4, voxel clipping (binary, distance), in the slice renderer (GLSL:
// render/shaders/slice/clip_voxel.glsl).
#include <cmath>
#include <stdexcept>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "render/slice/passes.h"

namespace incise::slice {

namespace {

// Section 4: a voxelized clip object, binary (nearest) or signed distance (trilinear),
// posed through its texture coordinates.
class Voxel final : public SliceClipTechnique {
 public:
  Voxel(bool binary, ClipMode mode) : binary_(binary), mode_(mode) {}
  const char* snippet() const override {
    return sliceClipSnippet(binary_ ? ClipTechnique::VoxelBinary : ClipTechnique::VoxelDistance);
  }
  int prepare(const SliceClipFrame& f) override {
    if (!f.volume) throw std::invalid_argument("clip: voxel clipping needs a clip volume");
    const auto& g = gl::fn();
    if (uploaded_ != f.volume || uploadedDims_ != f.volume->grid.dims) {
      tex_ = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_3D, tex_.id());
      const glm::ivec3 d = f.volume->grid.dims;
      const std::vector<float> data = binary_ ? f.volume->binary() : f.volume->distance;
      g.glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, d.x, d.y, d.z, 0, GL_RED, GL_FLOAT, data.data());
      const GLint filter = binary_ ? GL_NEAREST : GL_LINEAR;
      g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
      g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
      for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
      gl::checkGlError("uploading the clip volume");
      uploaded_ = f.volume;
      uploadedDims_ = d;
    }
    return 1;
  }
  void beginSweep(int, const gl::Program& p, const SliceClipFrame& f) override {
    const auto& g = gl::fn();
    p.use();
    bindPassTexture(GL_TEXTURE_3D, unit::SliceClip0, tex_.id(), p, "uClipVolume");
    const glm::mat4 m(f.volume->worldToTexture());
    g.glUniformMatrix4fv(p.uniform("uWorldToClipTex"), 1, GL_FALSE, glm::value_ptr(m));
    g.glUniform1i(p.uniform("uCut"), mode_ == ClipMode::Cut ? 1 : 0);
    g.glUniform1i(p.uniform("uBinary"), binary_ ? 1 : 0);
    g.glUniform1f(p.uniform("uFadeWidth"), float(f.clip->fadeWidthMm));
    const glm::vec3 texel(1.0 / glm::dvec3(f.volume->grid.dims));
    const double scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(f.volume->pose))));
    g.glUniform4f(p.uniform("uClipTexel"), texel.x, texel.y, texel.z, float(scale));  // impregnation variants
    g.glDisable(GL_DEPTH_TEST);
  }

 private:
  bool binary_;
  ClipMode mode_;
  gl::Texture tex_;
  const ClipVolume* uploaded_ = nullptr;
  glm::ivec3 uploadedDims_{0};
};

}  // namespace

std::unique_ptr<SliceClipTechnique> makeVoxel(bool binary, ClipMode mode) {
  return std::make_unique<Voxel>(binary, mode);
}

}  // namespace incise::slice
