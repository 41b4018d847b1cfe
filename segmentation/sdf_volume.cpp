#include "segmentation/sdf_volume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/packing.hpp>

namespace incise {

const char* sdfStorageName(SdfStorage s) {
  switch (s) {
    case SdfStorage::Unorm8:
      return "unorm8";
    case SdfStorage::Unorm16:
      return "unorm16";
    case SdfStorage::Float16:
      return "f16";
    case SdfStorage::Float32:
      return "f32";
  }
  return "?";
}

SdfStorage sdfStorageFromName(const std::string& name) {
  for (SdfStorage s : {SdfStorage::Unorm8, SdfStorage::Unorm16, SdfStorage::Float16, SdfStorage::Float32})
    if (name == sdfStorageName(s)) return s;
  throw std::invalid_argument("unknown distance storage '" + name + "'; expected unorm8, unorm16, f16 or f32");
}

size_t sdfStorageBytes(SdfStorage s) {
  switch (s) {
    case SdfStorage::Unorm8:
      return 1;
    case SdfStorage::Unorm16:
      return 2;
    case SdfStorage::Float16:
      return 2;
    case SdfStorage::Float32:
      return 4;
  }
  return 4;
}

double SignedDistanceVolume::sampleIndex(const glm::dvec3& index) const {
  const glm::ivec3 d = grid.dims;
  const glm::dvec3 p = glm::clamp(index, glm::dvec3(0.0), glm::dvec3(d - 1));
  const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(p)), glm::max(d - 2, glm::ivec3(0)));
  const glm::ivec3 i1 = glm::min(i0 + 1, d - 1);
  const glm::dvec3 f = p - glm::dvec3(i0);
  auto v = [&](int i, int j, int k) { return double(distance[grid.linearIndex(i, j, k)]); };
  const double c00 = glm::mix(v(i0.x, i0.y, i0.z), v(i1.x, i0.y, i0.z), f.x);
  const double c10 = glm::mix(v(i0.x, i1.y, i0.z), v(i1.x, i1.y, i0.z), f.x);
  const double c01 = glm::mix(v(i0.x, i0.y, i1.z), v(i1.x, i0.y, i1.z), f.x);
  const double c11 = glm::mix(v(i0.x, i1.y, i1.z), v(i1.x, i1.y, i1.z), f.x);
  return glm::mix(glm::mix(c00, c10, f.y), glm::mix(c01, c11, f.y), f.z);
}

glm::dvec3 SignedDistanceVolume::gradient(const glm::dvec3& world) const {
  const glm::dvec3 idx = grid.toIndex(world);
  glm::dvec3 g(0.0);
  for (int a = 0; a < 3; ++a) {
    glm::dvec3 e(0.0);
    e[a] = 1.0;
    // One-sided at the clamped border so the difference never spans zero length.
    const double lo = std::max(idx[a] - 1.0, 0.0), hi = std::min(idx[a] + 1.0, double(grid.dims[a] - 1));
    if (hi <= lo) continue;
    glm::dvec3 pl = idx, ph = idx;
    pl[a] = lo;
    ph[a] = hi;
    g[a] = (sampleIndex(ph) - sampleIndex(pl)) / ((hi - lo) * grid.spacing[a]);
  }
  return grid.direction * g;
}

glm::dvec3 SignedDistanceVolume::normal(const glm::dvec3& world) const {
  const glm::dvec3 g = gradient(world);
  const double len = glm::length(g);
  return len > 0.0 ? g / len : glm::dvec3(0.0);
}

Volume SignedDistanceVolume::toVolume() const {
  Volume v = Volume::fromFloats(grid, distance);
  v.unit = "mm";
  return v;
}

SignedDistanceVolume SignedDistanceVolume::fromVolume(const Volume& v) {
  SignedDistanceVolume s;
  s.grid = v.grid();
  s.distance = v.physicalFloats();
  return s;
}

void SignedDistanceVolume::range(float& lo, float& hi) const {
  lo = hi = 0.0f;
  if (distance.empty()) return;
  const auto [mn, mx] = std::minmax_element(distance.begin(), distance.end());
  lo = *mn;
  hi = *mx;
}

PackedSdf packForGpu(const SignedDistanceVolume& sdf, SdfStorage format, double range) {
  if (!(range > 0.0) && (format == SdfStorage::Unorm8 || format == SdfStorage::Unorm16))
    throw std::invalid_argument("normalized distance storage needs a range > 0 mm");
  PackedSdf p;
  p.format = format;
  p.dims = sdf.grid.dims;
  p.range = range;
  const size_t n = sdf.distance.size(), bytes = sdfStorageBytes(format);
  p.texels.resize(n * bytes);
  auto unorm = [&](float d, double maxCode) {
    const double t = std::clamp(0.5 + double(d) / (2.0 * range), 0.0, 1.0);
    return std::lround(t * maxCode);
  };
  for (size_t i = 0; i < n; ++i) {
    const float d = sdf.distance[i];
    uint8_t* out = p.texels.data() + i * bytes;
    switch (format) {
      case SdfStorage::Unorm8:
        out[0] = uint8_t(unorm(d, 255.0));
        break;
      case SdfStorage::Unorm16: {
        const uint16_t c = uint16_t(unorm(d, 65535.0));
        std::memcpy(out, &c, 2);
        break;
      }
      case SdfStorage::Float16: {
        const uint16_t h = glm::packHalf1x16(std::clamp(d, -65504.0f, 65504.0f));
        std::memcpy(out, &h, 2);
        break;
      }
      case SdfStorage::Float32:
        std::memcpy(out, &d, 4);
        break;
    }
  }
  return p;
}

double unpackTexel(const PackedSdf& p, size_t index) {
  const uint8_t* in = p.texels.data() + index * sdfStorageBytes(p.format);
  switch (p.format) {
    case SdfStorage::Unorm8:
      return (in[0] / 255.0 - 0.5) * 2.0 * p.range;
    case SdfStorage::Unorm16: {
      uint16_t c;
      std::memcpy(&c, in, 2);
      return (c / 65535.0 - 0.5) * 2.0 * p.range;
    }
    case SdfStorage::Float16: {
      uint16_t h;
      std::memcpy(&h, in, 2);
      return glm::unpackHalf1x16(h);
    }
    case SdfStorage::Float32: {
      float f;
      std::memcpy(&f, in, 4);
      return f;
    }
  }
  return 0.0;
}

}  // namespace incise
