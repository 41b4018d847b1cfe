#include "app/viewer/refine.h"

#include <algorithm>
#include <cmath>

namespace incise::viewer {

BandSchedule::BandSchedule(int height, double budgetMs, int firstRows)
    : height_(std::max(0, height)),
      rows_(std::max(kRowBlock, firstRows / kRowBlock * kRowBlock)),
      budgetMs_(budgetMs > 0.0 ? budgetMs : 40.0) {}

BandSchedule::BandSchedule(int height, double budgetMs, std::vector<double> rowWeights, double msPerWeight)
    : BandSchedule(height, budgetMs, 8) {
  weights_ = std::move(rowWeights);
  weights_.resize(size_t(height_), weights_.empty() ? 1.0 : weights_.back());
  for (double& w : weights_) w = std::max(1e-6, w);
  msPerWeight_ = std::max(0.0, msPerWeight);
  plan();
}

void BandSchedule::plan() {
  if (weights_.empty() || msPerWeight_ <= 0.0 || done()) return;
  // Whole blocks while the predicted cost fits the budget (at least one block).
  double cost = 0.0;
  int rows = 0;
  for (int r = row_; r < height_; ++r) {
    cost += weights_[size_t(r)] * msPerWeight_;
    if (cost > budgetMs_ && rows >= kRowBlock) break;
    ++rows;
  }
  if (row_ + rows < height_) rows = std::max(kRowBlock, rows / kRowBlock * kRowBlock);
  rows_ = rows;
}

Band BandSchedule::next() const {
  if (done()) return {height_, 0};
  return {row_, std::min(rows_, height_ - row_)};
}

void BandSchedule::finished(const Band& b, double ms) {
  if (b.rows <= 0) return;
  row_ = std::max(row_, std::min(height_, b.row + b.rows));
  ++bands_;
  if (!weights_.empty()) {
    double w = 0.0;
    for (int r = b.row; r < std::min(height_, b.row + b.rows); ++r) w += weights_[size_t(r)];
    const double measured = std::max(1e-3, ms) / std::max(1e-9, w);
    msPerWeight_ = msPerWeight_ > 0.0 ? 0.5 * (msPerWeight_ + measured) : measured;
    plan();
    return;
  }
  const double perRow = std::max(1e-3, ms) / b.rows;
  // Whole 4-row blocks: llvmpipe shades 4x4 pixel blocks, so a thinner band costs as much.
  const double want = std::floor(budgetMs_ / perRow / kRowBlock) * kRowBlock;
  rows_ = int(std::clamp(want, double(kRowBlock), 4.0 * b.rows));
}

}  // namespace incise::viewer

namespace incise::viewer {

std::vector<double> rowWeightsFromPreview(const ImageRGBA& preview, int height, const glm::dvec3& background) {
  std::vector<double> w(size_t(std::max(0, height)), 1.0);
  if (preview.width <= 0 || preview.height <= 0 || height <= 0) return w;
  const glm::vec3 bg(background);
  std::vector<double> perPreviewRow(size_t(preview.height));
  for (int y = 0; y < preview.height; ++y) {
    int hit = 0;
    for (int x = 0; x < preview.width; ++x) {
      const float* p = preview.at(x, y);
      if (std::abs(p[0] - bg.r) > 1.0f / 255 || std::abs(p[1] - bg.g) > 1.0f / 255 ||
          std::abs(p[2] - bg.b) > 1.0f / 255)
        ++hit;
    }
    perPreviewRow[size_t(y)] = 0.01 + double(hit) / preview.width;
  }
  for (int r = 0; r < height; ++r)
    w[size_t(r)] = perPreviewRow[size_t(std::min(preview.height - 1, int((r + 0.5) * preview.height / height)))];
  return w;
}

}  // namespace incise::viewer
