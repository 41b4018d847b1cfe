// The only file that sees GDCM types (see dicom_internal.h). Everything here runs in the
// decoder process: Debian's GDCM asserts on some corrupt files.
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmScanner.h>
#include <gdcmSplitMosaicFilter.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include "io/dicom_internal.h"
#include "io/error.h"
#include "io/load_support.h"

namespace incise::dicom {
namespace {

const gdcm::Tag kGdcmTags[kTagCount] = {{0x0020, 0x000e}, {0x0020, 0x0052}, {0x0020, 0x0037}, {0x0020, 0x0032},
                                        {0x0028, 0x0010}, {0x0028, 0x0011}, {0x0008, 0x103e}, {0x0028, 0x0030},
                                        {0x0008, 0x0008}, {0x0008, 0x0060}, {0x0028, 0x0008}, {0x0008, 0x0070}};

std::string trimmed(const char* v) {
  if (!v) return {};
  std::string r(v);
  while (!r.empty() && (r.back() == ' ' || r.back() == '\0')) r.pop_back();
  while (!r.empty() && r.front() == ' ') r.erase(r.begin());
  return r;
}

void quiet() {
  // GDCM prints codec warnings ("correcting ...") to the console; errors reach us as
  // return values, so its chatter is switched off.
  gdcm::Trace::WarningOff();
  gdcm::Trace::DebugOff();
}

template <typename T>
std::vector<T> take(const std::vector<char>& buffer, uint64_t n) {
  if (buffer.size() < n * sizeof(T)) throw std::runtime_error("pixel buffer shorter than the image");
  std::vector<T> v(n);
  std::memcpy(v.data(), buffer.data(), n * sizeof(T));
  return v;
}

VoxelBuffer voxelsOf(const std::string& file, const gdcm::PixelFormat& pf, const std::vector<char>& buffer,
                     uint64_t n) {
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8:
      return take<uint8_t>(buffer, n);
    case gdcm::PixelFormat::INT8: {
      const auto v = take<int8_t>(buffer, n);
      return std::vector<int16_t>(v.begin(), v.end());
    }
    case gdcm::PixelFormat::UINT16:
      return take<uint16_t>(buffer, n);
    case gdcm::PixelFormat::INT16:
      return take<int16_t>(buffer, n);
    case gdcm::PixelFormat::INT32:
      return take<int32_t>(buffer, n);
    case gdcm::PixelFormat::UINT32: {
      const auto v = take<uint32_t>(buffer, n);
      return std::vector<float>(v.begin(), v.end());
    }
    case gdcm::PixelFormat::FLOAT32:
      return take<float>(buffer, n);
    default:
      throw InputError(file, "BitsAllocated", std::string("unsupported pixel format ") + pf.GetScalarTypeAsString());
  }
}

}  // namespace

FileHeader scanFile(const std::string& file) {
  quiet();
  gdcm::Scanner scanner;
  for (const auto& t : kGdcmTags) scanner.AddTag(t);
  FileHeader h;
  h.file = file;
  if (!scanner.Scan({file}) || !scanner.IsKey(file.c_str())) return h;
  h.dicom = true;
  for (int t = 0; t < kTagCount; ++t) h.tags[size_t(t)] = trimmed(scanner.GetValue(file.c_str(), kGdcmTags[t]));
  return h;
}

namespace {

// A 1-bit image (DICOM SEG BINARY): bits packed little-endian first, frames back to back
// without padding (PS3.5 8.1.1), unpacked to one 0/1 byte per pixel.
std::vector<uint8_t> unpackBits(const std::string& file, const std::vector<char>& buffer, uint64_t n) {
  if (buffer.size() < (n + 7) / 8)
    throw InputError(file, "PixelData",
                     "1-bit pixel data holds " + std::to_string(buffer.size()) + " bytes, " +
                         std::to_string((n + 7) / 8) + " expected");
  std::vector<uint8_t> out(n);
  for (uint64_t i = 0; i < n; ++i) out[i] = uint8_t((uint8_t(buffer[i / 8]) >> (i % 8)) & 1u);
  return out;
}

Decoded decodedOf(const std::string& file, const gdcm::Image& image) {
  const gdcm::PixelFormat pf = image.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1)
    throw InputError(
        file, "SamplesPerPixel",
        "expected a greyscale image, got " + std::to_string(pf.GetSamplesPerPixel()) + " samples per pixel");
  Decoded d;
  const unsigned* dims = image.GetDimensions();
  d.dims[0] = dims[0];
  d.dims[1] = dims[1];
  d.dims[2] = image.GetNumberOfDimensions() > 2 ? dims[2] : 1;
  const uint64_t n = uint64_t(d.dims[0]) * d.dims[1] * d.dims[2];
  const bool bits = pf.GetScalarType() == gdcm::PixelFormat::SINGLEBIT;
  checkImageSize(file, "Rows/Columns", bits ? n : n * pf.GetPixelSize());
  checkImageSize(file, "PixelData", image.GetBufferLength());
  std::vector<char> buffer(image.GetBufferLength());
  if (n == 0 || (!bits && buffer.size() < n * pf.GetPixelSize()) || !image.GetBuffer(buffer.data()))
    throw InputError(file, "PixelData", "cannot decode the pixel data (truncated or corrupt)");
  d.voxels = bits ? VoxelBuffer(unpackBits(file, buffer, n)) : voxelsOf(file, pf, buffer, n);
  d.slope = image.GetSlope();
  d.intercept = image.GetIntercept();
  const double* o = image.GetOrigin();
  const double* c = image.GetDirectionCosines();
  const double* s = image.GetSpacing();
  d.origin = {o[0], o[1], o[2]};
  d.row = {c[0], c[1], c[2]};
  d.column = {c[3], c[4], c[5]};
  d.spacing = {s[0], s[1], s[2]};
  return d;
}

// ---- functional groups (PS3.3 C.7.6.16) --------------------------------------------------

std::string text(const gdcm::DataSet& ds, uint16_t group, uint16_t element) {
  const gdcm::Tag tag(group, element);
  if (!ds.FindDataElement(tag)) return {};
  const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
  if (!bv || bv->GetLength() == 0) return {};
  return trimmed(std::string(bv->GetPointer(), bv->GetLength()).c_str());
}

std::vector<double> numbers(const std::string& t) {
  std::string s = t;
  for (char& c : s)
    if (c == '\\') c = ' ';
  std::istringstream in(s);
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

// US values (binary, little endian as every transfer syntax GDCM hands us keeps them).
std::vector<unsigned> shorts(const gdcm::DataSet& ds, uint16_t group, uint16_t element) {
  const gdcm::Tag tag(group, element);
  std::vector<unsigned> out;
  if (!ds.FindDataElement(tag)) return out;
  const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
  if (!bv) return out;
  const auto* p = reinterpret_cast<const unsigned char*>(bv->GetPointer());
  for (uint32_t i = 0; i + 1 < bv->GetLength(); i += 2) out.push_back(unsigned(p[i]) | (unsigned(p[i + 1]) << 8));
  return out;
}

gdcm::SmartPointer<gdcm::SequenceOfItems> sequence(const gdcm::DataSet& ds, uint16_t group, uint16_t element) {
  const gdcm::Tag tag(group, element);
  if (!ds.FindDataElement(tag)) return nullptr;
  return ds.GetDataElement(tag).GetValueAsSQ();
}

// Calls f with the nested data set of every item of (group, element).
template <typename F>
void eachItem(const gdcm::DataSet& ds, uint16_t group, uint16_t element, F f) {
  const auto sq = sequence(ds, group, element);
  if (!sq) return;
  for (gdcm::SequenceOfItems::SizeType i = 1; i <= sq->GetNumberOfItems(); ++i) f(sq->GetItem(i).GetNestedDataSet());
}

// One frame's functional groups (shared or per-frame) laid over `f`.
void applyGroups(const gdcm::DataSet& groups, FrameGeometry& f, double* spacingBetween,
                 std::set<std::string>& sources) {
  eachItem(groups, 0x0020, 0x9113, [&](const gdcm::DataSet& d) {  // PlanePositionSequence
    const auto p = numbers(text(d, 0x0020, 0x0032));
    if (p.size() == 3) f.position = {p[0], p[1], p[2]}, f.hasPosition = true;
  });
  eachItem(groups, 0x0020, 0x9116, [&](const gdcm::DataSet& d) {  // PlaneOrientationSequence
    const auto o = numbers(text(d, 0x0020, 0x0037));
    if (o.size() == 6) f.row = {o[0], o[1], o[2]}, f.column = {o[3], o[4], o[5]}, f.hasOrientation = true;
  });
  eachItem(groups, 0x0028, 0x9110, [&](const gdcm::DataSet& d) {  // PixelMeasuresSequence
    const auto ps = numbers(text(d, 0x0028, 0x0030));
    if (ps.size() == 2) f.pixelSpacing = {ps[1], ps[0]};
    const auto between = numbers(text(d, 0x0018, 0x0088));
    if (between.size() == 1 && spacingBetween) *spacingBetween = between[0];
  });
  eachItem(groups, 0x0028, 0x9145, [&](const gdcm::DataSet& d) {  // PixelValueTransformationSequence
    const auto in = numbers(text(d, 0x0028, 0x1052)), sl = numbers(text(d, 0x0028, 0x1053));
    if (in.size() == 1) f.intercept = in[0];
    if (sl.size() == 1) f.slope = sl[0];
  });
  eachItem(groups, 0x0062, 0x000a, [&](const gdcm::DataSet& d) {  // SegmentIdentificationSequence
    const auto n = shorts(d, 0x0062, 0x000b);
    if (!n.empty()) f.segment = int(n[0]);
  });
  eachItem(groups, 0x0008, 0x9124, [&](const gdcm::DataSet& d) {  // DerivationImageSequence
    eachItem(d, 0x0008, 0x2112, [&](const gdcm::DataSet& src) {   // SourceImageSequence
      const std::string uid = text(src, 0x0008, 0x1155);
      if (!uid.empty()) sources.insert(uid);
    });
  });
}

// CIELab (PS3.3 C.10.7.1.1: L 0..100, a and b -128..127, each scaled to 0..65535) to sRGB.
std::array<uint8_t, 3> cielabToRgb(const std::vector<unsigned>& lab) {
  const double L = lab[0] * 100.0 / 65535.0, a = lab[1] * 255.0 / 65535.0 - 128.0, b = lab[2] * 255.0 / 65535.0 - 128.0;
  auto finv = [](double t) {
    return t > 6.0 / 29.0 ? t * t * t : 3.0 * (6.0 / 29.0) * (6.0 / 29.0) * (t - 4.0 / 29.0);
  };
  const double fy = (L + 16.0) / 116.0;
  const double X = 0.95047 * finv(fy + a / 500.0), Y = finv(fy), Z = 1.08883 * finv(fy - b / 200.0);
  const double lin[3] = {3.2406 * X - 1.5372 * Y - 0.4986 * Z, -0.9689 * X + 1.8758 * Y + 0.0415 * Z,
                         0.0557 * X - 0.2040 * Y + 1.0570 * Z};
  std::array<uint8_t, 3> rgb{};
  for (int i = 0; i < 3; ++i) {
    const double c = std::clamp(lin[i], 0.0, 1.0);
    const double g = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
    rgb[size_t(i)] = uint8_t(std::lround(g * 255.0));
  }
  return rgb;
}

}  // namespace

Decoded decodeFile(const std::string& file, bool splitMosaic) {
  quiet();
  gdcm::ImageReader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read()) throw InputError(file, "DICOM", "cannot read the image (corrupt or unsupported encoding)");
  if (!splitMosaic) return decodedOf(file, reader.GetImage());
  gdcm::SplitMosaicFilter filter;
  filter.SetImage(reader.GetImage());
  filter.SetFile(reader.GetFile());
  if (!filter.Split()) throw InputError(file, "MOSAIC", "cannot split the Siemens mosaic into slices");
  return decodedOf(file, filter.GetImage());
}

MultiFrame decodeMultiFrame(const std::string& file) {
  quiet();
  gdcm::ImageReader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read()) throw InputError(file, "DICOM", "cannot read the image (corrupt or unsupported encoding)");
  MultiFrame m;
  m.pixels = decodedOf(file, reader.GetImage());
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  m.modality = text(ds, 0x0008, 0x0060);
  m.segmentationType = text(ds, 0x0062, 0x0001);
  const auto maxFractional = shorts(ds, 0x0062, 0x000e);
  if (!maxFractional.empty()) m.maxFractional = maxFractional[0];
  FrameGeometry shared;
  std::set<std::string> sources;
  eachItem(ds, 0x5200, 0x9229,
           [&](const gdcm::DataSet& d) { applyGroups(d, shared, &m.spacingBetweenSlices, sources); });
  const auto perFrame = sequence(ds, 0x5200, 0x9230);
  m.perFrameGroups = bool(perFrame);
  const size_t frames = m.pixels.dims[2];
  for (size_t i = 0; i < frames; ++i) {
    FrameGeometry f = shared;
    if (perFrame && i < perFrame->GetNumberOfItems())
      applyGroups(perFrame->GetItem(i + 1).GetNestedDataSet(), f, nullptr, sources);
    m.frames.push_back(f);
  }
  if (perFrame && perFrame->GetNumberOfItems() != frames)
    throw InputError(file, "PerFrameFunctionalGroupsSequence",
                     std::to_string(perFrame->GetNumberOfItems()) + " items for " + std::to_string(frames) +
                         " frames (NumberOfFrames)");
  m.referencedImages = sources.size();
  eachItem(ds, 0x0008, 0x1115, [&](const gdcm::DataSet& d) {  // ReferencedSeriesSequence
    if (m.referencedSeries.empty()) m.referencedSeries = text(d, 0x0020, 0x000e);
  });
  eachItem(ds, 0x0062, 0x0002, [&](const gdcm::DataSet& d) {  // SegmentSequence
    SegmentEntry e;
    const auto n = shorts(d, 0x0062, 0x0004);
    e.number = n.empty() ? 0 : int(n[0]);
    e.label = text(d, 0x0062, 0x0005);
    const auto lab = shorts(d, 0x0062, 0x000d);
    if (lab.size() == 3) e.rgb = cielabToRgb(lab);
    m.segments.push_back(e);
  });
  return m;
}

}  // namespace incise::dicom
