#include "render/features.h"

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
  if (scene.clip.enabled()) {
    k = k.with(Feature::Clip);
    if (scene.clip.technique == ClipTechnique::Analytic) k = k.with(Feature::ClipAnalytic);
  }
  if (scene.shading.enabled) k = k.with(Feature::Shading);
  return k;
}

std::string variantDefines(VariantKey key) {
  std::string s = "// variant: " + key.name() + "\n";
  s += "#define MAX_CLIP_SHAPES " + std::to_string(kMaxClipShapes) + "\n";
  s += "#define MAX_INTERVALS " + std::to_string(kMaxClipIntervals) + "\n";
  for (const auto& i : kFeatures)
    if (key.has(i.feature)) s += "#define " + std::string(i.define) + " 1\n";
  return s;
}

}  // namespace incise
