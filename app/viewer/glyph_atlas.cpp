#include "app/viewer/glyph_atlas.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace incise::viewer {

std::u32string decodeUtf8(const std::string& s) {
  std::u32string out;
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (n < 0) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = n == 0 ? c : char32_t(c & (0x3F >> n));
    bool ok = true;
    for (int k = 1; k <= n; ++k) {
      if (i + size_t(k) >= s.size() || (static_cast<unsigned char>(s[i + k]) >> 6) != 2) {
        ok = false;
        break;
      }
      cp = (cp << 6) | char32_t(static_cast<unsigned char>(s[i + k]) & 0x3F);
    }
    out.push_back(ok ? cp : char32_t(0xFFFD));
    i += ok ? size_t(n) + 1 : 1;
  }
  return out;
}

std::filesystem::path GlyphAtlas::defaultFont() {
  std::vector<std::filesystem::path> tried;
  if (const char* env = std::getenv("INCISE_FONT"); env && *env) {
    if (std::filesystem::exists(env)) return env;
    tried.emplace_back(env);
  }
  for (const char* p : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf",
                        "/usr/share/fonts/dejavu/DejaVuSans.ttf"}) {
    if (std::filesystem::exists(p)) return p;
    tried.emplace_back(p);
  }
  std::string list;
  for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t.string();
  throw std::runtime_error("no overlay font: tried " + list + " (install fonts-dejavu-core or set INCISE_FONT)");
}

GlyphAtlas::GlyphAtlas(const std::filesystem::path& font, int pixelHeight) {
  FT_Library lib = nullptr;
  if (FT_Init_FreeType(&lib)) throw std::runtime_error("FreeType: cannot initialise");
  FT_Face face = nullptr;
  if (FT_New_Face(lib, font.c_str(), 0, &face)) {
    FT_Done_FreeType(lib);
    throw std::runtime_error(font.string() + ": FreeType cannot open this font");
  }
  FT_Set_Pixel_Sizes(face, 0, FT_UInt(pixelHeight));
  lineHeight_ = int(face->size->metrics.height >> 6);
  ascender_ = int(face->size->metrics.ascender >> 6);
  std::vector<char32_t> codes;
  for (char32_t c = 32; c < 127; ++c) codes.push_back(c);
  for (char32_t c : {U'\u00B0', U'\u00D7', U'\u00B1', U'\u2026', U'\u2190', U'\u2192', U'\u2191', U'\u2193', U'\u25CF',
                     U'\u25CB', U'\u2013', U'\u00B7', U'\uFFFD'})
    codes.push_back(c);
  pixels_.assign(size_t(width_) * height_, 0);
  int penX = 1, penY = 1, rowH = 0;
  for (char32_t c : codes) {
    if (FT_Load_Char(face, FT_ULong(c), FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot g = face->glyph;
    const int w = int(g->bitmap.width), h = int(g->bitmap.rows);
    if (penX + w + 1 > width_) {
      penX = 1;
      penY += rowH + 1;
      rowH = 0;
    }
    if (penY + h + 1 > height_) break;  // atlas full: the rest fall back to '?'
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        pixels_[size_t(penY + y) * width_ + penX + x] = g->bitmap.buffer[y * g->bitmap.pitch + x];
    Glyph gl;
    gl.x = penX;
    gl.y = penY;
    gl.w = w;
    gl.h = h;
    gl.bearingX = g->bitmap_left;
    gl.bearingY = g->bitmap_top;
    gl.advance = double(g->advance.x) / 64.0;
    glyphs_[c] = gl;
    penX += w + 1;
    rowH = std::max(rowH, h);
  }
  FT_Done_Face(face);
  FT_Done_FreeType(lib);
  if (!glyphs_.count(U'?')) throw std::runtime_error(font.string() + ": the font has no '?' glyph");
}

const Glyph& GlyphAtlas::glyph(char32_t c) const {
  auto it = glyphs_.find(c);
  return it != glyphs_.end() ? it->second : glyphs_.at(U'?');
}

double GlyphAtlas::measure(const std::string& utf8) const {
  double w = 0.0;
  for (char32_t c : decodeUtf8(utf8)) w += glyph(c).advance;
  return w;
}

}  // namespace incise::viewer
