#pragma once
// A small progress bar on stderr ("label [#####     ] 12/40  1.3 s") for long loads.
// It draws only when stderr is a terminal, so tests, pipes and logs stay quiet.
#include <chrono>
#include <cstddef>
#include <string>

namespace incise {

class ProgressBar {
 public:
  // `enabled` false (or stderr not a terminal) makes every call a no-op.
  ProgressBar(std::string label, size_t total, bool enabled = true);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void advance(size_t steps = 1);
  void finish();  // draws the final state and ends the line (also done by the destructor)
  bool active() const { return active_; }

 private:
  void draw(bool force);
  std::string label_;
  size_t total_, done_ = 0;
  bool active_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace incise
