#include "io/nrrd.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <type_traits>

#include "io/error.h"
#include "io/hounsfield.h"
#include "io/label_table.h"
#include "io/load_support.h"
#include "io/segments.h"

namespace incise {
namespace {

enum class Raw { U8, I8, I16, U16, I32, U32, I64, U64, F32, F64 };

struct NrrdHeader {
  std::map<std::string, std::string> fields;     // lower-case field name -> value
  std::map<std::string, std::string> keyValues;  // key:=value
  size_t dataOffset = 0;                         // attached data: bytes after the header
};

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::string readAll(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "file", std::filesystem::exists(file) ? "cannot open" : "does not exist");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

NrrdHeader parseHeader(const std::string& file, const std::string& bytes) {
  if (bytes.rfind("NRRD000", 0) != 0) throw InputError(file, "magic", "expected 'NRRD000X' on the first line");
  NrrdHeader h;
  size_t at = bytes.find('\n');
  if (at == std::string::npos) throw InputError(file, "header", "truncated after the magic line");
  ++at;
  while (true) {
    const size_t end = bytes.find('\n', at);
    if (end == std::string::npos) {  // a detached header may end without a blank line
      h.dataOffset = bytes.size();
      break;
    }
    std::string line = bytes.substr(at, end - at);
    at = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      h.dataOffset = at;
      break;
    }
    if (line[0] == '#') continue;
    if (const size_t kv = line.find(":="); kv != std::string::npos) {
      h.keyValues[line.substr(0, kv)] = line.substr(kv + 2);
      continue;
    }
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) throw InputError(file, "header", "malformed line '" + line + "'");
    std::string name = line.substr(0, colon);
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    h.fields[name] = trim(line.substr(colon + 2));
  }
  return h;
}

std::string field(const NrrdHeader& h, const std::string& file, const std::string& name, bool required = true) {
  auto it = h.fields.find(name);
  if (it == h.fields.end()) {
    if (name == "data file" && h.fields.count("datafile")) return h.fields.at("datafile");
    if (required) throw InputError(file, name, "required field is missing");
    return {};
  }
  return it->second;
}

Raw parseType(const std::string& file, const std::string& t) {
  static const std::map<std::string, Raw> types = {{"uchar", Raw::U8},
                                                   {"unsigned char", Raw::U8},
                                                   {"uint8", Raw::U8},
                                                   {"uint8_t", Raw::U8},
                                                   {"signed char", Raw::I8},
                                                   {"int8", Raw::I8},
                                                   {"int8_t", Raw::I8},
                                                   {"short", Raw::I16},
                                                   {"short int", Raw::I16},
                                                   {"signed short", Raw::I16},
                                                   {"signed short int", Raw::I16},
                                                   {"int16", Raw::I16},
                                                   {"int16_t", Raw::I16},
                                                   {"ushort", Raw::U16},
                                                   {"unsigned short", Raw::U16},
                                                   {"unsigned short int", Raw::U16},
                                                   {"uint16", Raw::U16},
                                                   {"uint16_t", Raw::U16},
                                                   {"int", Raw::I32},
                                                   {"signed int", Raw::I32},
                                                   {"int32", Raw::I32},
                                                   {"int32_t", Raw::I32},
                                                   {"uint", Raw::U32},
                                                   {"unsigned int", Raw::U32},
                                                   {"uint32", Raw::U32},
                                                   {"uint32_t", Raw::U32},
                                                   {"longlong", Raw::I64},
                                                   {"long long", Raw::I64},
                                                   {"int64", Raw::I64},
                                                   {"int64_t", Raw::I64},
                                                   {"ulonglong", Raw::U64},
                                                   {"unsigned long long", Raw::U64},
                                                   {"uint64", Raw::U64},
                                                   {"uint64_t", Raw::U64},
                                                   {"float", Raw::F32},
                                                   {"double", Raw::F64}};
  auto it = types.find(t);
  if (it == types.end()) throw InputError(file, "type", "unsupported NRRD type '" + t + "'");
  return it->second;
}

size_t rawSize(Raw r) {
  switch (r) {
    case Raw::U8:
    case Raw::I8:
      return 1;
    case Raw::I16:
    case Raw::U16:
      return 2;
    case Raw::I32:
    case Raw::U32:
    case Raw::F32:
      return 4;
    default:
      return 8;
  }
}

// "(1,0,0) (0,1,0) none" -> vectors (nullopt for "none").
std::vector<std::optional<glm::dvec3>> parseVectors(const std::string& file, const std::string& name,
                                                    const std::string& text) {
  std::vector<std::optional<glm::dvec3>> out;
  size_t at = 0;
  while (at < text.size()) {
    while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at]))) ++at;
    if (at >= text.size()) break;
    if (text.compare(at, 4, "none") == 0) {
      out.push_back(std::nullopt);
      at += 4;
      continue;
    }
    if (text[at] != '(') throw InputError(file, name, "expected '(x,y,z)' vectors, got '" + text + "'");
    const size_t close = text.find(')', at);
    if (close == std::string::npos) throw InputError(file, name, "unbalanced parenthesis in '" + text + "'");
    std::string inner = text.substr(at + 1, close - at - 1);
    std::replace(inner.begin(), inner.end(), ',', ' ');
    std::istringstream s(inner);
    glm::dvec3 v;
    if (!(s >> v.x >> v.y >> v.z)) throw InputError(file, name, "expected three numbers in '(" + inner + ")'");
    out.push_back(v);
    at = close + 1;
  }
  return out;
}

std::string inflateAll(const std::string& file, const char* data, size_t size, size_t expected) {
  std::string out(expected, '\0');
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw InputError(file, "encoding", "zlib initialisation failed");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
  z.avail_in = uInt(std::min<size_t>(size, 0xffffffffu));
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(expected);
  const int rc = inflate(&z, Z_FINISH);
  const size_t produced = expected - z.avail_out;
  inflateEnd(&z);
  if (produced < expected)
    throw InputError(file, "data",
                     "gzip data truncated or corrupt: " + std::to_string(produced) + " of " + std::to_string(expected) +
                         " bytes (zlib " + std::to_string(rc) + ")");
  return out;
}

template <typename T>
T load(const char* p, bool swap) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

template <typename Out, typename In>
std::vector<Out> convert(const std::string& bytes, size_t n, bool swap) {
  std::vector<Out> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = Out(load<In>(bytes.data() + i * sizeof(In), swap));
  return out;
}

template <typename In>
VoxelBuffer wide(const std::string& bytes, size_t n, bool swap) {
  bool fits = true;
  for (size_t i = 0; i < n && fits; ++i) {
    const double v = double(load<In>(bytes.data() + i * sizeof(In), swap));
    fits = v == std::round(v) && v >= -2147483648.0 && v <= 2147483647.0;
  }
  if (fits) return convert<int32_t, In>(bytes, n, swap);
  return convert<float, In>(bytes, n, swap);
}

struct NrrdImage {
  Grid grid;
  VoxelBuffer voxels;
  NrrdHeader header;
  // A non-spatial axis with several entries (Slicer's segmentation layers), read only when
  // the caller allows it: voxel v of layer l is element low + stride * (l + layers * high),
  // with low = v % stride and high = v / stride.
  int64_t layers = 1;
  size_t layerStride = 1;
};

VoxelBuffer decodeVoxels(const std::string& file, Raw type, const std::string& bytes, size_t n, bool swap) {
  switch (type) {
    case Raw::U8:
      return convert<uint8_t, uint8_t>(bytes, n, false);
    case Raw::I8:
      return convert<int16_t, int8_t>(bytes, n, false);
    case Raw::I16:
      return convert<int16_t, int16_t>(bytes, n, swap);
    case Raw::U16:
      return convert<uint16_t, uint16_t>(bytes, n, swap);
    case Raw::I32:
      return convert<int32_t, int32_t>(bytes, n, swap);
    case Raw::U32:
      return wide<uint32_t>(bytes, n, swap);
    case Raw::I64:
      return wide<int64_t>(bytes, n, swap);
    case Raw::U64:
      return wide<uint64_t>(bytes, n, swap);
    case Raw::F32:
      return convert<float, float>(bytes, n, swap);
    case Raw::F64:
      return convert<float, double>(bytes, n, swap);
  }
  throw InputError(file, "type", "unsupported");
}

// One ASCII value stored as T; a value T cannot hold (NaN, out of range) is refused, not
// converted (the conversion is undefined behaviour; found by the nrrd fuzzer).
template <typename T>
void storeAscii(const std::string& file, double v, size_t i, char* p) {
  const bool fits = std::is_floating_point_v<T> ? !std::isnan(v)
                                                : (v >= double(std::numeric_limits<T>::lowest()) &&
                                                   v < double(std::numeric_limits<T>::max()) + 1.0);
  if (!fits)
    throw InputError(
        file, "data",
        "ascii value " + std::to_string(i) + " (" + std::to_string(v) + ") does not fit the declared type");
  const T x = T(v);
  std::memcpy(p, &x, sizeof x);
}

std::string asciiToBytes(const std::string& file, const std::string& text, Raw type, size_t n) {
  std::string out(n * rawSize(type), '\0');
  std::istringstream s(text);
  for (size_t i = 0; i < n; ++i) {
    double v;
    if (!(s >> v)) throw InputError(file, "data", "ascii data ends after " + std::to_string(i) + " values");
    char* p = out.data() + i * rawSize(type);
    switch (type) {
      case Raw::U8:
        storeAscii<uint8_t>(file, v, i, p);
        break;
      case Raw::I8:
        storeAscii<int8_t>(file, v, i, p);
        break;
      case Raw::I16:
        storeAscii<int16_t>(file, v, i, p);
        break;
      case Raw::U16:
        storeAscii<uint16_t>(file, v, i, p);
        break;
      case Raw::I32:
        storeAscii<int32_t>(file, v, i, p);
        break;
      case Raw::U32:
        storeAscii<uint32_t>(file, v, i, p);
        break;
      case Raw::I64:
        storeAscii<int64_t>(file, v, i, p);
        break;
      case Raw::U64:
        storeAscii<uint64_t>(file, v, i, p);
        break;
      case Raw::F32:
        storeAscii<float>(file, v, i, p);
        break;
      case Raw::F64:
        storeAscii<double>(file, v, i, p);
        break;
    }
  }
  return out;
}

NrrdImage readNrrd(const std::filesystem::path& path, const LoadOptions& options, bool allowLayers = false) {
  const std::string file = path.string();
  const std::string bytes = readAll(file);
  NrrdImage img;
  img.header = parseHeader(file, bytes);
  const NrrdHeader& h = img.header;
  const Raw type = parseType(file, field(h, file, "type"));
  const int dimension = std::atoi(field(h, file, "dimension").c_str());
  std::vector<int64_t> sizes;
  {
    std::istringstream s(field(h, file, "sizes"));
    for (int64_t v; s >> v;) sizes.push_back(v);
  }
  if (dimension < 2 || dimension > 4 || int(sizes.size()) != dimension)
    throw InputError(file, "sizes",
                     "expected 2 to 4 sizes matching 'dimension', got '" + field(h, file, "sizes") + "'");
  for (int64_t s : sizes)
    if (s < 1) throw InputError(file, "sizes", "expected positive sizes, got '" + field(h, file, "sizes") + "'");

  // Spatial axes: those with a space direction (or all, without 'space directions').
  std::vector<std::optional<glm::dvec3>> dirs;
  if (h.fields.count("space directions")) {
    dirs = parseVectors(file, "space directions", field(h, file, "space directions"));
    if (dirs.size() != sizes.size())
      throw InputError(file, "space directions", "expected one entry per axis (" + std::to_string(sizes.size()) + ")");
  } else {
    std::istringstream s(field(h, file, "spacings", false));
    for (size_t a = 0; a < sizes.size(); ++a) {
      double sp = 1.0;
      if (!(s >> sp) || !std::isfinite(sp)) sp = 1.0;
      dirs.push_back(glm::dvec3(0.0));
      (*dirs.back())[int(std::min<size_t>(a, 2))] = sp;
    }
    if (sizes.size() == 4) dirs[0] = std::nullopt;
    addNote(options, file, "no 'space directions': axis-aligned grid from 'spacings'");
  }
  std::vector<int> spatial;
  for (size_t a = 0; a < sizes.size(); ++a)
    if (dirs[a]) {
      spatial.push_back(int(a));
    } else if (sizes[a] != 1) {
      if (!allowLayers || img.layers != 1)
        throw InputError(file, "sizes",
                         "non-spatial axis " + std::to_string(a) + " has " + std::to_string(sizes[a]) +
                             (allowLayers ? " entries, and another non-spatial axis has several too; expected at most "
                                            "one layer axis"
                                          : " entries (a multi-layer or vector image); expected one scalar per voxel"));
      img.layers = sizes[a];
      img.layerStride = 1;
      for (size_t b = 0; b < a; ++b) img.layerStride *= size_t(sizes[b]);
    }
  if (spatial.size() == 2) spatial.push_back(-1);
  if (spatial.size() != 3) throw InputError(file, "space directions", "expected three spatial axes");

  // Frame: the project's is LPS; RAS and LAS flip axes here.
  glm::dvec3 flip(1.0);
  const std::string space = field(h, file, "space", false);
  if (space == "right-anterior-superior" || space == "RAS")
    flip = {-1, -1, 1};
  else if (space == "left-anterior-superior" || space == "LAS")
    flip = {1, -1, 1};
  else if (!space.empty() && space != "left-posterior-superior" && space != "LPS")
    addNote(options, file, "space '" + space + "' taken as LPS");
  Grid& g = img.grid;
  for (int a = 0; a < 3; ++a) {
    const int axis = spatial[size_t(a)];
    const glm::dvec3 v = axis >= 0 ? *dirs[size_t(axis)] * flip : glm::dvec3(a == 2 ? 1.0 : 0.0);
    g.dims[a] = axis >= 0 ? int(std::min<int64_t>(sizes[size_t(axis)], 1 << 30)) : 1;
    g.spacing[a] = glm::length(v);
    g.direction[a] = g.spacing[a] > 0 ? v / g.spacing[a] : v;
  }
  if (h.fields.count("space origin")) {
    auto o = parseVectors(file, "space origin", field(h, file, "space origin"));
    if (o.size() != 1 || !o[0]) throw InputError(file, "space origin", "expected one '(x,y,z)' vector");
    g.origin = *o[0] * flip;
  }
  g.validate(file);

  uint64_t count = 1;
  for (int64_t s : sizes) {  // checked as it grows: the product can never overflow
    count *= uint64_t(s);
    checkImageSize(file, "sizes", count * rawSize(type));
  }
  const size_t n = size_t(count), needed = n * rawSize(type);

  // The data block: attached after the blank line, or a detached file.
  std::string data;
  const std::string dataFile = field(h, file, "data file", false);
  if (!dataFile.empty()) {
    if (dataFile.rfind("LIST", 0) == 0 || dataFile.find('%') != std::string::npos)
      throw InputError(file, "data file", "multi-file data ('" + dataFile + "') is not supported");
    const auto dataPath =
        std::filesystem::path(dataFile).is_absolute() ? std::filesystem::path(dataFile) : path.parent_path() / dataFile;
    data = readAll(dataPath.string());
  } else {
    data = bytes.substr(std::min(h.dataOffset, bytes.size()));
  }
  const long skip = std::atol(field(h, file, "byte skip", false).c_str());
  std::string encoding = field(h, file, "encoding");
  std::string raw;
  if (encoding == "raw") {
    const size_t offset = skip == -1 ? (data.size() >= needed ? data.size() - needed : 0) : size_t(std::max(0L, skip));
    if (data.size() < offset + needed)
      throw InputError(file, "data",
                       "truncated: " + std::to_string(needed) + " bytes expected, " +
                           std::to_string(data.size() > offset ? data.size() - offset : 0) + " present");
    raw = data.substr(offset, needed);
  } else if (encoding == "gzip" || encoding == "gz") {
    raw = inflateAll(file, data.data(), data.size(), needed);
  } else if (encoding == "ascii" || encoding == "text" || encoding == "txt") {
    raw = asciiToBytes(file, data, type, n);
  } else {
    throw InputError(file, "encoding", "unsupported encoding '" + encoding + "' (raw, gzip and ascii are read)");
  }
  const std::string endian = field(h, file, "endian", false);
  const bool swap = endian == "big" && encoding != "ascii" && encoding != "text" && encoding != "txt";
  img.voxels = decodeVoxels(file, type, raw, n, swap);
  return img;
}

}  // namespace

Volume readNrrdVolume(const std::filesystem::path& path, const LoadOptions& options) {
  NrrdImage img = readNrrd(path, options);
  Volume v(img.grid, std::move(img.voxels));
  v.checkFinite(path.string());
  const auto units = img.header.fields.find("sample units");
  recogniseHounsfield(v, {"", units == img.header.fields.end() ? "" : units->second});
  return v;
}

namespace {

// Slicer's Segment<N>_* keys (N = 0, 1, ... without gaps).
struct SlicerSegment {
  std::string prefix;  // "Segment<N>_"
  int64_t layer = 0;
  int32_t value = 0;
  LabelInfo info;
};

int64_t integerKey(const std::string& file, const std::string& key, const std::string& text) {
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < std::numeric_limits<int32_t>::min() ||
      v > std::numeric_limits<int32_t>::max())
    throw InputError(file, key, "expected an integer, got '" + text + "'");
  return v;
}

std::vector<SlicerSegment> slicerSegments(const NrrdHeader& h, const std::string& file) {
  std::vector<SlicerSegment> out;
  const auto& kv = h.keyValues;
  for (int s = 0; kv.count("Segment" + std::to_string(s) + "_ID") || kv.count("Segment" + std::to_string(s) + "_Name");
       ++s) {
    SlicerSegment seg;
    seg.prefix = "Segment" + std::to_string(s) + "_";
    auto get = [&](const std::string& k) {
      auto it = kv.find(seg.prefix + k);
      return it == kv.end() ? std::string() : trim(it->second);
    };
    // Slicer: _LabelValue defaults to N + 1, _Layer to 0, _Color is "r g b" in 0..1.
    const std::string layer = get("Layer"), value = get("LabelValue");
    seg.layer = layer.empty() ? 0 : integerKey(file, seg.prefix + "Layer", layer);
    seg.value = value.empty() ? s + 1 : int32_t(integerKey(file, seg.prefix + "LabelValue", value));
    if (seg.value <= 0)
      throw InputError(file, seg.prefix + "LabelValue", "expected a label value above 0, got '" + value + "'");
    seg.info.name = get("Name");
    std::istringstream c(get("Color"));
    double r, gr, b;
    if (c >> r >> gr >> b)
      seg.info.rgb = {uint8_t(std::lround(std::clamp(r, 0.0, 1.0) * 255)),
                      uint8_t(std::lround(std::clamp(gr, 0.0, 1.0) * 255)),
                      uint8_t(std::lround(std::clamp(b, 0.0, 1.0) * 255))};
    out.push_back(seg);
  }
  return out;
}

std::vector<int32_t> integerLabels(const VoxelBuffer& voxels, const std::string& file) {
  return std::visit(
      [&](const auto& v) {
        std::vector<int32_t> out(v.size());
        for (size_t i = 0; i < v.size(); ++i) {
          const double x = double(v[i]);
          if (!std::isfinite(x) || x != std::round(x))
            throw InputError(file, "data", "voxel " + std::to_string(i) + " is not an integer label");
          out[i] = int32_t(x);
        }
        return out;
      },
      voxels);
}

// Several layers (Slicer's overlapping segments): each segment is the voxels of its layer
// holding its label value; flattened with the later segment winning (noted).
void flattenLayers(LabelMap& lm, const NrrdImage& img, const std::vector<int32_t>& all, std::vector<SlicerSegment> segs,
                   const std::string& file, const LoadOptions& options) {
  const std::string layers = std::to_string(img.layers);
  if (segs.empty())
    throw InputError(file, "sizes",
                     layers + " layers but no Segment<N>_Layer/_LabelValue keys saying which segment each holds");
  std::map<int32_t, int> uses;
  for (const auto& s : segs) {
    if (s.layer < 0 || s.layer >= img.layers)
      throw InputError(file, s.prefix + "Layer",
                       "layer " + std::to_string(s.layer) + " is outside the " + layers + " layers of 'sizes'");
    ++uses[s.value];
  }
  const bool renumber = uses.size() != segs.size();
  if (renumber)
    addNote(options, file,
            "label values repeat across the " + layers + " layers; segments numbered 1 to " +
                std::to_string(segs.size()) + " in file order");
  std::vector<SegmentLabel> labels;
  for (size_t s = 0; s < segs.size(); ++s) labels.push_back({renumber ? int32_t(s + 1) : segs[s].value, segs[s].info});
  const size_t stride = img.layerStride, count = size_t(img.layers);
  flattenSegments(
      lm, labels,
      [&](size_t s, size_t v) {
        const size_t element = v % stride + stride * (size_t(segs[s].layer) + count * (v / stride));
        return all[element] == segs[s].value;
      },
      file, options);
}

}  // namespace

LabelMap readNrrdLabels(const std::filesystem::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  NrrdImage img = readNrrd(path, options, true);
  LabelMap lm;
  lm.grid = img.grid;
  const std::vector<SlicerSegment> segs = slicerSegments(img.header, file);
  if (img.layers > 1) {
    flattenLayers(lm, img, integerLabels(img.voxels, file), segs, file, options);
  } else {
    lm.labels = integerLabels(img.voxels, file);
    for (const auto& s : segs) {
      if (s.layer != 0)
        throw InputError(file, s.prefix + "Layer",
                         "layer " + std::to_string(s.layer) + " is outside the 1 layer of 'sizes'");
      lm.table[s.value] = s.info;
    }
  }
  if (auto sidecar = findSidecarLabelTable(path))
    for (auto& [value, info] : readLabelTableFile(*sidecar)) lm.table[value] = info;
  finishLabelMap(lm, file, options);
  return lm;
}

bool nrrdLooksLikeLabels(const std::filesystem::path& path) {
  if (endsWith(lowerName(path), ".seg.nrrd")) return true;
  std::ifstream in(path, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  const size_t end = head.find("\n\n");
  return head.substr(0, end).find("Segment0_") != std::string::npos;
}

}  // namespace incise
