#pragma once
// The slice renderer's sampling, GL-free: the camera it draws with and its stack of
// view-aligned slices. The GL slice renderer (render/slice/slice_renderer.cpp) and its
// same-representation reference (render/reference/same_representation_slice.h) both take
// them from here, so they sample the same planes.
#include "render/camera.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::slice {

// The stack of view-aligned slices: `slices` planes at eye depths zMin + (k + 0.5) dx.
struct SliceStack {
  double zMin = 0.0, dx = 0.0;
  int slices = 0;
};

// The camera the slice renderer draws with: the scene's, with the far plane moved behind the
// volume (and the exploded part) where it cuts them. The far plane bounds no ray
// (docs/conventions.md): the slices, like the ray caster's rays and the reference, go through
// the whole volume, and the clip meshes keep their depths there (a face beyond the far plane
// would be clamped to it).
Camera sliceCamera(const Scene& scene, const VolumeData& data);

// The slices span the volume's extent in eye depth (and the exploded part's), from the near
// plane on, dx = render.step_mm apart. Throws std::invalid_argument for a step that would
// need more than 100000 slices.
SliceStack sliceStack(const Scene& scene, const VolumeData& data);

}  // namespace incise::slice
