#pragma once
// Helpers for the io tests: a scratch folder per test and hand-made files (NIfTI headers
// written byte by byte, so the tests do not trust the code they check).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace incise::test {

// A fresh folder under the build tree, named after the running test.
std::filesystem::path scratchDir();

void writeBytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);
void writeText(const std::filesystem::path& path, const std::string& text);
std::vector<uint8_t> readBytes(const std::filesystem::path& path);
void writeGzip(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);
std::vector<uint8_t> gzipBytes(const std::vector<uint8_t>& bytes);

// A NIfTI-1 single file (.nii) described field by field.
struct RawNifti {
  std::array<int16_t, 3> dims{2, 2, 2};
  int16_t datatype = 4, bitpix = 16;  // int16
  std::array<float, 3> pixdim{1, 1, 1};
  float qfac = 1.0f;
  int16_t qformCode = 0, sformCode = 0, intentCode = 0;
  std::array<float, 3> quatern{0, 0, 0}, qoffset{0, 0, 0};
  std::array<std::array<float, 4>, 3> srow{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};
  float sclSlope = 0.0f, sclInter = 0.0f;
  std::string extension;  // ecode 0 payload (e.g. CaretExtension XML), empty for none
  std::vector<uint8_t> data;

  template <typename T>
  void setData(const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(v.data());
    data.assign(p, p + v.size() * sizeof(T));
  }
  std::vector<uint8_t> bytes() const;
};

// NIfTI-2 equivalent of RawNifti (sform only, float32 data).
std::vector<uint8_t> rawNifti2Float(std::array<int64_t, 3> dims, std::array<std::array<double, 4>, 3> srow,
                                    const std::vector<float>& data);

}  // namespace incise::test
