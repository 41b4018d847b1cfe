// Enhanced multi-frame DICOM and DICOM SEG, written element by element by
// tests/support/dicom_writer.h (../shared/data holds neither): frames placed by their
// per-frame functional groups, segments with names and colours, overlaps, and the exact
// errors for the malformed variants.
#include <gtest/gtest.h>

#include <cmath>

#include "io/error.h"
#include "io/load.h"
#include "tests/support/dicom_writer.h"
#include "tests/support/io_test_util.h"

namespace incise {
namespace {

using test::dcm::DataSet;
using test::dcm::ds;

constexpr int kCols = 8, kRows = 6;
const char* kEnhancedCt = "1.2.840.10008.5.1.4.1.1.2.1";
const char* kSeg = "1.2.840.10008.5.1.4.1.1.66.4";

DataSet item() { return DataSet(); }

DataSet planePosition(const glm::dvec3& p) {
  return item().sequence(0x0020, 0x9113, {item().text(0x0020, 0x0032, "DS", ds({p.x, p.y, p.z}))});
}
DataSet& orient(DataSet& d, const glm::dvec3& r, const glm::dvec3& c) {
  return d.sequence(0x0020, 0x9116, {item().text(0x0020, 0x0037, "DS", ds({r.x, r.y, r.z, c.x, c.y, c.z}))});
}

// The common image attributes of a multi-frame object.
DataSet imageBase(const std::string& sopClass, const std::string& modality, int frames, int bits) {
  DataSet d;
  d.text(0x0008, 0x0016, "UI", sopClass)
      .text(0x0008, 0x0018, "UI", "1.2.826.0.1.3680043.9.7777.2." + modality)
      .text(0x0008, 0x0060, "CS", modality)
      .text(0x0008, 0x103e, "LO", modality + " test object")
      .text(0x0020, 0x000d, "UI", "1.2.826.0.1.3680043.9.7777.3")
      .text(0x0020, 0x000e, "UI", "1.2.826.0.1.3680043.9.7777.4." + modality)
      .text(0x0020, 0x0052, "UI", "1.2.826.0.1.3680043.9.7777.5")
      .us(0x0028, 0x0002, {1})
      .text(0x0028, 0x0004, "CS", "MONOCHROME2")
      .text(0x0028, 0x0008, "IS", std::to_string(frames))
      .us(0x0028, 0x0010, {kRows})
      .us(0x0028, 0x0011, {kCols})
      .us(0x0028, 0x0100, {uint16_t(bits)})
      .us(0x0028, 0x0101, {uint16_t(bits)})
      .us(0x0028, 0x0102, {uint16_t(bits - 1)})
      .us(0x0028, 0x0103, {uint16_t(bits == 16 ? 1 : 0)});
  return d;
}

// ---- enhanced CT ------------------------------------------------------------------------

const glm::dvec3 kRow{1, 0, 0};
const glm::dvec3 kCol{0, std::cos(0.5), -std::sin(0.5)};  // tilted 28.6 degrees about x
glm::dvec3 normal() { return glm::normalize(glm::cross(kRow, kCol)); }

// Frames stored out of order: frame f lies at along[f] mm along the normal.
const std::vector<double> kAlong = {5.0, 2.0, 11.0, 8.0};
const glm::dvec3 kOrigin{-20, 10, 40};

int16_t pixel(int frame, int x, int y) { return int16_t(100 * frame + 10 * y + x); }

struct EnhancedOptions {
  int dropPositionOf = -1;    // frame without PlanePositionSequence
  int reorientFrame = -1;     // frame with another orientation
  int duplicateOf = -1;       // frame 1 placed where this frame is
  bool dropLastItem = false;  // one per-frame item fewer than NumberOfFrames
};

std::filesystem::path writeEnhanced(const std::filesystem::path& dir, const std::string& name,
                                    const EnhancedOptions& o = {}) {
  const int frames = int(kAlong.size());
  DataSet d = imageBase(kEnhancedCt, "CT", frames, 16);
  DataSet shared;
  orient(shared, kRow, kCol);
  shared.sequence(0x0028, 0x9110, {item().text(0x0028, 0x0030, "DS", ds({0.7, 0.5}))});  // rows 0.7, cols 0.5
  shared.sequence(0x0028, 0x9145, {item().text(0x0028, 0x1052, "DS", "-1024").text(0x0028, 0x1053, "DS", "1")});
  d.sequence(0x5200, 0x9229, {shared});
  std::vector<DataSet> perFrame;
  std::vector<int16_t> px;
  for (int f = 0; f < frames; ++f) {
    const double along = f == 1 && o.duplicateOf >= 0 ? kAlong[size_t(o.duplicateOf)] : kAlong[size_t(f)];
    DataSet fg = f == o.dropPositionOf ? item() : planePosition(kOrigin + along * normal());
    if (f == o.reorientFrame) orient(fg, kRow, glm::dvec3(0, 1, 0));
    fg.sequence(0x0020, 0x9111, {item().us(0x0020, 0x9157, {1, uint16_t(f + 1)})});  // FrameContent: indices
    if (!(o.dropLastItem && f == frames - 1)) perFrame.push_back(fg);
    for (int y = 0; y < kRows; ++y)
      for (int x = 0; x < kCols; ++x) px.push_back(pixel(f, x, y));
  }
  d.sequence(0x5200, 0x9230, perFrame);
  d.raw(0x7fe0, 0x0010, "OW", test::dcm::int16Pixels(px));
  const auto path = dir / name;
  d.writeFile(path, kEnhancedCt, "1.2.826.0.1.3680043.9.7777.2.CT");
  return path;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DicomMultiFrame, EnhancedFramesAreStackedByTheirPositions) {
  const auto dir = test::scratchDir();
  const auto path = writeEnhanced(dir, "enhanced.dcm");
  std::vector<std::string> notes;
  LoadOptions options;
  options.notes = &notes;
  const Volume v = loadVolume(path, options);
  const Grid& g = v.grid();
  EXPECT_EQ(g.dims, glm::ivec3(kCols, kRows, 4));
  EXPECT_NEAR(g.spacing.x, 0.5, 1e-9);
  EXPECT_NEAR(g.spacing.y, 0.7, 1e-9);
  EXPECT_NEAR(g.spacing.z, 3.0, 1e-6);
  const glm::dvec3 first = kOrigin + 2.0 * normal();  // the lowest frame (stored second)
  EXPECT_NEAR(glm::length(g.origin - first), 0.0, 1e-6);
  EXPECT_NEAR(glm::length(g.direction[1] - kCol), 0.0, 1e-9);
  EXPECT_NEAR(glm::length(g.direction[2] - normal()), 0.0, 1e-9);
  // Slice k holds the frame at 2 + 3k mm: frames 1, 0, 3, 2; stored values, rescale -1024 (HU).
  const int frameAt[4] = {1, 0, 3, 2};
  for (int k = 0; k < 4; ++k) EXPECT_EQ(v.value(3, 4, k), pixel(frameAt[k], 3, 4) - 1024) << k;
  EXPECT_EQ(v.rescaleIntercept(), -1024.0);
  EXPECT_EQ(v.unit, "HU");
  ASSERT_FALSE(notes.empty());
  EXPECT_EQ(notes[0], path.string() + ": multi-frame image: 4 frames placed by their PlanePositionSequence");
}

TEST(DicomMultiFrame, MalformedEnhancedImagesAreRefusedByName) {
  const auto dir = test::scratchDir();
  auto load = [&](const std::string& name, const EnhancedOptions& o) {
    const auto p = writeEnhanced(dir / name, name + ".dcm", o);
    return errorOf([&] { loadVolume(p); });
  };
  auto file = [&](const std::string& name) { return (dir / name / (name + ".dcm")).string(); };
  for (const char* n : {"nopos", "orient", "dup", "items"}) std::filesystem::create_directories(dir / n);
  EXPECT_EQ(load("nopos", {2}), file("nopos") + ": PlanePositionSequence: frame 3 has no ImagePositionPatient");
  EXPECT_EQ(load("orient", {-1, 1}), file("orient") +
                                         ": PlaneOrientationSequence: frame 2 is oriented differently from frame 1 "
                                         "(several stacks in one file)");
  // Frame 2 is placed where frame 4 is (8 mm above kOrigin): the later of the two is named.
  EXPECT_EQ(load("dup", {-1, -1, 3}), file("dup") +
                                          " frame 4: ImagePositionPatient: two slices at the same position (" +
                                          std::to_string(glm::dot(kOrigin, normal()) + 8.0) +
                                          " mm along the normal): the series mixes acquisitions (time points, echoes)");
  EXPECT_EQ(load("items", {-1, -1, -1, true}),
            file("items") + ": PerFrameFunctionalGroupsSequence: 3 items for 4 frames (NumberOfFrames)");
}

// ---- SEG --------------------------------------------------------------------------------

// CIELab of sRGB red (255, 0, 0) and blue (0, 0, 255), scaled as PS3.3 C.10.7.1.1.
std::vector<uint16_t> lab(double L, double a, double b) {
  return {uint16_t(std::lround(L / 100.0 * 65535)), uint16_t(std::lround((a + 128) / 255.0 * 65535)),
          uint16_t(std::lround((b + 128) / 255.0 * 65535))};
}

struct SegFrame {
  int segment;
  double along;
  std::vector<uint8_t> mask;  // kCols * kRows, 0/1 (binary) or 0..255 (fractional)
};

struct SegOptions {
  std::string type = "BINARY";
  bool spacingBetween = true;
};

std::filesystem::path writeSeg(const std::filesystem::path& path, const std::vector<SegFrame>& frames,
                               const SegOptions& o = {}) {
  const bool binary = o.type == "BINARY";
  DataSet d = imageBase(kSeg, "SEG", int(frames.size()), binary ? 1 : 8);
  if (!o.type.empty()) d.text(0x0062, 0x0001, "CS", o.type);
  if (!binary) d.us(0x0062, 0x000e, {255});
  d.sequence(0x0008, 0x1115, {item().text(0x0020, 0x000e, "UI", "1.2.826.0.1.3680043.9.7777.4.CT")});
  d.sequence(
      0x0062, 0x0002,
      {item().us(0x0062, 0x0004, {1}).text(0x0062, 0x0005, "LO", "liver").us(0x0062, 0x000d, lab(53.24, 80.09, 67.20)),
       item()
           .us(0x0062, 0x0004, {2})
           .text(0x0062, 0x0005, "LO", "tumour")
           .us(0x0062, 0x000d, lab(32.30, 79.19, -107.86))});
  DataSet shared;
  orient(shared, kRow, kCol);
  DataSet measures = item().text(0x0028, 0x0030, "DS", ds({0.7, 0.5}));
  if (o.spacingBetween) measures.text(0x0018, 0x0088, "DS", "3");
  shared.sequence(0x0028, 0x9110, {measures});
  d.sequence(0x5200, 0x9229, {shared});
  std::vector<DataSet> perFrame;
  std::vector<uint8_t> px;
  for (size_t f = 0; f < frames.size(); ++f) {
    DataSet fg = planePosition(kOrigin + frames[f].along * normal());
    fg.sequence(0x0062, 0x000a, {item().us(0x0062, 0x000b, {uint16_t(frames[f].segment)})});
    fg.sequence(
        0x0008, 0x9124,
        {item().sequence(0x0008, 0x2112,
                         {item().text(0x0008, 0x1155, "UI",
                                      "1.2.826.0.1.3680043.9.7777.6." + std::to_string(int(frames[f].along)))})});
    perFrame.push_back(fg);
    px.insert(px.end(), frames[f].mask.begin(), frames[f].mask.end());
  }
  d.sequence(0x5200, 0x9230, perFrame);
  d.raw(0x7fe0, 0x0010, "OB", binary ? test::dcm::packBits(px) : std::string(px.begin(), px.end()));
  d.writeFile(path, kSeg, "1.2.826.0.1.3680043.9.7777.2.SEG");
  return path;
}

// A mask with the pixels x0 <= x < x1 (all rows) set to `on`.
std::vector<uint8_t> band(int x0, int x1, uint8_t on = 1) {
  std::vector<uint8_t> m(kCols * kRows, 0);
  for (int y = 0; y < kRows; ++y)
    for (int x = x0; x < x1; ++x) m[size_t(y * kCols + x)] = on;
  return m;
}

// liver on slices 0 and 2 (x 0..5) and 1 (x 0..3), tumour on slice 1 (x 2..7): they overlap
// in x 2..3 of slice 1 (12 voxels).
std::vector<SegFrame> twoSegments() {
  return {{1, 2.0, band(0, 6)}, {1, 5.0, band(0, 4)}, {2, 5.0, band(2, 8)}, {1, 8.0, band(0, 6)}};
}

TEST(DicomSeg, SegmentsBecomeLabelsWithNamesColoursAndOverlapsNoted) {
  const auto dir = test::scratchDir();
  const auto path = writeSeg(dir / "seg.dcm", twoSegments());
  EXPECT_TRUE(looksLikeLabelMap(path));
  std::vector<std::string> notes;
  LoadOptions options;
  options.notes = &notes;
  const LabelMap lm = loadLabelMap(path, options);
  EXPECT_EQ(lm.grid.dims, glm::ivec3(kCols, kRows, 3));
  EXPECT_NEAR(lm.grid.spacing.z, 3.0, 1e-9);
  EXPECT_NEAR(glm::length(lm.grid.origin - (kOrigin + 2.0 * normal())), 0.0, 1e-6);
  EXPECT_NEAR(glm::length(lm.grid.direction[1] - kCol), 0.0, 1e-9);
  EXPECT_EQ(lm.nameOf(1), "liver");
  EXPECT_EQ(lm.nameOf(2), "tumour");
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(lm.table.at(1).rgb[size_t(c)], (std::array<int, 3>{255, 0, 0})[size_t(c)], 2) << c;
    EXPECT_NEAR(lm.table.at(2).rgb[size_t(c)], (std::array<int, 3>{0, 0, 255})[size_t(c)], 2) << c;
  }
  EXPECT_EQ(lm.at(1, 0, 0), 1);
  EXPECT_EQ(lm.at(6, 0, 0), 0);
  EXPECT_EQ(lm.at(1, 3, 1), 1);
  EXPECT_EQ(lm.at(3, 3, 1), 2);  // overlap: the later segment
  EXPECT_EQ(lm.at(7, 3, 1), 2);
  const auto counts = lm.voxelCounts();
  EXPECT_EQ(counts.at(1), size_t(36 + 12 + 36));
  EXPECT_EQ(counts.at(2), size_t(36));
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0], path.string() +
                          ": segments 'liver' (1) and 'tumour' (2) overlap in 12 voxels, labelled 'tumour' (2) there "
                          "(the later segment wins)");
  EXPECT_EQ(notes[1], path.string() +
                          ": DICOM SEG (BINARY): 2 segment(s) on 4 frame(s), 3 slice(s) 3 mm apart, derived from 3 "
                          "source image(s) of series 1.2.826.0.1.3680043.9.7777.4.CT");
}

TEST(DicomSeg, FractionalSegmentsAreThresholdedAtHalf) {
  const auto dir = test::scratchDir();
  std::vector<uint8_t> m(kCols * kRows, 0);
  m[0] = 255;
  m[1] = 128;  // >= 127.5: inside
  m[2] = 127;  // outside
  SegOptions o;
  o.type = "FRACTIONAL";
  o.spacingBetween = false;  // one plane per segment: no spacing needed
  const auto path = writeSeg(dir / "frac.dcm", {{2, 5.0, m}}, o);
  const LabelMap lm = loadLabelMap(path);
  EXPECT_EQ(lm.grid.dims.z, 1);
  EXPECT_EQ(lm.at(0, 0, 0), 2);
  EXPECT_EQ(lm.at(1, 0, 0), 2);
  EXPECT_EQ(lm.at(2, 0, 0), 0);
  EXPECT_EQ(lm.voxelCounts().at(2), 2u);
}

TEST(DicomSeg, MalformedSegmentationsAreRefusedByName) {
  const auto dir = test::scratchDir();
  auto labels = [&](const std::string& name, std::vector<SegFrame> frames, SegOptions o = {}) {
    const auto p = writeSeg(dir / name, frames, o);
    return errorOf([&] { loadLabelMap(p); });
  };
  auto frames = twoSegments();
  frames[1].segment = 7;
  EXPECT_EQ(labels("unknown.dcm", frames), (dir / "unknown.dcm").string() +
                                               ": SegmentIdentificationSequence: frame 2 refers to segment 7, which "
                                               "the SegmentSequence does not describe");
  frames = twoSegments();
  frames[3].along = 9.5;
  EXPECT_EQ(
      labels("offgrid.dcm", frames),
      (dir / "offgrid.dcm").string() + ": PlanePositionSequence: frame 4 lies between the slices of the 3 mm grid");
  frames = twoSegments();
  frames[3].along = 5.0;
  frames[3].segment = 2;
  EXPECT_EQ(labels("twice.dcm", frames), (dir / "twice.dcm").string() +
                                             ": PlanePositionSequence: frame 3 and frame 4 both hold segment 2 at one "
                                             "position");
  SegOptions untyped;
  untyped.type = "";
  // Without SegmentationType the 1-bit pixels still decode; the type is what is missing.
  EXPECT_EQ(labels("untyped.dcm", twoSegments(), untyped),
            (dir / "untyped.dcm").string() + ": SegmentationType: expected BINARY or FRACTIONAL, got ''");
  // A SEG is not a volume, an image is not a SEG.
  const auto seg = writeSeg(dir / "seg.dcm", twoSegments());
  EXPECT_EQ(errorOf([&] { loadVolume(seg); }),
            seg.string() + ": Modality: is a DICOM segmentation (SEG): read it as a label map (--labels)");
  std::filesystem::create_directories(dir / "ct");
  const auto ct = writeEnhanced(dir / "ct", "ct.dcm");
  EXPECT_EQ(errorOf([&] { loadLabelMap(ct); }),
            ct.string() + ": Modality: 'CT' is not a DICOM segmentation (SEG); DICOM label maps must be SEG objects");
}

}  // namespace
}  // namespace incise
