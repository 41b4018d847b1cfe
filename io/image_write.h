#pragma once
// Image output. Writes go to a temporary file in the same folder and are renamed
// into place only when complete, so a failed write never leaves a partial image.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace incise {

// Premultiplied-free straight RGBA in [0,1], row 0 at the top.
struct ImageRGBA {
  int width = 0, height = 0;
  std::vector<float> rgba;  // width*height*4
  float* at(int x, int y) { return &rgba[(size_t(y) * width + x) * 4]; }
  const float* at(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

void writePng(const std::filesystem::path& path, const ImageRGBA& image);
// PNG output for illustrations: 8 or 16 bits per channel, RGBA. PNG stores straight
// (un-premultiplied) alpha; with `premultiplied` the image's colours are premultiplied
// by its alpha (what compositing renderers produce) and are divided by it on the way out
// (colour 0 where alpha is 0).
struct PngFormat {
  int bitDepth = 8;  // 8 or 16
  bool premultiplied = false;
};
void writePng(const std::filesystem::path& path, const ImageRGBA& image, const PngFormat& format);
// Portable float map (PFM, RGB, little endian) for float output.
void writePfm(const std::filesystem::path& path, const ImageRGBA& image);
// Reads 8- and 16-bit PNGs (grey, RGB, RGBA, palette) into [0,1] straight RGBA; `bitDepth`
// receives the file's bits per channel.
ImageRGBA readPng(const std::filesystem::path& path, int* bitDepth = nullptr);

// Writes `bytes` atomically (temp file + rename). Throws InputError on failure.
void writeFileAtomically(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);

}  // namespace incise
