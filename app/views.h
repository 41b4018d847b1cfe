#pragma once
// A set of views of one scene (`--views AZ,EL;AZ,EL...`, `--turntable N`): numbered
// frames (IMAGE_000.png, ...) and a contact sheet (IMAGE_sheet.png) with each view's angles.
#include <filesystem>
#include <string>
#include <vector>

#include "io/image_write.h"

namespace incise::app {

struct ViewAngles {
  double azimuthDeg = 0.0, elevationDeg = 0.0;
};

// "30,20;120,20" -> views; throws UsageError naming `flag`.
std::vector<ViewAngles> parseViews(const std::string& flag, const std::string& text);
// N views evenly around the superior axis from `start` azimuth, at `elevation`.
std::vector<ViewAngles> turntable(int n, double startAzimuthDeg, double elevationDeg);
// IMAGE.png -> IMAGE_007.png (index 7), as many digits as `count` needs (at least 3).
std::filesystem::path numberedPath(const std::filesystem::path& path, size_t index, size_t count);
// IMAGE.png -> IMAGE_sheet.png
std::filesystem::path sheetPath(const std::filesystem::path& path);
// The frames (straight alpha, equal sizes) in a grid of about square shape on white, each
// with its caption under it; frames wider than 4096 px in all are shrunk by an integer box filter.
ImageRGBA contactSheet(const std::vector<ImageRGBA>& frames, const std::vector<std::string>& captions);

}  // namespace incise::app
