// The GDCM-free half of the DICOM reader (io/dicom_internal.h) on synthetic headers: a
// gantry-tilted series resampled onto an orthogonal grid with analytic values, and the
// byte form that carries results out of the decoder process.
#include <gtest/gtest.h>

#include <cmath>

#include "io/dicom_internal.h"
#include "io/error.h"
#include "io/hounsfield.h"

namespace incise {
namespace {

using dicom::Decoded;
using dicom::FileHeader;

// One 16x16 CT slice, 1 mm pixels, axial, at `position`; its pixels hold world y (mm) + 100.
FileHeader header(int k, const glm::dvec3& position) {
  FileHeader h;
  h.file = "slice" + std::to_string(k) + ".dcm";
  h.dicom = true;
  h.tags[dicom::kSeriesUid] = "1.2.840.1";
  h.tags[dicom::kOrientation] = "1\\0\\0\\0\\1\\0";
  char ipp[96];
  std::snprintf(ipp, sizeof ipp, "%.6f\\%.6f\\%.6f", position.x, position.y, position.z);
  h.tags[dicom::kPosition] = ipp;
  h.tags[dicom::kRows] = "16";
  h.tags[dicom::kColumns] = "16";
  h.tags[dicom::kPixelSpacing] = "1\\1";
  h.tags[dicom::kModality] = "CT";
  return h;
}

std::vector<Decoded> worldY(const std::vector<dicom::Slice>& slices) {
  std::vector<Decoded> out;
  for (const auto& s : slices) {
    Decoded d;
    d.dims[0] = 16;
    d.dims[1] = 16;
    d.dims[2] = 1;
    std::vector<float> v(256);
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) v[size_t(j * 16 + i)] = float((s.position + double(j) * s.column).y + 100.0);
    d.voxels = std::move(v);
    out.push_back(std::move(d));
  }
  return out;
}

TEST(DicomAssembly, GantryTiltedSeriesIsRefusedThenResampledOntoTheTrueGeometry) {
  // 20 degrees of gantry tilt: each 2 mm step along z moves the slice 2 tan(20) mm in y.
  const double shift = 2.0 * std::tan(20.0 * M_PI / 180.0);
  std::vector<FileHeader> headers;
  for (int k = 0; k < 6; ++k) headers.push_back(header(k, {-8.0, -8.0 + k * shift, 40.0 + 2.0 * k}));
  const auto series = dicom::groupSeries(headers);
  ASSERT_EQ(series.size(), 1u);
  LoadOptions options;
  try {
    dicom::stackSeries(series[0], "tilted", options, worldY);
    ADD_FAILURE() << "a tilted series was stacked as if orthogonal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("slices drift 3.6397 mm in-plane over the stack (gantry tilt)"),
              std::string::npos)
        << e.what();
  }
  std::vector<std::string> notes;
  options.allowResample = true;
  options.notes = &notes;
  const Volume v = dicom::stackSeries(series[0], "tilted", options, worldY);
  const Grid& g = v.grid();
  EXPECT_EQ(g.dims, glm::ivec3(16, 16, 6));
  EXPECT_NEAR(g.spacing.z, 2.0, 1e-9);
  EXPECT_EQ(g.direction, glm::dmat3(1.0));  // orthogonal, not sheared
  EXPECT_EQ(v.unit, "HU");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("gantry tilt"), std::string::npos) << notes[0];
  // Where the tilted slices cover the output voxel, it holds its own world y + 100 exactly
  // (bilinear interpolation of a linear function).
  size_t checked = 0;
  for (int k = 0; k < 6; ++k)
    for (int j = int(std::ceil(k * shift)); j < 16; ++j)
      for (int i = 0; i < 16; ++i) {
        EXPECT_NEAR(v.value(i, j, k), g.toWorld(glm::dvec3(i, j, k)).y + 100.0, 1e-4) << i << " " << j << " " << k;
        ++checked;
      }
  EXPECT_GT(checked, 1000u);
}

TEST(DicomAssembly, DecodedImagesSurviveTheirByteForm) {
  Decoded d;
  d.dims[0] = 3;
  d.dims[1] = 2;
  d.dims[2] = 1;
  d.voxels = std::vector<int16_t>{-1024, 0, 1, 2, 3, 3071};
  d.slope = 0.5;
  d.intercept = -1024;
  d.origin = {1, 2, 3};
  d.spacing = {0.7, 0.8, 2.5};
  const Decoded back = dicom::deserializeDecoded(dicom::serialize(d), "x.dcm");
  EXPECT_EQ(std::get<std::vector<int16_t>>(back.voxels), std::get<std::vector<int16_t>>(d.voxels));
  EXPECT_EQ(back.slope, 0.5);
  EXPECT_EQ(back.intercept, -1024);
  EXPECT_EQ(back.origin, d.origin);
  EXPECT_EQ(back.spacing, d.spacing);
  std::string cut = dicom::serialize(d);
  cut.resize(cut.size() - 3);
  EXPECT_THROW(dicom::deserializeDecoded(cut, "x.dcm"), InputError);
  FileHeader h = header(0, {1, 2, 3});
  const FileHeader hb = dicom::deserializeHeader(dicom::serialize(h));
  EXPECT_EQ(hb.tags, h.tags);
  EXPECT_EQ(hb.file, h.file);
}

Volume values(const std::vector<float>& v) { return Volume::fromFloats(Grid{{int(v.size()), 1, 1}}, v); }

TEST(Hounsfield, RecognisedFromModalityDescriptionOrValueRangeNeverGuessedForMr) {
  const std::vector<float> ct = {-1024, -1000, -990, -50, 40, 60, 400, 1500};
  Volume a = values(ct);
  recogniseHounsfield(a, {"MR", ""});
  EXPECT_EQ(a.unit, "");  // a named non-CT modality is never guessed
  Volume b = values({0, 1, 2});
  recogniseHounsfield(b, {"CT", ""});
  EXPECT_EQ(b.unit, "HU");
  EXPECT_EQ(b.unitSource, "DICOM Modality CT");
  Volume c = values({0, 1, 2});
  recogniseHounsfield(c, {"", "CT abdomen, values in HU"});
  EXPECT_EQ(c.unitSource, "the file's description 'CT abdomen, values in HU'");
  Volume d = values({0, 1, 2});
  recogniseHounsfield(d, {"", "THUMB"});  // "HU" inside a word is not the unit
  EXPECT_EQ(d.unit, "");
  Volume e = values(ct);
  recogniseHounsfield(e, {"", ""});
  EXPECT_EQ(e.unit, "HU");
  EXPECT_EQ(e.unitSource, "the value range (air near -1000, bone above +150)");
  Volume mr = values({0, 10, 400, 1200});
  recogniseHounsfield(mr, {"", ""});
  EXPECT_EQ(mr.unit, "");
}

}  // namespace
}  // namespace incise
