#pragma once
// The image an illustrator asked for, from renderers that each draw one opaque image:
// - supersampling (RenderSettings::samples = N): the scene is rendered at N x the size and
//   box-filtered down, N x N samples per pixel on the regular sub-pixel grid. Chosen over N
//   jittered renders because it is one render through every renderer as it stands (GL ray,
//   GL slice, CPU reference: same camera, same pixel-centre convention, no sub-pixel
//   projection offset to add to each), deterministic, so a saved scene re-renders bit for
//   bit, and an N x N ordered grid resolves a straight cut edge to 1/N^2 of a pixel;
// - a transparent background (RenderSettings::transparentBackground): the renderers
//   composite colour C and transmittance T over the background B as C + T B, so two
//   renders over black and white give C (premultiplied colour) and T; alpha = 1 - T. The
//   box filter runs on premultiplied colour, and the PNG writer un-premultiplies.
#include <filesystem>
#include <string>

#include "io/image_write.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::app {

struct OutputImage {
  ImageRGBA image;             // scene.render.width x height
  bool premultiplied = false;  // colour premultiplied by alpha (transparent background)
};

OutputImage renderOutputImage(const Scene& scene, const VolumeData& data, const std::string& backend,
                              const std::string& context, RenderReport& report, const std::filesystem::path& cacheDir);
// Mean of each factor x factor block (the box filter); width and height divide by factor.
ImageRGBA boxDownsample(const ImageRGBA& image, int factor);
// PNG at the scene's bit depth, straight alpha.
void writeOutputPng(const std::filesystem::path& path, const OutputImage& image, const RenderSettings& settings);

}  // namespace incise::app
