// Every NIfTI data set in ../shared/data loads with the dimensions, spacing,
// orientation and value range its README / VERIFY.txt states.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <ostream>

#include "io/grid_mapping.h"
#include "io/load.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

struct Expected {
  const char* path;
  glm::ivec3 dims;
  glm::dvec3 spacing;
  glm::dvec3 originLps;  // voxel (0,0,0) centre
  const char* orientation;
  ScalarType type;
  double min, max;
};

// Readable test names and failure messages: the data set's file name.
std::string nameOf(const char* path) {
  std::string n = std::filesystem::path(path).filename().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}
void PrintTo(const Expected& e, std::ostream* os) { *os << e.path; }
std::string paramName(const ::testing::TestParamInfo<Expected>& info) {
  return nameOf(info.param.path) + "_" + std::to_string(info.index);
}

class RealNifti : public ::testing::TestWithParam<Expected> {};

TEST_P(RealNifti, LoadsAsStated) {
  const Expected& e = GetParam();
  if (!test::hasSharedData(e.path)) GTEST_SKIP() << "no shared data";
  const Volume v = loadVolume(test::sharedData(e.path));
  const Grid& g = v.grid();
  EXPECT_EQ(g.dims, e.dims);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(g.spacing[a], e.spacing[a], 1e-3) << a;
    EXPECT_NEAR(g.origin[a], e.originLps[a], 0.06) << a;  // README values have 4 digits
  }
  EXPECT_EQ(orientationCode(g), e.orientation) << g.describe();
  EXPECT_EQ(v.scalarType(), e.type);
  EXPECT_DOUBLE_EQ(v.range().min, e.min);
  EXPECT_DOUBLE_EQ(v.range().max, e.max);
}

// RAS (NIfTI) srow offsets become LPS by negating x and y.
INSTANTIATE_TEST_SUITE_P(SharedData, RealNifti,
                         ::testing::Values(Expected{"totalsegmentator-ct-mr-examples/ct/example_ct_sm.nii.gz",
                                                    {122, 101, 30},
                                                    {3, 3, 3},
                                                    {178, -11.32, 94.3},
                                                    "RAS",
                                                    ScalarType::Int16,
                                                    -1100,
                                                    1207},
                                           Expected{"totalsegmentator-ct-mr-examples/ct/example_ct.nii.gz",
                                                    {122, 101, 112},
                                                    {3, 3, 3},
                                                    {178, -11.32, 94.3},
                                                    "RAS",
                                                    ScalarType::Int32,
                                                    -1207,
                                                    3382},
                                           Expected{"totalsegmentator-ct-mr-examples/mr/example_mr_sm.nii.gz",
                                                    {117, 91, 20},
                                                    {3, 3, 3},
                                                    {-168.6, -166.4, 28.99},
                                                    "LPS",
                                                    ScalarType::Int16,
                                                    -47,
                                                    833},
                                           Expected{"ct-head-gantry-pitch-oblique/CT_pitch.nii.gz",
                                                    {175, 248, 58},
                                                    {0.8125, 0.8125, 2.39705},
                                                    {69.02, 134.4, -13.57},
                                                    "oblique (closest RAS)",
                                                    ScalarType::UInt8,
                                                    0,
                                                    255},
                                           Expected{"opensciviz-engine-bonsai/engine.nii.gz",
                                                    {256, 256, 128},
                                                    {1, 1, 1},
                                                    {127, 127, -64},
                                                    "RAS",
                                                    ScalarType::UInt8,
                                                    0,
                                                    255},
                                           Expected{"opensciviz-engine-bonsai/bonsai.nii.gz",
                                                    {256, 256, 256},
                                                    {1, 1, 1},
                                                    {127, 127, -128},
                                                    "RAS",
                                                    ScalarType::UInt8,
                                                    0,
                                                    255},
                                           Expected{"dcm_qa_ts-transfer-syntaxes/Ref/1.nii",
                                                    {64, 64, 35},
                                                    {3.25, 3.25, 3.6},
                                                    {-104, 58.68, -84.8},
                                                    "oblique (closest LAS)",
                                                    ScalarType::Int16,
                                                    0,
                                                    2362}),
                         paramName);

struct ExpectedLabels {
  const char* path;
  glm::ivec3 dims;
  size_t present, named;
  int32_t label;
  const char* name;
  size_t voxels;
};

void PrintTo(const ExpectedLabels& e, std::ostream* os) { *os << e.path; }
std::string labelParamName(const ::testing::TestParamInfo<ExpectedLabels>& info) { return nameOf(info.param.path); }

class RealLabels : public ::testing::TestWithParam<ExpectedLabels> {};

TEST_P(RealLabels, LoadWithNamesAndCounts) {
  const ExpectedLabels& e = GetParam();
  if (!test::hasSharedData(e.path)) GTEST_SKIP() << "no shared data";
  EXPECT_TRUE(looksLikeLabelMap(test::sharedData(e.path)));
  const LabelMap lm = loadLabelMap(test::sharedData(e.path));
  EXPECT_EQ(lm.grid.dims, e.dims);
  const auto counts = lm.voxelCounts();
  EXPECT_EQ(counts.size(), e.present);
  EXPECT_GE(lm.table.size(), e.named);
  for (const auto& [value, n] : counts) EXPECT_EQ(lm.nameOf(value).rfind("label ", 0), std::string::npos) << value;
  EXPECT_EQ(lm.nameOf(e.label), e.name);
  EXPECT_EQ(counts.at(e.label), e.voxels);
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealLabels,
    ::testing::Values(
        ExpectedLabels{"totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz",
                       {122, 101, 30},
                       41,
                       117,
                       13,
                       "lung_middle_lobe_right",
                       1},
        ExpectedLabels{
            "totalsegmentator-ct-mr-examples/ct/example_seg_fast.nii.gz", {122, 101, 30}, 40, 40, 5, "liver", 39350},
        ExpectedLabels{"totalsegmentator-ct-mr-examples/ct/example_seg_fast_force_split.nii.gz",
                       {122, 101, 112},
                       61,
                       61,
                       18,
                       "small_bowel",
                       19717},
        ExpectedLabels{"totalsegmentator-ct-mr-examples/mr/example_seg_mr.nii.gz",
                       {117, 91, 20},
                       23,
                       23,
                       46,
                       "autochthon_left",
                       3272},
        ExpectedLabels{"totalsegmentator-ct-mr-examples/ct_dicom_series/example_seg_dicom.nii.gz",
                       {512, 512, 20},
                       31,
                       31,
                       5,
                       "liver",
                       366708}),
    labelParamName);

TEST(RealLabels, SegmentationSharesTheCtGrid) {
  const std::string ct = "totalsegmentator-ct-mr-examples/ct/example_ct_sm.nii.gz";
  const std::string seg = "totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz";
  if (!test::hasSharedData(ct)) GTEST_SKIP() << "no shared data";
  EXPECT_TRUE(loadVolume(test::sharedData(ct)).grid().sameAs(loadLabelMap(test::sharedData(seg)).grid));
}

}  // namespace
}  // namespace incise
