// DICOM entry points (see dicom_series.h): GDCM runs in a decoder process (io/isolated.h),
// so a file that makes it abort, crash, hang or allocate without bound is reported by name
// and the rest of the folder still loads.
#include "io/dicom_series.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <mutex>

#include "io/dicom_internal.h"
#include "io/error.h"
#include "io/isolated.h"
#include "io/load_support.h"
#include "io/progress.h"

namespace incise {
namespace {

using dicom::Decoded;
using dicom::FileHeader;
using dicom::Series;
using dicom::Slice;

constexpr double kScanSeconds = 30.0;  // header of one file
// Address space a header scan may add: a header is kilobytes. A corrupt length field makes
// GDCM allocate and zero gigabytes (mutants of dcm_qa_ts 5.dcm spend minutes in memset under
// load); with this bound they fail at once with bad_alloc, whatever the machine's load.
constexpr uint64_t kScanBytes = uint64_t(1) << 30;
constexpr double kDecodeSeconds = 120.0;  // pixel data of one file (JPEG 2000 on a slow machine)

std::vector<std::string> filesUnder(const std::filesystem::path& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(
           folder, std::filesystem::directory_options::skip_permission_denied, ec);
       it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it->is_regular_file(ec)) files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool hasDicomMagic(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[132] = {};
  in.read(magic, 132);
  return in.gcount() == 132 && std::memcmp(magic + 128, "DICM", 4) == 0;
}

// A file that claims to be DICOM but could not be read: its reason, for the notes.
struct BadFile {
  std::string file, field, problem;
};

struct ScanResult {
  std::vector<Series> series;
  std::vector<BadFile> bad;
};

// What the files under a folder were when scanned: names, sizes and modification times.
std::string fingerprint(const std::vector<std::string>& files) {
  std::string f;
  for (const auto& file : files) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    const auto time = std::filesystem::last_write_time(file, ec).time_since_epoch().count();
    f += file + '\0' + std::to_string(size) + '\0' + std::to_string(time) + '\n';
  }
  return f;
}

ScanResult scanFiles(const std::vector<std::string>& files);

// The last folder scanned, kept while its files are unchanged: listing a folder and then
// loading its series (`incise info`, the viewer's series chooser) scans it once.
ScanResult scan(const std::filesystem::path& folder) {
  static std::mutex mutex;
  static std::string lastKey;
  static ScanResult last;
  const std::vector<std::string> files = filesUnder(folder);
  const std::string key = fingerprint(files);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!files.empty() && key == lastKey) return last;
  }
  ScanResult result = scanFiles(files);
  std::lock_guard<std::mutex> lock(mutex);
  lastKey = key;
  last = result;
  return result;
}

ScanResult scanFiles(const std::vector<std::string>& files) {
  const auto results = runIsolated(files.size(), [&](size_t i) { return dicom::serialize(dicom::scanFile(files[i])); },
                                   {kScanSeconds, kScanBytes});
  std::vector<FileHeader> headers;
  ScanResult out;
  for (size_t i = 0; i < files.size(); ++i) {
    if (results[i].ok) {
      headers.push_back(dicom::deserializeHeader(results[i].data));
      if (!headers.back().dicom && hasDicomMagic(files[i]))
        out.bad.push_back({files[i], "DICOM", "has the DICM signature but its header cannot be read"});
    } else {
      out.bad.push_back({files[i], results[i].field, results[i].problem});
    }
  }
  out.series = dicom::groupSeries(headers);
  return out;
}

void noteBadFiles(const ScanResult& scanned, const LoadOptions& options) {
  for (const auto& b : scanned.bad)
    addNote(options, b.file, "skipped: " + (b.field.empty() ? "" : b.field + ": ") + b.problem);
}

std::vector<Decoded> decodeIsolated(const std::vector<Slice>& slices, bool splitMosaic, const LoadOptions& options) {
  ProgressBar bar("reading DICOM", slices.size(), options.progress && slices.size() > 1);
  const auto results = runIsolated(
      slices.size(), [&](size_t i) { return dicom::serialize(dicom::decodeFile(slices[i].file, splitMosaic)); },
      {kDecodeSeconds}, [&](size_t) { bar.advance(); });
  bar.finish();
  std::vector<Decoded> decoded;
  decoded.reserve(slices.size());
  for (size_t i = 0; i < slices.size(); ++i) {
    if (!results[i].ok) throw InputError(slices[i].file, results[i].field, results[i].problem);
    decoded.push_back(dicom::deserializeDecoded(results[i].data, slices[i].file));
  }
  return decoded;
}

Volume loadMultiSlice(const Slice& slice, const std::string& modality, const LoadOptions& options) {
  return dicom::mosaicVolume(slice, std::move(decodeIsolated({slice}, true, options)[0]), modality);
}

// A multi-frame file (enhanced image or SEG), decoded with its functional groups in the
// decoder process.
dicom::MultiFrame decodeMultiFrameIsolated(const std::string& file) {
  const auto results =
      runIsolated(1, [&](size_t) { return dicom::serialize(dicom::decodeMultiFrame(file)); }, {kDecodeSeconds});
  if (!results[0].ok) throw InputError(file, results[0].field, results[0].problem);
  return dicom::deserializeMultiFrame(results[0].data, file);
}

constexpr const char* kSegAsVolume = "is a DICOM segmentation (SEG): read it as a label map (--labels)";

Volume loadMultiFrame(const Slice& slice, const Series& series, const LoadOptions& options) {
  if (series.summary.modality == "SEG") throw InputError(slice.file, "Modality", kSegAsVolume);
  dicom::MultiFrame m = decodeMultiFrameIsolated(slice.file);
  if (m.modality == "SEG") throw InputError(slice.file, "Modality", kSegAsVolume);
  return dicom::multiFrameVolume(std::move(m), slice.file, series.summary.description, options);
}

// `path` is one file: the series it belongs to in its folder (a mosaic is a volume alone).
Volume readSingleFile(const std::filesystem::path& path, const LoadOptions& options) {
  // "5.dcm" has an empty parent path: its folder is the working directory.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const ScanResult scanned = scan(folder);
  for (const auto& b : scanned.bad)
    if (std::filesystem::equivalent(b.file, path)) throw InputError(path.string(), b.field, b.problem);
  for (const auto& s : scanned.series)
    for (const auto& sl : s.slices) {
      if (!std::filesystem::equivalent(sl.file, path)) continue;
      if (sl.mosaic) return loadMultiSlice(sl, s.summary.modality, options);
      if (sl.frames > 1) return loadMultiFrame(sl, s, options);
      noteBadFiles(scanned, options);
      return dicom::stackSeries(s, path.string(), options,
                                [&](const std::vector<Slice>& v) { return decodeIsolated(v, false, options); });
    }
  throw InputError(path.string(), "DICOM", "not a DICOM image file");
}

Volume readFolder(const std::filesystem::path& folder, const LoadOptions& options) {
  const ScanResult scanned = scan(folder);
  noteBadFiles(scanned, options);
  if (scanned.series.empty() && !scanned.bad.empty()) {
    const BadFile& b = scanned.bad.front();
    throw InputError(folder.string(), "DICOM",
                     "no readable DICOM image files (" + std::to_string(scanned.bad.size()) + " unreadable, first " +
                         b.file + ": " + b.problem + ")");
  }
  const Series& chosen = dicom::chooseSeries(scanned.series, folder.string(), options);
  if (chosen.slices.size() == 1 && chosen.slices[0].mosaic)
    return loadMultiSlice(chosen.slices[0], chosen.summary.modality, options);
  if (chosen.slices.size() == 1 && chosen.slices[0].frames > 1)
    return loadMultiFrame(chosen.slices[0], chosen, options);
  for (const auto& sl : chosen.slices)
    if (sl.frames > 1)
      throw InputError(
          sl.file, "NumberOfFrames",
          "a multi-frame file in a series of " + std::to_string(chosen.slices.size()) + " files; read the file alone");
  return dicom::stackSeries(chosen, folder.string(), options,
                            [&](const std::vector<Slice>& v) { return decodeIsolated(v, false, options); });
}

}  // namespace

bool isDicomFile(const std::filesystem::path& path) {
  return std::filesystem::is_directory(path) || hasDicomMagic(path.string());
}

std::vector<SeriesSummary> listDicomSeries(const std::filesystem::path& folder, const LoadOptions& options) {
  if (!std::filesystem::is_directory(folder)) throw InputError(folder.string(), "folder", "is not a folder");
  const ScanResult scanned = scan(folder);
  noteBadFiles(scanned, options);
  std::vector<SeriesSummary> out;
  for (const auto& s : scanned.series) out.push_back(s.summary);
  return out;
}

LabelMap readDicomSegmentation(const std::filesystem::path& path, const LoadOptions& options) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "file", "does not exist");
  std::string file = path.string();
  if (std::filesystem::is_directory(path)) {
    const ScanResult scanned = scan(path);
    noteBadFiles(scanned, options);
    std::vector<Series> segs;
    for (const auto& s : scanned.series)
      if (s.summary.modality == "SEG") segs.push_back(s);
    if (segs.empty()) throw InputError(path.string(), "Modality", "no DICOM segmentation (SEG) in this folder");
    const Series& chosen = dicom::chooseSeries(segs, path.string(), options);
    if (chosen.slices.size() != 1)
      throw InputError(path.string(), "series",
                       "the SEG series has " + std::to_string(chosen.slices.size()) + " files; name one");
    file = chosen.slices[0].file;
  }
  const dicom::MultiFrame m = decodeMultiFrameIsolated(file);
  if (m.modality != "SEG")
    throw InputError(file, "Modality",
                     "'" + m.modality + "' is not a DICOM segmentation (SEG); DICOM label maps must be SEG objects");
  return dicom::segmentationLabels(m, file, options);
}

bool dicomLooksLikeLabels(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path) || !hasDicomMagic(path.string())) return false;
  const std::string file = path.string();
  const auto r =
      runIsolated(1, [&](size_t) { return dicom::serialize(dicom::scanFile(file)); }, {kScanSeconds, kScanBytes});
  return r[0].ok && dicom::deserializeHeader(r[0].data).tags[dicom::kModality] == "SEG";
}

Volume readDicomSeries(const std::filesystem::path& path, const LoadOptions& options) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "file", "does not exist");
  return std::filesystem::is_directory(path) ? readFolder(path, options) : readSingleFile(path, options);
}

}  // namespace incise
