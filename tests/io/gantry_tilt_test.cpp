// A real gantry-pitched head CT (../shared/data/ct-head-gantry-pitch-oblique/CT_pitch.nii.gz:
// 175 x 248 x 58, 0.8125 x 0.8125 x 2.397 mm, pitched ~16.5 degrees, rotated without shear)
// written as DICOM series by tests/support/dicom_writer.h, slice by slice with its real
// pixels, and read back through the DICOM reader:
//  - as acquired (oblique planes, positions along the tilted normal): the assembled grid is
//    the NIfTI's, voxel for voxel, and every slice position is the tag's;
//  - as a tilted gantry writes it (the same tilted planes, the table stepping along z): a
//    sheared stack, refused without --resample; with it, resampled so that each slice's
//    pixels stay where its ImagePositionPatient puts them.
#include <gtest/gtest.h>

#include <cmath>

#include "io/error.h"
#include "io/load.h"
#include "tests/support/dicom_writer.h"
#include "tests/support/image_compare.h"
#include "tests/support/io_test_util.h"

namespace incise {
namespace {

using test::dcm::DataSet;
using test::dcm::ds;

const char* kCtPitch = "ct-head-gantry-pitch-oblique/CT_pitch.nii.gz";
const char* kCtImage = "1.2.840.10008.5.1.4.1.1.2";

// Slice k of `v` as a CT file at `position` (orientation and pixel spacing from v's grid).
void writeSlice(const std::filesystem::path& path, const Volume& v, int k, const glm::dvec3& position,
                double tiltDegrees) {
  const Grid& g = v.grid();
  std::vector<int16_t> px;
  for (int j = 0; j < g.dims.y; ++j)
    for (int i = 0; i < g.dims.x; ++i) px.push_back(int16_t(v.value(i, j, k)));
  const glm::dvec3 r = g.direction[0], c = g.direction[1];
  const std::string uid = "1.2.826.0.1.3680043.9.7777.8." + std::to_string(k + 1);
  DataSet d;
  d.text(0x0008, 0x0016, "UI", kCtImage)
      .text(0x0008, 0x0018, "UI", uid)
      .text(0x0008, 0x0060, "CS", "CT")
      .text(0x0008, 0x103e, "LO", "head, gantry pitch")
      .text(0x0018, 0x0050, "DS", ds({g.spacing.z}))
      .text(0x0018, 0x1120, "DS", ds({tiltDegrees}))
      .text(0x0020, 0x000d, "UI", "1.2.826.0.1.3680043.9.7777.3")
      .text(0x0020, 0x000e, "UI", "1.2.826.0.1.3680043.9.7777.9")
      .text(0x0020, 0x0013, "IS", std::to_string(k + 1))
      .text(0x0020, 0x0032, "DS", ds({position.x, position.y, position.z}))
      .text(0x0020, 0x0037, "DS", ds({r.x, r.y, r.z, c.x, c.y, c.z}))
      .text(0x0020, 0x0052, "UI", "1.2.826.0.1.3680043.9.7777.5")
      .us(0x0028, 0x0002, {1})
      .text(0x0028, 0x0004, "CS", "MONOCHROME2")
      .us(0x0028, 0x0010, {uint16_t(g.dims.y)})
      .us(0x0028, 0x0011, {uint16_t(g.dims.x)})
      .text(0x0028, 0x0030, "DS", ds({g.spacing.y, g.spacing.x}))
      .us(0x0028, 0x0100, {16})
      .us(0x0028, 0x0101, {16})
      .us(0x0028, 0x0102, {15})
      .us(0x0028, 0x0103, {1})
      .text(0x0028, 0x1052, "DS", "0")
      .text(0x0028, 0x1053, "DS", "1")
      .raw(0x7fe0, 0x0010, "OW", test::dcm::int16Pixels(px));
  d.writeFile(path, kCtImage, uid);
}

// Slice k of `v` sampled bilinearly at pixel (x, y), inside the slice.
double bilinear(const Volume& v, int k, double x, double y) {
  const int x0 = std::min(int(std::floor(x)), v.grid().dims.x - 2),
            y0 = std::min(int(std::floor(y)), v.grid().dims.y - 2);
  const double fx = x - x0, fy = y - y0;
  return (v.value(x0, y0, k) * (1 - fx) + v.value(x0 + 1, y0, k) * fx) * (1 - fy) +
         (v.value(x0, y0 + 1, k) * (1 - fx) + v.value(x0 + 1, y0 + 1, k) * fx) * fy;
}

double tiltOf(const Grid& g) {  // the angle of the slice normal to the scanner's z axis
  return std::acos(std::abs(g.direction[2].z)) * 180.0 / M_PI;
}

TEST(GantryTilt, PitchedSeriesAsAcquiredIsTheNiftiGrid) {
  if (!test::hasSharedData(kCtPitch)) GTEST_SKIP() << "no shared data";
  const Volume nifti = loadVolume(test::sharedData(kCtPitch));
  const Grid& g = nifti.grid();
  ASSERT_EQ(g.dims, glm::ivec3(175, 248, 58));
  EXPECT_NEAR(tiltOf(g), 16.5, 0.1);
  const auto dir = test::scratchDir();
  std::vector<glm::dvec3> tags;
  for (int k = 0; k < g.dims.z; ++k) {
    tags.push_back(g.toWorld(glm::dvec3(0, 0, k)));
    writeSlice(dir / ("slice" + std::to_string(1000 + (k * 37) % 58) + ".dcm"), nifti, k, tags.back(), tiltOf(g));
  }
  std::vector<std::string> notes;
  LoadOptions options;
  options.notes = &notes;
  const Volume v = loadVolume(dir, options);
  EXPECT_TRUE(notes.empty()) << notes.front();  // regular: no resampling
  const Grid& a = v.grid();
  ASSERT_EQ(a.dims, g.dims);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(a.spacing[c], g.spacing[c], 1e-4);
    EXPECT_NEAR(glm::length(a.direction[c] - g.direction[c]), 0.0, 1e-6) << c;
  }
  for (int k = 0; k < g.dims.z; ++k)  // slice positions: the tags'
    EXPECT_NEAR(glm::length(a.toWorld(glm::dvec3(0, 0, k)) - tags[size_t(k)]), 0.0, 1e-3) << k;
  for (int k : {0, 20, 40, 57})
    for (int j : {0, 100, 247})
      for (int i : {0, 87, 174}) EXPECT_EQ(v.value(i, j, k), nifti.value(i, j, k));
}

TEST(GantryTilt, ShearedSeriesIsRefusedThenResampledToItsPositions) {
  if (!test::hasSharedData(kCtPitch)) GTEST_SKIP() << "no shared data";
  const Volume nifti = loadVolume(test::sharedData(kCtPitch));
  const Grid& g = nifti.grid();
  // A tilted gantry: the tilted planes, the table moving along z by the step that keeps the
  // planes' distance (2.397 mm / cos 16.5 = 2.5 mm).
  const double table = g.spacing.z / g.direction[2].z;
  EXPECT_NEAR(table, 2.5, 0.01);
  const auto dir = test::scratchDir();
  std::vector<glm::dvec3> tags;
  for (int k = 0; k < g.dims.z; ++k) {
    tags.push_back(g.origin + glm::dvec3(0, 0, table * k));
    writeSlice(dir / ("slice" + std::to_string(1000 + k) + ".dcm"), nifti, k, tags.back(), tiltOf(g));
  }
  const glm::dvec3 shift = tags.back() - tags.front();
  const double drift = glm::length(shift - glm::dot(shift, g.direction[2]) * g.direction[2]);
  EXPECT_NEAR(drift, 57 * 2.5 * std::sin(tiltOf(g) * M_PI / 180.0), 0.2);  // ~40 mm
  try {
    loadVolume(dir);
    ADD_FAILURE() << "a sheared series loaded without --resample";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ImagePositionPatient");
    EXPECT_NE(std::string(e.what()).find("in-plane over the stack (gantry tilt); refusing to stretch it silently"),
              std::string::npos)
        << e.what();
  }
  std::vector<std::string> notes;
  LoadOptions options;
  options.allowResample = true;
  options.notes = &notes;
  const Volume v = loadVolume(dir, options);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("resampled 58 slices"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("gantry tilt"), std::string::npos) << notes[0];
  const Grid& a = v.grid();
  ASSERT_EQ(a.dims, g.dims);
  EXPECT_NEAR(a.spacing.z, g.spacing.z, 1e-3);
  EXPECT_NEAR(glm::length(a.origin - tags.front()), 0.0, 1e-3);
  EXPECT_NEAR(glm::length(a.direction[2] - g.direction[2]), 0.0, 1e-6);
  EXPECT_NEAR(tiltOf(a), 16.5, 0.1);
  // Each output slice k lies on input plane k, shifted back by that slice's drift as its
  // tags give it: output voxel (i, j, k) is source slice k at pixel (i, j) - offset_k, where
  // offset_k is the tag's in-plane displacement from slice 0 in pixels. At the top slice the
  // shift is the whole shear (~50 pixels, 40 mm).
  size_t compared = 0;
  for (int k = 0; k < g.dims.z; k += 3) {
    const glm::dvec3 d = tags[size_t(k)] - tags.front();
    const glm::dvec2 offset(glm::dot(d, g.direction[0]) / g.spacing.x, glm::dot(d, g.direction[1]) / g.spacing.y);
    if (k == 57) {
      EXPECT_NEAR(glm::length(offset) * g.spacing.y, drift, 1e-4);
    }
    for (int j = 0; j < g.dims.y; j += 5)
      for (int i = 0; i < g.dims.x; i += 7) {
        const double x = i - offset.x, y = j - offset.y;
        if (x < 0 || y < 0 || x > g.dims.x - 1 || y > g.dims.y - 1) continue;
        ASSERT_NEAR(v.value(i, j, k), bilinear(nifti, k, x, y), 1e-3) << i << " " << j << " " << k;
        ++compared;
      }
  }
  EXPECT_GT(compared, 15000u);
}

}  // namespace
}  // namespace incise
