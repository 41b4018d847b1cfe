#include "io/image_write.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include "io/error.h"

namespace incise {

void writeFileAtomically(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  std::filesystem::path tmp = path;
  tmp += ".tmp" + std::to_string(std::random_device{}());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path.string(), "output", "cannot open for writing");
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp);
      throw InputError(path.string(), "output", "write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw InputError(path.string(), "output", "cannot move into place: " + ec.message());
  }
}

namespace {
void pngWriteToVector(png_structp png, png_bytep data, png_size_t len) {
  auto* v = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  v->insert(v->end(), data, data + len);
}
uint8_t toByte(float v) {
  if (!(v >= 0.0f)) v = 0.0f;  // NaN -> 0
  return uint8_t(std::lround(std::min(v, 1.0f) * 255.0f));
}
}  // namespace

void writePng(const std::filesystem::path& path, const ImageRGBA& image) {
  std::vector<uint8_t> bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path.string(), "png", "encoding failed");
  }
  png_set_write_fn(png, &bytes, pngWriteToVector, nullptr);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<uint8_t> row(size_t(image.width) * 4);
  for (int y = 0; y < image.height; ++y) {
    const float* src = image.at(0, y);
    for (size_t i = 0; i < row.size(); ++i) row[i] = toByte(src[i]);
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  writeFileAtomically(path, bytes);
}

void writePfm(const std::filesystem::path& path, const ImageRGBA& image) {
  std::string header = "PF\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n-1.0\n";
  std::vector<uint8_t> bytes(header.begin(), header.end());
  // PFM rows run bottom to top.
  for (int y = image.height - 1; y >= 0; --y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) {
        float v = image.at(x, y)[c];
        uint8_t b[4];
        std::memcpy(b, &v, 4);
        bytes.insert(bytes.end(), b, b + 4);
      }
  writeFileAtomically(path, bytes);
}

ImageRGBA readPng(const std::filesystem::path& path) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw InputError(path.string(), "png", std::string("cannot read: ") + img.message);
  img.format = PNG_FORMAT_RGBA;
  std::vector<uint8_t> buf(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr))
    throw InputError(path.string(), "png", std::string("cannot decode: ") + img.message);
  ImageRGBA out;
  out.width = int(img.width);
  out.height = int(img.height);
  out.rgba.resize(buf.size());
  for (size_t i = 0; i < buf.size(); ++i) out.rgba[i] = float(buf[i]) / 255.0f;
  return out;
}

}  // namespace incise
