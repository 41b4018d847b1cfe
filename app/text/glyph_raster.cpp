#include "app/text/glyph_raster.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "io/error.h"

namespace incise {

struct GlyphRasterizer::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Face() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

namespace {

std::vector<char32_t> decodeUtf8(const std::string& s) {
  std::vector<char32_t> out;
  for (size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (n == 0 || i + size_t(n) > s.size()) {
      out.push_back(U'?');
      ++i;
      continue;
    }
    char32_t cp = n == 1 ? c : c & (0x7f >> n);
    for (int k = 1; k < n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + size_t(k)]) & 0x3f);
    out.push_back(cp);
    i += size_t(n);
  }
  return out;
}

}  // namespace

std::filesystem::path GlyphRasterizer::defaultFontPath() {
  if (const char* env = std::getenv("INCISE_FONT"); env && *env) return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

GlyphRasterizer::GlyphRasterizer(int pixelHeight, const std::filesystem::path& font) : face_(std::make_unique<Face>()) {
  if (FT_Init_FreeType(&face_->library)) throw InputError(font.string(), "font", "FreeType failed to start");
  if (FT_New_Face(face_->library, font.c_str(), 0, &face_->face))
    throw InputError(font.string(), "font",
                     "cannot load the font (install fonts-dejavu-core, or point INCISE_FONT at a .ttf file)");
  FT_Set_Pixel_Sizes(face_->face, 0, FT_UInt(std::max(pixelHeight, 4)));
}

GlyphRasterizer::~GlyphRasterizer() = default;

int GlyphRasterizer::ascent() const { return int(face_->face->size->metrics.ascender >> 6); }
int GlyphRasterizer::lineHeight() const { return int(face_->face->size->metrics.height >> 6); }

int GlyphRasterizer::textWidth(const std::string& utf8) const {
  long w = 0;
  for (char32_t cp : decodeUtf8(utf8))
    if (!FT_Load_Char(face_->face, cp, FT_LOAD_DEFAULT)) w += face_->face->glyph->advance.x;
  return int(w >> 6);
}

void GlyphRasterizer::draw(ImageRGBA& image, int x, int baseline, const std::string& utf8,
                           const glm::vec3& colour) const {
  long penX = long(x) << 6;
  for (char32_t cp : decodeUtf8(utf8)) {
    if (FT_Load_Char(face_->face, cp, FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot g = face_->face->glyph;
    const FT_Bitmap& bm = g->bitmap;
    const int left = int(penX >> 6) + g->bitmap_left, top = baseline - g->bitmap_top;
    for (unsigned row = 0; row < bm.rows; ++row)
      for (unsigned col = 0; col < bm.width; ++col) {
        const int px = left + int(col), py = top + int(row);
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
        const float a = float(bm.buffer[int(row) * bm.pitch + int(col)]) / 255.0f;
        if (a <= 0.0f) continue;
        float* p = image.at(px, py);
        for (int c = 0; c < 3; ++c) p[c] = p[c] * (1.0f - a) + colour[c] * a;
        p[3] = p[3] + (1.0f - p[3]) * a;
      }
    penX += g->advance.x;
  }
}

}  // namespace incise
