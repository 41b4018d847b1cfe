#include "app/viewer/refine.h"

#include <algorithm>
#include <cmath>

namespace incise::viewer {

BandSchedule::BandSchedule(int height, double budgetMs, int firstRows)
    : height_(std::max(0, height)),
      rows_(std::max(kRowBlock, firstRows / kRowBlock * kRowBlock)),
      budgetMs_(budgetMs > 0.0 ? budgetMs : 40.0) {}

Band BandSchedule::next() const {
  if (done()) return {height_, 0};
  return {row_, std::min(rows_, height_ - row_)};
}

void BandSchedule::finished(const Band& b, double ms) {
  if (b.rows <= 0) return;
  row_ = std::max(row_, std::min(height_, b.row + b.rows));
  ++bands_;
  const double perRow = std::max(1e-3, ms) / b.rows;
  // Whole 4-row blocks: llvmpipe shades 4x4 pixel blocks, so a thinner band costs as much.
  const double want = std::floor(budgetMs_ / perRow / kRowBlock) * kRowBlock;
  rows_ = int(std::clamp(want, double(kRowBlock), 4.0 * b.rows));
}

}  // namespace incise::viewer
