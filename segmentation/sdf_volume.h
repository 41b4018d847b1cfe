#pragma once
// A signed distance volume: the voxel-clipping form of a clip object (paper, section 4)
// and the source of the clip-surface normal for shading (section 5.3).
//
// Values are signed Euclidean distances in mm in the patient frame, negative inside,
// the clip surface is the zero level set. Where a volume was computed only in a narrow
// band, |d| is clamped to `band` outside it (the sign stays exact).
//
// GPU storage (`packForGpu`), with `range` > 0 in mm:
//   Unorm8 / Unorm16:  t = clamp(0.5 + d / (2 * range), 0, 1), stored as round(t * (2^bits - 1));
//                      the surface sits at t = 0.5 (the paper's isovalue 0.5), |d| >= range saturates.
//                      Decode: d = (t - 0.5) * 2 * range.
//   Float16 / Float32: d in mm as IEEE half / single floats (Float16 clamps |d| to 65504).
// Texels are laid out x fastest, then y, then z (the grid's linear index), little-endian.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "io/grid.h"
#include "io/volume.h"

namespace incise {

enum class SdfStorage { Unorm8, Unorm16, Float16, Float32 };
const char* sdfStorageName(SdfStorage s);
SdfStorage sdfStorageFromName(const std::string& name);  // "unorm8", "unorm16", "f16", "f32"
size_t sdfStorageBytes(SdfStorage s);                    // bytes per texel

struct SignedDistanceVolume {
  Grid grid;
  std::vector<float> distance;                            // grid.voxelCount() values, mm, < 0 inside
  double band = std::numeric_limits<double>::infinity();  // |d| clamped to this outside the band

  float at(int i, int j, int k) const { return distance[grid.linearIndex(i, j, k)]; }
  // Trilinear interpolation in index space with the index clamped to [0, dim - 1] on each
  // axis, as GL_CLAMP_TO_EDGE does (docs/conventions.md).
  double sampleIndex(const glm::dvec3& index) const;
  double sample(const glm::dvec3& world) const { return sampleIndex(grid.toIndex(world)); }
  bool inside(const glm::dvec3& world) const { return sample(world) < 0.0; }
  // Gradient of the trilinear field in world coordinates (mm / mm), by central differences
  // one voxel apart along each grid axis; near the surface its direction is the outward
  // clip-surface normal.
  glm::dvec3 gradient(const glm::dvec3& world) const;
  // Unit outward normal (gradient normalized; zero where the gradient vanishes).
  glm::dvec3 normal(const glm::dvec3& world) const;

  // As a float volume (for NIfTI output and the renderers' volume upload) and back.
  Volume toVolume() const;
  static SignedDistanceVolume fromVolume(const Volume& v);
  // min and max stored distance.
  void range(float& lo, float& hi) const;
};

struct PackedSdf {
  SdfStorage format = SdfStorage::Float32;
  glm::ivec3 dims{0};
  double range = 0.0;           // mm, the normalization range of Unorm formats
  std::vector<uint8_t> texels;  // dims product * sdfStorageBytes(format) bytes
};
PackedSdf packForGpu(const SignedDistanceVolume& sdf, SdfStorage format, double range);
// Decodes texel `index` back to mm (inverse of the mapping above, up to quantization).
double unpackTexel(const PackedSdf& packed, size_t index);

}  // namespace incise
