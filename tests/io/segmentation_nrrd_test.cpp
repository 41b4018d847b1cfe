// 3D Slicer's multi-layer .seg.nrrd (overlapping segments: one layer axis, each layer
// holding labels; names and colours from the Segment<N>_* keys), written by hand: the
// shared data holds no .seg.nrrd.
#include <gtest/gtest.h>

#include "io/error.h"
#include "io/load.h"
#include "tests/support/io_test_util.h"

namespace incise {
namespace {

// 4 x 3 x 2 voxels in 2 layers. layersFirst: Slicer's "sizes: 2 4 3 2" (the layer axis
// first, kinds "list domain domain domain"); otherwise the layer axis last.
std::filesystem::path writeLayers(const std::filesystem::path& path, const std::string& segmentKeys,
                                  bool layersFirst = true) {
  std::string h = "NRRD0004\ntype: unsigned char\ndimension: 4\nspace: left-posterior-superior\n";
  h += layersFirst ? "sizes: 2 4 3 2\nspace directions: none (0.5,0,0) (0,0.5,0) (0,0,2)\n"
                     "kinds: list domain domain domain\n"
                   : "sizes: 4 3 2 2\nspace directions: (0.5,0,0) (0,0.5,0) (0,0,2) none\n"
                     "kinds: domain domain domain list\n";
  h += "space origin: (1,2,3)\nencoding: gzip\n" + segmentKeys + "\n";
  // layer 0: label 1 at x = 0..1, label 2 at x = 3; layer 1: label 1 at x = 1..2 (overlaps
  // layer 0's label 1 at x = 1), every row and slice.
  std::vector<uint8_t> layer[2] = {std::vector<uint8_t>(24, 0), std::vector<uint8_t>(24, 0)};
  for (size_t v = 0; v < 24; ++v) {
    const size_t x = v % 4;
    layer[0][v] = x <= 1 ? 1 : x == 3 ? 2 : 0;
    layer[1][v] = x == 1 || x == 2 ? 1 : 0;
  }
  std::vector<uint8_t> data(48);
  for (size_t v = 0; v < 24; ++v)
    for (size_t l = 0; l < 2; ++l) data[layersFirst ? v * 2 + l : l * 24 + v] = layer[l][v];
  std::vector<uint8_t> b(h.begin(), h.end());
  const auto z = test::gzipBytes(data);
  b.insert(b.end(), z.begin(), z.end());
  test::writeBytes(path, b);
  return path;
}

const std::string kSkinBoneFat =
    "Segment0_ID:=Segment_1\nSegment0_Name:=skin\nSegment0_Color:=1 0 0\nSegment0_Layer:=0\n"
    "Segment0_LabelValue:=1\n"
    "Segment1_ID:=Segment_2\nSegment1_Name:=bone\nSegment1_Color:=0 1 0\nSegment1_Layer:=1\n"
    "Segment1_LabelValue:=1\n"
    "Segment2_ID:=Segment_3\nSegment2_Name:=fat\nSegment2_Color:=0 0 1\nSegment2_Layer:=0\n"
    "Segment2_LabelValue:=2\n";

TEST(SegNrrdLayers, OverlappingSegmentsFlattenWithTheLaterWinning) {
  const auto dir = test::scratchDir();
  for (bool first : {true, false}) {
    const auto path = writeLayers(dir / (first ? "first.seg.nrrd" : "last.seg.nrrd"), kSkinBoneFat, first);
    ASSERT_TRUE(looksLikeLabelMap(path));
    std::vector<std::string> notes;
    LoadOptions options;
    options.notes = &notes;
    const LabelMap lm = loadLabelMap(path, options);
    EXPECT_EQ(lm.grid.dims, glm::ivec3(4, 3, 2));
    EXPECT_NEAR(lm.grid.spacing.z, 2.0, 1e-12);
    EXPECT_NEAR(lm.grid.origin.y, 2.0, 1e-12);
    // Label values repeat (skin and bone are both 1 in their layers): numbered 1, 2, 3.
    EXPECT_EQ(lm.nameOf(1), "skin");
    EXPECT_EQ(lm.nameOf(2), "bone");
    EXPECT_EQ(lm.nameOf(3), "fat");
    EXPECT_EQ(lm.table.at(2).rgb, (std::array<uint8_t, 3>{0, 255, 0}));
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j) {
        EXPECT_EQ(lm.at(0, j, k), 1);
        EXPECT_EQ(lm.at(1, j, k), 2);  // skin and bone overlap: bone, the later segment
        EXPECT_EQ(lm.at(2, j, k), 2);
        EXPECT_EQ(lm.at(3, j, k), 3);
      }
    ASSERT_EQ(notes.size(), 2u);
    EXPECT_EQ(notes[0],
              path.string() + ": label values repeat across the 2 layers; segments numbered 1 to 3 in file order");
    EXPECT_EQ(notes[1], path.string() +
                            ": segments 'skin' (1) and 'bone' (2) overlap in 6 voxels, labelled 'bone' (2) there (the "
                            "later segment wins)");
  }
}

TEST(SegNrrdLayers, DistinctLabelValuesAreKept) {
  const auto dir = test::scratchDir();
  // skin is label 1 of layer 1, fat label 2 of layer 0: distinct values, kept as they are.
  const std::string distinct =
      "Segment0_ID:=a\nSegment0_Name:=skin\nSegment0_Layer:=1\nSegment0_LabelValue:=1\n"
      "Segment1_ID:=b\nSegment1_Name:=fat\nSegment1_Layer:=0\nSegment1_LabelValue:=2\n";
  const LabelMap lm = loadLabelMap(writeLayers(dir / "d.seg.nrrd", distinct));
  EXPECT_EQ(lm.nameOf(1), "skin");
  EXPECT_EQ(lm.nameOf(2), "fat");
  EXPECT_EQ(lm.at(0, 0, 0), 0);  // layer 0's label 1 belongs to no segment
  EXPECT_EQ(lm.at(1, 0, 0), 1);
  EXPECT_EQ(lm.at(3, 0, 0), 2);
}

TEST(SegNrrdLayers, MalformedLayerKeysAreRefused) {
  const auto dir = test::scratchDir();
  auto error = [&](const std::string& name, const std::string& keys) {
    const auto p = writeLayers(dir / name, keys);
    try {
      loadLabelMap(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  std::string badLayer = kSkinBoneFat;
  badLayer.replace(badLayer.find("Segment1_Layer:=1"), 17, "Segment1_Layer:=3");
  EXPECT_EQ(error("layer.seg.nrrd", badLayer),
            (dir / "layer.seg.nrrd").string() + ": Segment1_Layer: layer 3 is outside the 2 layers of 'sizes'");
  EXPECT_EQ(error("nokeys.seg.nrrd", ""),
            (dir / "nokeys.seg.nrrd").string() +
                ": sizes: 2 layers but no Segment<N>_Layer/_LabelValue keys saying which segment each holds");
  std::string badValue = kSkinBoneFat;
  badValue.replace(badValue.find("Segment0_LabelValue:=1"), 22, "Segment0_LabelValue:=x");
  EXPECT_EQ(error("value.seg.nrrd", badValue),
            (dir / "value.seg.nrrd").string() + ": Segment0_LabelValue: expected an integer, got 'x'");
  // A volume reader still refuses the layer axis.
  try {
    loadVolume(writeLayers(dir / "vol.nrrd", kSkinBoneFat));
    ADD_FAILURE() << "a layered file loaded as a volume";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "vol.nrrd").string() +
                                         ": sizes: non-spatial axis 0 has 2 entries (a multi-layer or vector image); "
                                         "expected one scalar per voxel");
  }
  // One layer, a segment claiming layer 1.
  const std::string single =
      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
      "encoding: raw\nSegment0_ID:=a\nSegment0_Layer:=1\n\n" +
      std::string(3, '\0') + std::string(1, '\1');
  test::writeText(dir / "one.seg.nrrd", single);
  try {
    loadLabelMap(dir / "one.seg.nrrd");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "one.seg.nrrd").string() + ": Segment0_Layer: layer 1 is outside the 1 layer of 'sizes'");
  }
}

}  // namespace
}  // namespace incise
