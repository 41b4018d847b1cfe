#pragma once
// Text on images (legends, contact-sheet captions; the viewer's overlays can use it
// too): FreeType rasterizes a TrueType font (DejaVu Sans from Debian's fonts-dejavu-core
// by default) into anti-aliased coverage, blended into an ImageRGBA. UTF-8 input.
#include <filesystem>
#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "io/image_write.h"

namespace incise {

class GlyphRasterizer {
 public:
  // The default font: $INCISE_FONT if set, else DejaVu Sans.
  static std::filesystem::path defaultFontPath();
  // Throws InputError naming the font file when it cannot be loaded.
  explicit GlyphRasterizer(int pixelHeight, const std::filesystem::path& font = defaultFontPath());
  ~GlyphRasterizer();
  GlyphRasterizer(const GlyphRasterizer&) = delete;
  GlyphRasterizer& operator=(const GlyphRasterizer&) = delete;

  int ascent() const;      // pixels above the baseline
  int lineHeight() const;  // baseline to baseline
  int textWidth(const std::string& utf8) const;
  // Draws `utf8` with its baseline at row `baseline`, starting at column `x`; colour is
  // blended over the image by the glyph coverage (alpha raised to cover the text).
  void draw(ImageRGBA& image, int x, int baseline, const std::string& utf8, const glm::vec3& colour) const;

 private:
  struct Face;
  std::unique_ptr<Face> face_;
};

}  // namespace incise
