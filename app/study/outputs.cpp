// What `incise study` writes: the CSV, the Markdown table, the plots, the strip of the
// Pareto images with their difference heat maps, the recommendation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/study/study.h"
#include "render/scene.h"

namespace incise::study {

namespace {

constexpr double kHeatScale = 0.1;  // the heat map's white

std::string fmt(double v, const char* f = "%.4g") {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

std::string mdCell(std::string s) {
  for (auto& c : s)
    if (c == '|' || c == '\n') c = ' ';
  return s;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  writeFileAtomically(path, std::vector<uint8_t>(text.begin(), text.end()));
}

bool onFront(const StudyResult& r, size_t i) { return std::find(r.front.begin(), r.front.end(), i) != r.front.end(); }

std::string csv(const StudyResult& r) {
  std::ostringstream o;
  o << "index,label,status,renderer,technique,step_mm,tex_spacing_mm,peel_cap,shading,gradients,clip_surface,width,"
       "height,scene_look,scene_setting,pareto,frames,frame_ms_median,frame_ms_min,frame_ms_max,setup_ms,"
       "texture_mib_estimate,peel_layers,cap_hit_pixels,variant,impl_rmse,impl_max,impl_p99,impl_psnr_db,"
       "impl_over_1_255,impl_ssim,total_rmse,total_max,total_p99,total_psnr_db,total_over_1_255,total_ssim,note\n";
  for (size_t i = 0; i < r.rows.size(); ++i) {
    const Row& w = r.rows[i];
    const Setting& s = w.setting;
    o << i << "," << w.label << "," << (w.drawn ? "drawn" : "refused") << ","
      << (s.renderer == RendererChoice::Slice ? "slice" : "ray") << "," << clipTechniqueName(s.technique) << ","
      << fmt(s.stepMm) << "," << (s.sdfSpacingMm > 0 ? fmt(s.sdfSpacingMm) : "") << ","
      << (s.maxPeelLayers > 0 ? std::to_string(s.maxPeelLayers) : "") << "," << (s.shading ? "on" : "off") << ","
      << (s.shading ? (s.precomputedGradients ? "texture" : "fly") : "") << "," << enumName(s.clipSurface) << ","
      << s.width << "," << s.height << "," << (w.sceneLook ? 1 : 0) << "," << (w.sceneSetting ? 1 : 0) << ","
      << (onFront(r, i) ? 1 : 0) << ",";
    if (!w.drawn) {
      o << std::string(21, ',') << csvCell(w.refusal) << "\n";
      continue;
    }
    o << w.frames << "," << fmt(w.medianMs) << "," << fmt(w.minMs) << "," << fmt(w.maxMs) << "," << fmt(w.setupMs)
      << "," << fmt(w.textureMiB) << "," << w.peelLayers << "," << w.capHitPixels << "," << csvCell(w.variant) << ",";
    if (w.implementation) {
      const ErrorMetrics& m = *w.implementation;
      o << fmt(m.rmse, "%.6g") << "," << fmt(m.maxError) << "," << fmt(m.p99) << "," << fmt(m.psnrDb) << ","
        << fmt(m.over1of255) << "," << fmt(m.ssim, "%.6f") << ",";
    } else {
      o << csvCell(w.implementationNote) << ",n/a,n/a,n/a,n/a,n/a,";
    }
    const ErrorMetrics& m = w.total;
    o << fmt(m.rmse, "%.6g") << "," << fmt(m.maxError) << "," << fmt(m.p99) << "," << fmt(m.psnrDb) << ","
      << fmt(m.over1of255) << "," << fmt(m.ssim, "%.6f") << ",";
    std::string note;
    if (w.capHitPixels > 0) note = std::to_string(w.capHitPixels) + " pixels hit the peel-layer cap";
    if (w.total.nonFinite > 0)
      note += (note.empty() ? "" : "; ") + std::to_string(w.total.nonFinite) + " non-finite pixels";
    o << csvCell(note) << "\n";
  }
  return o.str();
}

std::string markdown(const StudyResult& r) {
  std::ostringstream o;
  o << "# Accuracy study: " << r.sceneName << "\n\n";
  o << "**Recommendation**: " << r.recommendation << ".\n\n";
  o << "- Device: " << r.device << "; timing: " << r.timing
    << ". Frame times on a shared, loaded machine are upper bounds.\n";
  o << "- Setup: " << r.setupNote << ".\n";
  o << "- Scene's own setting: `" << r.scene.label() << "` (variant `" << r.baseVariant << "`).\n";
  o << "- Total error: against the CPU reference with the exact clip geometry (shapes in closed form, meshes and "
       "segment "
       "meshes intersected exactly) at dx = "
    << fmt(r.fineStepMm) << " mm, at the scene's size (smaller images resampled bilinearly).\n";
  o << "- Implementation error: against the CPU reference evaluating the same representation at the same dx and "
       "early termination (clip texture, tessellated meshes, transfer table and gradient texture as GL samples them; "
       "the "
       "slice renderer's slices and depth images).\n";
  o << "- Errors over RGB in [0, 1]: RMSE, max, 99th percentile of the per-pixel largest channel error, PSNR, the "
       "fraction of pixels off by more than 1/255, SSIM of the luminance (7x7).\n";
  o << "- Texture memory is an estimate from the textures the variant allocates (the render report has no figure).\n";
  o << "- Wall time of the study: " << fmt(r.wallSeconds, "%.1f") << " s (CPU references "
    << fmt(r.referenceSeconds, "%.1f") << " s, clip resources " << fmt(r.resolveSeconds, "%.1f") << " s, feature costs "
    << fmt(r.featureSeconds, "%.1f") << " s, the rest the GL sweep).\n\n";
  o << "![error against time](error-vs-time.png)\n\n";

  o << "## Pareto front (scene's look)\n\n| # | setting | frame ms | total RMSE | PSNR dB | SSIM "
       "|\n|---|---|---|---|---|---|\n";
  for (size_t i : r.front) {
    const Row& w = r.rows[i];
    o << "| " << i << " | " << w.label << " | " << fmt(w.medianMs, "%.3g") << " | " << fmt(w.total.rmse) << " | "
      << fmt(w.total.psnrDb, "%.1f") << " | " << fmt(w.total.ssim, "%.4f") << " |\n";
  }
  o << "\n![front strip](front-strip.png)\n\nTop: the exact reference, then the front's images left to right (fastest "
       "first); bottom: the largest channel difference from the reference (black 0, white "
    << kHeatScale << " and above).\n\n";

  o << "## Every combination\n\n| # | setting | frame ms (min..max) | setup ms | tex MiB (est.) | layers | impl. RMSE "
       "| "
       "total RMSE | max | p99 | PSNR dB | > 1/255 | SSIM |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < r.rows.size(); ++i) {
    const Row& w = r.rows[i];
    if (!w.drawn) continue;
    std::string name = w.label;
    if (w.sceneSetting) name += " (scene)";
    if (!w.sceneLook) name += " (other look)";
    if (onFront(r, i)) name = "**" + name + "**";
    o << "| " << i << " | " << name << " | " << fmt(w.medianMs, "%.3g") << " (" << fmt(w.minMs, "%.3g") << ".."
      << fmt(w.maxMs, "%.3g") << ") | " << fmt(w.setupMs, "%.3g") << " | " << fmt(w.textureMiB, "%.3g") << " | "
      << w.peelLayers << (w.capHitPixels > 0 ? " (cap hit: " + std::to_string(w.capHitPixels) + " px)" : "") << " | "
      << (w.implementation ? fmt(w.implementation->rmse, "%.3g") : mdCell(w.implementationNote)) << " | "
      << fmt(w.total.rmse) << " | " << fmt(w.total.maxError, "%.3g") << " | " << fmt(w.total.p99, "%.3g") << " | "
      << fmt(w.total.psnrDb, "%.1f") << " | " << fmt(w.total.over1of255, "%.3g") << " | " << fmt(w.total.ssim, "%.4f")
      << " |\n";
  }
  o << "\n## Refused\n\nWhat the renderers refused to draw, in their words.\n\n";
  bool any = false;
  for (size_t i = 0; i < r.rows.size(); ++i)
    if (!r.rows[i].drawn) {
      o << "- `" << r.rows[i].label << "`: " << mdCell(r.rows[i].refusal) << "\n";
      any = true;
    }
  if (!any) o << "- nothing\n";
  o << "\n## What each effect costs at the scene's own setting\n\nEach feature bit of the variant key `"
    << r.baseVariant
    << "` switched off once by the scene edit shown (medians of frames drawn with and without the bit alternately; "
       "--quick: 2 each).\n\n"
       "| feature | switched off by | with ms | without ms | cost ms | note |\n|---|---|---|---|---|---|\n";
  for (const FeatureCost& f : r.featureCosts) {
    o << "| " << f.feature << " | " << mdCell(f.edit) << " | " << (f.measured ? fmt(f.withMs, "%.3g") : "-") << " | "
      << (f.measured ? fmt(f.withoutMs, "%.3g") : "-") << " | "
      << (f.measured ? fmt(f.withMs - f.withoutMs, "%+.3g") : "-") << " | " << mdCell(f.note) << " |\n";
  }
  return o.str();
}

// The exact reference and the front's images on top, their heat maps below.
ImageRGBA frontStrip(const StudyResult& r) {
  const ImageRGBA& ref = r.exactReference;
  std::vector<size_t> cols = r.front;
  constexpr size_t kMaxColumns = 8;
  if (cols.size() > kMaxColumns) {  // evenly spaced along the front, ends kept
    std::vector<size_t> pick;
    for (size_t k = 0; k < kMaxColumns; ++k) pick.push_back(cols[k * (cols.size() - 1) / (kMaxColumns - 1)]);
    cols = pick;
  }
  // Small renderings are enlarged (nearest) so each cell is at least 128 pixels wide.
  const int zoom = std::max(1, 128 / std::max(1, ref.width));
  const int w = ref.width * zoom, h = ref.height * zoom, gap = 4;
  ImageRGBA out;
  out.width = int(cols.size() + 1) * (w + gap) - gap;
  out.height = 2 * h + gap;
  out.rgba.assign(size_t(out.width) * out.height * 4, 1.0f);
  auto blit = [&](const ImageRGBA& im, int x0, int y0) {
    for (int y = 0; y < im.height * zoom; ++y)
      for (int x = 0; x < im.width * zoom; ++x) {
        const float* s = im.at(x / zoom, y / zoom);
        float* d = out.at(x0 + x, y0 + y);
        d[0] = s[0];
        d[1] = s[1];
        d[2] = s[2];
        d[3] = 1.0f;
      }
  };
  blit(ref, 0, 0);
  blit(differenceHeatMap(ref, ref, kHeatScale), 0, h + gap);
  for (size_t c = 0; c < cols.size(); ++c) {
    const ImageRGBA im = resample(r.rows[cols[c]].image, ref.width, ref.height);
    blit(im, int(c + 1) * (w + gap), 0);
    blit(differenceHeatMap(im, ref, kHeatScale), int(c + 1) * (w + gap), h + gap);
  }
  return out;
}

}  // namespace

void writeOutputs(const StudyResult& r, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  writeText(dir / "study.csv", csv(r));
  writeText(dir / "study.md", markdown(r));
  writeText(dir / "recommendation.txt", r.recommendation + "\n");
  plotErrorVsTime(r, dir / "error-vs-time.png", "pngcairo");
  plotErrorVsTime(r, dir / "error-vs-time.svg", "svgcairo");
  writePng(dir / "front-strip.png", frontStrip(r));
}

void writeConvergence(const std::vector<ConvergencePoint>& points, const std::string& sceneName,
                      const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::ostringstream o;
  o << "model,dx_mm,gl_rmse,reference_rmse\n";
  for (const auto& p : points)
    o << p.model << "," << fmt(p.dx) << "," << fmt(p.glRmse, "%.6g") << "," << fmt(p.referenceRmse, "%.6g") << "\n";
  writeText(dir / "convergence.csv", o.str());
  plotConvergence(points, sceneName, dir / "convergence.png", "pngcairo");
  plotConvergence(points, sceneName, dir / "convergence.svg", "svgcairo");
}

}  // namespace incise::study
