// Fills hook `gradient` from the packed value + gradient texture (render/ray/shading.cpp, the
// ray caster's fast path for precomputed gradients): bound as uVolume, r the texel value that
// classify reads, gba the world gradient at the voxel centres, sampled trilinearly, stored as
// g = gba * uPackedGradient.x + uPackedGradient.y (float: as is; 16-bit normalized: scaled by
// the largest component). The fetch is the one classify made at the same point (the driver
// merges identical fetches), so a lit sample reads the volume once.
#include "common/optical_model.glsl"
// INCISE_PACKED_RGBA8 (opt-in, RayRenderer::setDiagnosticDefines / bench_table1 --defines): for
// 8-bit data in native textures the texture is RGBA8 instead of RGBA16 (render/ray/shading.cpp
// reads the uniform's name): the same decode, 4 instead of 8 B/voxel, shaded frames 1.1-1.2x
// faster on llvmpipe, which filters 8-bit formats with 8-bit weights and results, so the
// image moves by RMSE 2.5e-3 - 5e-3, max 0.085 on the engine and bonsai (docs/performance.md,
// "Lit frames (session 6)"): beyond every bound the tests hold the renderer to, not a default.
#ifdef INCISE_PACKED_RGBA8
uniform vec2 uPackedGradient8;
#define uPackedGradient uPackedGradient8
#else
uniform vec2 uPackedGradient;
#endif
vec3 volumeGradient(vec3 tex) { return texture(uVolume, tex).gba * uPackedGradient.x + uPackedGradient.y; }

// The transparent prefix (session 7, docs/performance.md "Lit frames (session 7)"): ray/raycast.frag's
// marchSteps marches the steps before an interval's first contributing one classified from the
// volume texture (one channel, the same texel values as r here; render/ray/shading.cpp binds it at
// the gradient unit, free with packed gradients) instead of the packed texture's four, then the
// rest as before from that step on. Only where classify is the transfer function of that value
// (not tagged), the gradient is not part of the classification (no gradient opacity) and r holds
// the volume's texel value exactly (not the opt-in RGBA8). INCISE_NO_LIT_PREFIX: no prefix.
#if !defined(INCISE_TAGGING) && !defined(INCISE_GRADIENT_OPACITY) && !defined(INCISE_PACKED_RGBA8) && \
    !defined(INCISE_NO_LIT_PREFIX)
#define INCISE_LIT_PREFIX 1
layout(binding = UNIT_GRADIENT) uniform sampler3D uVolumeScalar;
vec4 classifyScalar(vec3 tex) { return classifyValue(texture(uVolumeScalar, tex).r); }
#endif
