// GDCM-free steps of the DICOM reader (see dicom_internal.h): byte form of the decoder's
// results, grouping files into series, and stacking slices into a volume.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "io/dicom_bytes.h"
#include "io/dicom_internal.h"
#include "io/error.h"
#include "io/hounsfield.h"
#include "io/load_support.h"

namespace incise::dicom {
namespace {

// ---- grouping -----------------------------------------------------------------------------

std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  std::string t = text;
  std::replace(t.begin(), t.end(), '\\', ' ');
  std::istringstream s(t);
  for (double v; s >> v;) out.push_back(v);
  return out;
}

glm::dvec3 unitOr(const glm::dvec3& v, const glm::dvec3& fallback) {
  const double n = glm::length(v);
  return std::isfinite(n) && n > 1e-6 ? v / n : fallback;
}

Slice sliceOf(const FileHeader& h, std::vector<double>& iop) {
  Slice s;
  s.file = h.file;
  s.rows = std::atoi(h.tags[kRows].c_str());
  s.columns = std::atoi(h.tags[kColumns].c_str());
  iop = numbers(h.tags[kOrientation]);
  if (iop.size() == 6) {
    s.row = unitOr(glm::dvec3(iop[0], iop[1], iop[2]), {1, 0, 0});
    s.column = unitOr(glm::dvec3(iop[3], iop[4], iop[5]), {0, 1, 0});
  }
  const auto ipp = numbers(h.tags[kPosition]);
  if (ipp.size() == 3) s.position = {ipp[0], ipp[1], ipp[2]};
  const auto ps = numbers(h.tags[kPixelSpacing]);
  if (ps.size() == 2) s.pixelSpacing = {ps[1], ps[0]};
  s.frames = std::max(1, std::atoi(h.tags[kFrames].c_str()));
  s.mosaic = h.tags[kImageType].find("MOSAIC") != std::string::npos;
  s.along = glm::dot(s.position, glm::cross(s.row, s.column));
  return s;
}

// Series key: the UID (or the frame of reference without one), orientation and matrix size.
std::string seriesKey(const FileHeader& h, const Slice& s, const std::vector<double>& iop) {
  const std::string& uid = h.tags[kSeriesUid];
  std::ostringstream key;
  key << (uid.empty() ? "FoR " + h.tags[kFrameOfReference] : uid) << " | " << std::fixed;
  key.precision(4);
  for (double v : iop) key << (std::abs(v) < 5e-5 ? 0.0 : v) << " ";
  key << "| " << s.rows << "x" << s.columns;
  return key.str();
}

// ---- stacking -----------------------------------------------------------------------------

struct StackGeometry {
  glm::dvec3 normal{0, 0, 1};
  double step = 1.0, lo = 1.0, hi = 1.0;
  bool uneven = false, tilted = false;
  double drift = 0.0;
};

StackGeometry measureStack(const std::vector<Slice>& slices) {
  const Slice& first = slices.front();
  StackGeometry g;
  g.normal = glm::normalize(glm::cross(first.row, first.column));
  std::vector<double> steps;
  for (size_t k = 1; k < slices.size(); ++k) {
    const double step = slices[k].along - slices[k - 1].along;
    if (!(step >= 1e-3))
      throw InputError(slices[k].file, "ImagePositionPatient",
                       "two slices at the same position (" + std::to_string(slices[k].along) +
                           " mm along the normal): the series mixes acquisitions (time points, echoes)");
    steps.push_back(step);
  }
  std::sort(steps.begin(), steps.end());
  g.step = steps[steps.size() / 2];
  g.lo = steps.front();
  g.hi = steps.back();
  const double tol = std::max(0.01, 0.01 * g.step);
  g.uneven = g.hi - g.lo > tol;
  // Gantry tilt: the slice positions drift in-plane, so the stack is sheared.
  const glm::dvec3 d = slices.back().position - first.position;
  g.drift = glm::length(d - glm::dot(d, g.normal) * g.normal);
  g.tilted = g.drift > tol;
  return g;
}

void refuseIrregular(const StackGeometry& g, const std::string& where) {
  std::ostringstream why;
  if (g.uneven)
    why << "slice spacing varies from " << g.lo << " to " << g.hi << " mm (missing slices or an irregular series)";
  else
    why << "slices drift " << g.drift << " mm in-plane over the stack (gantry tilt)";
  why << "; refusing to stretch it silently. Allow resampling to place it on a regular grid";
  throw InputError(where, "ImagePositionPatient", why.str());
}

std::vector<Decoded> decodeChecked(const std::vector<Slice>& slices, const DecodeSlices& decode) {
  std::vector<Decoded> decoded = decode(slices);
  const int w = slices.front().columns, h = slices.front().rows;
  for (size_t k = 0; k < decoded.size(); ++k)
    if (int(decoded[k].dims[0]) != w || int(decoded[k].dims[1]) != h || decoded[k].dims[2] != 1)
      throw InputError(slices[k].file, "Rows/Columns", "slice size differs from the rest of the series");
  return decoded;
}

bool sameRescale(const std::vector<Decoded>& decoded) {
  for (const auto& d : decoded)
    if (d.slope != decoded[0].slope || d.intercept != decoded[0].intercept ||
        d.voxels.index() != decoded[0].voxels.index())
      return false;
  return true;
}

std::vector<float> physical(const Decoded& d, int w, int h) {
  return Volume(Grid{{w, h, 1}}, d.voxels, d.slope, d.intercept).physicalFloats();
}

// Slices on a regular grid: stored values kept when every slice has the same rescale.
Volume regularVolume(const Grid& g, const std::vector<Decoded>& decoded, const std::string& where) {
  const size_t plane = size_t(g.dims.x) * size_t(g.dims.y);
  if (sameRescale(decoded)) {
    VoxelBuffer voxels = std::visit(
        [&](const auto& v0) -> VoxelBuffer {
          using V = std::decay_t<decltype(v0)>;
          V all(plane * decoded.size());
          for (size_t k = 0; k < decoded.size(); ++k) {
            const auto& v = std::get<V>(decoded[k].voxels);
            std::copy(v.begin(), v.end(), all.begin() + std::ptrdiff_t(k * plane));
          }
          return all;
        },
        decoded[0].voxels);
    Volume vol(g, std::move(voxels), decoded[0].slope, decoded[0].intercept);
    vol.checkFinite(where);
    return vol;
  }
  std::vector<float> all(plane * decoded.size());
  for (size_t k = 0; k < decoded.size(); ++k) {
    const auto f = physical(decoded[k], g.dims.x, g.dims.y);
    std::copy(f.begin(), f.end(), all.begin() + std::ptrdiff_t(k * plane));
  }
  Volume vol = Volume::fromFloats(g, std::move(all));
  vol.checkFinite(where);
  return vol;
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

// In-plane pixel offset of `s` relative to `first` (the drift a gantry tilt causes).
glm::dvec2 pixelOffset(const Slice& s, const Slice& first, const Grid& g) {
  const glm::dvec3 shift = s.position - first.position;
  return {glm::dot(shift, first.row) / g.spacing.x, glm::dot(shift, first.column) / g.spacing.y};
}

// One output slice at `z` mm along the normal: linear between the neighbouring input
// slices, each shifted back by its drift.
void resampleSlice(const std::vector<Slice>& slices, const std::vector<std::vector<float>>& phys, const Grid& g,
                   size_t below, double z, float* out) {
  const int w = g.dims.x, h = g.dims.y;
  const size_t above = below + 1;
  const double t = std::clamp((z - slices[below].along) / (slices[above].along - slices[below].along), 0.0, 1.0);
  const glm::dvec2 offA = pixelOffset(slices[below], slices.front(), g);
  const glm::dvec2 offB = pixelOffset(slices[above], slices.front(), g);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double a = sampleSlice(phys[below], w, h, i - offA.x, j - offA.y);
      const double b = sampleSlice(phys[above], w, h, i - offB.x, j - offB.y);
      out[size_t(j) * size_t(w) + size_t(i)] = float(a * (1 - t) + b * t);
    }
}

// Explicit resampling onto a regular orthogonal grid: along the normal at the median step,
// in-plane undoing each slice's drift. Noted for the user.
Volume resampledVolume(Grid g, const std::vector<Slice>& slices, const std::vector<Decoded>& decoded,
                       const StackGeometry& geo, const std::string& where, const LoadOptions& options) {
  const double length = slices.back().along - slices.front().along;
  const double count = std::round(length / geo.step) + 1;
  checkImageSize(where, "ImagePositionPatient",
                 uint64_t(g.dims.x) * uint64_t(g.dims.y) * 4 * uint64_t(std::clamp(count, 2.0, 1e12)));
  g.dims.z = int(count);
  g.spacing.z = length / double(g.dims.z - 1);
  g.validate(where);
  std::vector<std::vector<float>> phys;
  for (const auto& d : decoded) phys.push_back(physical(d, g.dims.x, g.dims.y));
  const size_t plane = size_t(g.dims.x) * size_t(g.dims.y);
  std::vector<float> out(plane * size_t(g.dims.z));
  size_t below = 0;
  for (int k = 0; k < g.dims.z; ++k) {
    const double z = slices.front().along + k * g.spacing.z;
    while (below + 2 < slices.size() && slices[below + 1].along <= z) ++below;
    resampleSlice(slices, phys, g, below, z, out.data() + size_t(k) * plane);
  }
  std::ostringstream note;
  note << "resampled " << slices.size() << " slices (spacing " << geo.lo << " to " << geo.hi << " mm"
       << (geo.tilted ? ", gantry tilt " + std::to_string(geo.drift) + " mm drift" : "") << ") onto " << g.dims.z
       << " slices " << g.spacing.z << " mm apart, linear interpolation";
  addNote(options, where, note.str());
  return Volume::fromFloats(g, std::move(out));
}

}  // namespace

std::string serialize(const FileHeader& h) {
  Writer w;
  w.put(h.file);
  w.put(uint8_t(h.dicom));
  for (const auto& t : h.tags) w.put(t);
  return w.bytes;
}

FileHeader deserializeHeader(const std::string& bytes) {
  Reader r(bytes, "");
  FileHeader h;
  h.file = r.string();
  h.dicom = r.get<uint8_t>() != 0;
  for (auto& t : h.tags) t = r.string();
  return h;
}

std::string serialize(const Decoded& d) {
  Writer w;
  w.put(uint8_t(d.voxels.index()));
  for (unsigned n : d.dims) w.put(uint32_t(n));
  w.put(d.slope);
  w.put(d.intercept);
  w.put(d.origin);
  w.put(d.row);
  w.put(d.column);
  w.put(d.spacing);
  std::visit(
      [&](const auto& v) { w.put(std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof v[0])); },
      d.voxels);
  return w.bytes;
}

Decoded deserializeDecoded(const std::string& bytes, const std::string& file) {
  Reader r(bytes, file);
  Decoded d;
  const uint8_t type = r.get<uint8_t>();
  for (unsigned& n : d.dims) n = r.get<uint32_t>();
  d.slope = r.get<double>();
  d.intercept = r.get<double>();
  d.origin = r.vec3();
  d.row = r.vec3();
  d.column = r.vec3();
  d.spacing = r.vec3();
  const std::string raw = r.string();
  auto fill = [&](auto v) -> VoxelBuffer {
    v.resize(raw.size() / sizeof v[0]);
    std::memcpy(v.data(), raw.data(), v.size() * sizeof v[0]);
    return v;
  };
  switch (type) {
    case 0:
      d.voxels = fill(std::vector<uint8_t>{});
      break;
    case 1:
      d.voxels = fill(std::vector<int16_t>{});
      break;
    case 2:
      d.voxels = fill(std::vector<uint16_t>{});
      break;
    case 3:
      d.voxels = fill(std::vector<int32_t>{});
      break;
    case 4:
      d.voxels = fill(std::vector<float>{});
      break;
    default:
      throw InputError(file, "DICOM", "the decoder process sent an unknown voxel type");
  }
  const uint64_t n = uint64_t(d.dims[0]) * d.dims[1] * d.dims[2];
  if (std::visit([](const auto& v) { return uint64_t(v.size()); }, d.voxels) != n)
    throw InputError(file, "DICOM", "the decoder process sent a result of the wrong size");
  return d;
}

std::vector<Series> groupSeries(const std::vector<FileHeader>& headers) {
  std::map<std::string, Series> groups;
  std::vector<std::string> order;
  for (const auto& h : headers) {
    if (!h.dicom) continue;
    std::vector<double> iop;
    const Slice s = sliceOf(h, iop);
    if (s.rows <= 0 || s.columns <= 0) continue;  // no image (DICOMDIR, report, ...)
    const std::string key = seriesKey(h, s, iop);
    auto [it, added] = groups.try_emplace(key);
    if (added) {
      order.push_back(key);
      SeriesSummary& m = it->second.summary;
      m.uid = h.tags[kSeriesUid];
      m.description = h.tags[kDescription];
      m.rows = s.rows;
      m.columns = s.columns;
      m.modality = h.tags[kModality];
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
    s << "\n  " << i << ": " << m.modality << " '" << m.description << "', " << m.slices << " slice(s) of " << m.columns
      << "x" << m.rows << ", SeriesInstanceUID " << (m.uid.empty() ? "(empty or missing)" : m.uid);
  }
  return s.str();
}

const Series& chooseSeries(const std::vector<Series>& series, const std::string& folder, const LoadOptions& options) {
  if (series.empty()) throw InputError(folder, "DICOM", "no DICOM image files found");
  if (options.series.empty()) {
    if (series.size() == 1) return series[0];
    throw InputError(folder, "series",
                     std::to_string(series.size()) +
                         " series in this folder; choose one by index or SeriesInstanceUID:" + describeSeries(series));
  }
  char* end = nullptr;
  const long index = std::strtol(options.series.c_str(), &end, 10);
  if (*end == '\0' && index >= 0 && size_t(index) < series.size()) return series[size_t(index)];
  const Series* match = nullptr;
  for (const auto& s : series)
    if (s.summary.uid == options.series) {
      if (match)
        throw InputError(folder, "series",
                         "UID " + options.series + " names several series; choose by index:" + describeSeries(series));
      match = &s;
    }
  if (!match)
    throw InputError(folder, "series",
                     "no series '" + options.series + "'; the folder holds:" + describeSeries(series));
  return *match;
}

Volume mosaicVolume(const Slice& slice, Decoded d, const std::string& modality) {
  Grid g;
  g.dims = {int(d.dims[0]), int(d.dims[1]), int(d.dims[2])};
  g.spacing = d.spacing;
  // ImagePositionPatient of a mosaic is the corner of the whole tiled frame; the first
  // slice's corner lies half the unused width and height further (the dcm2niix
  // correction). GDCM's own origin for the split image is not that corner, so it is not used.
  const glm::dvec3 row = glm::normalize(d.row), column = glm::normalize(d.column);
  g.origin = slice.position + row * (g.spacing.x * double(slice.columns - g.dims.x) / 2.0) +
             column * (g.spacing.y * double(slice.rows - g.dims.y) / 2.0);
  g.direction = glm::dmat3(row, column, glm::normalize(glm::cross(row, column)));
  g.validate(slice.file);
  Volume v(g, std::move(d.voxels), d.slope, d.intercept);
  recogniseHounsfield(v, {modality, ""});
  return v;
}

Volume stackSeries(const Series& series, const std::string& where, const LoadOptions& options,
                   const DecodeSlices& decode) {
  std::vector<Slice> slices = series.slices;
  if (slices.size() < 2) throw InputError(where, "slices", "the series has one slice: a volume needs at least two");
  // Stable: of two slices at one position, the error names the later file (or frame).
  std::stable_sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });
  const StackGeometry geo = measureStack(slices);
  const bool regular = !geo.uneven && !geo.tilted;
  if (!regular && !options.allowResample) refuseIrregular(geo, where);

  const Slice& first = slices.front();
  checkImageSize(where, "Rows/Columns", uint64_t(first.columns) * uint64_t(first.rows) * slices.size() * 4);
  Grid g;
  g.dims = {first.columns, first.rows, int(slices.size())};
  g.spacing = {first.pixelSpacing.x, first.pixelSpacing.y, geo.step};
  g.origin = first.position;
  g.direction = glm::dmat3(first.row, first.column, geo.normal);
  if (regular) g.validate(where);
  const std::vector<Decoded> decoded = decodeChecked(slices, decode);
  Volume vol = regular ? regularVolume(g, decoded, where) : resampledVolume(g, slices, decoded, geo, where, options);
  recogniseHounsfield(vol, {series.summary.modality, series.summary.description});
  return vol;
}

}  // namespace incise::dicom
