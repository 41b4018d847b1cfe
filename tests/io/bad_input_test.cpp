// Bad input as a new user would bring it: every case is an InputError naming the file
// and the problem, never a crash or a huge allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/error.h"
#include "io/load.h"
#include "tests/support/io_test_util.h"

namespace incise {
namespace {

using test::RawNifti;

RawNifti small() {
  RawNifti n;
  n.dims = {4, 4, 4};
  n.sformCode = 1;
  n.setData(std::vector<int16_t>(64, 5));
  return n;
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void expectMentions(const std::string& message, const std::string& a, const std::string& b) {
  EXPECT_NE(message.find(a), std::string::npos) << message;
  EXPECT_NE(message.find(b), std::string::npos) << message;
}

TEST(BadInput, TruncatedNiftiPlainAndGzipped) {
  const auto dir = test::scratchDir();
  auto bytes = small().bytes();
  bytes.resize(bytes.size() - 50);
  test::writeBytes(dir / "cut.nii", bytes);
  expectMentions(errorOf([&] { loadVolume(dir / "cut.nii"); }), "cut.nii", "truncated");
  test::writeGzip(dir / "cut.nii.gz", bytes);
  expectMentions(errorOf([&] { loadVolume(dir / "cut.nii.gz"); }), "cut.nii.gz", "truncated");
  // A gzip stream cut in the middle (its length trailer is lost).
  auto gz = test::gzipBytes(small().bytes());
  gz.resize(gz.size() / 2);
  test::writeBytes(dir / "cutstream.nii.gz", gz);
  EXPECT_NE(errorOf([&] { loadVolume(dir / "cutstream.nii.gz"); }), "(no error)");
  test::writeBytes(dir / "tiny.nii", std::vector<uint8_t>(100, 0));
  expectMentions(errorOf([&] { loadVolume(dir / "tiny.nii"); }), "tiny.nii", "header");
}

TEST(BadInput, WrongMagic) {
  const auto dir = test::scratchDir();
  auto bytes = small().bytes();
  std::memcpy(bytes.data() + 344, "xyz\0", 4);
  test::writeBytes(dir / "magic.nii", bytes);
  expectMentions(errorOf([&] { loadVolume(dir / "magic.nii"); }), "magic.nii", "magic");
  test::writeText(dir / "text.nii", std::string(400, 'a'));
  expectMentions(errorOf([&] { loadVolume(dir / "text.nii"); }), "text.nii", "not a NIfTI");
}

TEST(BadInput, HeaderDimensionsBeyondMemoryAreRefusedBeforeAllocating) {
  const auto dir = test::scratchDir();
  RawNifti n = small();
  n.dims = {32000, 32000, 32000};
  test::writeBytes(dir / "huge.nii", n.bytes());
  expectMentions(errorOf([&] { loadVolume(dir / "huge.nii"); }), "huge.nii", "MiB limit");
  n.dims = {1000, 1000, 100};  // plausible size, but the file holds 128 bytes
  test::writeGzip(dir / "claims.nii.gz", n.bytes());
  expectMentions(errorOf([&] { loadVolume(dir / "claims.nii.gz"); }), "claims.nii.gz", "truncated");
  n.dims = {-4, 4, 4};
  test::writeBytes(dir / "negative.nii", n.bytes());
  expectMentions(errorOf([&] { loadVolume(dir / "negative.nii"); }), "negative.nii", "dim[1]");
}

TEST(BadInput, NanAndInfVoxels) {
  const auto dir = test::scratchDir();
  RawNifti n = small();
  n.datatype = 16;
  n.bitpix = 32;
  std::vector<float> v(64, 1.0f);
  v[17] = std::numeric_limits<float>::quiet_NaN();
  n.setData(v);
  test::writeBytes(dir / "nan.nii", n.bytes());
  expectMentions(errorOf([&] { loadVolume(dir / "nan.nii"); }), "nan.nii", "NaN");
  v[17] = 1.0f;
  v[3] = std::numeric_limits<float>::infinity();
  n.setData(v);
  test::writeBytes(dir / "inf.nii", n.bytes());
  expectMentions(errorOf([&] { loadVolume(dir / "inf.nii"); }), "inf.nii", "Inf");
}

TEST(BadInput, ZeroAndNegativeSpacing) {
  const auto dir = test::scratchDir();
  RawNifti n = small();
  n.srow = {{{1, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 1, 0}}};  // j axis collapsed
  n.qformCode = 0;
  test::writeBytes(dir / "zero.nii", n.bytes());
  EXPECT_NE(errorOf([&] { loadVolume(dir / "zero.nii"); }).find("zero.nii"), std::string::npos);
  Grid g;
  g.dims = {2, 2, 2};
  g.spacing = {1, -1, 1};
  EXPECT_THROW(saveNifti(dir / "neg.nii", Volume(g, std::vector<uint8_t>(8, 0))), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "neg.nii"));
}

TEST(BadInput, EmptyLabelMapAndLabelsBeyondTheTable) {
  const auto dir = test::scratchDir();
  RawNifti n = small();
  n.datatype = 2;
  n.bitpix = 8;
  n.setData(std::vector<uint8_t>(64, 0));
  test::writeBytes(dir / "empty.nii", n.bytes());
  expectMentions(errorOf([&] { loadLabelMap(dir / "empty.nii"); }), "empty.nii", "empty");
  std::vector<uint8_t> labels(64, 0);
  labels[1] = 1;
  labels[2] = 200;
  n.setData(labels);
  n.extension =
      "<CaretExtension><LabelTable><Label Key=\"1\" Red=\"1\" Green=\"0\" Blue=\"0\"><![CDATA[spleen]]></Label>"
      "</LabelTable></CaretExtension>";
  test::writeBytes(dir / "beyond.nii", n.bytes());
  std::vector<std::string> notes;
  LoadOptions o;
  o.notes = &notes;
  const LabelMap lm = loadLabelMap(dir / "beyond.nii", o);
  EXPECT_EQ(lm.nameOf(1), "spleen");
  ASSERT_EQ(notes.size(), 1u);
  expectMentions(notes[0], "beyond.nii", "200");
  // Non-integer values cannot be labels.
  n.datatype = 16;
  n.bitpix = 32;
  n.extension.clear();
  std::vector<float> f(64, 0.0f);
  f[5] = 1.5f;
  n.setData(f);
  test::writeBytes(dir / "float.nii", n.bytes());
  expectMentions(errorOf([&] { loadLabelMap(dir / "float.nii"); }), "float.nii", "integer");
}

TEST(BadInput, MissingFilesAndUnknownFormats) {
  const auto dir = test::scratchDir();
  expectMentions(errorOf([&] { loadVolume(dir / "nope.nii.gz"); }), "nope.nii.gz", "does not exist");
  test::writeText(dir / "notes.txt", "hello");
  expectMentions(errorOf([&] { loadVolume(dir / "notes.txt"); }), "notes.txt", "unknown");
  expectMentions(errorOf([&] { loadLabelMap(dir / "notes.txt"); }), "notes.txt", "unknown");
}

}  // namespace
}  // namespace incise
