// DICOM series on real data: grouping without series UIDs, sorting, spacing from
// positions, rescale, compressed transfer syntaxes, and the DICOM/NIfTI overlay.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <unistd.h>

#include "io/error.h"
#include "io/grid_mapping.h"
#include "io/load.h"
#include "io/progress.h"
#include "tests/support/io_test_util.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

const char* kSeg3d = "seg3d-mr-head-dicom-series/example_dicom";
const char* kTotalSegDicom = "totalsegmentator-ct-mr-examples/ct_dicom_series/example_ct_dicom";

std::vector<std::filesystem::path> dicomFiles(const std::string& rel) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(test::sharedData(rel))) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A scratch folder of links to some of the real files (no copying of 40 MB).
std::filesystem::path linkFolder(const std::vector<std::filesystem::path>& files) {
  const auto dir = test::scratchDir();
  for (const auto& f : files) std::filesystem::create_symlink(f, dir / f.filename());
  return dir;
}

TEST(Dicom, MrHeadSeriesWithoutSeriesUidLoads) {
  if (!test::hasSharedData(kSeg3d)) GTEST_SKIP() << "no shared data";
  const auto series = listDicomSeries(test::sharedData(kSeg3d));
  ASSERT_EQ(series.size(), 1u);
  EXPECT_TRUE(series[0].uid.empty());
  EXPECT_EQ(series[0].slices, 44);
  const Volume v = loadVolume(test::sharedData(kSeg3d));
  const Grid& g = v.grid();
  EXPECT_EQ(g.dims, glm::ivec3(640, 640, 44));
  EXPECT_NEAR(g.spacing.x, 0.625, 1e-6);
  EXPECT_NEAR(g.spacing.y, 0.625, 1e-6);
  EXPECT_NEAR(g.spacing.z, 2.5, 1e-4);
  EXPECT_NEAR(g.origin.z, -17.120460510254, 1e-6);
  EXPECT_NEAR(g.toWorld(glm::dvec3(0, 0, 43)).z, 90.379539489746, 1e-4);
  EXPECT_EQ(orientationCode(g), "LPS");
  EXPECT_EQ(v.scalarType(), ScalarType::UInt16);
  EXPECT_GE(v.range().min, 0.0);
  EXPECT_LE(v.range().max, 4095.0);  // 12 bits stored
  EXPECT_GT(v.range().max, 100.0);
}

TEST(Dicom, Jpeg2000CtSeriesWithEmptyUidAndReversedInstanceNumbers) {
  if (!test::hasSharedData(kTotalSegDicom)) GTEST_SKIP() << "no shared data";
  const Volume v = loadVolume(test::sharedData(kTotalSegDicom));
  const Grid& g = v.grid();
  EXPECT_EQ(g.dims, glm::ivec3(512, 512, 20));
  EXPECT_NEAR(g.spacing.x, 0.9765625, 1e-7);
  EXPECT_NEAR(g.spacing.z, 2.0, 1e-6);  // from the positions: SliceThickness says 3
  EXPECT_NEAR(g.origin.z, -804.5, 1e-6);
  EXPECT_EQ(orientationCode(g), "LPS");
  EXPECT_DOUBLE_EQ(v.rescaleIntercept(), -1024.0);
  EXPECT_EQ(v.unit, "HU");
  EXPECT_GE(v.range().min, -1024.0);
  EXPECT_LE(v.range().max, 4095.0 - 1024.0);
}

TEST(Dicom, SegmentationNiftiOverlaysTheDicomSeriesVoxelExactly) {
  if (!test::hasSharedData(kTotalSegDicom)) GTEST_SKIP() << "no shared data";
  const Volume ct = loadVolume(test::sharedData(kTotalSegDicom));
  const LabelMap seg =
      loadLabelMap(test::sharedData("totalsegmentator-ct-mr-examples/ct_dicom_series/example_seg_dicom.nii.gz"));
  const auto m = findIndexMapping(seg.grid, ct.grid(), 0.01);
  ASSERT_TRUE(m.has_value()) << seg.grid.describe() << "\n" << ct.grid().describe();
  EXPECT_TRUE(m->sameExtent);
  EXPECT_FALSE(m->identity());  // the NIfTI is stored flipped relative to the DICOM
  // Same world positions of voxel centres through the mapping.
  for (const glm::ivec3 s : {glm::ivec3(0, 0, 0), glm::ivec3(511, 0, 19), glm::ivec3(100, 300, 7)}) {
    glm::ivec3 t;
    for (int b = 0; b < 3; ++b) t[b] = m->offset[size_t(b)] + m->sign[size_t(b)] * s[m->axis[size_t(b)]];
    EXPECT_LT(glm::length(seg.grid.toWorld(glm::dvec3(s)) - ct.grid().toWorld(glm::dvec3(t))), 0.01);
  }
  // Labelled voxels land on plausible HU: liver is soft tissue, vertebrae are bone.
  const std::string report;
  const LabelMap onCt = resampleLabelsOnto(seg, ct.grid(), "seg");
  double liverSum = 0, boneSum = 0;
  size_t liver = 0, liverSoft = 0, bone = 0;
  for (size_t i = 0; i < onCt.labels.size(); ++i) {
    if (onCt.labels[i] == 5) {
      const double hu = ct.value(i);
      liverSum += hu;
      liverSoft += hu > -100 && hu < 300;
      ++liver;
    } else if (onCt.labels[i] == 32 || onCt.labels[i] == 33) {
      boneSum += ct.value(i);
      ++bone;
    }
  }
  ASSERT_GT(liver, 100000u);
  EXPECT_EQ(onCt.voxelCounts().at(5), seg.voxelCounts().at(5));
  EXPECT_GT(liverSum / double(liver), 20.0);
  EXPECT_LT(liverSum / double(liver), 200.0);
  EXPECT_GT(double(liverSoft) / double(liver), 0.95);
  ASSERT_GT(bone, 1000u);
  EXPECT_GT(boneSum / double(bone), 150.0);
}

TEST(Dicom, AllNineTransferSyntaxesDecodeToTheReferenceVoxels) {
  const std::string base = "dcm_qa_ts-transfer-syntaxes";
  if (!test::hasSharedData(base)) GTEST_SKIP() << "no shared data";
  const Volume ref = loadVolume(test::sharedData(base + "/Ref/1.nii"));
  for (int n = 1; n <= 9; ++n) {
    SCOPED_TRACE("In/" + std::to_string(n) + ".dcm");
    const Volume v = loadVolume(test::sharedData(base + "/In/" + std::to_string(n) + ".dcm"));
    ASSERT_EQ(v.grid().dims, glm::ivec3(64, 64, 35));
    const auto m = findIndexMapping(v.grid(), ref.grid(), 0.05);
    ASSERT_TRUE(m.has_value()) << v.grid().describe() << "\n" << ref.grid().describe();
    ASSERT_TRUE(m->sameExtent) << v.grid().describe() << "\n"
                               << ref.grid().describe() << "\noffset " << m->offset[0] << " " << m->offset[1] << " "
                               << m->offset[2] << " axis " << m->axis[0] << m->axis[1] << m->axis[2] << " sign "
                               << m->sign[0] << m->sign[1] << m->sign[2];
    size_t mismatches = 0;
    for (int k = 0; k < 35; ++k)
      for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
          const glm::ivec3 s(i, j, k);
          glm::ivec3 t;
          for (int b = 0; b < 3; ++b) t[b] = m->offset[size_t(b)] + m->sign[size_t(b)] * s[m->axis[size_t(b)]];
          mismatches += v.value(i, j, k) != ref.value(t.x, t.y, t.z);
        }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_DOUBLE_EQ(v.range().max, 2362.0);
  }
}

TEST(Dicom, FolderWithTwoSeriesAsksToChoose) {
  if (!test::hasSharedData(kSeg3d) || !test::hasSharedData(kTotalSegDicom)) GTEST_SKIP() << "no shared data";
  auto a = dicomFiles(kSeg3d), b = dicomFiles(kTotalSegDicom);
  std::vector<std::filesystem::path> mixed(a.begin(), a.begin() + 3);
  mixed.insert(mixed.end(), b.begin(), b.begin() + 4);
  const auto dir = linkFolder(mixed);
  EXPECT_EQ(listDicomSeries(dir).size(), 2u);
  try {
    loadVolume(dir);
    ADD_FAILURE() << "ambiguous folder loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "series");
    EXPECT_NE(std::string(e.what()).find(": MR 'My Special Series For Testing', 3 slice(s)"), std::string::npos)
        << e.what();
  }
  const auto listed = listDicomSeries(dir);
  const size_t ct = listed[0].modality == "CT" ? 0 : 1;
  EXPECT_EQ(listed[ct].slices, 4);
  LoadOptions o;
  o.series = std::to_string(ct);
  EXPECT_EQ(loadVolume(dir, o).grid().dims.z, 4);
  o.series = "7";
  EXPECT_THROW(loadVolume(dir, o), InputError);
}

TEST(Dicom, OneSliceAndMissingSlicesAreRefusedOrReportedlyResampled) {
  if (!test::hasSharedData(kSeg3d)) GTEST_SKIP() << "no shared data";
  auto files = dicomFiles(kSeg3d);
  {
    const auto dir = linkFolder({files[5]});
    try {
      loadVolume(dir);
      ADD_FAILURE();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("one slice"), std::string::npos) << e.what();
    }
  }
  std::vector<std::filesystem::path> gap(files.begin(), files.begin() + 8);
  gap.erase(gap.begin() + 4);  // a missing slice
  const auto dir = linkFolder(gap);
  try {
    loadVolume(dir);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spacing varies"), std::string::npos) << e.what();
  }
  std::vector<std::string> notes;
  LoadOptions o;
  o.allowResample = true;
  o.notes = &notes;
  const Volume v = loadVolume(dir, o);
  EXPECT_EQ(v.grid().dims.z, 8);
  EXPECT_NEAR(v.grid().spacing.z, 2.5, 1e-3);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("resampled"), std::string::npos);
}

TEST(Progress, QuietWhenStderrIsNotATerminal) {
  if (isatty(STDERR_FILENO)) GTEST_SKIP() << "stderr is a terminal";
  ProgressBar bar("reading", 10);
  EXPECT_FALSE(bar.active());
  bar.advance(3);
  bar.finish();
  EXPECT_FALSE(ProgressBar("off", 5, false).active());
}

TEST(Dicom, NotDicomFolderIsRefused) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "readme.txt", "nothing here");
  EXPECT_THROW(loadVolume(dir), InputError);
  test::writeBytes(dir / "broken.dcm", std::vector<uint8_t>(200, 0));
  EXPECT_THROW(loadVolume(dir / "broken.dcm"), InputError);
}

}  // namespace
}  // namespace incise
