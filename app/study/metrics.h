#pragma once
// Image error metrics of the accuracy study (incise study): one rendering against a
// reference, over the RGB channels of straight [0,1] images. A rendering compared with
// itself gives RMSE 0, max 0, PSNR infinity and SSIM 1.
#include <string>

#include "io/image_write.h"

namespace incise::study {

struct ErrorMetrics {
  double rmse = 0.0;        // over all pixels and the three colour channels
  double maxError = 0.0;    // largest channel difference
  double p99 = 0.0;         // 99th percentile of the per-pixel largest channel difference
  double psnrDb = 0.0;      // 20 log10(1 / RMSE); +inf when RMSE is 0
  double over1of255 = 0.0;  // fraction of pixels whose largest channel difference exceeds 1/255
  double ssim = 1.0;        // mean SSIM of the luminance (7x7 windows, C1/C2 of Wang et al. 2004)
  long nonFinite = 0;       // pixels with a NaN or Inf in either image
};

// Throws std::invalid_argument when the sizes differ.
ErrorMetrics compareImages(const ImageRGBA& image, const ImageRGBA& reference);

// Bilinear resampling to w x h (pixel centres aligned), for comparing a smaller rendering
// with a reference at the scene's size.
ImageRGBA resample(const ImageRGBA& image, int w, int h);

// The per-pixel largest channel difference as a heat map (black 0, through red and yellow,
// to white at `fullScale` and above).
ImageRGBA differenceHeatMap(const ImageRGBA& image, const ImageRGBA& reference, double fullScale);

}  // namespace incise::study
