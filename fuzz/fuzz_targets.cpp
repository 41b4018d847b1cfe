// The fuzz targets (see fuzz_targets.h).
#include "fuzz/fuzz_targets.h"

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "app/scene_file.h"
#include "io/dicom_internal.h"
#include "io/error.h"
#include "io/label_table.h"
#include "io/load.h"
#include "io/mesh_files.h"

namespace incise::fuzz {
namespace {

// A scratch folder per process; each input is written under a fixed name.
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    auto d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / ("incise-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::filesystem::path write(const std::string& name, const uint8_t* data, size_t size) {
  const auto path = scratch() / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

// Runs `read`; an InputError is a clean refusal.
template <typename F>
void refusedCleanly(F&& read) {
  try {
    read();
  } catch (const InputError&) {}
}

LoadOptions quietOptions() {
  LoadOptions o;
  o.progress = false;
  return o;
}

void nifti(const uint8_t* data, size_t size) {
  const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const auto path = write(gz ? "input.nii.gz" : "input.nii", data, size);
  refusedCleanly([&] { loadVolume(path, quietOptions()); });
  refusedCleanly([&] { loadLabelMap(path, quietOptions()); });
}

void nrrd(const uint8_t* data, size_t size) {
  const auto path = write("input.nrrd", data, size);
  refusedCleanly([&] { loadVolume(path, quietOptions()); });
  refusedCleanly([&] { loadLabelMap(path, quietOptions()); });
}

// A detached header: the input up to the first blank line is input.nhdr, the rest is
// input.raw (what a "data file: input.raw" line names).
void nhdr(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t blank = text.find("\n\n");
  const size_t header = blank == std::string::npos ? size : blank + 2;
  const auto path = write("input.nhdr", data, header);
  write("input.raw", data + header, size - header);
  refusedCleanly([&] { loadVolume(path, quietOptions()); });
  refusedCleanly([&] { loadLabelMap(path, quietOptions()); });
}

void segNrrd(const uint8_t* data, size_t size) {
  const auto path = write("input.seg.nrrd", data, size);
  refusedCleanly([&] { loadLabelMap(path, quietOptions()); });
}

// One file in its own folder through the whole reader: scan and decode in the decoder
// process, series assembly in this one.
void dicomFile(const uint8_t* data, size_t size) {
  const auto path = write("dicom/input.dcm", data, size);
  refusedCleanly([&] { loadVolume(path, quietOptions()); });
  refusedCleanly([&] { loadLabelMap(path, quietOptions()); });  // DICOM SEG
}

// Reads bytes off the front of the input.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : p_(data), n_(size) {}
  uint8_t byte() { return n_ ? (--n_, *p_++) : 0; }
  // Text up to the next '|' (or the end), at most 64 characters.
  std::string field() {
    std::string s;
    while (n_ && *p_ != '|' && s.size() < 64) s += char(byte());
    if (n_ && *p_ == '|') byte();
    return s;
  }
  double number() {
    double v;
    uint8_t b[8];
    for (auto& x : b) x = byte();
    std::memcpy(&v, b, 8);
    return v;
  }
  bool empty() const { return n_ == 0; }

 private:
  const uint8_t* p_;
  size_t n_;
};

// Series assembly without GDCM: the input describes up to 12 files' header tags (text
// fields separated by '|', matrix at most 8x8) and their decoded pixels' rescale.
void dicomSeries(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  LoadOptions options = quietOptions();
  const uint8_t flags = in.byte();
  options.allowResample = flags & 1;
  if (flags & 2) options.series = in.field();
  std::vector<dicom::FileHeader> headers;
  const int files = 1 + in.byte() % 12;
  for (int f = 0; f < files && !in.empty(); ++f) {
    dicom::FileHeader h;
    h.file = "file" + std::to_string(f) + ".dcm";
    h.dicom = in.byte() != 0;
    for (auto& t : h.tags) t = in.field();
    for (const int t : {dicom::kRows, dicom::kColumns})
      if (std::atoi(h.tags[size_t(t)].c_str()) > 8) h.tags[size_t(t)] = std::to_string(8);
    headers.push_back(h);
  }
  const double slope = in.number(), intercept = in.number();
  const uint8_t type = in.byte();
  const auto decode = [&](const std::vector<dicom::Slice>& slices) {
    std::vector<dicom::Decoded> out;
    for (const auto& s : slices) {
      dicom::Decoded d;
      d.dims[0] = unsigned(s.columns);
      d.dims[1] = unsigned(s.rows);
      d.dims[2] = 1;
      const size_t n = size_t(s.columns) * size_t(s.rows);
      if (type % 3 == 0)
        d.voxels = std::vector<int16_t>(n, int16_t(type));
      else if (type % 3 == 1)
        d.voxels = std::vector<uint16_t>(n, uint16_t(type * 7));
      else
        d.voxels = std::vector<float>(n, float(type) / 3.0f);
      d.slope = (&s == &slices.front()) ? slope : 1.0;
      d.intercept = intercept;
      out.push_back(std::move(d));
    }
    return out;
  };
  refusedCleanly([&] {
    const auto series = dicom::groupSeries(headers);
    dicom::describeSeries(series);
    const auto& chosen = dicom::chooseSeries(series, "folder", options);
    dicom::stackSeries(chosen, "folder", options, decode);
  });
}

// Multi-frame assembly without GDCM: the input describes a decoded multi-frame file (up to
// 16 frames of at most 8x8 pixels, their functional-group geometry, up to 4 segments) as an
// enhanced image (stacked as a series) or a SEG (placed on a label grid).
void dicomFrames(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  LoadOptions options = quietOptions();
  const uint8_t flags = in.byte();
  options.allowResample = flags & 1;
  const bool seg = flags & 2;
  dicom::MultiFrame m;
  m.modality = seg ? "SEG" : "CT";
  m.segmentationType = (flags & 4) ? "FRACTIONAL" : (flags & 8) ? in.field() : "BINARY";
  m.maxFractional = double(in.byte());
  m.spacingBetweenSlices = (flags & 16) ? in.number() : 0.0;
  m.perFrameGroups = !(flags & 32);
  const unsigned cols = 1 + in.byte() % 8, rows = 1 + in.byte() % 8, frames = 1 + in.byte() % 16;
  const glm::dvec3 row(1, 0, 0), column(0, 1, 0);
  for (unsigned f = 0; f < frames && !in.empty(); ++f) {
    dicom::FrameGeometry g;
    const uint8_t b = in.byte();
    g.hasPosition = !(b & 1);
    g.hasOrientation = !(b & 2);
    g.position =
        (b & 4) ? glm::dvec3(in.number(), in.number(), in.number()) : glm::dvec3(0, 0, double(int8_t(in.byte())) * 0.5);
    g.row = (b & 8) ? glm::dvec3(in.number(), in.number(), in.number()) : row;
    g.column = (b & 16) ? glm::dvec3(in.number(), in.number(), in.number()) : column;
    g.pixelSpacing = (b & 32) ? glm::dvec2(in.number(), in.number()) : glm::dvec2(0.5, 0.5);
    g.slope = (b & 64) ? in.number() : 1.0;
    g.segment = in.byte() % 6;
    m.frames.push_back(g);
  }
  const int segments = in.byte() % 5;
  for (int s = 0; s < segments; ++s) m.segments.push_back({in.byte() % 6, in.field(), {1, 2, 3}});
  m.pixels.dims[0] = cols;
  m.pixels.dims[1] = rows;
  m.pixels.dims[2] = unsigned(m.frames.size());
  std::vector<uint8_t> px(size_t(cols) * rows * m.frames.size());
  for (auto& p : px) p = in.byte();
  m.pixels.voxels = std::move(px);
  refusedCleanly([&] {
    if (seg)
      dicom::segmentationLabels(m, "input.dcm", options);
    else
      dicom::multiFrameVolume(m, "input.dcm", "", options);
  });
}

void mesh(const uint8_t* data, size_t size) {
  static const char* kExt[] = {".stl", ".obj", ".off", ".ply", ".vtk", ".vtp"};
  if (size == 0) return;
  const auto path = write(std::string("input") + kExt[data[0] % 6], data + 1, size - 1);
  refusedCleanly([&] {
    const TriangleMesh m = loadMesh(path);
    analyzeMesh(m);
  });
}

void labelTable(const uint8_t* data, size_t size) {
  if (size == 0) return;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  refusedCleanly([&] {
    if (data[0] & 1)
      parseCaretLabelTable(text);
    else
      parseLabelTableText(text, "input.tsv");
  });
}

void scene(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  refusedCleanly([&] { parseScene(text, "input.json"); });
}

void transferFunction(const uint8_t* data, size_t size) {
  const auto path = write("tf.json", data, size);
  refusedCleanly([&] { readTransferFunctionFile(path); });
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {
      {"nifti", "NIfTI-1/-2 header, extensions (label tables) and data, .nii and .nii.gz", nifti},
      {"nrrd", "NRRD attached header and data (raw, gzip, ascii)", nrrd},
      {"nhdr", "NRRD detached header (.nhdr) with its data file", nhdr},
      {"seg_nrrd", "3D Slicer .seg.nrrd segmentation (Segment<N>_ keys, layers)", segNrrd},
      {"dicom_file", "one DICOM file through the isolated GDCM scan and decode (volume, SEG)", dicomFile},
      {"dicom_series", "DICOM series grouping, sorting, spacing, tilt and resampling", dicomSeries},
      {"dicom_frames", "enhanced multi-frame stacking and DICOM SEG label grids (functional groups)", dicomFrames},
      {"mesh", "STL, OBJ, OFF (ours), PLY, VTK, VTP (VTK) meshes", mesh},
      {"label_table", "CaretExtension XML, TSV and Slicer colour-table label tables", labelTable},
      {"scene", "scene JSON (app/scene_file.cpp parseScene)", scene},
      {"transfer_function", "transfer-function JSON file", transferFunction},
  };
  return all;
}

const Target* findTarget(const std::string& name) {
  for (const auto& t : targets())
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace incise::fuzz
