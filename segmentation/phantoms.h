#pragma once
// The catalogue of procedural phantoms with analytic answers, shared by tests,
// benchmarks and the app (`incise phantom NAME`). Every phantom is defined in
// patient-space millimetres and then sampled on a grid, so the anisotropic and oblique
// variants describe the same anatomy on other grids.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/label_map.h"
#include "io/volume.h"

namespace incise {

struct PhantomSegment {
  int32_t label;
  std::string name;
  std::function<double(const glm::dvec3&)> sdf;  // exact signed distance, mm, < 0 inside
};

struct Phantom {
  std::string name;
  Volume volume;
  std::optional<LabelMap> labels;
  std::vector<PhantomSegment> segments;  // analytic distance of each labelled segment
  std::string description;
};

// Names: "fig9" (the paper's Fig. 9 test cube, 128^3), "segmentation" (body with nested
// organs), "segmentation-aniso" (0.7 x 0.7 x 3 mm), "segmentation-oblique" (tilted
// direction matrix), "engine-like" is not a phantom: real data lives in ../shared/data.
const std::vector<std::string>& phantomNames();
// Throws std::invalid_argument naming the known phantoms for an unknown name.
// `size` overrides the default resolution along each axis (0 keeps the default).
Phantom makePhantom(const std::string& name, int size = 0);

// The Fig. 9 scalar profile along the vertical axis: piecewise linear in [0.2, 0.8];
// h in [0,1] is the normalized height. The cube's outer voxel layer has value 1.
double fig9Profile(double h);

}  // namespace incise
