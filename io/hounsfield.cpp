#include "io/hounsfield.h"

#include <algorithm>
#include <cctype>
#include <regex>

namespace incise {
namespace {

bool namesHounsfield(const std::string& text) {
  static const std::regex unit(R"((^|[^A-Za-z])(HU|hounsfield)([^A-Za-z]|$))", std::regex::icase);
  return std::regex_search(text, unit);
}

// Share of voxels between -1100 and -900 HU (air), on a sample of at most ~1M voxels.
double airFraction(const Volume& v) {
  const size_t n = v.grid().voxelCount();
  const size_t stride = std::max<size_t>(1, n / 1000000);
  size_t air = 0, seen = 0;
  for (size_t i = 0; i < n; i += stride, ++seen) {
    const double x = v.value(i);
    if (x >= -1100.0 && x <= -900.0) ++air;
  }
  return seen ? double(air) / double(seen) : 0.0;
}

}  // namespace

void recogniseHounsfield(Volume& v, const UnitEvidence& e) {
  if (!v.unit.empty()) return;
  std::string modality = e.modality;
  std::transform(modality.begin(), modality.end(), modality.begin(),
                 [](unsigned char c) { return char(std::toupper(c)); });
  if (modality == "CT") {
    v.unit = "HU";
    v.unitSource = "DICOM Modality CT";
    return;
  }
  if (!modality.empty()) return;
  if (namesHounsfield(e.description)) {
    v.unit = "HU";
    v.unitSource = "the file's description '" + e.description + "'";
    return;
  }
  const ValueRange r = v.range();
  // Air at -1000 (padding down to -3024 outside the field of view), bone above +150,
  // metal at most a few tens of thousands; and some voxels of air in the volume.
  if (r.min >= -3100.0 && r.min <= -900.0 && r.max >= 150.0 && r.max <= 40000.0 && airFraction(v) >= 0.001) {
    v.unit = "HU";
    v.unitSource = "the value range (air near -1000, bone above +150)";
  }
}

}  // namespace incise
