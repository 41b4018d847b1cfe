// Fills hook `gradient` from the precomputed gradient texture (VolumeTextures: world
// gradients at the voxel centres, RGBA32F, sampled trilinearly). Cheaper than six fetches,
// but the interpolated gradient differs from the gradient of the interpolated data.
#include "optical_model.glsl"
layout(binding = 2) uniform sampler3D uGradient;
vec3 volumeGradient(vec3 tex) { return texture(uGradient, tex).xyz; }
