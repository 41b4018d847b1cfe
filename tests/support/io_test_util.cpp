#include "tests/support/io_test_util.h"

#include <zlib.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace incise::test {

std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "io";
  for (char& c : name)
    if (c == '/') c = '_';
  const auto dir = std::filesystem::path(INCISE_TEST_OUTPUT) / "io-scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void writeBytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  writeBytes(path, std::vector<uint8_t>(text.begin(), text.end()));
}

std::vector<uint8_t> readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

std::vector<uint8_t> gzipBytes(const std::vector<uint8_t>& bytes) {
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::vector<uint8_t> out(deflateBound(&z, uLong(bytes.size())) + 64);
  z.next_in = const_cast<Bytef*>(bytes.data());
  z.avail_in = uInt(bytes.size());
  z.next_out = out.data();
  z.avail_out = uInt(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

void writeGzip(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  writeBytes(path, gzipBytes(bytes));
}

namespace {
template <typename T>
void put(std::vector<uint8_t>& b, size_t offset, T v) {
  std::memcpy(b.data() + offset, &v, sizeof(T));
}
}  // namespace

std::vector<uint8_t> RawNifti::bytes() const {
  size_t extSize = 0;
  if (!extension.empty()) extSize = (8 + extension.size() + 1 + 15) / 16 * 16;
  const size_t voxOffset = 352 + extSize;
  std::vector<uint8_t> b(voxOffset, 0);
  put<int32_t>(b, 0, 348);
  put<int16_t>(b, 40, 3);
  for (size_t a = 0; a < 3; ++a) put<int16_t>(b, 42 + 2 * a, dims[a]);
  for (size_t a = 3; a < 7; ++a) put<int16_t>(b, 42 + 2 * a, 1);
  put<int16_t>(b, 68, intentCode);
  put<int16_t>(b, 70, datatype);
  put<int16_t>(b, 72, bitpix);
  put<float>(b, 76, qfac);
  for (size_t a = 0; a < 3; ++a) put<float>(b, 80 + 4 * a, pixdim[a]);
  put<float>(b, 108, float(voxOffset));
  put<float>(b, 112, sclSlope);
  put<float>(b, 116, sclInter);
  b[123] = 2;  // xyzt_units: mm
  put<int16_t>(b, 252, qformCode);
  put<int16_t>(b, 254, sformCode);
  for (size_t a = 0; a < 3; ++a) {
    put<float>(b, 256 + 4 * a, quatern[a]);
    put<float>(b, 268 + 4 * a, qoffset[a]);
  }
  for (size_t r = 0; r < 3; ++r)
    for (size_t c = 0; c < 4; ++c) put<float>(b, 280 + 16 * r + 4 * c, srow[r][c]);
  std::memcpy(b.data() + 344, "n+1\0", 4);
  if (!extension.empty()) {
    b[348] = 1;
    put<int32_t>(b, 352, int32_t(extSize));
    put<int32_t>(b, 356, 0);
    std::memcpy(b.data() + 360, extension.data(), extension.size());
  }
  b.insert(b.end(), data.begin(), data.end());
  return b;
}

std::vector<uint8_t> rawNifti2Float(std::array<int64_t, 3> dims, std::array<std::array<double, 4>, 3> srow,
                                    const std::vector<float>& data) {
  std::vector<uint8_t> b(544 + data.size() * 4, 0);
  put<int32_t>(b, 0, 540);
  std::memcpy(b.data() + 4, "n+2\0\r\n\032\n", 8);
  put<int16_t>(b, 12, 16);  // float32
  put<int16_t>(b, 14, 32);
  put<int64_t>(b, 16, 3);
  for (size_t a = 0; a < 3; ++a) put<int64_t>(b, 24 + 8 * a, dims[a]);
  for (size_t a = 3; a < 7; ++a) put<int64_t>(b, 24 + 8 * a, 1);
  put<double>(b, 104, 1.0);
  for (size_t a = 0; a < 3; ++a)
    put<double>(b, 112 + 8 * a, std::sqrt(srow[0][a] * srow[0][a] + srow[1][a] * srow[1][a] + srow[2][a] * srow[2][a]));
  put<int64_t>(b, 168, 544);
  put<int32_t>(b, 348, 2);  // sform_code
  for (size_t r = 0; r < 3; ++r)
    for (size_t c = 0; c < 4; ++c) put<double>(b, 400 + 32 * r + 8 * c, srow[r][c]);
  put<int32_t>(b, 500, 2);  // xyzt_units
  if (!data.empty()) std::memcpy(b.data() + 544, data.data(), data.size() * 4);
  return b;
}

}  // namespace incise::test
