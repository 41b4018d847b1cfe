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
}  // namespace

void writePng(const std::filesystem::path& path, const ImageRGBA& image) { writePng(path, image, PngFormat{}); }

void writePng(const std::filesystem::path& path, const ImageRGBA& image, const PngFormat& format) {
  if (format.bitDepth != 8 && format.bitDepth != 16)
    throw InputError(path.string(), "png", "bit depth must be 8 or 16, got " + std::to_string(format.bitDepth));
  std::vector<uint8_t> bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path.string(), "png", "encoding failed");
  }
  png_set_write_fn(png, &bytes, pngWriteToVector, nullptr);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), format.bitDepth, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const int bytesPerSample = format.bitDepth / 8;
  const float maxValue = format.bitDepth == 16 ? 65535.0f : 255.0f;
  std::vector<uint8_t> row(size_t(image.width) * 4 * bytesPerSample);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      float px[4];
      std::memcpy(px, image.at(x, y), sizeof px);
      if (format.premultiplied) {
        const float a = std::clamp(std::isfinite(px[3]) ? px[3] : 0.0f, 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c) px[c] = a > 0.0f ? px[c] / a : 0.0f;
      }
      for (int c = 0; c < 4; ++c) {
        float v = px[c];
        if (!(v >= 0.0f)) v = 0.0f;  // NaN -> 0
        const auto q = uint32_t(std::lround(std::min(v, 1.0f) * maxValue));
        uint8_t* dst = &row[(size_t(x) * 4 + c) * bytesPerSample];
        if (bytesPerSample == 2) {
          dst[0] = uint8_t(q >> 8);  // PNG is big endian
          dst[1] = uint8_t(q & 0xff);
        } else {
          dst[0] = uint8_t(q);
        }
      }
    }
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

namespace {
struct PngReadState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  FILE* file = nullptr;
  ~PngReadState() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (file) std::fclose(file);
  }
};
void pngError(png_structp png, png_const_charp message) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = message;
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}
}  // namespace

ImageRGBA readPng(const std::filesystem::path& path, int* bitDepth) {
  PngReadState st;
  std::string error;
  st.file = std::fopen(path.c_str(), "rb");
  if (!st.file) throw InputError(path.string(), "png", "cannot read: cannot open the file");
  st.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, pngError, pngWarning);
  st.info = png_create_info_struct(st.png);
  ImageRGBA out;
  std::vector<uint8_t> rows;
  std::vector<png_bytep> pointers;  // declared before setjmp: nothing with a destructor is skipped by a longjmp
  if (setjmp(png_jmpbuf(st.png))) throw InputError(path.string(), "png", "cannot decode: " + error);
  png_init_io(st.png, st.file);
  png_read_info(st.png, st.info);
  const int depth = png_get_bit_depth(st.png, st.info);
  const int type = png_get_color_type(st.png, st.info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(st.png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(st.png);
  if (png_get_valid(st.png, st.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(st.png);
  if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(st.png);
  const bool wide = depth == 16;
  if (!(type & PNG_COLOR_MASK_ALPHA) && !png_get_valid(st.png, st.info, PNG_INFO_tRNS))
    png_set_add_alpha(st.png, wide ? 0xffff : 0xff, PNG_FILLER_AFTER);
  png_read_update_info(st.png, st.info);
  out.width = int(png_get_image_width(st.png, st.info));
  out.height = int(png_get_image_height(st.png, st.info));
  const size_t rowBytes = png_get_rowbytes(st.png, st.info);
  if (rowBytes != size_t(out.width) * 4 * (wide ? 2 : 1)) throw InputError(path.string(), "png", "unexpected layout");
  rows.resize(rowBytes * size_t(out.height));
  pointers.resize(size_t(out.height));
  for (int y = 0; y < out.height; ++y) pointers[size_t(y)] = rows.data() + rowBytes * size_t(y);
  png_read_image(st.png, pointers.data());
  png_read_end(st.png, nullptr);
  out.rgba.resize(size_t(out.width) * out.height * 4);
  for (size_t i = 0; i < out.rgba.size(); ++i)
    out.rgba[i] = wide ? float((rows[2 * i] << 8) | rows[2 * i + 1]) / 65535.0f : float(rows[i]) / 255.0f;
  if (bitDepth) *bitDepth = wide ? 16 : 8;
  return out;
}

}  // namespace incise
