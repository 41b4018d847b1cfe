#include "app/viewer/refine.h"

#include <algorithm>
#include <cmath>

namespace incise::viewer {

BandSchedule::BandSchedule(int height, double budgetMs, int firstRows)
    : height_(std::max(0, height)), rows_(std::max(1, firstRows)), budgetMs_(budgetMs > 0.0 ? budgetMs : 40.0) {}

Band BandSchedule::next() const {
  if (done()) return {height_, 0};
  return {row_, std::min(rows_, height_ - row_)};
}

void BandSchedule::finished(const Band& b, double ms) {
  if (b.rows <= 0) return;
  row_ = std::max(row_, std::min(height_, b.row + b.rows));
  ++bands_;
  const double perRow = std::max(1e-3, ms) / b.rows;
  const double want = std::floor(budgetMs_ / perRow);
  rows_ = int(std::clamp(want, 1.0, 4.0 * b.rows));
}

}  // namespace incise::viewer
