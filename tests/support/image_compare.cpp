#include "tests/support/image_compare.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace incise::test {

ImageError compareImages(const ImageRGBA& a, const ImageRGBA& e, double threshold) {
  ImageError err;
  if (a.width != e.width || a.height != e.height) {
    err.rmse = err.maxError = 1e9;
    return err;
  }
  double sum = 0.0;
  size_t over = 0;
  const size_t n = size_t(a.width) * a.height;
  for (size_t p = 0; p < n; ++p) {
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double va = a.rgba[p * 4 + c], ve = e.rgba[p * 4 + c];
      if (!std::isfinite(va) || !std::isfinite(ve)) err.hasNonFinite = true;
      const double d = std::abs(va - ve);
      sum += d * d;
      worst = std::max(worst, d);
    }
    err.maxError = std::max(err.maxError, worst);
    if (worst > threshold) ++over;
  }
  err.rmse = std::sqrt(sum / double(n * 3));
  err.fractionOver = double(over) / double(n);
  return err;
}

double maxRgbDifference(const ImageRGBA& a, const ImageRGBA& b) { return compareImages(a, b).maxError; }

double maxDifference4(const ImageRGBA& a, const ImageRGBA& b) {
  if (a.width != b.width || a.height != b.height) return 1e30;
  double m = 0.0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    const double d = std::abs(double(a.rgba[i]) - double(b.rgba[i]));
    if (!(d <= m)) m = std::isnan(d) ? 1e30 : d;
  }
  return m;
}

size_t differingValues(const ImageRGBA& a, const ImageRGBA& b) {
  if (a.rgba.size() != b.rgba.size()) return size_t(-1);
  size_t n = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) n += a.rgba[i] != b.rgba[i] ? 1 : 0;
  return n;
}

size_t valuesUnlikeTheFirstPixel(const ImageRGBA& a) {
  size_t n = 0;
  for (size_t p = 1; p * 4 < a.rgba.size(); ++p)
    for (int c = 0; c < 3; ++c) n += a.rgba[p * 4 + size_t(c)] != a.rgba[size_t(c)] ? 1 : 0;
  return n;
}

long shownPixels(const ImageRGBA& img, const glm::dvec3& bg) {
  long shown = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* p = img.at(x, y);
      if (p[0] != float(bg.r) || p[1] != float(bg.g) || p[2] != float(bg.b)) ++shown;
    }
  return shown;
}

static std::filesystem::path outDir() {
  std::filesystem::path d(INCISE_TEST_OUTPUT);
  std::filesystem::create_directories(d);
  return d;
}

std::string reportImages(const std::string& name, const ImageRGBA& a, const ImageRGBA& e, const ImageError& err,
                         bool failed) {
  std::ostringstream s;
  s << name << ": RMSE " << err.rmse << ", max " << err.maxError << ", over-threshold fraction " << err.fractionOver
    << (err.hasNonFinite ? ", NON-FINITE PIXELS" : "");
  if (failed && a.width == e.width && a.height == e.height) {
    const auto d = outDir();
    ImageRGBA diff = a;
    for (size_t i = 0; i < diff.rgba.size(); ++i)
      diff.rgba[i] = (i % 4 == 3) ? 1.0f : std::min(1.0f, 4.0f * std::abs(a.rgba[i] - e.rgba[i]));
    writePng(d / (name + "-actual.png"), a);
    writePng(d / (name + "-expected.png"), e);
    writePng(d / (name + "-diff.png"), diff);
    s << " (images in " << d.string() << ")";
  }
  return s.str();
}

std::string keepArtifact(const std::string& name, const ImageRGBA& image) {
  const auto p = outDir() / (name + ".png");
  writePng(p, image);
  return p.string();
}

std::string sharedData(const std::string& rel) { return std::string(INCISE_SHARED_DATA) + "/" + rel; }
bool hasSharedData(const std::string& rel) { return std::filesystem::exists(sharedData(rel)); }

}  // namespace incise::test
