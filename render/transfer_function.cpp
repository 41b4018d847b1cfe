#include "render/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace incise {

double extinctionFromOpacity(double opacity) { return -std::log(1.0 - std::clamp(opacity, 0.0, 0.999)); }

TransferFunction::Sample TransferFunction::at(double v) const {
  if (points.empty()) return {glm::dvec3(0.0), 0.0};
  const double u = normalized(v);
  if (u <= points.front().u) return {points.front().colour, extinctionFromOpacity(points.front().opacity)};
  if (u >= points.back().u) return {points.back().colour, extinctionFromOpacity(points.back().opacity)};
  auto hi = std::upper_bound(points.begin(), points.end(), u, [](double x, const TfPoint& p) { return x < p.u; });
  auto lo = hi - 1;
  const double w = (hi->u > lo->u) ? (u - lo->u) / (hi->u - lo->u) : 0.0;
  const glm::dvec3 c = glm::mix(lo->colour, hi->colour, w);
  const double a = lo->opacity + (hi->opacity - lo->opacity) * w;
  return {c, extinctionFromOpacity(a)};
}

std::vector<float> TransferFunction::table(int n) const {
  std::vector<float> t(size_t(n) * 4);
  for (int i = 0; i < n; ++i) {
    const double u = double(i) / (n - 1);
    const Sample s = at(level - 0.5 * window + u * window);
    t[size_t(i) * 4 + 0] = float(s.colour.r);
    t[size_t(i) * 4 + 1] = float(s.colour.g);
    t[size_t(i) * 4 + 2] = float(s.colour.b);
    t[size_t(i) * 4 + 3] = float(s.tau);  // extinction per mm, not clamped to [0,1]
  }
  return t;
}

void TransferFunction::validate() const {
  if (!(window > 0.0) || !std::isfinite(window))
    throw std::invalid_argument("window: expected a finite width > 0, got " + std::to_string(window));
  if (!std::isfinite(level)) throw std::invalid_argument("level: expected a finite value");
  if (points.empty()) throw std::invalid_argument("points: expected at least one control point");
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const std::string where = "points[" + std::to_string(i) + "]";
    if (!(p.u >= 0.0 && p.u <= 1.0)) throw std::invalid_argument(where + ": expected u in [0,1]");
    if (i > 0 && p.u < points[i - 1].u) throw std::invalid_argument(where + ": expected positions in increasing order");
    for (int c = 0; c < 3; ++c)
      if (!(p.colour[c] >= 0.0 && p.colour[c] <= 1.0))
        throw std::invalid_argument(where + ": expected colour components in [0,1]");
    if (!(p.opacity >= 0.0 && p.opacity <= 1.0)) throw std::invalid_argument(where + ": expected opacity in [0,1]");
  }
}

const std::vector<std::string>& TransferFunction::presetNames() {
  static const std::vector<std::string> n = {"ct-bone",    "ct-soft-tissue", "ct-angio",
                                             "mr-default", "fig9",           "grayscale"};
  return n;
}

TransferFunction TransferFunction::preset(const std::string& name) {
  TransferFunction tf;
  tf.presetName = name;
  if (name == "ct-bone") {
    tf.level = 500;
    tf.window = 1400;  // -200 .. 1200 HU
    tf.points = {{0.0, {0, 0, 0}, 0.0},
                 {0.28, {0.75, 0.45, 0.35}, 0.0},
                 {0.40, {0.9, 0.7, 0.55}, 0.08},
                 {0.60, {1.0, 0.95, 0.85}, 0.5},
                 {1.0, {1, 1, 1}, 0.8}};
  } else if (name == "ct-soft-tissue") {
    tf.level = 40;
    tf.window = 500;  // -210 .. 290 HU
    tf.points = {{0.0, {0, 0, 0}, 0.0},
                 {0.35, {0.55, 0.25, 0.15}, 0.0},
                 {0.45, {0.85, 0.45, 0.35}, 0.04},
                 {0.6, {0.95, 0.75, 0.6}, 0.12},
                 {1.0, {1, 1, 0.95}, 0.5}};
  } else if (name == "ct-angio") {
    tf.level = 250;
    tf.window = 600;
    tf.points = {
        {0.0, {0, 0, 0}, 0.0}, {0.4, {0.6, 0.1, 0.1}, 0.0}, {0.55, {0.9, 0.3, 0.2}, 0.2}, {1.0, {1, 0.95, 0.9}, 0.7}};
  } else if (name == "mr-default") {
    tf.level = 0.5;
    tf.window = 1.0;  // normalized intensities; set window/level from the data
    tf.points = {
        {0.0, {0, 0, 0}, 0.0}, {0.15, {0.3, 0.2, 0.15}, 0.0}, {0.4, {0.8, 0.6, 0.5}, 0.05}, {1.0, {1, 1, 1}, 0.3}};
  } else if (name == "fig9") {
    // The paper's look: blue to yellow along the profile, brown-orange on the boundary (value 1).
    tf.level = 0.5;
    tf.window = 1.0;
    tf.points = {{0.0, {0, 0, 0}, 0.0},
                 {0.2, {0.15, 0.25, 0.9}, 0.04},
                 {0.8, {0.95, 0.9, 0.15}, 0.04},
                 {0.9, {0.95, 0.9, 0.15}, 0.04},
                 {1.0, {0.8, 0.45, 0.15}, 0.6}};
  } else if (name == "grayscale") {
    tf.level = 0.5;
    tf.window = 1.0;
    tf.points = {{0.0, {0, 0, 0}, 0.0}, {1.0, {1, 1, 1}, 0.1}};
  } else {
    std::string known;
    for (const auto& k : presetNames()) known += (known.empty() ? "" : ", ") + k;
    throw std::invalid_argument("unknown transfer-function preset '" + name + "'; expected one of: " + known);
  }
  return tf;
}

TransferFunction defaultTransferFunction(const std::vector<float>& values, double minValue, double maxValue,
                                         bool hounsfield) {
  if (hounsfield || (minValue <= -900.0 && maxValue >= 300.0)) return TransferFunction::preset("ct-soft-tissue");
  std::vector<float> sample;
  const size_t stride = std::max<size_t>(1, values.size() / 200000);
  for (size_t i = 0; i < values.size(); i += stride)
    if (values[i] > minValue) sample.push_back(values[i]);
  TransferFunction tf = TransferFunction::preset("mr-default");
  if (sample.size() < 2) return tf;
  auto pct = [&](double q) {
    auto it = sample.begin() + std::ptrdiff_t(q * double(sample.size() - 1));
    std::nth_element(sample.begin(), it, sample.end());
    return double(*it);
  };
  const double lo = pct(0.01), hi = pct(0.995);
  if (hi > lo) {
    tf.window = hi - lo;
    tf.level = 0.5 * (hi + lo);
  }
  return tf;
}

}  // namespace incise
