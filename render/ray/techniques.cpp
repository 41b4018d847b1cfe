// The ray caster's technique registry: every feature bit of the variant key that the ray
// caster draws, with the hooks it fills, what it needs, what it refuses and what it binds.
// Adding a technique is one entry here plus its file (render/ray/techniques.h).
#include "render/ray/techniques.h"

#include <algorithm>
#include <stdexcept>

namespace incise::ray {

namespace {

constexpr uint32_t bit(Feature f) { return uint32_t(f); }
constexpr uint32_t kAnyClip = bit(Feature::ClipAnalytic) | bit(Feature::ClipDepth) | bit(Feature::ClipVoxelBinary) |
                              bit(Feature::ClipVoxelDistance);
constexpr uint32_t kAnyDistance = bit(Feature::ClipAnalytic) | bit(Feature::ClipVoxelDistance);
// Clip techniques that give the intervals of any ray (not only this pixel's primary ray).
constexpr uint32_t kAnyVolumeClip =
    bit(Feature::ClipAnalytic) | bit(Feature::ClipVoxelBinary) | bit(Feature::ClipVoxelDistance);

std::vector<RayTechnique> makeRegistry() {
  std::vector<RayTechnique> t;
  // Clip techniques (each fills clip_intervals: two of them in one key are a conflict).
  t.push_back({"analytic",
               Feature::ClipAnalytic,
               bit(Feature::Clip),
               0,
               {{"clip_intervals", "ray/clip_analytic.glsl"}},
               true,
               ClipTechnique::Analytic,
               checkAnalyticClip,
               makeAnalyticClip});
  t.push_back({"ray-depth",
               Feature::ClipDepth,
               bit(Feature::Clip),
               0,
               {{"clip_intervals", "ray/clip_depth_layers.glsl"}},
               true,
               ClipTechnique::RayDepth,
               checkDepthClip,
               makeDepthClip});
  t.push_back({"voxel-binary",
               Feature::ClipVoxelBinary,
               bit(Feature::Clip),
               0,
               {{"clip_intervals", "ray/clip_voxel.glsl"}},
               true,
               ClipTechnique::VoxelBinary,
               checkVoxelClip,
               makeVoxelClip});
  t.push_back({"voxel-distance",
               Feature::ClipVoxelDistance,
               bit(Feature::Clip),
               0,
               {{"clip_intervals", "ray/clip_voxel.glsl"}},
               true,
               ClipTechnique::VoxelDistance,
               checkVoxelClip,
               makeVoxelClip});
  // The optical model and volume tagging.
  t.push_back({"shading",
               Feature::Shading,
               0,
               0,
               {{"shade", "common/shade_phong.glsl"}},
               false,
               ClipTechnique::None,
               nullptr,
               makeShading});
  t.push_back({"tagging",
               Feature::Tagging,
               0,
               0,
               {{"classify", "ray/classify_tagged.glsl"}},
               false,
               ClipTechnique::None,
               checkTagging,
               makeTagging});
  // Refinements: a snippet or a #define only; their parent's part binds what they read.
  t.push_back({"clip-torus",
               Feature::ClipTorus,
               bit(Feature::Clip) | bit(Feature::ClipAnalytic),
               0,
               {},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  t.push_back({"clip-one-shape",
               Feature::ClipOneShape,
               bit(Feature::Clip) | bit(Feature::ClipAnalytic),
               0,
               {},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  t.push_back({"clip-one-interval",
               Feature::ClipOneInterval,
               bit(Feature::Clip) | bit(Feature::ClipAnalytic) | bit(Feature::ClipOneShape),
               0,
               {},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  t.push_back({"clip-half-space",
               Feature::ClipHalfSpace,
               bit(Feature::Clip) | bit(Feature::ClipAnalytic) | bit(Feature::ClipOneShape),
               0,
               {},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  t.push_back(
      {"lights", Feature::ShadingLights, bit(Feature::Shading), 0, {}, false, ClipTechnique::None, nullptr, nullptr});
  t.push_back({"gradient-texture",
               Feature::GradientTexture,
               bit(Feature::Shading),
               0,
               {{"gradient", "common/gradient_texture.glsl"}},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  t.push_back({"gradient-opacity",
               Feature::GradientOpacity,
               bit(Feature::Shading),
               0,
               {},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  t.push_back({"skin",
               Feature::ClipSkin,
               bit(Feature::Shading) | bit(Feature::Clip),
               kAnyClip,
               {{"clip_surface", "common/clip_surface_skin.glsl"}},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  // Impregnation: the clip distance of the shapes or the clip volume, or for ray-depth the
  // distance from the peeled boundary along the ray (ray/clip_depth_layers.glsl).
  t.push_back({"impregnation",
               Feature::ClipImpregnation,
               bit(Feature::Shading) | bit(Feature::Clip),
               kAnyDistance | bit(Feature::ClipDepth),
               {{"clip_surface", "common/clip_surface_impregnation.glsl"}},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  t.push_back({"clip-surface",
               Feature::ClipSurface,
               bit(Feature::Shading) | bit(Feature::Clip),
               kAnyClip,
               {{"clip_surface", "common/clip_surface_layer.glsl"}},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  t.push_back({"smooth-segments",
               Feature::SmoothSegments,
               bit(Feature::Tagging),
               0,
               {},
               false,
               ClipTechnique::None,
               nullptr,
               nullptr});
  // Fading and the exploded view: the whole ray in marchParts (one snippet, shared by both).
  // Fading needs the clip technique's distance (a binary mask has none: variantFor drops
  // the bit and the report says so); neither draws with ray-depth (refused in checkSupported).
  t.push_back({"clip-fade",
               Feature::ClipFade,
               bit(Feature::Clip),
               kAnyDistance,
               {{"clip_parts", "ray/clip_parts.glsl"}},
               false,
               ClipTechnique::None,
               nullptr,
               makeClipParts});
  t.push_back({"clip-explode",
               Feature::ClipExplode,
               bit(Feature::Clip),
               kAnyVolumeClip,
               {{"clip_parts", "ray/clip_parts.glsl"}},
               false,
               ClipTechnique::None,
               nullptr,
               makeClipParts});
  t.push_back({"ortho", Feature::Orthographic, 0, 0, {}, false, ClipTechnique::None, nullptr, nullptr});
  return t;
}

// The snippet of a hook no active technique fills.
const char* defaultSnippet(const std::string& hook, VariantKey key) {
  if (hook == "classify") return "ray/classify_tf.glsl";
  if (hook == "clip_intervals") return "ray/clip_none.glsl";
  if (hook == "gradient")
    return key.has(Feature::Shading) ? "common/gradient_central.glsl" : "common/gradient_none.glsl";
  if (hook == "shade") return "common/shade_none.glsl";
  if (hook == "clip_surface") return "common/clip_surface_none.glsl";
  if (hook == "clip_parts") return "ray/clip_parts_none.glsl";
  throw std::logic_error("ray caster: no default snippet for hook '" + hook + "'");
}

}  // namespace

bool RayTechnique::activeIn(VariantKey key) const {
  return key.has(bit) && (key.bits & needs) == needs && (needsAny == 0 || (key.bits & needsAny) != 0);
}

const std::vector<RayTechnique>& rayTechniques() {
  static const std::vector<RayTechnique> registry = makeRegistry();
  return registry;
}

std::vector<const RayTechnique*> activeTechniques(VariantKey key) {
  std::vector<const RayTechnique*> active;
  std::map<std::string, const RayTechnique*> filled;
  for (const auto& t : rayTechniques()) {
    if (!t.activeIn(key)) continue;
    for (const auto& [hook, snippet] : t.hooks) {
      auto [it, fresh] = filled.emplace(hook, &t);
      // Two techniques may share one snippet (fading and the exploded view: clip_parts).
      const bool sameSnippet =
          !fresh && std::any_of(it->second->hooks.begin(), it->second->hooks.end(), [&](const auto& other) {
            return std::string(other.first) == hook && std::string(other.second) == snippet;
          });
      if (!fresh && !sameSnippet)
        throw std::invalid_argument(std::string("variant ") + key.name() + ": features '" + it->second->name +
                                    "' and '" + t.name + "' both fill hook '" + hook +
                                    "' of the ray caster; a scene has one of them");
    }
    active.push_back(&t);
  }
  return active;
}

gl::HookMap hooksFor(VariantKey key) {
  gl::HookMap h;
  for (const RayTechnique* t : activeTechniques(key))
    for (const auto& [hook, snippet] : t->hooks) h[hook] = snippet;
  for (const char* hook : {"classify", "clip_intervals", "gradient", "shade", "clip_surface", "clip_parts"})
    if (!h.count(hook)) h[hook] = defaultSnippet(hook, key);
  return h;
}

}  // namespace incise::ray
