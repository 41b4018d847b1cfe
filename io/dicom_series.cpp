// The only file that sees GDCM types (see dicom_series.h).
#include "io/dicom_series.h"

#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmScanner.h>
#include <gdcmSplitMosaicFilter.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "io/error.h"
#include "io/load_support.h"
#include "io/progress.h"

namespace incise {
namespace {

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kFrameOfReference(0x0020, 0x0052), kOrientation(0x0020, 0x0037),
    kPosition(0x0020, 0x0032), kRows(0x0028, 0x0010), kColumns(0x0028, 0x0011), kDescription(0x0008, 0x103e),
    kPixelSpacing(0x0028, 0x0030), kImageType(0x0008, 0x0008), kModality(0x0008, 0x0060),
    kFrames(0x0028, 0x0008), kManufacturer(0x0008, 0x0070);

struct Slice {
  std::string file;
  glm::dvec3 position{0.0}, row{1, 0, 0}, column{0, 1, 0};
  glm::dvec2 pixelSpacing{1.0};  // (between columns, between rows) = (x, y)
  int rows = 0, columns = 0, frames = 1;
  bool mosaic = false;
  double along = 0.0;  // position along the slice normal
};

struct Series {
  SeriesSummary summary;
  std::vector<Slice> slices;
};

std::string value(const gdcm::Scanner& s, const std::string& file, const gdcm::Tag& t) {
  const char* v = s.GetValue(file.c_str(), t);
  if (!v) return {};
  std::string r(v);
  while (!r.empty() && (r.back() == ' ' || r.back() == '\0')) r.pop_back();
  while (!r.empty() && r.front() == ' ') r.erase(r.begin());
  return r;
}

std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  std::string t = text;
  std::replace(t.begin(), t.end(), '\\', ' ');
  std::istringstream s(t);
  for (double v; s >> v;) out.push_back(v);
  return out;
}

std::vector<Series> scan(const std::filesystem::path& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(
           folder, std::filesystem::directory_options::skip_permission_denied, ec);
       it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it->is_regular_file(ec)) files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  gdcm::Scanner scanner;
  for (const auto& t : {kSeriesUid, kFrameOfReference, kOrientation, kPosition, kRows, kColumns, kDescription,
                        kPixelSpacing, kImageType, kModality, kFrames, kManufacturer})
    scanner.AddTag(t);
  if (!files.empty() && !scanner.Scan(files))
    throw InputError(folder.string(), "DICOM", "cannot scan the folder");
  std::map<std::string, Series> groups;
  std::vector<std::string> order;
  for (const auto& f : files) {
    if (!scanner.IsKey(f.c_str())) continue;  // not DICOM
    Slice s;
    s.file = f;
    s.rows = std::atoi(value(scanner, f, kRows).c_str());
    s.columns = std::atoi(value(scanner, f, kColumns).c_str());
    if (s.rows <= 0 || s.columns <= 0) continue;  // no image (DICOMDIR, report, ...)
    const auto iop = numbers(value(scanner, f, kOrientation));
    if (iop.size() == 6) {
      s.row = glm::normalize(glm::dvec3(iop[0], iop[1], iop[2]));
      s.column = glm::normalize(glm::dvec3(iop[3], iop[4], iop[5]));
    }
    const auto ipp = numbers(value(scanner, f, kPosition));
    if (ipp.size() == 3) s.position = {ipp[0], ipp[1], ipp[2]};
    const auto ps = numbers(value(scanner, f, kPixelSpacing));
    if (ps.size() == 2) s.pixelSpacing = {ps[1], ps[0]};
    s.frames = std::max(1, std::atoi(value(scanner, f, kFrames).c_str()));
    s.mosaic = value(scanner, f, kImageType).find("MOSAIC") != std::string::npos;
    const glm::dvec3 normal = glm::cross(s.row, s.column);
    s.along = glm::dot(s.position, normal);
    const std::string uid = value(scanner, f, kSeriesUid);
    std::ostringstream key;
    key << (uid.empty() ? "FoR " + value(scanner, f, kFrameOfReference) : uid) << " | " << std::fixed;
    key.precision(4);
    for (double v : iop) key << (std::abs(v) < 5e-5 ? 0.0 : v) << " ";
    key << "| " << s.rows << "x" << s.columns;
    auto [it, added] = groups.try_emplace(key.str());
    if (added) {
      order.push_back(key.str());
      it->second.summary.uid = uid;
      it->second.summary.description = value(scanner, f, kDescription);
      it->second.summary.rows = s.rows;
      it->second.summary.columns = s.columns;
      it->second.summary.modality = value(scanner, f, kModality);
    }
    it->second.slices.push_back(s);
  }
  std::vector<Series> out;
  for (const auto& k : order) {
    Series& s = groups[k];
    s.summary.slices = int(s.slices.size());
    out.push_back(std::move(s));
  }
  return out;
}

std::string describeSeries(const std::vector<Series>& series) {
  std::ostringstream s;
  for (size_t i = 0; i < series.size(); ++i) {
    const auto& m = series[i].summary;
    s << "\n  " << i << ": " << m.modality << " '" << m.description << "', " << m.slices << " slice(s) of "
      << m.columns << "x" << m.rows << ", SeriesInstanceUID " << (m.uid.empty() ? "(empty or missing)" : m.uid);
  }
  return s.str();
}

const Series& chooseSeries(const std::vector<Series>& series, const std::string& folder, const LoadOptions& options) {
  if (series.empty()) throw InputError(folder, "DICOM", "no DICOM image files found");
  if (options.series.empty()) {
    if (series.size() == 1) return series[0];
    throw InputError(folder, "series", std::to_string(series.size()) +
                                           " series in this folder; choose one by index or SeriesInstanceUID:" +
                                           describeSeries(series));
  }
  char* end = nullptr;
  const long index = std::strtol(options.series.c_str(), &end, 10);
  if (*end == '\0' && index >= 0 && size_t(index) < series.size()) return series[size_t(index)];
  const Series* match = nullptr;
  for (const auto& s : series)
    if (s.summary.uid == options.series) {
      if (match)
        throw InputError(folder, "series", "UID " + options.series + " names several series; choose by index:" +
                                               describeSeries(series));
      match = &s;
    }
  if (!match)
    throw InputError(folder, "series", "no series '" + options.series + "'; the folder holds:" + describeSeries(series));
  return *match;
}

// One decoded frame (or a whole mosaic volume) as stored values.
struct Decoded {
  VoxelBuffer voxels;
  double slope = 1.0, intercept = 0.0;
  unsigned dims[3] = {0, 0, 0};
  glm::dvec3 origin{0.0}, row{1, 0, 0}, column{0, 1, 0}, spacing{1.0};
};

Decoded decode(const std::string& file, bool splitMosaic) {
  // GDCM prints codec warnings ("correcting ...") to the console; errors reach us as
  // return values, so its chatter is switched off.
  gdcm::Trace::WarningOff();
  gdcm::Trace::DebugOff();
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
    throw InputError(file, "SamplesPerPixel", "expected a greyscale image, got " +
                                                  std::to_string(pf.GetSamplesPerPixel()) + " samples per pixel");
  Decoded d;
  const unsigned* dims = image.GetDimensions();
  d.dims[0] = dims[0];
  d.dims[1] = dims[1];
  d.dims[2] = image.GetNumberOfDimensions() > 2 ? dims[2] : 1;
  const uint64_t n = uint64_t(d.dims[0]) * d.dims[1] * d.dims[2];
  checkImageSize(file, "Rows/Columns", n * pf.GetPixelSize());
  std::vector<char> buffer(image.GetBufferLength());
  if (buffer.size() < n * pf.GetPixelSize() || !image.GetBuffer(buffer.data()))
    throw InputError(file, "PixelData", "cannot decode the pixel data (truncated or corrupt)");
  auto take = [&](auto tag) {
    using T = decltype(tag);
    std::vector<T> v(n);
    std::memcpy(v.data(), buffer.data(), n * sizeof(T));
    return v;
  };
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8: d.voxels = take(uint8_t{}); break;
    case gdcm::PixelFormat::INT8: { auto v = take(int8_t{}); d.voxels = std::vector<int16_t>(v.begin(), v.end()); break; }
    case gdcm::PixelFormat::UINT16: d.voxels = take(uint16_t{}); break;
    case gdcm::PixelFormat::INT16: d.voxels = take(int16_t{}); break;
    case gdcm::PixelFormat::INT32: d.voxels = take(int32_t{}); break;
    case gdcm::PixelFormat::UINT32: { auto v = take(uint32_t{}); d.voxels = std::vector<float>(v.begin(), v.end()); break; }
    case gdcm::PixelFormat::FLOAT32: d.voxels = take(float{}); break;
    default:
      throw InputError(file, "BitsAllocated", std::string("unsupported pixel format ") + pf.GetScalarTypeAsString());
  }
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

Volume loadMosaic(const Slice& slice, const std::string& modality) {
  Decoded d = decode(slice.file, true);
  Grid g;
  g.dims = {int(d.dims[0]), int(d.dims[1]), int(d.dims[2])};
  g.spacing = d.spacing;
  // ImagePositionPatient of a mosaic is the corner of the whole tiled frame; the first
  // slice's corner lies half the unused width and height further (the dcm2niix
  // correction). GDCM's own origin for the split image is not that corner, so it is not used.
  const glm::dvec3 row = glm::normalize(d.row), column = glm::normalize(d.column);
  g.origin = slice.position + row * (g.spacing.x * double(slice.columns - g.dims.x) / 2.0) +
             column * (g.spacing.y * double(slice.rows - g.dims.y) / 2.0);
  g.direction = glm::dmat3(glm::normalize(d.row), glm::normalize(d.column),
                           glm::normalize(glm::cross(d.row, d.column)));
  g.validate(slice.file);
  Volume v(g, std::move(d.voxels), d.slope, d.intercept);
  if (modality == "CT") v.unit = "HU";
  return v;
}

// Bilinear sample of slice `s` (physical values) at continuous pixel (x, y); clamps at the border.
double sampleSlice(const std::vector<float>& s, int w, int h, double x, double y) {
  x = std::clamp(x, 0.0, double(w - 1));
  y = std::clamp(y, 0.0, double(h - 1));
  const int x0 = std::min(int(x), w - 2 < 0 ? 0 : w - 2), y0 = std::min(int(y), h - 2 < 0 ? 0 : h - 2);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int i, int j) { return double(s[size_t(j) * size_t(w) + size_t(i)]); };
  return (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) + (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
}

}  // namespace

bool isDicomFile(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) return true;
  std::ifstream in(path, std::ios::binary);
  char magic[132] = {};
  in.read(magic, 132);
  return in.gcount() == 132 && std::memcmp(magic + 128, "DICM", 4) == 0;
}

std::vector<SeriesSummary> listDicomSeries(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder)) throw InputError(folder.string(), "folder", "is not a folder");
  std::vector<SeriesSummary> out;
  for (const auto& s : scan(folder)) out.push_back(s.summary);
  return out;
}

Volume readDicomSeries(const std::filesystem::path& path, const LoadOptions& options) {
  const bool single = !std::filesystem::is_directory(path);
  const std::filesystem::path folder = single ? path.parent_path() : path;
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "file", "does not exist");
  const std::vector<Series> allSeries = scan(folder);
  const Series* chosen = nullptr;
  if (single) {
    for (const auto& s : allSeries)
      for (const auto& sl : s.slices)
        if (std::filesystem::equivalent(sl.file, path)) chosen = &s;
    if (!chosen) throw InputError(path.string(), "DICOM", "not a DICOM image file");
    for (const auto& sl : chosen->slices)  // a mosaic file is a volume on its own
      if (sl.mosaic && std::filesystem::equivalent(sl.file, path)) return loadMosaic(sl, chosen->summary.modality);
  } else {
    chosen = &chooseSeries(allSeries, folder.string(), options);
  }
  const std::string where = single ? path.string() : folder.string();
  std::vector<Slice> slices = chosen->slices;
  if (slices.size() == 1 && slices[0].mosaic) return loadMosaic(slices[0], chosen->summary.modality);
  if (slices.size() == 1 && slices[0].frames > 1)
    throw InputError(slices[0].file, "NumberOfFrames", "multi-frame DICOM objects are not supported yet");
  if (slices.size() < 2)
    throw InputError(where, "slices", "the series has one slice: a volume needs at least two");

  std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });
  const Slice& first = slices.front();
  const glm::dvec3 normal = glm::normalize(glm::cross(first.row, first.column));
  std::vector<double> steps;
  for (size_t k = 1; k < slices.size(); ++k) {
    const double step = slices[k].along - slices[k - 1].along;
    if (step < 1e-3)
      throw InputError(slices[k].file, "ImagePositionPatient",
                       "two slices at the same position (" + std::to_string(slices[k].along) +
                           " mm along the normal): the series mixes acquisitions (time points, echoes)");
    steps.push_back(step);
  }
  std::vector<double> sorted = steps;
  std::sort(sorted.begin(), sorted.end());
  const double step = sorted[sorted.size() / 2], lo = sorted.front(), hi = sorted.back();
  const double tol = std::max(0.01, 0.01 * step);
  const bool uneven = hi - lo > tol;
  // Gantry tilt: the slice positions drift in-plane, so the stack is sheared.
  const glm::dvec3 drift = (slices.back().position - first.position) -
                           glm::dot(slices.back().position - first.position, normal) * normal;
  const bool tilted = glm::length(drift) > tol;
  if ((uneven || tilted) && !options.allowResample) {
    std::ostringstream why;
    if (uneven)
      why << "slice spacing varies from " << lo << " to " << hi << " mm (missing slices or an irregular series)";
    else
      why << "slices drift " << glm::length(drift) << " mm in-plane over the stack (gantry tilt)";
    why << "; refusing to stretch it silently. Allow resampling to place it on a regular grid";
    throw InputError(where, "ImagePositionPatient", why.str());
  }

  const int w = first.columns, h = first.rows;
  checkImageSize(where, "Rows/Columns", uint64_t(w) * uint64_t(h) * slices.size() * 4);
  ProgressBar bar("reading DICOM", slices.size(), options.progress);
  std::vector<Decoded> decoded;
  decoded.reserve(slices.size());
  bool sameRescale = true;
  for (const auto& s : slices) {
    Decoded d = decode(s.file, false);
    if (int(d.dims[0]) != w || int(d.dims[1]) != h)
      throw InputError(s.file, "Rows/Columns", "slice size differs from the rest of the series");
    if (!decoded.empty())
      sameRescale = sameRescale && d.slope == decoded[0].slope && d.intercept == decoded[0].intercept &&
                    d.voxels.index() == decoded[0].voxels.index();
    decoded.push_back(std::move(d));
    bar.advance();
  }
  bar.finish();

  Grid g;
  g.dims = {w, h, int(slices.size())};
  g.spacing = {first.pixelSpacing.x, first.pixelSpacing.y, step};
  g.origin = first.position;
  g.direction = glm::dmat3(first.row, first.column, normal);
  const std::string unit = chosen->summary.modality == "CT" ? "HU" : "";
  const size_t plane = size_t(w) * size_t(h);

  if (!uneven && !tilted) {
    g.validate(where);
    VoxelBuffer voxels;
    if (sameRescale) {
      voxels = std::visit([&](const auto& v0) -> VoxelBuffer {
        using V = std::decay_t<decltype(v0)>;
        V all(plane * slices.size());
        for (size_t k = 0; k < decoded.size(); ++k) {
          const auto& v = std::get<V>(decoded[k].voxels);
          std::copy(v.begin(), v.end(), all.begin() + std::ptrdiff_t(k * plane));
        }
        return all;
      }, decoded[0].voxels);
      Volume vol(g, std::move(voxels), decoded[0].slope, decoded[0].intercept);
      vol.unit = unit;
      vol.checkFinite(where);
      return vol;
    }
    std::vector<float> all(plane * slices.size());
    for (size_t k = 0; k < decoded.size(); ++k) {
      const Volume one(Grid{{w, h, 1}}, decoded[k].voxels, decoded[k].slope, decoded[k].intercept);
      const auto f = one.physicalFloats();
      std::copy(f.begin(), f.end(), all.begin() + std::ptrdiff_t(k * plane));
    }
    Volume vol = Volume::fromFloats(g, std::move(all));
    vol.unit = unit;
    vol.checkFinite(where);
    return vol;
  }

  // Explicit resampling onto a regular orthogonal grid: along the normal at the median
  // step (linear between the neighbouring slices), in-plane undoing each slice's drift.
  const double length = slices.back().along - first.along;
  const int count = int(std::lround(length / step)) + 1;
  g.dims.z = count;
  g.spacing.z = length / double(count - 1);
  g.validate(where);
  std::vector<std::vector<float>> phys;
  for (auto& d : decoded) phys.push_back(Volume(Grid{{w, h, 1}}, d.voxels, d.slope, d.intercept).physicalFloats());
  std::vector<float> out(plane * size_t(count));
  size_t below = 0;
  for (int k = 0; k < count; ++k) {
    const double z = first.along + k * g.spacing.z;
    while (below + 2 < slices.size() && slices[below + 1].along <= z) ++below;
    const size_t above = below + 1;
    const double t = std::clamp((z - slices[below].along) / (slices[above].along - slices[below].along), 0.0, 1.0);
    const glm::dvec3 shiftA = slices[below].position - first.position, shiftB = slices[above].position - first.position;
    const glm::dvec2 offA(glm::dot(shiftA, first.row) / g.spacing.x, glm::dot(shiftA, first.column) / g.spacing.y);
    const glm::dvec2 offB(glm::dot(shiftB, first.row) / g.spacing.x, glm::dot(shiftB, first.column) / g.spacing.y);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const double a = sampleSlice(phys[below], w, h, i - offA.x, j - offA.y);
        const double b = sampleSlice(phys[above], w, h, i - offB.x, j - offB.y);
        out[size_t(k) * plane + size_t(j) * size_t(w) + size_t(i)] = float(a * (1 - t) + b * t);
      }
  }
  std::ostringstream note;
  note << "resampled " << slices.size() << " slices (spacing " << lo << " to " << hi << " mm"
       << (tilted ? ", gantry tilt" : "") << ") onto " << count << " slices " << g.spacing.z
       << " mm apart, linear interpolation";
  addNote(options, where, note.str());
  Volume vol = Volume::fromFloats(g, std::move(out));
  vol.unit = unit;
  return vol;
}

}  // namespace incise
