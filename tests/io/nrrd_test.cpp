// NRRD: attached/detached headers, raw/gzip/ascii encodings, frames, .seg.nrrd.
#include <gtest/gtest.h>

#include <cstring>

#include "io/error.h"
#include "io/load.h"
#include "tests/support/io_test_util.h"

namespace incise {
namespace {

std::vector<uint8_t> int16Bytes(size_t n, bool bigEndian = false) {
  std::vector<uint8_t> b(n * 2);
  for (size_t i = 0; i < n; ++i) {
    const int16_t v = int16_t(int(i) * 7 - 20);
    uint8_t p[2];
    std::memcpy(p, &v, 2);
    if (bigEndian) std::swap(p[0], p[1]);
    b[2 * i] = p[0];
    b[2 * i + 1] = p[1];
  }
  return b;
}

std::string header(const std::string& encoding, const std::string& extra = "") {
  return "NRRD0004\n# a comment\ntype: short\ndimension: 3\nspace: left-posterior-superior\nsizes: 4 3 2\n"
         "space directions: (0.5,0,0) (0,0.75,0) (0,0,2)\nspace origin: (10,-20,30)\nendian: little\n"
         "encoding: " +
         encoding + "\n" + extra;
}

void expectVolume(const Volume& v) {
  EXPECT_EQ(v.grid().dims, glm::ivec3(4, 3, 2));
  EXPECT_NEAR(v.grid().spacing.y, 0.75, 1e-12);
  EXPECT_NEAR(v.grid().origin.y, -20.0, 1e-12);
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_EQ(v.value(3, 2, 1), 23 * 7 - 20);
  EXPECT_EQ(v.value(0, 0, 0), -20);
}

TEST(Nrrd, RawGzipAsciiAndDetachedAgree) {
  const auto dir = test::scratchDir();
  const auto raw = int16Bytes(24);
  auto attached = [&](const std::string& name, const std::string& enc, const std::vector<uint8_t>& data) {
    std::string h = header(enc) + "\n";
    std::vector<uint8_t> b(h.begin(), h.end());
    b.insert(b.end(), data.begin(), data.end());
    test::writeBytes(dir / name, b);
    return dir / name;
  };
  expectVolume(loadVolume(attached("raw.nrrd", "raw", raw)));
  expectVolume(loadVolume(attached("gz.nrrd", "gzip", test::gzipBytes(raw))));
  std::string ascii;
  for (size_t i = 0; i < 24; ++i) ascii += std::to_string(int(i) * 7 - 20) + (i % 4 == 3 ? "\n" : " ");
  expectVolume(loadVolume(attached("ascii.nrrd", "ascii", std::vector<uint8_t>(ascii.begin(), ascii.end()))));
  test::writeBytes(dir / "data.raw", raw);
  test::writeText(dir / "detached.nhdr", header("raw", "data file: data.raw\n"));
  expectVolume(loadVolume(dir / "detached.nhdr"));
}

TEST(Nrrd, BigEndianAndRasSpaceAreConverted) {
  const auto dir = test::scratchDir();
  std::string h = header("raw");
  h.replace(h.find("endian: little"), 14, "endian: big");
  h.replace(h.find("left-posterior-superior"), 23, "right-anterior-superior");
  h += "\n";
  std::vector<uint8_t> b(h.begin(), h.end());
  const auto data = int16Bytes(24, true);
  b.insert(b.end(), data.begin(), data.end());
  test::writeBytes(dir / "be.nrrd", b);
  const Volume v = loadVolume(dir / "be.nrrd");
  EXPECT_EQ(v.value(3, 2, 1), 23 * 7 - 20);
  EXPECT_NEAR(v.grid().origin.x, -10.0, 1e-12);  // RAS x=10 is LPS x=-10
  EXPECT_NEAR(v.grid().origin.y, 20.0, 1e-12);
  EXPECT_NEAR(v.grid().direction[0].x, -1.0, 1e-12);
}

TEST(Nrrd, SlicerSegmentationCarriesSegmentNames) {
  const auto dir = test::scratchDir();
  std::string h =
      "NRRD0004\ntype: unsigned char\ndimension: 3\nspace: left-posterior-superior\nsizes: 3 3 2\n"
      "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (0,0,0)\nencoding: gzip\n"
      "Segment0_ID:=Segment_1\nSegment0_Name:=tumour\nSegment0_LabelValue:=4\nSegment0_Color:=1 0 0\n"
      "Segment0_Layer:=0\nSegment1_ID:=Segment_2\nSegment1_Name:=vessel tree\nSegment1_LabelValue:=9\n"
      "Segment1_Color:=0 0 1\nSegment1_Layer:=0\n\n";
  std::vector<uint8_t> labels(18, 0);
  labels[4] = 4;
  labels[13] = 9;
  labels[14] = 9;
  std::vector<uint8_t> b(h.begin(), h.end());
  const auto z = test::gzipBytes(labels);
  b.insert(b.end(), z.begin(), z.end());
  test::writeBytes(dir / "case.seg.nrrd", b);
  EXPECT_TRUE(looksLikeLabelMap(dir / "case.seg.nrrd"));
  const LabelMap lm = loadLabelMap(dir / "case.seg.nrrd");
  EXPECT_EQ(lm.nameOf(4), "tumour");
  EXPECT_EQ(lm.nameOf(9), "vessel tree");
  EXPECT_EQ(lm.table.at(4).rgb, (std::array<uint8_t, 3>{255, 0, 0}));
  EXPECT_EQ(lm.voxelCounts().at(9), 2u);
}

TEST(Nrrd, BadHeadersAreRefused) {
  const auto dir = test::scratchDir();
  auto expectError = [&](const std::string& name, const std::string& text, const std::string& field) {
    test::writeText(dir / name, text);
    try {
      loadVolume(dir / name);
      ADD_FAILURE() << name << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos);
    }
  };
  expectError("magic.nrrd", "NRRX0004\n", "magic");
  expectError("huge.nrrd",
              header("raw").replace(header("raw").find("sizes: 4 3 2"), 12, "sizes: 100000 100000 1000") + "\n",
              "sizes");
  expectError("short.nrrd", header("raw") + "\n" + std::string(10, 'x'), "data");
  expectError("gz.nrrd", header("gzip") + "\n" + std::string(10, 'x'), "data");
  expectError("zero.nrrd",
              header("raw").replace(header("raw").find("(0.5,0,0)"), 9, "(0,0,0)") + "\n" + std::string(48, 'x'),
              "spacing");
  expectError("layers.nrrd",
              "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 3 3 2\nspace: LPS\n"
              "space directions: none (1,0,0) (0,1,0) (0,0,1)\nencoding: raw\n\n" +
                  std::string(36, '\0'),
              "sizes");
}

}  // namespace
}  // namespace incise
