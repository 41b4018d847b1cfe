#pragma once
// Text for the overlay: glyphs rasterized by FreeType from a TrueType font (DejaVu Sans
// from Debian's fonts-dejavu-core by default) into one 8-bit coverage atlas. GL-free:
// the overlay uploads `pixels` as a texture.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace incise::viewer {

struct Glyph {
  int x = 0, y = 0, w = 0, h = 0;  // atlas rectangle
  int bearingX = 0, bearingY = 0;  // pen to the bitmap's left / top (pixels, y up)
  double advance = 0.0;            // pen advance (pixels)
};

class GlyphAtlas {
 public:
  // Rasterizes code points 32..126 and a few symbols (degree, times, ellipsis, arrows) at
  // `pixelHeight`. Throws std::runtime_error naming the font file when FreeType fails.
  GlyphAtlas(const std::filesystem::path& font, int pixelHeight);

  // The font used when none is given: $INCISE_FONT, else DejaVu Sans; throws naming the
  // paths tried and the Debian package when none exists.
  static std::filesystem::path defaultFont();

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<uint8_t>& pixels() const { return pixels_; }  // row 0 at the top
  int lineHeight() const { return lineHeight_; }
  int ascender() const { return ascender_; }
  // The glyph of a code point; the '?' glyph for one not in the atlas.
  const Glyph& glyph(char32_t c) const;
  // Advance width of a UTF-8 string.
  double measure(const std::string& utf8) const;

 private:
  int width_ = 512, height_ = 256, lineHeight_ = 0, ascender_ = 0;
  std::vector<uint8_t> pixels_;
  std::map<char32_t, Glyph> glyphs_;
};

// UTF-8 to code points (invalid bytes become U+FFFD).
std::u32string decodeUtf8(const std::string& s);

}  // namespace incise::viewer
