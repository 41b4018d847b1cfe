#include "render/common/feature_key.h"

namespace incise {

namespace {
struct FeatureInfo {
  Feature feature;
  const char* name;    // in variant names
  const char* define;  // in GLSL
};
constexpr FeatureInfo kFeatures[] = {
    {Feature::Orthographic, "ortho", "INCISE_ORTHOGRAPHIC"},
    {Feature::Clip, "clip", "INCISE_CLIP"},
    {Feature::ClipAnalytic, "clip-analytic", "INCISE_CLIP_ANALYTIC"},
    {Feature::Shading, "shading", "INCISE_SHADING"},
    {Feature::ClipTorus, "clip-torus", "INCISE_CLIP_TORUS"},
    {Feature::ClipDepth, "clip-depth", "INCISE_CLIP_DEPTH"},
    {Feature::ClipVoxelBinary, "clip-voxel-binary", "INCISE_CLIP_VOXEL_BINARY"},
    {Feature::ClipVoxelDistance, "clip-voxel-distance", "INCISE_CLIP_VOXEL_DISTANCE"},
    {Feature::GradientTexture, "gradient-texture", "INCISE_GRADIENT_TEXTURE"},
    {Feature::ClipSkin, "skin", "INCISE_CLIP_SKIN"},
    {Feature::ClipImpregnation, "impregnation", "INCISE_CLIP_IMPREGNATION"},
    {Feature::ClipSurface, "clip-surface", "INCISE_CLIP_SURFACE"},
    {Feature::Tagging, "tagging", "INCISE_TAGGING"},
    {Feature::SmoothSegments, "smooth-segments", "INCISE_SMOOTH_SEGMENTS"},
    {Feature::GradientOpacity, "gradient-opacity", "INCISE_GRADIENT_OPACITY"},
    {Feature::ClipFade, "clip-fade", "INCISE_CLIP_FADE"},
    {Feature::ClipExplode, "clip-explode", "INCISE_CLIP_EXPLODE"},
};
}  // namespace

const char* featureName(Feature f) {
  for (const auto& i : kFeatures)
    if (i.feature == f) return i.name;
  return "?";
}

const std::vector<Feature>& allFeatures() {
  static const std::vector<Feature> all = [] {
    std::vector<Feature> v;
    for (const auto& i : kFeatures) v.push_back(i.feature);
    return v;
  }();
  return all;
}

std::string VariantKey::name() const {
  std::string n;
  for (const auto& i : kFeatures)
    if (has(i.feature)) {
      if (!n.empty()) n += '+';
      n += i.name;
    }
  return n.empty() ? "base" : n;
}

VariantKey variantKeyFor(const Scene& scene) {
  VariantKey k;
  if (scene.camera.projection == Projection::Orthographic) k = k.with(Feature::Orthographic);
  const ClipTechnique t = scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None;
  if (t != ClipTechnique::None) {
    k = k.with(Feature::Clip);
    if (t == ClipTechnique::Analytic) {
      k = k.with(Feature::ClipAnalytic);
      for (const auto& o : scene.clip.objects)
        if (o.shape && o.shape->kind == ShapeKind::Torus) k = k.with(Feature::ClipTorus);
    }
    if (t == ClipTechnique::RayDepth) k = k.with(Feature::ClipDepth);
    if (t == ClipTechnique::VoxelBinary) k = k.with(Feature::ClipVoxelBinary);
    if (t == ClipTechnique::VoxelDistance) k = k.with(Feature::ClipVoxelDistance);
    if (scene.clip.fadeWidthMm > 0.0) k = k.with(Feature::ClipFade);
    if (scene.clip.exploded()) k = k.with(Feature::ClipExplode);
  }
  const Shading& sh = scene.shading;
  if (sh.enabled) {
    k = k.with(Feature::Shading);
    if (sh.precomputedGradients) k = k.with(Feature::GradientTexture);
    if (sh.gradientOpacityModulation) k = k.with(Feature::GradientOpacity);
    if (t != ClipTechnique::None) {
      if (sh.clipSurface == ClipSurfaceModel::Skin) k = k.with(Feature::ClipSkin);
      if (sh.clipSurface == ClipSurfaceModel::Surface) k = k.with(Feature::ClipSurface);
      // The layer needs a distance: the shapes' combined SDF, the clip volume, or for clip
      // meshes (ray-depth) the distance along the ray from the peeled boundary the ray enters
      // through (render/reference/layer_distance.h); a binary mask has none.
      const bool hasDistance =
          t == ClipTechnique::Analytic || t == ClipTechnique::VoxelDistance || t == ClipTechnique::RayDepth;
      if (sh.clipSurface == ClipSurfaceModel::Impregnation && hasDistance) k = k.with(Feature::ClipImpregnation);
    }
  }
  if (!scene.segments.empty()) {
    k = k.with(Feature::Tagging);
    if (scene.smoothSegmentBoundaries) k = k.with(Feature::SmoothSegments);
  }
  return k;
}

int maxIntervals(VariantKey key) {
  const bool manyIntervals = key.has(Feature::ClipDepth) || key.has(Feature::ClipVoxelBinary) ||
                             key.has(Feature::ClipVoxelDistance) || key.has(Feature::ClipTorus);
  return manyIntervals ? kMaxDepthIntervals : kMaxClipIntervals;
}

std::string variantDefines(VariantKey key) {
  std::string s = "// variant: " + key.name() + "\n";
  s += "#define MAX_CLIP_SHAPES " + std::to_string(kMaxClipShapes) + "\n";
  s += "#define MAX_INTERVALS " + std::to_string(maxIntervals(key)) + "\n";
  s += "#define MAX_LIGHTS " + std::to_string(kMaxLights) + "\n";
  s += "#define MAX_SEGMENT_STYLES " + std::to_string(kMaxSegmentStyles) + "\n";
  s += "#define MAX_DEPTH_OBJECTS " + std::to_string(kMaxDepthObjects) + "\n";
  for (const auto& i : kFeatures)
    if (key.has(i.feature)) s += "#define " + std::string(i.define) + " 1\n";
  return s;
}

}  // namespace incise
