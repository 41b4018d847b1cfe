// Fills hook `gradient` from the precomputed gradient texture (VolumeTextures: world
// gradients at the voxel centres, RGBA32F, sampled trilinearly). Cheaper than six fetches,
// but the interpolated gradient differs from the gradient of the interpolated data.
#include "common/units.glsl"
#include "common/optical_model.glsl"
layout(binding = UNIT_GRADIENT) uniform sampler3D uGradient;
vec3 volumeGradient(vec3 tex) { return texture(uGradient, tex).xyz; }
