#pragma once
// Image comparison for tests: per-pixel RMSE and max error over RGB; a failing
// comparison writes actual, expected and difference images under the build folder
// (build/test-output/<name>-{actual,expected,diff}.png).
#include <cstddef>
#include <string>

#include <glm/glm.hpp>

#include "io/image_write.h"

namespace incise::test {

struct ImageError {
  double rmse = 0.0;
  double maxError = 0.0;
  double fractionOver = 0.0;  // fraction of pixels whose max channel error exceeds `threshold`
  bool hasNonFinite = false;
};

ImageError compareImages(const ImageRGBA& actual, const ImageRGBA& expected, double threshold = 0.05);
// The largest per-channel difference over RGB (compareImages' maxError): 0 when two renders
// agree bit for bit.
double maxRgbDifference(const ImageRGBA& a, const ImageRGBA& b);
// The largest difference over all four channels (the step-counting diagnostics write alpha
// too); 1e30 for images of different sizes or a NaN difference.
double maxDifference4(const ImageRGBA& a, const ImageRGBA& b);
// Pixels whose RGB differs from the background `bg`: the scene shows something there.
long shownPixels(const ImageRGBA& img, const glm::dvec3& bg);
// How many float values (all four channels) differ between two images; size_t(-1) for images of
// different sizes. 0: the same image bit for bit.
size_t differingValues(const ImageRGBA& a, const ImageRGBA& b);
// RGB values unlike the first pixel's: more than a few means the scene shows something.
size_t valuesUnlikeTheFirstPixel(const ImageRGBA& a);
// Writes the three images when `failed`; returns a description for the assertion message.
std::string reportImages(const std::string& name, const ImageRGBA& actual, const ImageRGBA& expected,
                         const ImageError& err, bool failed);
// Always writes `image` as an artifact (build/test-output/<name>.png); returns the path.
std::string keepArtifact(const std::string& name, const ImageRGBA& image);
std::string sharedData(const std::string& relative);  // ../shared/data/<relative>
bool hasSharedData(const std::string& relative);

}  // namespace incise::test
