// Fills hook `gradient` from the packed value + gradient texture (render/ray/shading.cpp, the
// ray caster's fast path for precomputed gradients): bound as uVolume, r the texel value that
// classify reads, gba the world gradient at the voxel centres, sampled trilinearly, stored as
// g = gba * uPackedGradient.x + uPackedGradient.y (float: as is; 16-bit normalized: scaled by
// the largest component). The fetch is the one classify made at the same point (the driver
// merges identical fetches), so a lit sample reads the volume once.
#include "common/optical_model.glsl"
uniform vec2 uPackedGradient;
vec3 volumeGradient(vec3 tex) { return texture(uVolume, tex).gba * uPackedGradient.x + uPackedGradient.y; }
