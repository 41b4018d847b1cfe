#include "render/common/feature_key.h"

namespace incise {

namespace {

ClipTechnique clipTechnique(const Scene& s) { return s.clip.enabled() ? s.clip.technique : ClipTechnique::None; }
bool clips(const Scene& s) { return clipTechnique(s) != ClipTechnique::None; }
bool shadedClip(const Scene& s, ClipSurfaceModel m) {
  return s.shading.enabled && clips(s) && s.shading.clipSurface == m;
}

// Each feature once: its name in variant names, its GLSL #define and when a scene calls
// for it. variantKeyFor is the OR of the rows whose predicate holds; a renderer that cannot
// draw a bit refuses the scene (render/ray/techniques.cpp, render/slice/techniques.cpp).
struct FeatureInfo {
  Feature feature;
  const char* name;    // in variant names
  const char* define;  // in GLSL
  bool (*calledFor)(const Scene&);
};
constexpr FeatureInfo kFeatures[] = {
    {Feature::Orthographic, "ortho", "INCISE_ORTHOGRAPHIC",
     [](const Scene& s) { return s.camera.projection == Projection::Orthographic; }},
    {Feature::Clip, "clip", "INCISE_CLIP", clips},
    {Feature::ClipAnalytic, "clip-analytic", "INCISE_CLIP_ANALYTIC",
     [](const Scene& s) { return clipTechnique(s) == ClipTechnique::Analytic; }},
    {Feature::Shading, "shading", "INCISE_SHADING", [](const Scene& s) { return s.shading.enabled; }},
    {Feature::ClipTorus, "clip-torus", "INCISE_CLIP_TORUS",
     [](const Scene& s) {
       if (clipTechnique(s) != ClipTechnique::Analytic) return false;
       for (const auto& o : s.clip.objects)
         if (o.shape && o.shape->kind == ShapeKind::Torus) return true;
       return false;
     }},
    {Feature::ClipDepth, "clip-depth", "INCISE_CLIP_DEPTH",
     [](const Scene& s) { return clipTechnique(s) == ClipTechnique::RayDepth; }},
    {Feature::ClipVoxelBinary, "clip-voxel-binary", "INCISE_CLIP_VOXEL_BINARY",
     [](const Scene& s) { return clipTechnique(s) == ClipTechnique::VoxelBinary; }},
    {Feature::ClipVoxelDistance, "clip-voxel-distance", "INCISE_CLIP_VOXEL_DISTANCE",
     [](const Scene& s) { return clipTechnique(s) == ClipTechnique::VoxelDistance; }},
    {Feature::GradientTexture, "gradient-texture", "INCISE_GRADIENT_TEXTURE",
     [](const Scene& s) { return s.shading.enabled && s.shading.precomputedGradients; }},
    {Feature::ClipSkin, "skin", "INCISE_CLIP_SKIN",
     [](const Scene& s) { return shadedClip(s, ClipSurfaceModel::Skin); }},
    // The layer needs a distance: the shapes' combined SDF, the clip volume, or for clip
    // meshes (ray-depth and the slice renderer's depth techniques) the distance along the ray
    // from the clip surface the ray enters through (render/reference/layer_distance.h); a
    // binary mask has none.
    {Feature::ClipImpregnation, "impregnation", "INCISE_CLIP_IMPREGNATION",
     [](const Scene& s) {
       return shadedClip(s, ClipSurfaceModel::Impregnation) && clipTechnique(s) != ClipTechnique::VoxelBinary;
     }},
    {Feature::ClipSurface, "clip-surface", "INCISE_CLIP_SURFACE",
     [](const Scene& s) { return shadedClip(s, ClipSurfaceModel::Surface); }},
    {Feature::Tagging, "tagging", "INCISE_TAGGING", [](const Scene& s) { return !s.segments.empty(); }},
    {Feature::SmoothSegments, "smooth-segments", "INCISE_SMOOTH_SEGMENTS",
     [](const Scene& s) { return !s.segments.empty() && s.smoothSegmentBoundaries; }},
    {Feature::GradientOpacity, "gradient-opacity", "INCISE_GRADIENT_OPACITY",
     [](const Scene& s) { return s.shading.enabled && s.shading.gradientOpacityModulation; }},
    {Feature::ClipFade, "clip-fade", "INCISE_CLIP_FADE",
     [](const Scene& s) { return clips(s) && s.clip.fadeWidthMm > 0.0; }},
    {Feature::ClipExplode, "clip-explode", "INCISE_CLIP_EXPLODE",
     [](const Scene& s) { return clips(s) && s.clip.exploded(); }},
    // One plane, box, sphere or cylinder (no torus): the ray caster's variant compiles its
    // one span without the span algebra, whose code alone cost llvmpipe 2.8x per pixel
    // (docs/performance.md).
    {Feature::ClipOneShape, "clip-one-shape", "INCISE_CLIP_ONE_SHAPE",
     [](const Scene& s) {
       return clipTechnique(s) == ClipTechnique::Analytic && s.clip.objects.size() == 1 &&
              s.clip.objects.front().shape && s.clip.objects.front().shape->kind != ShapeKind::Torus;
     }},
    // ... of which a ray keeps at most one visible interval: a half-space (probe or cut) or any
    // convex probe (not drawn exploded or faded, which also integrate the other side). The
    // ray caster marches it as the unclipped program does, [a, b] tightened to it
    // (MAX_INTERVALS 1, no interval switching; docs/performance.md).
    {Feature::ClipOneInterval, "clip-one-interval", "INCISE_CLIP_ONE_INTERVAL",
     [](const Scene& s) {
       if (clipTechnique(s) != ClipTechnique::Analytic || s.clip.objects.size() != 1) return false;
       const auto& shape = s.clip.objects.front().shape;
       if (!shape || shape->kind == ShapeKind::Torus || s.clip.fadeWidthMm > 0.0 || s.clip.exploded()) return false;
       return shape->kind == ShapeKind::HalfSpace || s.clip.mode == ClipMode::Probe;
     }},
    // ... whose shape is a plane: the snippet compiles the plane's span only (llvmpipe runs
    // every branch of an `if`, so the other kinds' code cost every pixel).
    {Feature::ClipHalfSpace, "clip-half-space", "INCISE_CLIP_HALF_SPACE",
     [](const Scene& s) {
       return clipTechnique(s) == ClipTechnique::Analytic && s.clip.objects.size() == 1 &&
              s.clip.objects.front().shape && s.clip.objects.front().shape->kind == ShapeKind::HalfSpace;
     }},
    // More than one light: the ray caster's fast path loops over them; with one (the default
    // headlight) or none it lights without a loop, which llvmpipe runs 1.1-1.4x faster
    // (ray/shade_phong.glsl, docs/performance.md "Lit frames (session 6)").
    {Feature::ShadingLights, "lights", "INCISE_SHADING_LIGHTS",
     [](const Scene& s) { return s.shading.enabled && s.shading.lights.size() > 1; }},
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
  for (const auto& i : kFeatures)
    if (i.calledFor(scene)) k = k.with(i.feature);
  return k;
}

int maxIntervals(VariantKey key) {
  const bool manyIntervals = key.has(Feature::ClipDepth) || key.has(Feature::ClipVoxelBinary) ||
                             key.has(Feature::ClipVoxelDistance) || key.has(Feature::ClipTorus);
  if (manyIntervals) return kMaxDepthIntervals;
  if (key.has(Feature::ClipOneInterval)) return 1;
  return key.has(Feature::ClipOneShape) ? 2 : kMaxClipIntervals;  // a convex shape leaves at most two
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
