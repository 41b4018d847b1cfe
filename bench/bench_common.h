#pragma once
// Helpers shared by the benchmark programs (bench_table1, bench_scaling, the VTK peer), all
// GL-free: number formatting for the printed tables, comma lists on the command line, medians
// and elapsed milliseconds. Frame times are RenderReport::frameMs (glFinish + CPU clock):
// llvmpipe's GL_TIME_ELAPSED queries read 20-30x low. The GL side (texture memory) is
// bench/texture_memory.h.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace incise::bench {

// `v` with `prec` digits after the point, for the Markdown tables.
inline std::string fmt(double v, int prec = 1) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

// "a,b,,c" -> {"a", "b", "c"} (command-line lists).
inline std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace incise::bench
