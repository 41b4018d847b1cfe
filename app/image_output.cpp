#include "app/image_output.h"

#include <algorithm>

#include "app/render_backend.h"

namespace incise::app {

ImageRGBA boxDownsample(const ImageRGBA& image, int factor) {
  if (factor <= 1) return image;
  ImageRGBA out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.rgba.assign(size_t(out.width) * out.height * 4, 0.0f);
  const float w = 1.0f / float(factor * factor);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      float* o = out.at(x, y);
      for (int sy = 0; sy < factor; ++sy)
        for (int sx = 0; sx < factor; ++sx) {
          const float* p = image.at(x * factor + sx, y * factor + sy);
          for (int c = 0; c < 4; ++c) o[c] += p[c] * w;
        }
    }
  return out;
}

OutputImage renderOutputImage(const Scene& scene, const VolumeData& data, const std::string& backend,
                              const std::string& context, RenderReport& report, const std::filesystem::path& cacheDir) {
  const int n = std::max(1, scene.render.samples);
  Scene big = scene;
  big.render.width = scene.render.width * n;
  big.render.height = scene.render.height * n;
  OutputImage out;
  if (!scene.render.transparentBackground) {
    out.image = boxDownsample(renderScene(big, data, backend, context, report, cacheDir), n);
    return out;
  }
  big.render.background = glm::dvec3(0.0);
  ImageRGBA over = renderScene(big, data, backend, context, report, cacheDir);
  big.render.background = glm::dvec3(1.0);
  RenderReport second;
  const ImageRGBA overWhite = renderScene(big, data, backend, context, second, cacheDir);
  report.frameMs += second.frameMs;
  report.notes.push_back("transparent background: rendered over black and over white (alpha = 1 - transmittance)");
  for (size_t p = 0; p < over.rgba.size(); p += 4) {
    float t = 0.0f;
    for (int c = 0; c < 3; ++c) t += (overWhite.rgba[p + c] - over.rgba[p + c]) / 3.0f;
    over.rgba[p + 3] = std::clamp(1.0f - t, 0.0f, 1.0f);
  }
  out.image = boxDownsample(over, n);
  out.premultiplied = true;
  return out;
}

void writeOutputPng(const std::filesystem::path& path, const OutputImage& image, const RenderSettings& settings) {
  writePng(path, image.image, PngFormat{settings.bitDepth, image.premultiplied});
}

}  // namespace incise::app
