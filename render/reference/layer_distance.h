#pragma once
// The impregnation layer's distance (paper 5.2-5.4) where the clip geometry has no distance
// field: clip meshes (segment meshes, mesh files, shapes drawn by ray-depth clipping). It is
// measured from the clip surface the ray entered the visible interval through, along the ray
// and projected on that surface's normal n0: |(t - t0) (d . n0)|. For a planar clip surface
// this is the exact distance; for a curved one it is the distance to the tangent plane at
// the entry, which agrees to second order within a layer thin against the curvature. It is
// the part of the layer this ray sees: beneath the clip surface facing it. An interval that
// starts at the volume's face or the near plane has no layer. The GL ray caster computes
// the same from its peeled layers (shaders/ray/clip_depth_layers.glsl); docs/feature-matrix.md
// says why this and not a narrow-band distance.
#include <optional>

#include <glm/glm.hpp>

#include "segmentation/clip_shapes.h"

namespace incise {

struct LayerSample {
  double distance = 0.0;             // mm, >= 0 (on the visible side)
  glm::dvec3 normal{0.0, 0.0, 1.0};  // the clip surface's unit normal at the entry
};

// The layer distance of the sample at ray parameter t inside `visible` (a visible interval of
// the ray with unit direction d); nullopt when the interval does not start on a clip surface.
std::optional<LayerSample> layerDistanceAlongRay(const ClipInterval& visible, const glm::dvec3& d, double t);

}  // namespace incise
