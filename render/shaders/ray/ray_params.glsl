// The ray caster's per-frame parameters. Mirror of RayParamsGpu in render/ray/ray_renderer.cpp
// (std140; its size and offsets are static_asserted there). Frames: docs/conventions.md.
#include "common/units.glsl"
layout(std140, binding = BLOCK_RAY_PARAMS) uniform RayParams {
  mat4 worldToTex;  // world (mm) -> volume texture coordinates (index + 0.5) / dims
  vec4 eye;         // xyz: the eye; orthographic: the centre of the eye plane
  vec4 forward;     // xyz: unit view direction
  vec4 right;       // xyz: unit image x axis
  vec4 up;          // xyz: unit image y axis (toward row 0)
  vec4 projection;  // x: tan(fovY / 2), y: aspect (w / h), z: orthographic height mm, w: near mm
  vec4 viewport;    // x: width, y: height (pixels), z: dx (mm), w: early-termination transmittance
  vec4 background;  // rgb: background colour, seen through the final transmittance
  vec4 transfer;    // x: window low end, y: 1 / window width (both in texel units: physical =
                    // texel * scale + offset folded in, render/common/volume_textures.h), z: table size
  vec4 bricks;      // xyz: volume dims / brick size, w: 1 to skip empty bricks (uOccupancy)
} ray;
