// The only file that sees GDCM types (see dicom_internal.h). Everything here runs in the
// decoder process: Debian's GDCM asserts on some corrupt files.
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmScanner.h>
#include <gdcmSplitMosaicFilter.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>

#include <cstring>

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

Decoded decodeFile(const std::string& file, bool splitMosaic) {
  quiet();
  gdcm::ImageReader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read()) throw InputError(file, "DICOM", "cannot read the image (corrupt or unsupported encoding)");
  gdcm::Image image = reader.GetImage();
  if (splitMosaic) {
    gdcm::SplitMosaicFilter filter;
    filter.SetImage(reader.GetImage());
    filter.SetFile(reader.GetFile());
    if (!filter.Split()) throw InputError(file, "MOSAIC", "cannot split the Siemens mosaic into slices");
    image = filter.GetImage();
  }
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
  checkImageSize(file, "Rows/Columns", n * pf.GetPixelSize());
  checkImageSize(file, "PixelData", image.GetBufferLength());
  std::vector<char> buffer(image.GetBufferLength());
  if (n == 0 || buffer.size() < n * pf.GetPixelSize() || !image.GetBuffer(buffer.data()))
    throw InputError(file, "PixelData", "cannot decode the pixel data (truncated or corrupt)");
  d.voxels = voxelsOf(file, pf, buffer, n);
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

}  // namespace incise::dicom
