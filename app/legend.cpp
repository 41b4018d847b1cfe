#include "app/legend.h"

#include <algorithm>
#include <set>

#include "app/scene_data.h"
#include "app/text/glyph_raster.h"
#include "render/common/feature_key.h"

namespace incise::app {

namespace {
glm::dvec3 tableColour(const LabelMap& lm, int label) {
  auto it = lm.table.find(label);
  if (it == lm.table.end()) return glm::dvec3(0.8);
  return glm::dvec3(it->second.rgb[0], it->second.rgb[1], it->second.rgb[2]) / 255.0;
}
}  // namespace

namespace {
std::set<int> presentLabels(const LabelMap& lm) {
  std::set<int> present(lm.labels.begin(), lm.labels.end());
  present.erase(0);
  return present;
}

// " (cut away)" / " (clipped away)" for a label that a clip of segments alone removes (a
// union of segment clip objects: --cut-labels, --probe-labels); "" otherwise.
std::string clippedNote(const ClipSettings& clip, int label) {
  if (!clip.enabled() || clip.objects.empty() || clip.combine != ClipCombine::Union) return "";
  bool listed = false;
  for (const auto& o : clip.objects) {
    if (o.labels.empty()) return "";  // a shape or mesh: which part of a segment stays is geometry
    listed = listed || std::find(o.labels.begin(), o.labels.end(), label) != o.labels.end();
  }
  if (clip.mode == ClipMode::Cut) return listed ? " (cut away)" : "";
  return listed ? "" : " (clipped away)";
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
      e.name += clippedNote(scene.clip, st.label);
      out.push_back(e);
    }
    return out;
  }
  for (int l : presentLabels(lm)) out.push_back({l, lm.nameOf(l) + clippedNote(scene.clip, l), tableColour(lm, l)});
  return out;
}

void styleSegmentsForLegend(Scene& scene, const VolumeData& data, std::vector<std::string>& notes) {
  if (!data.labels || !scene.segments.empty()) return;
  std::vector<int> kept;  // present and not removed by a clip of segments
  const std::set<int> present = presentLabels(*data.labels);
  for (int l : present)
    if (clippedNote(scene.clip, l).empty()) kept.push_back(l);
  if (kept.empty()) return;
  const std::string removed = kept.size() < present.size() ? " (" + std::to_string(present.size() - kept.size()) +
                                                                 " more are clipped away and not listed)"
                                                           : std::string();
  if (int(kept.size()) > kMaxSegmentStyles) {
    notes.push_back("--legend: " + std::to_string(kept.size()) + " segments, more than the " +
                    std::to_string(kMaxSegmentStyles) +
                    " a renderer styles: the image keeps the transfer function's colours; the legend shows the label "
                    "table's (style the segments to draw in them: scene segments, or fewer with --probe-labels)");
    return;
  }
  for (int l : kept) scene.segments.push_back(SegmentStyle{l});
  colourSegmentsFromTable(scene, data, notes);
  notes.push_back("--legend: no segment was styled, so the " + std::to_string(kept.size()) +
                  " segments drawn are in their label-table colours, the colours the legend shows" + removed);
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
