#pragma once
// The raw NIfTI-1/-2 header and its extensions, read with zlib before any voxel is
// decoded: it lets the loader refuse absurd sizes before allocating and gives access
// to the header extensions (label tables) that VTK's reader does not expose.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace incise {

struct NiftiExtension {
  int32_t code = 0;
  std::string data;
};

struct NiftiHeader {
  int version = 1;  // 1 or 2
  bool byteSwapped = false;
  std::array<int64_t, 8> dim{};  // dim[0] = number of dimensions
  std::array<double, 8> pixdim{};
  int datatype = 0, bitpix = 0;
  int64_t voxOffset = 0;
  double sclSlope = 0.0, sclInter = 0.0;
  int qformCode = 0, sformCode = 0, intentCode = 0;
  std::string description, intentName;  // descrip, intent_name (NUL-terminated text, trimmed)
  std::vector<NiftiExtension> extensions;

  uint64_t voxelBytes() const;  // product of dims 1..dim[0] times bitpix/8 (saturating)
};

// Throws InputError for a missing or truncated file, a wrong magic or impossible sizes.
NiftiHeader readNiftiHeader(const std::string& path);

// Bytes of decoded data a NIfTI file can hold: the file size (.nii) or gzip's ISIZE
// field (.nii.gz, exact below 4 GiB). 0 when unknown.
uint64_t niftiPayloadBytes(const std::string& path);

}  // namespace incise
