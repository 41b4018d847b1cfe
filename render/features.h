#pragma once
// The shader variant key: which features a scene calls for, as an OR of bits. One
// function (variantKeyFor) computes it from the Scene, one (variantDefines) turns it into
// the #define block every variant's GLSL starts with, and renderers cache programs per key.
// No GL here: the key is plain data, testable without a context.
#include <cstdint>
#include <string>
#include <vector>

#include "render/scene.h"

namespace incise {

enum class Feature : uint32_t {
  Orthographic = 1u << 0,  // parallel rays from the eye plane
  Clip = 1u << 1,          // some clip geometry restricts the integrated intervals
  ClipAnalytic = 1u << 2,  // ...given by procedural shapes in closed form (clip_analytic.glsl)
  Shading = 1u << 3,       // gradient (Phong) shading of the volume
};

// Compile-time limits shared by the GLSL (#define block) and the C++ parameter blocks.
inline constexpr int kMaxClipShapes = 4;
inline constexpr int kMaxClipIntervals = 8;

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
std::string variantDefines(VariantKey key);

// The name of each feature bit ("ortho", "clip", "clip-analytic", "shading").
const char* featureName(Feature f);
const std::vector<Feature>& allFeatures();

}  // namespace incise
