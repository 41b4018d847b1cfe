// Label tables (CaretExtension XML, TSV, Slicer colour tables) and label resampling.
#include <gtest/gtest.h>

#include "io/error.h"
#include "io/label_table.h"
#include "io/load.h"
#include "tests/support/io_test_util.h"

namespace incise {
namespace {

TEST(LabelTable, CaretExtensionXmlIsParsed) {
  const std::string xml =
      "<CaretExtension><VolumeInformation Index=\"0\"><LabelTable>\n"
      "<Label Key=\"1\" Red=\"0.0\" Green=\"1.0\" Blue=\"0.0\" Alpha=\"1\"><![CDATA[spleen]]></Label>\n"
      "<Label Key=\"117\" Red=\"1.0\" Green=\"0.5019607843137255\" Blue=\"0.0\" "
      "Alpha=\"1\"><![CDATA[costal_cartilages]]></Label>\n"
      "</LabelTable></VolumeInformation></CaretExtension>";
  const LabelTable t = parseCaretLabelTable(xml);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.at(1).name, "spleen");
  EXPECT_EQ(t.at(117).rgb, (std::array<uint8_t, 3>{255, 128, 0}));
}

TEST(LabelTable, TsvAndSlicerTablesAreParsed) {
  const LabelTable tsv =
      parseLabelTableText("# value\tname\tR\tG\tB\n5\tliver\t0.0\t1.0\t1.0\t38634\n7\tleft lung\t1\t0\t0\n", "x.tsv");
  EXPECT_EQ(tsv.at(5).name, "liver");
  EXPECT_EQ(tsv.at(7).name, "left lung");
  EXPECT_EQ(tsv.at(5).rgb, (std::array<uint8_t, 3>{0, 255, 255}));
  const LabelTable ctbl =
      parseLabelTableText("# Color table file\n0 Background 0 0 0 0\n3 tumor 250 10 20 255\n", "x.ctbl");
  EXPECT_EQ(ctbl.at(3).name, "tumor");
  EXPECT_EQ(ctbl.at(3).rgb, (std::array<uint8_t, 3>{250, 10, 20}));
  EXPECT_THROW(parseLabelTableText("1 a 0 0 0\nx b 0 0 0\n", "bad.tsv"), InputError);
}

TEST(LabelTable, SidecarIsFoundNextToTheImage) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "seg.labels.tsv", "1\tspleen\t0\t1\t0\n");
  const auto found = findSidecarLabelTable(dir / "seg.nii.gz");
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->filename(), "seg.labels.tsv");
  EXPECT_FALSE(findSidecarLabelTable(dir / "other.nii.gz").has_value());
}

LabelMap cube(const Grid& g) {
  LabelMap lm;
  lm.grid = g;
  lm.labels.assign(g.voxelCount(), 0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) lm.labels[g.linearIndex(i, j, k)] = 1 + i + 10 * j + 100 * k;
  return lm;
}

TEST(LabelResample, FlippedGridWithCoincidentCentresIsReindexedExactly) {
  Grid a;
  a.dims = {4, 3, 2};
  a.spacing = {1, 2, 3};
  Grid b = a;
  b.direction[0] = -b.direction[0];  // same voxel centres, i reversed
  b.origin = a.toWorld(glm::dvec3(3, 0, 0));
  std::string report;
  const LabelMap r = resampleLabelsOnto(cube(a), b, "labels.nii", &report);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r.at(i, 1, 1), 1 + (3 - i) + 10 + 100);
  EXPECT_NE(report.find("exact"), std::string::npos) << report;
}

TEST(LabelResample, CoarserTargetTakesTheNearestLabelAndDisjointGridsAreRefused) {
  Grid a;
  a.dims = {8, 8, 8};
  Grid coarse;
  coarse.dims = {4, 4, 4};
  coarse.spacing = glm::dvec3(2.0);
  coarse.origin = glm::dvec3(0.5 + 1e-3);  // between fine centres, nearer the upper one
  const LabelMap r = resampleLabelsOnto(cube(a), coarse, "labels.nii");
  EXPECT_EQ(r.at(1, 2, 3), 1 + 3 + 10 * 5 + 100 * 7);
  Grid far = coarse;
  far.origin = glm::dvec3(1000.0);
  try {
    resampleLabelsOnto(cube(a), far, "labels.nii");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not overlap"), std::string::npos);
  }
}

}  // namespace
}  // namespace incise
