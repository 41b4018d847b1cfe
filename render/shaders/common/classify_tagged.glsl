// Volume tagging (scene.segments, SegmentStyle) as both GL renderers classify: the transfer
// function sample, then the style of the nearest label (texel floor(index + 0.5) clamped,
// as VolumeData::labelAt): a per-segment transfer function (a layer of the RGBA32F table
// array), a colour override, and its visibility (clipped: tau 0, ghosted: tau times
// ghostOpacity), exactly as the reference's applySegmentStyle. The includer declares
// uVolume and uTransfer and defines INCISE_TRANSFER_MAP (as common/classify_tf.glsl);
// render/common/tagging_block.h binds the rest.
#include "common/units.glsl"
layout(binding = UNIT_LABELS) uniform isampler3D uLabels;
layout(binding = UNIT_TAG_TRANSFER) uniform sampler1DArray uTransferArray;  // layer k: the table of style k-1's tf

// Mirror of SegmentStyleGpu / SegmentStylesGpu in render/common/tagging_block.cpp (std140).
struct SegmentStyleGpu {
  ivec4 info;    // x: label, y: 0 shown / 1 clipped / 2 ghosted, z: tf layer (0: the scene's), w: colour override
  vec4 colour;   // rgb: override colour, a: ghost opacity (extinction multiplier)
  vec4 window;   // x: the style tf's window low end, y: 1 / its window width
};
layout(std140, binding = BLOCK_SEGMENT_STYLES) uniform SegmentStyles {
  SegmentStyleGpu styles[MAX_SEGMENT_STYLES];
  ivec4 count;  // x: styles in use
} tagging;

#ifdef INCISE_SMOOTH_SEGMENTS
// Smooth boundaries (VolumeData::smoothLabelAt): the signed distances (mm) of up to 8
// segments, channels of two RGBA32F textures on the volume grid, sampled trilinearly; the
// most negative wins, else the nearest label unless it is one of them (then background).
layout(binding = UNIT_SEGMENT_DISTANCE0) uniform sampler3D uSegmentDistance0;
layout(binding = UNIT_SEGMENT_DISTANCE1) uniform sampler3D uSegmentDistance1;
uniform ivec4 uDistanceLabels0, uDistanceLabels1;  // the label of each channel, 0: unused

int smoothLabel(vec3 tex, int nearest) {
  const vec4 d0 = texture(uSegmentDistance0, tex), d1 = texture(uSegmentDistance1, tex);
  int best = -1;
  float bestD = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int label = c < 4 ? uDistanceLabels0[c] : uDistanceLabels1[c - 4];
    const float d = c < 4 ? d0[c] : d1[c - 4];
    if (label != 0 && d < bestD) {
      bestD = d;
      best = label;
    }
  }
  if (best >= 0) return best;
  for (int c = 0; c < 8; ++c)
    if ((c < 4 ? uDistanceLabels0[c] : uDistanceLabels1[c - 4]) == nearest && nearest != 0) return 0;
  return nearest;
}
#endif

// The value at tex, the segment style of the label at styleTex (the surface model's layer
// takes its style just behind the clip surface: docs/conventions.md); classify(tex) is both at tex.
vec4 classifyStyled(vec3 tex, vec3 styleTex) {
  const float value = texture(uVolume, tex).r;
  const float n = INCISE_TRANSFER_MAP.z;
  const float u = clamp((value - INCISE_TRANSFER_MAP.x) * INCISE_TRANSFER_MAP.y, 0.0, 1.0);
  vec4 s = texture(uTransfer, (u * (n - 1.0) + 0.5) / n);
  const ivec3 dims = textureSize(uLabels, 0);
#ifdef INCISE_SMOOTH_SEGMENTS
  const int label =
      smoothLabel(styleTex, texelFetch(uLabels, clamp(ivec3(floor(styleTex * vec3(dims))), ivec3(0), dims - 1), 0).r);
#else
  const int label = texelFetch(uLabels, clamp(ivec3(floor(styleTex * vec3(dims))), ivec3(0), dims - 1), 0).r;
#endif
  for (int i = 0; i < tagging.count.x; ++i) {
    if (tagging.styles[i].info.x != label) continue;
    const SegmentStyleGpu st = tagging.styles[i];
    if (st.info.z > 0) {
      const float us = clamp((value - st.window.x) * st.window.y, 0.0, 1.0);
      s = texture(uTransferArray, vec2((us * (n - 1.0) + 0.5) / n, float(st.info.z - 1)));
    }
    if (st.info.w != 0) s.rgb = st.colour.rgb;
    if (st.info.y == 1) s.a = 0.0;
    else if (st.info.y == 2) s.a *= st.colour.a;
    break;
  }
  return s;
}
vec4 classify(vec3 tex) { return classifyStyled(tex, tex); }
