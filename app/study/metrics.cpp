#include "app/study/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace incise::study {

namespace {

std::vector<double> luminance(const ImageRGBA& im) {
  std::vector<double> y(size_t(im.width) * im.height);
  for (size_t p = 0; p < y.size(); ++p)
    y[p] = 0.2126 * im.rgba[p * 4] + 0.7152 * im.rgba[p * 4 + 1] + 0.0722 * im.rgba[p * 4 + 2];
  return y;
}

// Mean SSIM over 7x7 windows (uniform weights) of the luminance; images smaller than a
// window use the whole image as one window.
double ssim(const ImageRGBA& a, const ImageRGBA& b) {
  const std::vector<double> ya = luminance(a), yb = luminance(b);
  const int w = a.width, h = a.height;
  const int r = std::min({3, (w - 1) / 2, (h - 1) / 2});
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  double sum = 0.0;
  long n = 0;
  for (int cy = r; cy < h - r; ++cy)
    for (int cx = r; cx < w - r; ++cx) {
      double ma = 0, mb = 0, vaa = 0, vbb = 0, vab = 0;
      const int count = (2 * r + 1) * (2 * r + 1);
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const size_t p = size_t(cy + dy) * w + (cx + dx);
          ma += ya[p];
          mb += yb[p];
        }
      ma /= count;
      mb /= count;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const size_t p = size_t(cy + dy) * w + (cx + dx);
          vaa += (ya[p] - ma) * (ya[p] - ma);
          vbb += (yb[p] - mb) * (yb[p] - mb);
          vab += (ya[p] - ma) * (yb[p] - mb);
        }
      vaa /= count;
      vbb /= count;
      vab /= count;
      sum += ((2 * ma * mb + c1) * (2 * vab + c2)) / ((ma * ma + mb * mb + c1) * (vaa + vbb + c2));
      ++n;
    }
  return n > 0 ? sum / double(n) : 1.0;
}

}  // namespace

ErrorMetrics compareImages(const ImageRGBA& image, const ImageRGBA& reference) {
  if (image.width != reference.width || image.height != reference.height)
    throw std::invalid_argument("compareImages: sizes differ (" + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " against " + std::to_string(reference.width) + "x" +
                                std::to_string(reference.height) + ")");
  ErrorMetrics m;
  const size_t pixels = size_t(image.width) * image.height;
  if (pixels == 0) return m;
  std::vector<double> worst(pixels, 0.0);
  double sum = 0.0;
  size_t over = 0;
  for (size_t p = 0; p < pixels; ++p) {
    bool finite = true;
    for (int c = 0; c < 3; ++c) {
      const double a = image.rgba[p * 4 + c], b = reference.rgba[p * 4 + c];
      if (!std::isfinite(a) || !std::isfinite(b)) {
        finite = false;
        continue;
      }
      const double d = std::abs(a - b);
      sum += d * d;
      worst[p] = std::max(worst[p], d);
    }
    if (!finite) ++m.nonFinite;
    m.maxError = std::max(m.maxError, worst[p]);
    over += worst[p] > 1.0 / 255.0;
  }
  m.rmse = std::sqrt(sum / (3.0 * double(pixels)));
  m.psnrDb = m.rmse > 0.0 ? 20.0 * std::log10(1.0 / m.rmse) : std::numeric_limits<double>::infinity();
  m.over1of255 = double(over) / double(pixels);
  const size_t k = std::min(pixels - 1, size_t(std::ceil(0.99 * double(pixels))) - 1);
  std::nth_element(worst.begin(), worst.begin() + long(k), worst.end());
  m.p99 = worst[k];
  m.ssim = ssim(image, reference);
  return m;
}

ImageRGBA resample(const ImageRGBA& image, int w, int h) {
  if (image.width == w && image.height == h) return image;
  ImageRGBA out;
  out.width = w;
  out.height = h;
  out.rgba.assign(size_t(w) * h * 4, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double sx = std::clamp((x + 0.5) * image.width / double(w) - 0.5, 0.0, double(image.width - 1));
      const double sy = std::clamp((y + 0.5) * image.height / double(h) - 0.5, 0.0, double(image.height - 1));
      const int x0 = int(sx), y0 = int(sy);
      const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
      const double fx = sx - x0, fy = sy - y0;
      for (int c = 0; c < 4; ++c) {
        const double top = image.at(x0, y0)[c] * (1 - fx) + image.at(x1, y0)[c] * fx;
        const double bottom = image.at(x0, y1)[c] * (1 - fx) + image.at(x1, y1)[c] * fx;
        out.at(x, y)[c] = float(top * (1 - fy) + bottom * fy);
      }
    }
  return out;
}

ImageRGBA differenceHeatMap(const ImageRGBA& image, const ImageRGBA& reference, double fullScale) {
  ImageRGBA out;
  out.width = image.width;
  out.height = image.height;
  out.rgba.assign(image.rgba.size(), 1.0f);
  for (size_t p = 0; p < size_t(image.width) * image.height; ++p) {
    double worst = 0.0;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(double(image.rgba[p * 4 + c]) - reference.rgba[p * 4 + c]));
    const double t = std::isfinite(worst) ? std::clamp(worst / fullScale, 0.0, 1.0) : 1.0;
    // black -> red -> yellow -> white
    out.rgba[p * 4 + 0] = float(std::clamp(3.0 * t, 0.0, 1.0));
    out.rgba[p * 4 + 1] = float(std::clamp(3.0 * t - 1.0, 0.0, 1.0));
    out.rgba[p * 4 + 2] = float(std::clamp(3.0 * t - 2.0, 0.0, 1.0));
  }
  return out;
}

}  // namespace incise::study
