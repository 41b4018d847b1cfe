#include "app/views.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/cli.h"
#include "app/image_output.h"
#include "app/text/glyph_raster.h"

namespace incise::app {

std::vector<ViewAngles> parseViews(const std::string& flag, const std::string& text) {
  std::vector<ViewAngles> views;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ';')) {
    std::vector<double> v;
    try {
      v = parseNumbers(flag, item);
    } catch (const UsageError&) {
      v.clear();
    }
    if (v.size() != 2 || v[1] < -90 || v[1] > 90)
      throw UsageError(flag + ": expected AZ,EL;AZ,EL... (degrees, elevation in [-90, 90]), got '" + text + "'");
    views.push_back({v[0], v[1]});
  }
  if (views.empty()) throw UsageError(flag + ": expected AZ,EL;AZ,EL..., got '" + text + "'");
  return views;
}

std::vector<ViewAngles> turntable(int n, double startAzimuthDeg, double elevationDeg) {
  std::vector<ViewAngles> v;
  for (int i = 0; i < n; ++i) v.push_back({startAzimuthDeg + 360.0 * i / n, elevationDeg});
  return v;
}

std::filesystem::path numberedPath(const std::filesystem::path& path, size_t index, size_t count) {
  const int digits = std::max(3, int(std::to_string(count > 0 ? count - 1 : 0).size()));
  std::string n = std::to_string(index);
  n.insert(0, size_t(std::max(0, digits - int(n.size()))), '0');
  std::filesystem::path p = path;
  p.replace_filename(path.stem().string() + "_" + n + path.extension().string());
  return p;
}

std::filesystem::path sheetPath(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  p.replace_filename(path.stem().string() + "_sheet" + path.extension().string());
  return p;
}

ImageRGBA contactSheet(const std::vector<ImageRGBA>& frames, const std::vector<std::string>& captions) {
  ImageRGBA sheet;
  if (frames.empty()) return sheet;
  const int n = int(frames.size());
  const int cols = int(std::ceil(std::sqrt(double(n))));
  const int rows = (n + cols - 1) / cols;
  const int shrink = std::max(1, int(std::ceil(double(cols * frames[0].width) / 4096.0)));
  const int w = frames[0].width / shrink, h = frames[0].height / shrink;
  const GlyphRasterizer text(std::clamp(h / 12, 10, 18));
  const int gap = 8, captionH = text.lineHeight() + 4;
  sheet.width = cols * w + (cols + 1) * gap;
  sheet.height = rows * (h + captionH) + (rows + 1) * gap;
  sheet.rgba.assign(size_t(sheet.width) * sheet.height * 4, 1.0f);  // opaque white
  for (int i = 0; i < n; ++i) {
    const ImageRGBA tile = boxDownsample(frames[size_t(i)], shrink);
    const int x0 = gap + (i % cols) * (w + gap), y0 = gap + (i / cols) * (h + captionH + gap);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float* p = tile.at(x, y);
        float* q = sheet.at(x0 + x, y0 + y);
        for (int c = 0; c < 3; ++c) q[c] = p[c] * p[3] + q[c] * (1.0f - p[3]);  // straight alpha over white
      }
    if (size_t(i) < captions.size())
      text.draw(sheet, x0, y0 + h + 2 + text.ascent(), captions[size_t(i)], glm::vec3(0.1f));
  }
  return sheet;
}

}  // namespace incise::app
