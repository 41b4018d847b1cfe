// The precomputed gradient texture (VolumeTextures::updateGradients, issue 13's one-time
// costs) read back from the GL: every texel of every brick is VolumeData::gradient at its
// voxel centre, rounded to float (RGBA32F, == per component; alpha 0), one texture and bricks.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "render/common/volume_textures.h"
#include "render/gl/gl_util.h"
#include "tests/support/gl_test_env.h"

namespace incise {
namespace {

void expectTexturesHoldTheReferenceGradient(const VolumeData& data, int limit, const std::string& what) {
  VolumeTextures tex;
  if (limit > 0) tex.setMaxTextureSize(limit);
  tex.update(data, TransferFunction::preset("ct-soft-tissue"), false, false, true);
  tex.updateGradients(data);
  const BrickLayout& layout = tex.bricks();
  ASSERT_EQ(layout.bricks.size() > 1, limit > 0) << what;
  const auto& g = gl::fn();
  long texels = 0, mismatches = 0;
  for (size_t b = 0; b < layout.bricks.size(); ++b) {
    const Brick& br = layout.bricks[b];
    std::vector<float> px(size_t(br.size.x) * br.size.y * br.size.z * 4, -1.0f);
    g.glBindTexture(GL_TEXTURE_3D, tex.brickGradients(b));
    g.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    g.glGetTexImage(GL_TEXTURE_3D, 0, GL_RGBA, GL_FLOAT, px.data());
    g.glBindTexture(GL_TEXTURE_3D, 0);
    gl::checkGlError("reading back the gradient texture");
    const float* p = px.data();
    for (int k = 0; k < br.size.z; ++k)
      for (int j = 0; j < br.size.y; ++j)
        for (int i = 0; i < br.size.x; ++i, p += 4) {
          const glm::ivec3 v = br.origin + glm::ivec3(i, j, k);
          const glm::dvec3 ref = data.gradient(glm::dvec3(v));
          const float want[4] = {float(ref.x), float(ref.y), float(ref.z), 0.0f};
          ++texels;
          if (!(p[0] == want[0] && p[1] == want[1] && p[2] == want[2] && p[3] == want[3])) {
            if (mismatches++ < 5)
              ADD_FAILURE() << what << ", brick " << b << ", voxel (" << v.x << ", " << v.y << ", " << v.z << "): ("
                            << p[0] << ", " << p[1] << ", " << p[2] << ", " << p[3] << "), expected (" << want[0]
                            << ", " << want[1] << ", " << want[2] << ", 0)";
          }
        }
  }
  EXPECT_EQ(mismatches, 0) << what;
  EXPECT_EQ(texels, long(layout.voxels())) << what;
}

TEST(GlGradientTexture, HoldsTheReferenceGradientAtEveryVoxel) {
  auto ctx = test::makeTestContext();
  for (const char* name : {"segmentation-oblique", "segmentation-aniso"}) {
    const VolumeData data = test::phantomData(name, 48);
    expectTexturesHoldTheReferenceGradient(data, 0, std::string(name) + ", one texture");
  }
}

TEST(GlGradientTexture, EveryBrickHoldsTheReferenceGradientOfItsVoxels) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation-oblique", 48);
  expectTexturesHoldTheReferenceGradient(data, 20, "segmentation-oblique, bricks of 20");
}

}  // namespace
}  // namespace incise
