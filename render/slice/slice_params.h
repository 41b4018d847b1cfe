#pragma once
// The slice renderer's per-frame parameter block: std140 mirror of SliceParams in
// render/shaders/slice/slice_params.glsl (binding block::SliceParams), read by the slices and
// the surface model's clip-surface layer. The one per-slice value, the eye depth zEye, stays
// a uniform.
#include <cstddef>

#include "render/scene.h"
#include "render/slice/slice_stack.h"
#include "render/volume_data.h"

namespace incise::slice {

struct SliceParamsGpu {
  float projection[16];  // eye -> clip
  float viewToWorld[16];
  float worldToTex[16];     // world (mm) -> volume texture coordinates
  float windowToWorld[16];  // inverse(projection * view)
  float eye[4];             // w: 1 orthographic, 0 perspective
  float forward[4];         // w: dx (mm)
  float halfSize[4];        // perspective half size per mm of depth (x, y); orthographic half size (z, w)
  float explode[4];         // offset (mm); w: 1 exploded
  float transfer[4];        // window low, 1 / window, table size
  float viewport[4];        // width, height
};
static_assert(sizeof(SliceParamsGpu) == 4 * 64 + 6 * 16, "SliceParams: std140 size");
static_assert(offsetof(SliceParamsGpu, eye) == 4 * 64 && offsetof(SliceParamsGpu, viewport) == 4 * 64 + 5 * 16,
              "SliceParams: std140 offsets");

// The block for `scene` on `data`'s grid with slice distance `dx` (mm).
SliceParamsGpu sliceParams(const Scene& scene, const VolumeData& data, double dx);

}  // namespace incise::slice
