// Volume tagging on the GPU, shared by both GL renderers (render/common/tagging_block.h;
// shaders/common/classify_tagged.glsl).
#include "render/common/tagging_block.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "render/common/gl_binding.h"
#include "render/common/units.h"
#include "render/gl/gl_util.h"

namespace incise {

namespace {

struct SegmentStyleGpu {
  int32_t info[4];  // label, visibility, tf layer, colour override
  float colour[4];  // rgb, ghost opacity
  float window[4];  // low end, 1 / width
};
struct SegmentStylesGpu {
  SegmentStyleGpu styles[kMaxSegmentStyles];
  int32_t count[4];
};
static_assert(sizeof(SegmentStyleGpu) == 48, "SegmentStyleGpu: std140 array stride");
static_assert(offsetof(SegmentStylesGpu, count) == 48 * kMaxSegmentStyles, "SegmentStyles: std140 offsets");

void put3(float* dst, const glm::dvec3& v, double w = 0.0) {
  dst[0] = float(v.x);
  dst[1] = float(v.y);
  dst[2] = float(v.z);
  dst[3] = float(w);
}

}  // namespace

std::vector<const TransferFunction*> TaggingBlock::transferFunctions(const Scene& scene) {
  std::vector<const TransferFunction*> tfs = {&scene.tf};
  for (const auto& st : scene.segments)
    if (st.tf) tfs.push_back(&*st.tf);
  return tfs;
}

void TaggingBlock::bind(const Scene& scene, const VolumeData& data, VariantKey key, const gl::Program& program,
                        VolumeTextures& textures) {
  SegmentStylesGpu s{};
  std::vector<float> tables = scene.tf.table(kTransferTableSize);  // layer 0: unused by styles, keeps >= 1 layer
  int layers = 1;
  for (size_t i = 0; i < scene.segments.size(); ++i) {
    const SegmentStyle& st = scene.segments[i];
    SegmentStyleGpu& g = s.styles[i];
    g.info[0] = st.label;
    g.info[1] = st.visibility == SegmentVisibility::Shown ? 0 : st.visibility == SegmentVisibility::Clipped ? 1 : 2;
    g.info[3] = st.colour ? 1 : 0;
    if (st.colour) put3(g.colour, *st.colour);
    g.colour[3] = float(st.ghostOpacity);
    if (st.tf) {
      const std::vector<float> t = st.tf->table(kTransferTableSize);
      tables.insert(tables.end(), t.begin(), t.end());
      g.info[2] = ++layers;  // layer (index + 1) of the array
      g.window[0] = float((st.tf->level - 0.5 * st.tf->window - textures.valueOffset()) / textures.valueScale());
      g.window[1] = float(textures.valueScale() / st.tf->window);
    }
  }
  s.count[0] = int(scene.segments.size());
  uploadBlock(ubo_, block::SegmentStyles, s);
  const auto& g = gl::fn();
  if (!tfArray_ || tables != tables_) {
    tfArray_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_1D_ARRAY, tfArray_.id());
    g.glTexImage2D(GL_TEXTURE_1D_ARRAY, 0, GL_RGBA32F, kTransferTableSize, layers, 0, GL_RGBA, GL_FLOAT, tables.data());
    g.glTexParameteri(GL_TEXTURE_1D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    g.glTexParameteri(GL_TEXTURE_1D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    g.glTexParameteri(GL_TEXTURE_1D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.glBindTexture(GL_TEXTURE_1D_ARRAY, 0);
    gl::checkGlError("uploading the segment transfer functions (RGBA32F 1D array)");
    tables_ = std::move(tables);
  }
  bindTexture(unit::Labels, GL_TEXTURE_3D, textures.labels());
  bindTexture(unit::TagTransfer, GL_TEXTURE_1D_ARRAY, tfArray_.id());
  if (key.has(Feature::SmoothSegments)) bindDistances(data, program);
}

void TaggingBlock::bindDistances(const VolumeData& d, const gl::Program& program) {
  const auto& g = gl::fn();
  if (int(d.distanceLabels.size()) > kMaxSmoothSegments)
    throw std::invalid_argument("smooth_segment_boundaries: at most " + std::to_string(kMaxSmoothSegments) +
                                " segments");
  if (!distances_[0] || distanceSource_ != d.segmentDistance.front().data()) {
    const glm::ivec3 n = d.grid.dims;
    const size_t voxels = d.grid.voxelCount();
    for (int t = 0; t < 2; ++t) {
      std::vector<float> rgba(voxels * 4, 1e6f);  // unused channels: far outside
      for (int c = 0; c < 4; ++c) {
        const size_t k = size_t(t * 4 + c);
        if (k >= d.segmentDistance.size()) continue;
        for (size_t v = 0; v < voxels; ++v) rgba[v * 4 + size_t(c)] = d.segmentDistance[k][v];
      }
      distances_[t] = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_3D, distances_[t].id());
      g.glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA32F, n.x, n.y, n.z, 0, GL_RGBA, GL_FLOAT, rgba.data());
      g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      g.glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        g.glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
    }
    gl::checkGlError("uploading the segment distance fields (2 x RGBA32F 3D)");
    distanceSource_ = d.segmentDistance.front().data();
  }
  bindTexture(unit::SegmentDistance0, GL_TEXTURE_3D, distances_[0].id());
  bindTexture(unit::SegmentDistance1, GL_TEXTURE_3D, distances_[1].id());
  int labels[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (size_t i = 0; i < d.distanceLabels.size(); ++i) labels[i] = d.distanceLabels[i];
  g.glUniform4i(program.uniform("uDistanceLabels0"), labels[0], labels[1], labels[2], labels[3]);
  g.glUniform4i(program.uniform("uDistanceLabels1"), labels[4], labels[5], labels[6], labels[7]);
}

}  // namespace incise
