// The slice renderer's per-frame parameters, read by the slices (slice/slice.vert,
// slice/slice.frag) and the surface model's layer (slice/clip_surface_layer.frag). Mirror of
// SliceParamsGpu in render/slice/slice_params.h (std140; size and offsets static_asserted
// there). Frames: docs/conventions.md. Also the volume and transfer textures and the shared
// transfer lookup (common/classify_tf.glsl) on this block's window mapping.
#include "common/units.glsl"
layout(std140, binding = BLOCK_SLICE_PARAMS) uniform SliceParams {
  mat4 projection;     // eye -> clip coordinates
  mat4 viewToWorld;    // eye (mm) -> world (mm)
  mat4 worldToTex;     // world (mm) -> volume texture coordinates (index + 0.5) / dims
  mat4 windowToWorld;  // inverse(projection * view): NDC -> world
  vec4 eye;            // xyz: the eye; w: 1 orthographic, 0 perspective
  vec4 forward;        // xyz: unit view direction; w: dx, the slice distance along it (mm)
  vec4 halfSize;       // xy: perspective half size per mm of depth (tan(fovY/2) aspect, tan(fovY/2)); zw: orthographic half size (mm)
  vec4 explode;        // xyz: exploded view offset of the clipped-away part (mm); w: 1 exploded, 0 not
  vec4 transfer;       // x: window low end (physical), y: 1 / window width, z: table size
  vec4 viewport;       // x: width, y: height (pixels)
} slice;

bool sliceOrthographic() { return slice.eye.w != 0.0; }

#ifndef INCISE_SLICE_NO_VOLUME
layout(binding = UNIT_VOLUME) uniform sampler3D uVolume;     // physical values, R32F
layout(binding = UNIT_TRANSFER) uniform sampler1D uTransfer;   // rgb: colour, a: tau per mm (4096 entries)

bool insideVolume(vec3 tex) { return all(greaterThanEqual(tex, vec3(0.0))) && all(lessThanEqual(tex, vec3(1.0))); }

#define INCISE_TRANSFER_MAP slice.transfer
#ifdef INCISE_TAGGING
#include "common/classify_tagged.glsl"
#else
#include "common/classify_tf.glsl"
#endif
#endif
