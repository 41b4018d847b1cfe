// NIfTI: orientation (sform over qform, RAS -> LPS, qfac), scaling, types, round trips.
#include <gtest/gtest.h>

#include <cmath>

#include "io/error.h"
#include "io/grid_mapping.h"
#include "io/load.h"
#include "tests/support/io_test_util.h"

namespace incise {
namespace {

using test::RawNifti;

std::vector<int16_t> codedVoxels(int nx, int ny, int nz) {
  std::vector<int16_t> v;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) v.push_back(int16_t(i + 10 * j + 100 * k));
  return v;
}

// For every loaded voxel: its LPS centre, turned back into RAS and through the file's own
// affine, must land on the file voxel whose coded value it holds.
void expectVoxelsAtFileAffine(const Volume& v, const glm::dmat4& fileIndexToRas, int nx, int ny, int nz) {
  const glm::dmat4 rasToFileIndex = glm::inverse(fileIndexToRas);
  for (int k = 0; k < v.grid().dims.z; ++k)
    for (int j = 0; j < v.grid().dims.y; ++j)
      for (int i = 0; i < v.grid().dims.x; ++i) {
        const glm::dvec3 lps = v.grid().toWorld(glm::dvec3(i, j, k));
        const glm::dvec3 idx(rasToFileIndex * glm::dvec4(-lps.x, -lps.y, lps.z, 1.0));
        const glm::ivec3 n(std::lround(idx.x), std::lround(idx.y), std::lround(idx.z));
        ASSERT_NEAR(glm::length(idx - glm::dvec3(n)), 0.0, 1e-4) << i << " " << j << " " << k;
        ASSERT_TRUE(n.x >= 0 && n.x < nx && n.y >= 0 && n.y < ny && n.z >= 0 && n.z < nz);
        EXPECT_EQ(v.value(i, j, k), n.x + 10 * n.y + 100 * n.z) << "voxel " << i << " " << j << " " << k;
      }
}

glm::dmat4 srowMatrix(const std::array<std::array<float, 4>, 3>& s) {
  glm::dmat4 m(1.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = s[size_t(r)][size_t(c)];
  return m;
}

TEST(Nifti, SformWinsAndKnownVoxelsLandAtTheirWorldPositions) {
  const auto dir = test::scratchDir();
  RawNifti n;
  n.dims = {4, 3, 2};
  n.setData(codedVoxels(4, 3, 2));
  n.pixdim = {2, 1.5, 3};
  n.sformCode = 1;
  // Permuted, mirrored axes: i -> -x, j -> +z, k -> +y (RAS).
  n.srow = {{{-2, 0, 0, 10}, {0, 0, 3, -5}, {0, 1.5f, 0, 7}}};
  n.qformCode = 1;  // a different, wrong qform: must lose
  n.qoffset = {999, 999, 999};
  n.qfac = -1;
  test::writeBytes(dir / "sform.nii", n.bytes());
  const Volume v = loadVolume(dir / "sform.nii");
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  expectVoxelsAtFileAffine(v, srowMatrix(n.srow), 4, 3, 2);
  // File voxel (0,0,0) sits at RAS (10,-5,7) = LPS (-10, 5, 7).
  bool found = false;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < v.grid().dims.y; ++j)
      for (int i = 0; i < v.grid().dims.x; ++i)
        if (v.value(i, j, k) == 0) {
          const glm::dvec3 w = v.grid().toWorld(glm::dvec3(i, j, k));
          EXPECT_NEAR(glm::length(w - glm::dvec3(-10, 5, 7)), 0.0, 1e-5);
          found = true;
        }
  EXPECT_TRUE(found);
}

TEST(Nifti, QformWithNegativeQfacIsHonoured) {
  const auto dir = test::scratchDir();
  RawNifti n;
  n.dims = {3, 4, 5};
  n.setData(codedVoxels(3, 4, 5));
  n.pixdim = {1, 2, 3};
  n.qformCode = 1;
  n.qfac = -1;  // k runs toward inferior
  n.qoffset = {-20, 30, 40};
  test::writeBytes(dir / "qform.nii", n.bytes());
  const Volume v = loadVolume(dir / "qform.nii");
  glm::dmat4 affine(1.0);
  affine[0][0] = 1;
  affine[1][1] = 2;
  affine[2][2] = -3;
  affine[3] = glm::dvec4(-20, 30, 40, 1);
  expectVoxelsAtFileAffine(v, affine, 3, 4, 5);
  EXPECT_EQ(orientationCode(v.grid()), "RAI") << v.grid().describe();  // file order kept
}

TEST(Nifti, ScaleSlopeAndInterceptGiveThePhysicalValue) {
  const auto dir = test::scratchDir();
  RawNifti n;
  n.setData(std::vector<int16_t>{0, 1, 2, 3, 4, 5, 6, 7});
  n.sclSlope = 2.0f;
  n.sclInter = -1024.0f;
  n.sformCode = 1;
  test::writeGzip(dir / "scaled.nii.gz", n.bytes());
  const Volume v = loadVolume(dir / "scaled.nii.gz");
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_DOUBLE_EQ(v.value(1, 1, 1), 7 * 2.0 - 1024.0);
  EXPECT_DOUBLE_EQ(v.range().min, -1024.0);
}

TEST(Nifti, Nifti2IsRead) {
  const auto dir = test::scratchDir();
  std::vector<float> data(2 * 3 * 4);
  for (size_t i = 0; i < data.size(); ++i) data[i] = float(i) * 0.5f;
  test::writeBytes(dir / "two.nii",
                   test::rawNifti2Float({2, 3, 4}, {{{0.5, 0, 0, 1}, {0, 0.5, 0, 2}, {0, 0, 2, 3}}}, data));
  const Volume v = loadVolume(dir / "two.nii");
  EXPECT_EQ(v.grid().dims, glm::ivec3(2, 3, 4));
  EXPECT_NEAR(v.grid().spacing.z, 2.0, 1e-9);
  EXPECT_EQ(v.scalarType(), ScalarType::Float32);
  EXPECT_FLOAT_EQ(float(v.range().max), 11.5f);
}

Grid obliqueGrid(bool mirrored) {
  Grid g;
  g.dims = {5, 4, 3};
  g.spacing = {0.8, 1.25, 2.5};
  g.origin = {-12.5, 30.25, 101.0};
  const double c = std::cos(0.3), s = std::sin(0.3);
  g.direction = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, c, s), glm::dvec3(0, -s, c));
  if (mirrored) g.direction[0] = -g.direction[0];
  return g;
}

template <typename T>
std::vector<T> ramp(size_t n, double scale, double offset) {
  std::vector<T> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = T(double(i) * scale + offset);
  return v;
}

TEST(Nifti, VolumesRoundTripExactlyForEveryScalarType) {
  const auto dir = test::scratchDir();
  for (bool mirrored : {false, true}) {
    const Grid g = obliqueGrid(mirrored);
    const size_t n = g.voxelCount();
    const std::vector<VoxelBuffer> buffers = {ramp<uint8_t>(n, 3, 1), ramp<int16_t>(n, -111, 300),
                                              ramp<uint16_t>(n, 999, 7), ramp<int32_t>(n, 123457, -5000000),
                                              ramp<float>(n, 0.123, -3.5)};
    for (const auto& buffer : buffers) {
      const Volume original(g, buffer, 0.5, -1024);
      for (const char* name : {"round.nii", "round.nii.gz"}) {
        saveNifti(dir / name, original);
        const Volume back = loadVolume(dir / name);
        SCOPED_TRACE(std::string(name) + " " + scalarTypeName(original.scalarType()) + (mirrored ? " mirrored" : ""));
        EXPECT_EQ(back.scalarType(), original.scalarType());
        EXPECT_TRUE(back.grid().sameAs(g, 1e-5)) << back.grid().describe() << "\nvs\n" << g.describe();
        EXPECT_TRUE(back.voxels() == original.voxels());
        EXPECT_DOUBLE_EQ(back.rescaleSlope(), 0.5);
        EXPECT_DOUBLE_EQ(back.rescaleIntercept(), -1024);
      }
    }
  }
  // Nothing but the two outputs is left behind (no temporary files).
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);
}

TEST(Nifti, LabelMapsRoundTripWithTheirTable) {
  const auto dir = test::scratchDir();
  LabelMap lm;
  lm.grid = obliqueGrid(true);
  lm.labels.assign(lm.grid.voxelCount(), 0);
  lm.labels[3] = 1;
  lm.labels[7] = 300;  // does not fit uint8: stored as int16
  lm.labels[8] = 300;
  lm.table[1] = {"liver", {10, 20, 30}};
  lm.table[300] = {"left kidney", {255, 0, 128}};
  saveNifti(dir / "labels.nii.gz", lm);
  EXPECT_TRUE(std::filesystem::exists(dir / "labels.labels.tsv"));
  EXPECT_TRUE(looksLikeLabelMap(dir / "labels.nii.gz"));
  const LabelMap back = loadLabelMap(dir / "labels.nii.gz");
  EXPECT_TRUE(back.grid.sameAs(lm.grid, 1e-5));
  EXPECT_EQ(back.labels, lm.labels);
  ASSERT_EQ(back.table.size(), 2u);
  EXPECT_EQ(back.table.at(300).name, "left kidney");
  EXPECT_EQ(back.table.at(1).rgb, (std::array<uint8_t, 3>{10, 20, 30}));
  EXPECT_EQ(back.voxelCounts().at(300), 2u);
}

}  // namespace
}  // namespace incise
