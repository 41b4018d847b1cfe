#include "app/legend.h"

#include <algorithm>
#include <set>

#include "app/text/glyph_raster.h"

namespace incise::app {

namespace {
glm::dvec3 tableColour(const LabelMap& lm, int label) {
  auto it = lm.table.find(label);
  if (it == lm.table.end()) return glm::dvec3(0.8);
  return glm::dvec3(it->second.rgb[0], it->second.rgb[1], it->second.rgb[2]) / 255.0;
}
}  // namespace

std::vector<LegendEntry> legendEntries(const Scene& scene, const VolumeData& data) {
  std::vector<LegendEntry> out;
  if (!data.labels) return out;
  const LabelMap& lm = *data.labels;
  if (!scene.segments.empty()) {
    for (const auto& st : scene.segments) {
      LegendEntry e{st.label, lm.nameOf(st.label), st.colour.value_or(tableColour(lm, st.label))};
      if (st.visibility != SegmentVisibility::Shown) e.name += std::string(" (") + enumName(st.visibility) + ")";
      out.push_back(e);
    }
    return out;
  }
  std::set<int> present(lm.labels.begin(), lm.labels.end());
  for (int l : present)
    if (l != 0) out.push_back({l, lm.nameOf(l), tableColour(lm, l)});
  return out;
}

ImageRGBA legendImage(const std::vector<LegendEntry>& entries, int pixelHeight) {
  const GlyphRasterizer text(pixelHeight);
  const int pad = pixelHeight / 2, swatch = text.lineHeight(), rowH = swatch + pad / 2;
  std::vector<std::string> lines;
  int textW = text.textWidth("no segments");
  for (const auto& e : entries) {
    lines.push_back(std::to_string(e.label) + "  " + e.name);
    textW = std::max(textW, text.textWidth(lines.back()));
  }
  ImageRGBA img;
  img.width = pad + swatch + pad + textW + pad;
  img.height = pad * 2 + std::max<int>(1, int(entries.size())) * rowH;
  img.rgba.assign(size_t(img.width) * img.height * 4, 1.0f);
  if (entries.empty()) text.draw(img, pad, pad + text.ascent(), "no segments", glm::vec3(0.1f));
  for (size_t i = 0; i < entries.size(); ++i) {
    const int y0 = pad + int(i) * rowH;
    for (int y = 0; y < swatch; ++y)
      for (int x = 0; x < swatch; ++x) {
        float* p = img.at(pad + x, y0 + y);
        const bool border = x == 0 || y == 0 || x == swatch - 1 || y == swatch - 1;
        for (int c = 0; c < 3; ++c) p[c] = border ? 0.2f : float(entries[i].colour[c]);
      }
    text.draw(img, pad + swatch + pad, y0 + text.ascent() + (swatch - text.lineHeight()) / 2, lines[i],
              glm::vec3(0.1f));
  }
  return img;
}

}  // namespace incise::app
