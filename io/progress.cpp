#include "io/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace incise {

ProgressBar::ProgressBar(std::string label, size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      active_(enabled && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {
  if (active_) draw(true);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(size_t steps) {
  done_ = std::min(total_, done_ + steps);
  if (active_) draw(done_ == total_);
}

void ProgressBar::finish() {
  if (!active_ || finished_) return;
  draw(true);
  std::fputc('\n', stderr);
  finished_ = true;
}

void ProgressBar::draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  // Redraw at most ten times a second: a terminal is slow and the loop is not.
  if (!force && now - lastDraw_ < std::chrono::milliseconds(100)) return;
  lastDraw_ = now;
  constexpr int width = 30;
  const double fraction = total_ ? double(done_) / double(total_) : 1.0;
  const int filled = int(fraction * width + 0.5);
  const double seconds = std::chrono::duration<double>(now - start_).count();
  std::string bar(size_t(filled), '#');
  bar.append(size_t(width - filled), ' ');
  std::fprintf(stderr, "\r%s [%s] %zu/%zu  %.1f s", label_.c_str(), bar.c_str(), done_, total_, seconds);
  std::fflush(stderr);
}

}  // namespace incise
