#include "io/nifti_header.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "io/error.h"

namespace incise {
namespace {

class GzFile {
 public:
  explicit GzFile(const std::string& path) : f_(gzopen(path.c_str(), "rb")) {}
  ~GzFile() {
    if (f_) gzclose(f_);
  }
  GzFile(const GzFile&) = delete;
  GzFile& operator=(const GzFile&) = delete;
  bool ok() const { return f_ != nullptr; }
  // Reads exactly n bytes or returns false (truncated or corrupt stream).
  bool read(void* dst, size_t n) { return gzread(f_, dst, unsigned(n)) == int(n); }
  bool skip(int64_t n) { return gzseek(f_, z_off_t(n), SEEK_CUR) >= 0; }

 private:
  gzFile f_;
};

template <typename T>
T get(const uint8_t* p, size_t offset, bool swap) {
  T v;
  uint8_t b[sizeof(T)];
  std::memcpy(b, p + offset, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  std::memcpy(&v, b, sizeof(T));
  return v;
}

}  // namespace

uint64_t NiftiHeader::voxelBytes() const {
  const int n = int(std::clamp<int64_t>(dim[0], 1, 7));
  uint64_t total = uint64_t(std::max(bitpix, 8) / 8);
  for (int a = 1; a <= n; ++a) {
    const uint64_t d = uint64_t(std::max<int64_t>(dim[size_t(a)], 1));
    if (total > std::numeric_limits<uint64_t>::max() / d) return std::numeric_limits<uint64_t>::max();
    total *= d;
  }
  return total;
}

namespace {

// A fixed-size text field: up to the first NUL, printable characters only, trimmed.
std::string text(const uint8_t* p, size_t n) {
  std::string s;
  for (size_t i = 0; i < n && p[i] != 0; ++i) s += (p[i] >= 32 && p[i] < 127) ? char(p[i]) : '?';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

}  // namespace

NiftiHeader readNiftiHeader(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "file", "does not exist");
  GzFile f(path);
  if (!f.ok()) throw InputError(path, "file", "cannot open");
  uint8_t h[540] = {};
  if (!f.read(h, 348)) throw InputError(path, "header", "truncated: shorter than a NIfTI header (348 bytes)");
  NiftiHeader hdr;
  int32_t size = get<int32_t>(h, 0, false);
  if (size != 348 && size != 540) {
    hdr.byteSwapped = true;
    size = get<int32_t>(h, 0, true);
  }
  if (size != 348 && size != 540)
    throw InputError(path, "sizeof_hdr",
                     "not a NIfTI file (expected 348 or 540, got " + std::to_string(get<int32_t>(h, 0, false)) + ")");
  const bool sw = hdr.byteSwapped;
  if (size == 348) {
    if (std::memcmp(h + 344, "n+1", 4) != 0 && std::memcmp(h + 344, "ni1", 4) != 0)
      throw InputError(path, "magic", "expected 'n+1' or 'ni1' (NIfTI-1)");
    hdr.version = 1;
    for (size_t a = 0; a < 8; ++a) {
      hdr.dim[a] = get<int16_t>(h, 40 + 2 * a, sw);
      hdr.pixdim[a] = get<float>(h, 76 + 4 * a, sw);
    }
    hdr.intentCode = get<int16_t>(h, 68, sw);
    hdr.datatype = get<int16_t>(h, 70, sw);
    hdr.bitpix = get<int16_t>(h, 72, sw);
    hdr.voxOffset = int64_t(get<float>(h, 108, sw));
    hdr.sclSlope = get<float>(h, 112, sw);
    hdr.sclInter = get<float>(h, 116, sw);
    hdr.qformCode = get<int16_t>(h, 252, sw);
    hdr.sformCode = get<int16_t>(h, 254, sw);
    hdr.description = text(h + 148, 80);
    hdr.intentName = text(h + 328, 16);
  } else {
    if (!f.read(h + 348, 540 - 348)) throw InputError(path, "header", "truncated NIfTI-2 header");
    if (std::memcmp(h + 4, "n+2", 4) != 0 && std::memcmp(h + 4, "ni2", 4) != 0)
      throw InputError(path, "magic", "expected 'n+2' (NIfTI-2)");
    hdr.version = 2;
    hdr.datatype = get<int16_t>(h, 12, sw);
    hdr.bitpix = get<int16_t>(h, 14, sw);
    for (size_t a = 0; a < 8; ++a) {
      hdr.dim[a] = get<int64_t>(h, 16 + 8 * a, sw);
      hdr.pixdim[a] = get<double>(h, 104 + 8 * a, sw);
    }
    hdr.voxOffset = get<int64_t>(h, 168, sw);
    hdr.sclSlope = get<double>(h, 176, sw);
    hdr.sclInter = get<double>(h, 184, sw);
    hdr.qformCode = get<int32_t>(h, 344, sw);
    hdr.sformCode = get<int32_t>(h, 348, sw);
    hdr.intentCode = get<int32_t>(h, 504, sw);
    hdr.description = text(h + 240, 80);
    hdr.intentName = text(h + 508, 16);
  }
  if (hdr.dim[0] < 1 || hdr.dim[0] > 7)
    throw InputError(path, "dim[0]", "expected 1..7 dimensions, got " + std::to_string(hdr.dim[0]));
  for (int64_t a = 1; a <= hdr.dim[0]; ++a)
    if (hdr.dim[size_t(a)] < 1)
      throw InputError(path, "dim[" + std::to_string(a) + "]",
                       "expected a positive size, got " + std::to_string(hdr.dim[size_t(a)]));
  if (hdr.bitpix <= 0 || hdr.bitpix % 8 != 0)
    throw InputError(path, "bitpix", "expected a positive multiple of 8, got " + std::to_string(hdr.bitpix));

  // Extensions: a 4-byte extender, then (esize, ecode, data) blocks up to vox_offset.
  const int64_t headerSize = size;
  uint8_t extender[4] = {};
  if (hdr.voxOffset >= headerSize + 4 && f.read(extender, 4) && extender[0] != 0) {
    int64_t at = headerSize + 4;
    while (at + 8 <= hdr.voxOffset) {
      uint8_t e[8];
      if (!f.read(e, 8)) throw InputError(path, "extension", "truncated header extension");
      const int32_t esize = get<int32_t>(e, 0, sw);
      if (esize < 8 || at + esize > hdr.voxOffset) break;  // malformed: ignore the rest
      NiftiExtension ext;
      ext.code = get<int32_t>(e, 4, sw);
      ext.data.resize(size_t(esize - 8));
      if (!ext.data.empty() && !f.read(ext.data.data(), ext.data.size()))
        throw InputError(path, "extension", "truncated header extension");
      while (!ext.data.empty() && ext.data.back() == '\0') ext.data.pop_back();
      hdr.extensions.push_back(std::move(ext));
      at += esize;
    }
  }
  return hdr;
}

uint64_t niftiPayloadBytes(const std::string& path) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return 0;
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  if (!gz) return size;
  std::ifstream in(path, std::ios::binary);
  uint8_t magic[2] = {};
  in.read(reinterpret_cast<char*>(magic), 2);
  if (magic[0] != 0x1f || magic[1] != 0x8b) return size;  // gzopen reads it as plain data
  if (size < 18) return 0;
  in.seekg(std::streamoff(size - 4));
  uint8_t b[4] = {};
  in.read(reinterpret_cast<char*>(b), 4);
  return uint64_t(b[0]) | uint64_t(b[1]) << 8 | uint64_t(b[2]) << 16 | uint64_t(b[3]) << 24;
}

}  // namespace incise
