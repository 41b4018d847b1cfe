// SignedDistanceVolume: trilinear sampling, the gradient as clip normal, GPU packing,
// and the on-disk geometry cache.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "segmentation/clip_shapes.h"
#include "segmentation/geometry_cache.h"
#include "segmentation/sdf_volume.h"

namespace incise {
namespace {

SignedDistanceVolume sphereSdf(glm::ivec3 dims, double h, const ClipShape& s, glm::dmat3 dir = glm::dmat3(1.0)) {
  SignedDistanceVolume v;
  v.grid.dims = dims;
  v.grid.spacing = glm::dvec3(h);
  v.grid.direction = dir;
  v.grid.origin = -(dir * (0.5 * h * (glm::dvec3(dims) - 1.0)));
  v.distance.resize(v.grid.voxelCount());
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
        v.distance[v.grid.linearIndex(i, j, k)] = float(s.sdf(v.grid.toWorld(glm::dvec3(i, j, k))));
  return v;
}

TEST(SdfVolume, TrilinearSampleAndClampToEdge) {
  SignedDistanceVolume v;
  v.grid.dims = {2, 2, 2};
  v.distance = {0, 1, 2, 3, 4, 5, 6, 7};  // = i + 2j + 4k
  EXPECT_DOUBLE_EQ(v.sampleIndex({0.5, 0.5, 0.5}), 3.5);
  EXPECT_DOUBLE_EQ(v.sampleIndex({0.25, 1.0, 0.0}), 2.25);
  EXPECT_DOUBLE_EQ(v.sampleIndex({-3.0, 0.0, 9.0}), 4.0);  // clamped to (0, 0, 1)
}

TEST(SdfVolume, GradientIsTheClipSurfaceNormal) {
  const ClipShape s = ClipShape::sphere({0, 0, 0}, 15.0);
  // Rotated grid axes: the gradient must come back in the patient frame.
  const SignedDistanceVolume v =
      sphereSdf({48, 48, 48}, 1.0, s, glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1)));
  for (const glm::dvec3 dir : {glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::normalize(glm::dvec3(1, 2, -2))}) {
    const glm::dvec3 p = 15.0 * dir;
    EXPECT_NEAR(std::abs(v.sample(p)), 0.0, 0.05);
    const glm::dvec3 n = v.normal(p);
    EXPECT_GT(glm::dot(n, dir), 0.995) << dir.x << "," << dir.y << "," << dir.z;
    EXPECT_NEAR(glm::length(v.gradient(p)), 1.0, 0.02);
  }
}

TEST(SdfVolume, GpuPackingMapsTheSurfaceToOneHalf) {
  SignedDistanceVolume v;
  v.grid.dims = {5, 1, 1};
  v.distance = {-8.0f, -1.0f, 0.0f, 1.0f, 8.0f};
  const double range = 4.0;
  const PackedSdf u8 = packForGpu(v, SdfStorage::Unorm8, range);
  ASSERT_EQ(u8.texels.size(), 5u);
  EXPECT_EQ(u8.texels[0], 0);    // saturated at -range
  EXPECT_EQ(u8.texels[4], 255);  // saturated at +range
  EXPECT_EQ(u8.texels[2], 128);  // 0.5 * 255 rounded
  EXPECT_NEAR(unpackTexel(u8, 3), 1.0, range / 255.0);
  const PackedSdf u16 = packForGpu(v, SdfStorage::Unorm16, range);
  EXPECT_NEAR(unpackTexel(u16, 1), -1.0, range / 65535.0);
  EXPECT_NEAR(unpackTexel(u16, 2), 0.0, range / 65535.0);
  const PackedSdf h = packForGpu(v, SdfStorage::Float16, range);
  EXPECT_EQ(h.texels.size(), 10u);
  EXPECT_DOUBLE_EQ(unpackTexel(h, 4), 8.0);
  const PackedSdf f = packForGpu(v, SdfStorage::Float32, 0.0);
  EXPECT_DOUBLE_EQ(unpackTexel(f, 1), -1.0);
  EXPECT_THROW(packForGpu(v, SdfStorage::Unorm8, 0.0), std::invalid_argument);
  EXPECT_EQ(sdfStorageFromName("unorm16"), SdfStorage::Unorm16);
}

std::filesystem::path scratch(const std::string& name) {
  const auto p = std::filesystem::path(INCISE_TEST_OUTPUT) / "segmentation" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

TEST(GeometryCache, StoresAndReloadsMeshesAndDistanceVolumes) {
  const GeometryCache cache(scratch("cache"));
  const TriangleMesh mesh = ClipShape::sphere({0, 0, 0}, 5.0).mesh(16);
  CacheKey key("mesh");
  key.add("labels", std::vector<int32_t>{2, 3}).add("smooth", 0.5);
  EXPECT_FALSE(cache.loadMesh(key).has_value());
  cache.storeMesh(key, mesh);
  const auto back = cache.loadMesh(key);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->vertices, mesh.vertices);
  EXPECT_EQ(back->triangles, mesh.triangles);

  CacheKey other("mesh");
  other.add("labels", std::vector<int32_t>{2, 3}).add("smooth", 0.6);
  EXPECT_NE(other.hex(), key.hex());
  EXPECT_FALSE(cache.loadMesh(other).has_value());

  const SignedDistanceVolume sdf = sphereSdf({8, 9, 10}, 2.0, ClipShape::sphere({0, 0, 0}, 5.0));
  CacheKey skey("sdf");
  skey.add("spacing", 2.0);
  cache.storeSdf(skey, sdf);
  const auto sback = cache.loadSdf(skey);
  ASSERT_TRUE(sback.has_value());
  EXPECT_TRUE(sback->grid.sameAs(sdf.grid));
  EXPECT_EQ(sback->distance, sdf.distance);
  EXPECT_FALSE(cache.loadMesh(skey).has_value());  // another kind of entry

  // A truncated entry is a miss, not a crash.
  std::filesystem::resize_file(cache.entryPath(skey), 40);
  EXPECT_FALSE(cache.loadSdf(skey).has_value());
}

TEST(GeometryCache, FileIdentityFollowsTheFile) {
  const auto dir = scratch("identity");
  const auto file = dir / "labels.nii";
  { std::ofstream(file) << "one"; }
  CacheKey a("sdf");
  a.addFile("labels", file);
  { std::ofstream(file) << "three"; }
  CacheKey b("sdf");
  b.addFile("labels", file);
  EXPECT_NE(a.hex(), b.hex());  // the size changed
  EXPECT_THROW(CacheKey("x").addFile("missing", dir / "nope"), std::filesystem::filesystem_error);
}

}  // namespace
}  // namespace incise
