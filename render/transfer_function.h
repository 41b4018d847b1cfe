#pragma once
// A 1D transfer function: physical value -> emission colour and extinction.
//
// Control points sit at normalized positions u in [0,1] of a window
// [level - window/2, level + window/2] (physical units, e.g. HU). Between points colour
// and `opacity` interpolate linearly; values outside the window clamp to its ends.
// `opacity` is the opacity of a 1 mm slab, so the extinction is tau = -ln(1 - opacity)
// per mm and a step of dx mm has alpha = 1 - exp(-tau dx) (docs/conventions.md).
#include <array>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace incise {

struct TfPoint {
  double u;           // normalized position in the window
  glm::dvec3 colour;  // emission colour, [0,1]
  double opacity;     // per mm, [0, 0.999]
};

struct TransferFunction {
  std::string presetName;  // name it came from, "" for custom
  double window = 1.0, level = 0.5;
  std::vector<TfPoint> points;

  // Colour and extinction (1/mm) at physical value v.
  struct Sample {
    glm::dvec3 colour;
    double tau;
  };
  Sample at(double v) const;
  double normalized(double v) const { return (v - (level - 0.5 * window)) / window; }
  // A table of `n` RGBA entries (colour, opacity) over the window for the GPU.
  std::vector<float> table(int n) const;
  // Throws std::invalid_argument with the offending point / field.
  void validate() const;

  // Presets: "ct-bone", "ct-soft-tissue", "ct-angio", "mr-default", "fig9", "grayscale".
  static TransferFunction preset(const std::string& name);
  static const std::vector<std::string>& presetNames();
};

// Extinction from a 1 mm opacity, clamped so opacity 1 stays finite.
double extinctionFromOpacity(double opacity);

// The transfer function for data that comes without one (`incise render`, the benchmarks):
// CT (`hounsfield`, or values spanning -900 .. 300 and beyond) gets the ct-soft-tissue
// preset; anything else the mr-default preset over the 1st to 99.5th percentile of the
// values above `minValue` (the background), sampled at most 200000 times.
TransferFunction defaultTransferFunction(const std::vector<float>& values, double minValue, double maxValue,
                                         bool hounsfield);

}  // namespace incise
