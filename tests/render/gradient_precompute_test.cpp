// The precomputed gradients (issue 13, one-time costs): VolumeData::voxelGradient, what the
// gradient textures hold, is VolumeData::gradient (six clamped trilinear samples) at every
// voxel centre, bit for bit, on grids with rotated axes, anisotropic spacing and axes of one
// and two voxels; and the analytic gradient of a linear ramp, inside and at the faces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "io/large_buffer.h"
#include "render/volume_data.h"
#include "segmentation/phantoms.h"

namespace incise {
namespace {

// Every voxel: the fast gradient equals the reference's, component by component (==: the
// same double, up to the sign of a zero).
void expectSameAtEveryVoxel(const VolumeData& d, const std::string& what) {
  const glm::ivec3 n = d.grid.dims;
  long checked = 0, mismatches = 0;
  for (int k = 0; k < n.z; ++k)
    for (int j = 0; j < n.y; ++j)
      for (int i = 0; i < n.x; ++i) {
        const glm::dvec3 fast = d.voxelGradient(i, j, k);
        const glm::dvec3 ref = d.gradient(glm::dvec3(i, j, k));
        ++checked;
        if (fast != ref && mismatches++ < 5)
          ADD_FAILURE() << what << ": voxel (" << i << ", " << j << ", " << k << "): fast (" << fast.x << ", " << fast.y
                        << ", " << fast.z << "), reference (" << ref.x << ", " << ref.y << ", " << ref.z << ")";
      }
  EXPECT_EQ(mismatches, 0) << what;
  EXPECT_EQ(checked, long(n.x) * n.y * n.z) << what;
}

// A grid with rotated axes (orthonormal, not the identity) and anisotropic spacing.
Grid skewedGrid(glm::ivec3 dims) {
  Grid g;
  g.dims = dims;
  g.spacing = glm::dvec3(0.7, 1.3, 2.9);
  const double a = 0.4, b = -1.1;
  const glm::dmat3 rz(std::cos(a), std::sin(a), 0.0, -std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0);
  const glm::dmat3 rx(1.0, 0.0, 0.0, 0.0, std::cos(b), std::sin(b), 0.0, -std::sin(b), std::cos(b));
  g.direction = rz * rx;
  g.origin = glm::dvec3(-12.5, 3.25, 40.0);
  return g;
}

TEST(GradientPrecompute, VoxelGradientIsTheTrilinearCentralDifferenceAtEveryVoxelOfThePhantoms) {
  for (const char* name : {"segmentation", "segmentation-aniso", "segmentation-oblique", "fig9"}) {
    Phantom p = makePhantom(name, 40);
    VolumeData d = VolumeData::fromVolume(p.volume);
    expectSameAtEveryVoxel(d, std::string(name) + " (phantom grid)");
    d.grid = skewedGrid(d.grid.dims);
    expectSameAtEveryVoxel(d, std::string(name) + " (rotated, anisotropic)");
  }
}

TEST(GradientPrecompute, VoxelGradientIsTheReferenceOnThinAndOddGrids) {
  // Pseudo-random values with negatives, fractions and zeros of both signs, so that no
  // difference is special.
  for (const glm::ivec3 dims : {glm::ivec3(1, 1, 1), glm::ivec3(1, 7, 3), glm::ivec3(2, 1, 5), glm::ivec3(5, 2, 1),
                                glm::ivec3(17, 9, 4), glm::ivec3(3, 31, 2)}) {
    VolumeData d;
    d.grid = skewedGrid(dims);
    d.values.resize(d.grid.voxelCount());
    uint32_t s = 12345u;
    for (float& v : d.values) {
      s = s * 1664525u + 1013904223u;
      const int r = int(s >> 20) % 2001 - 1000;
      v = r == 0 ? ((s & 1u) ? -0.0f : 0.0f) : float(r) * 0.37f;
    }
    expectSameAtEveryVoxel(
        d, "random " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z));
  }
}

// v = 3 i - 2 j + 5 k on a 0.5 x 1 x 2 mm axis-aligned grid: d/dx = 3 / 0.5, d/dy = -2,
// d/dz = 5 / 2 inside (exact in binary), half of that on the faces (one-sided difference / 2).
TEST(GradientPrecompute, VoxelGradientOfALinearRampIsItsAnalyticGradient) {
  VolumeData d;
  d.grid.dims = glm::ivec3(6, 5, 4);
  d.grid.spacing = glm::dvec3(0.5, 1.0, 2.0);
  d.values.resize(d.grid.voxelCount());
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) d.values[d.grid.linearIndex(i, j, k)] = float(3 * i - 2 * j + 5 * k);
  const glm::ivec3 n = d.grid.dims;
  for (int k = 0; k < n.z; ++k)
    for (int j = 0; j < n.y; ++j)
      for (int i = 0; i < n.x; ++i) {
        auto face = [](int c, int m) { return c == 0 || c == m - 1 ? 0.5 : 1.0; };
        const glm::dvec3 expected(6.0 * face(i, n.x), -2.0 * face(j, n.y), 2.5 * face(k, n.z));
        EXPECT_EQ(d.voxelGradient(i, j, k), expected) << "voxel (" << i << ", " << j << ", " << k << ")";
      }
}

// The physical floats' buffer (io/large_buffer.h): huge-page advice changes nothing of the
// vector - the size asked for, every element zero, small and large, and the conversion fills it.
TEST(GradientPrecompute, LargeVectorIsAZeroedVectorOfTheSizeAskedFor) {
  for (const size_t n : {size_t(0), size_t(7), size_t(3) << 20, (size_t(5) << 20) + 3}) {
    const std::vector<float> v = largeVector<float>(n);
    ASSERT_EQ(v.size(), n);
    size_t nonZero = 0;
    for (float x : v) nonZero += x != 0.0f ? 1 : 0;
    EXPECT_EQ(nonZero, 0u) << n;
  }
  Grid g;
  g.dims = glm::ivec3(256, 128, 64);  // 8 MiB of floats: advised
  std::vector<int16_t> raw(g.voxelCount());
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = int16_t(int(i % 4001) - 2000);
  const std::vector<float> f = Volume(g, raw, 0.5, -3.0).physicalFloats();
  ASSERT_EQ(f.size(), raw.size());
  for (size_t i = 0; i < raw.size(); i += 9973) EXPECT_EQ(f[i], float(double(raw[i]) * 0.5 - 3.0)) << i;
  EXPECT_EQ(f.back(), float(double(raw.back()) * 0.5 - 3.0));
}

}  // namespace
}  // namespace incise
