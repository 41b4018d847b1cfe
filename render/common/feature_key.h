#pragma once
// The shader variant key: which features a scene calls for, as an OR of bits. One table
// (kFeatures in feature_key.cpp) names each bit, its #define and when a scene calls for it;
// variantKeyFor evaluates it, variantDefines turns a key into the #define block every
// variant's GLSL starts with, and renderers cache programs per key.
// No GL here: the key is plain data, testable without a context.
#include <cstdint>
#include <string>
#include <vector>

#include "render/scene.h"

namespace incise {

enum class Feature : uint32_t {
  Orthographic = 1u << 0,       // parallel rays from the eye plane
  Clip = 1u << 1,               // some clip geometry restricts the integrated intervals
  ClipAnalytic = 1u << 2,       // ...given by procedural shapes in closed form (ray/clip_analytic.glsl)
  Shading = 1u << 3,            // gradient (Phong) shading of the volume
  ClipTorus = 1u << 4,          // ClipAnalytic with a torus (sphere tracing + bisection)
  ClipDepth = 1u << 5,          // ClipTechnique::RayDepth: peeled depth layers of clip meshes
  ClipVoxelBinary = 1u << 6,    // ClipTechnique::VoxelBinary: nearest inside mask
  ClipVoxelDistance = 1u << 7,  // ClipTechnique::VoxelDistance: trilinear signed distance
  GradientTexture = 1u << 8,    // Shading from a precomputed gradient texture
  ClipSkin = 1u << 9,           // Shading: clip surface model "skin" (5.2)
  ClipImpregnation = 1u << 10,  // Shading: impregnation layer (5.2-5.4)
  ClipSurface = 1u << 11,       // Shading: the clip surface as a lit layer (5.5)
  Tagging = 1u << 12,           // volume tagging: per-label style (scene.segments)
  SmoothSegments = 1u << 13,    // Tagging with boundaries from the segments' distance fields
  GradientOpacity = 1u << 14,   // extinction scaled by the gradient magnitude (shading)
  ClipFade = 1u << 15,          // clip.fade_width_mm: smoothstep of the clip distance instead of a hard clip
  ClipExplode = 1u << 16,       // clip.explode_offset_mm: the clipped-away part drawn displaced
  ClipOneShape = 1u << 17,      // ClipAnalytic with one convex shape: its one span, no span lists compiled
  ClipOneInterval = 1u << 18,   // ClipOneShape leaving one visible interval (a half-space, a convex probe)
  ClipHalfSpace = 1u << 19,     // ClipOneShape whose shape is a half-space: only the plane's code compiled
  ShadingLights = 1u << 20,     // Shading with more than one light (one light: the ray caster's loop-free path)
};

// Compile-time limits shared by the GLSL (#define block) and the C++ parameter blocks.
inline constexpr int kMaxSmoothSegments = 8;  // two RGBA32F distance textures
inline constexpr int kMaxClipShapes = 4;
inline constexpr int kMaxClipIntervals = 8;
inline constexpr int kMaxDepthIntervals = 16;  // depth / voxel variants: many layers per ray
inline constexpr int kMaxLights = 4;
inline constexpr int kMaxSegmentStyles = 32;
inline constexpr int kMaxDepthObjects = 4;  // winding counts per pixel (ivec4)

struct VariantKey {
  uint32_t bits = 0;

  bool has(Feature f) const { return (bits & uint32_t(f)) != 0; }
  VariantKey with(Feature f) const { return {bits | uint32_t(f)}; }
  VariantKey without(Feature f) const { return {bits & ~uint32_t(f)}; }
  // "base", or the features joined by '+': "ortho+clip+clip-analytic".
  std::string name() const;
  bool operator==(const VariantKey&) const = default;
  bool operator<(const VariantKey& o) const { return bits < o.bits; }
};

// The features `scene` calls for (every bit a renderer may need; a renderer that lacks a
// feature says so instead of silently dropping it).
VariantKey variantKeyFor(const Scene& scene);

// The GLSL #define block of `key` (after #version, before the first file): the limits,
// then one INCISE_<FEATURE> 1 per bit set.
// MAX_INTERVALS of the variant: visible clip intervals a ray keeps (more are counted per pixel,
// RenderReport::intervalOverflowPixels).
int maxIntervals(VariantKey key);
std::string variantDefines(VariantKey key);

// The name of each feature bit ("ortho", "clip", "clip-analytic", "shading").
const char* featureName(Feature f);
const std::vector<Feature>& allFeatures();

}  // namespace incise
