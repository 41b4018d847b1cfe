#pragma once
// Camera helpers of the viewer: framing that fills the view with the volume, and the
// projection of a world point to a pixel (for handles drawn over the 3D view).
#include <glm/glm.hpp>

#include "io/grid.h"
#include "render/camera.h"

namespace incise::viewer {

// `c` moved along its view direction (target, angles and projection kept) so the
// volume's eight corners just fit a view of aspect `aspect` (width / height), with
// `margin` (1.04: 4% around the tightest side); near / far enclose the volume.
Camera fitCamera(Camera c, const Grid& grid, double aspect, double margin = 1.04);

// The full-quality step for a case opened without a scene: half the smallest voxel spacing
// where that is coarser than `defaultStepMm` (the scene default), else `defaultStepMm`.
double caseStepMm(const Grid& grid, double defaultStepMm);
// Pixel (x right, y down from the top-left) of world point p in a width x height view;
// false behind the eye.
bool projectToPixel(const Camera& c, const glm::dvec3& p, int width, int height, glm::dvec2& pixel);

}  // namespace incise::viewer
