// The ray caster's shading and tagging parts (render/ray_parts.h): the std140 blocks of
// optical_model.glsl and classify_tagged.glsl and their textures.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "render/gl/gl_util.h"
#include "render/ray_parts.h"

namespace incise::ray {

namespace {

struct ShadingParamsGpu {
  float indexGradToWorld[16];
  float texel[4];     // 1 / dims, gradient epsilon
  float material[4];  // ambient, diffuse, specular, shininess
  float layer[4];     // thickness, weight function, visible side, mark
  int32_t info[4];    // light count
  float lightTravel[kMaxLights][4];
  float lightColour[kMaxLights][4];
};
static_assert(sizeof(ShadingParamsGpu) == 64 + 4 * 16 + 2 * 16 * kMaxLights, "ShadingParams: std140 size");
static_assert(offsetof(ShadingParamsGpu, info) == 64 + 3 * 16 && offsetof(ShadingParamsGpu, lightTravel) == 64 + 4 * 16,
              "ShadingParams: std140 offsets");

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

int weightCode(WeightFunction w) {
  switch (w) {
    case WeightFunction::Step: return 0;
    case WeightFunction::Linear: return 1;
    case WeightFunction::Smooth: return 2;
  }
  return 0;
}

}  // namespace

void ShadingPart::bind(const Frame& f, VolumeTextures& textures) {
  const Shading& sh = f.scene.shading;
  if (int(sh.lights.size()) > kMaxLights)
    throw std::invalid_argument("shading.lights: the GL ray caster takes at most " + std::to_string(kMaxLights) +
                                " lights, got " + std::to_string(sh.lights.size()));
  ShadingParamsGpu p{};
  const Grid& grid = f.data.grid;
  const glm::dmat3 toWorld = grid.direction * glm::dmat3(glm::dvec3(1.0 / grid.spacing.x, 0, 0),
                                                          glm::dvec3(0, 1.0 / grid.spacing.y, 0),
                                                          glm::dvec3(0, 0, 1.0 / grid.spacing.z));
  const glm::mat4 m{glm::mat3(toWorld)};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) p.indexGradToWorld[c * 4 + r] = m[c][r];
  put3(p.texel, 1.0 / glm::dvec3(grid.dims), 1e-3 * f.scene.tf.window);
  p.material[0] = float(sh.ambient);
  p.material[1] = float(sh.diffuse);
  p.material[2] = float(sh.specular);
  p.material[3] = float(sh.shininess);
  p.layer[0] = float(sh.layerThicknessMm);
  p.layer[1] = float(weightCode(sh.weight));
  p.layer[2] = f.scene.clip.mode == ClipMode::Cut ? 1.0f : -1.0f;
  p.layer[3] = sh.markClipSurface ? 1.0f : 0.0f;
  p.info[0] = int(sh.lights.size());
  const glm::dvec3 forward = f.scene.camera.frame().forward;
  for (size_t i = 0; i < sh.lights.size(); ++i) {
    put3(p.lightTravel[i], sh.lights[i].headlight ? forward : sh.lights[i].direction);
    put3(p.lightColour[i], sh.lights[i].colour);
  }
  uploadBlock(ubo_, 2, p);
  if (f.key.has(Feature::GradientTexture)) {
    textures.updateGradients(f.data);
    bindTexture(2, GL_TEXTURE_3D, textures.gradients());
  }
  if (f.key.has(Feature::GradientOpacity))
    gl::fn().glUniform1f(f.program.uniform("uOpacityPerGradient"), float(sh.gradientOpacityScaleMm / f.scene.tf.window));
}

void TaggingPart::check(const Scene& scene) {
  if (scene.smoothSegmentBoundaries && int(scene.segments.size()) > kMaxSmoothSegments)
    throw std::invalid_argument("smooth_segment_boundaries: the GL ray caster places the boundaries of at most " +
                                std::to_string(kMaxSmoothSegments) + " styled segments, got " +
                                std::to_string(scene.segments.size()));
  if (int(scene.segments.size()) > kMaxSegmentStyles)
    throw std::invalid_argument("segments: the GL ray caster takes at most " + std::to_string(kMaxSegmentStyles) +
                                " styled labels, got " + std::to_string(scene.segments.size()));
}

void TaggingPart::bind(const Frame& f, VolumeTextures& textures) {
  SegmentStylesGpu s{};
  std::vector<float> tables = f.scene.tf.table(kTransferTableSize);  // layer 0: unused by styles, keeps >= 1 layer
  int layers = 1;
  for (size_t i = 0; i < f.scene.segments.size(); ++i) {
    const SegmentStyle& st = f.scene.segments[i];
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
      g.window[0] = float(st.tf->level - 0.5 * st.tf->window);
      g.window[1] = float(1.0 / st.tf->window);
    }
  }
  s.count[0] = int(f.scene.segments.size());
  uploadBlock(ubo_, 3, s);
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
  bindTexture(6, GL_TEXTURE_3D, textures.labels());
  bindTexture(7, GL_TEXTURE_1D_ARRAY, tfArray_.id());
  if (f.key.has(Feature::SmoothSegments)) bindDistances(f);
}

void TaggingPart::bindDistances(const Frame& f) {
  const VolumeData& d = f.data;
  const auto& g = gl::fn();
  if (int(d.distanceLabels.size()) > kMaxSmoothSegments)
    throw std::invalid_argument("smooth_segment_boundaries: at most " + std::to_string(kMaxSmoothSegments) + " segments");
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
  bindTexture(8, GL_TEXTURE_3D, distances_[0].id());
  bindTexture(9, GL_TEXTURE_3D, distances_[1].id());
  int labels[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (size_t i = 0; i < d.distanceLabels.size(); ++i) labels[i] = d.distanceLabels[i];
  g.glUniform4i(f.program.uniform("uDistanceLabels0"), labels[0], labels[1], labels[2], labels[3]);
  g.glUniform4i(f.program.uniform("uDistanceLabels1"), labels[4], labels[5], labels[6], labels[7]);
}

}  // namespace incise::ray
