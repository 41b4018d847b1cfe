// Fills hook `clip_intervals` with voxel clipping (paper section 4) in the ray caster: the
// clip volume (render/clip/clip_volume.h) on its own grid, placed by its pose through
// texture coordinates. VoxelBinary (INCISE_CLIP_VOXEL_BINARY): the inside mask, constant on
// each clip voxel (nearest): the ray walks the voxels it crosses (3D DDA) and reads each
// one's mask by its index, so the clip surface sits exactly on the voxel faces. Probing the
// mask at points instead put every other probe exactly on a voxel face whenever the ray
// entered through one (the volume's box faces are clip voxel faces) and the probe spacing
// was half a voxel, and which voxel a point on a face reads is float rounding (issue 11).
// VoxelDistance: the signed distance sampled trilinearly, probed every min(dx, half a clip
// voxel), each change of sign bisected onto the trilinear zero crossing. Probe keeps the
// inside, cut the outside (inversion). Distance normals: the field's gradient.
#include "common/units.glsl"
layout(binding = UNIT_RAY_CLIP_VOLUME) uniform sampler3D uClipVolume;  // R32F: binary 1 inside / 0 outside (nearest), or signed mm (linear)
uniform mat4 uClipWorldToTex;  // ClipVolume::worldToTexture (pose included)
uniform vec4 uClipVoxel;       // xyz: one clip voxel in texture space (1 / dims), w: pose scale (object mm -> world mm)
uniform int uClipCut;
#if defined(INCISE_FAST_PATHS) && !defined(INCISE_CLIP_VOXEL_BINARY)
// Sphere tracing between the probes: along a unit ray the trilinear field changes by at most
// this factor times its value's distance in mm (render/ray/voxel_clip.cpp: 1 / (sqrt(3) x the
// pose's largest stretch), the distance volume changing by at most one voxel spacing per voxel
// along each axis), so no probe closer than |field| x this can see another sign.
uniform float uClipSafeStep;
#endif

// One visible interval into iv / n0, or counted as dropped (intervalsDropped).
#define INCISE_CLIP_EMIT(ta, tb, nrm) \
  if (m < MAX_INTERVALS) {            \
    iv[m] = vec2(ta, tb);             \
    n0[m++] = nrm;                    \
  } else {                            \
    intervalsDropped();               \
  }

float clipFieldAt(vec3 tc) {  // < 0 inside; tc: clip texture coordinates
  INCISE_COUNT(3);
#ifdef INCISE_CLIP_VOXEL_BINARY
  return 0.5 - texture(uClipVolume, tc).r;
#else
  return uClipVoxel.w * texture(uClipVolume, tc).r;
#endif
}
float clipField(vec3 p) { return clipFieldAt((uClipWorldToTex * vec4(p, 1.0)).xyz); }

#include "common/clip_volume_normal.glsl"
// Unit outward normal of the clip surface near p.
vec3 clipFieldNormal(vec3 p) {
  return clipVolumeNormal(uClipVolume, (uClipWorldToTex * vec4(p, 1.0)).xyz, uClipVoxel.xyz, mat3(uClipWorldToTex));
}

#ifdef INCISE_CLIP_VOXEL_BINARY
// The voxels along o + t d, t in [a, b], in order (Amanatides-Woo): in voxel index space
// (texel coordinate tc dims, voxel i spans [i, i + 1)) the ray is g0 + (t - a) gD; each
// voxel's mask is read with texelFetch (outside the grid: the edge voxel, as
// GL_CLAMP_TO_EDGE), and visibility can change only where the ray crosses a voxel face,
// t = a + (face - g0) / gD. The same walk in double: render/reference/same_representation.cpp.
int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS]) {
  const bool cut = (uClipCut != 0) != gClipInvert;  // the exploded view's removed part swaps them
  const ivec3 dims = textureSize(uClipVolume, 0);
  const vec3 gD = (mat3(uClipWorldToTex) * d) * vec3(dims);  // voxels per mm along the ray, per axis
  const vec3 g0 = (uClipWorldToTex * vec4(o + a * d, 1.0)).xyz * vec3(dims);
  ivec3 cell = ivec3(floor(g0));
  const ivec3 stepDir = ivec3(sign(gD));
  vec3 tFace, tDelta;  // the t of the next face crossing per axis, and between crossings
  for (int k = 0; k < 3; ++k) {
    if (gD[k] == 0.0) {
      tFace[k] = 3.0e38;
      tDelta[k] = 3.0e38;
    } else {
      tFace[k] = a + (float(cell[k] + (gD[k] > 0.0 ? 1 : 0)) - g0[k]) / gD[k];
      tDelta[k] = 1.0 / abs(gD[k]);
    }
  }
  // At most one crossing per axis per voxel of extent: a bound on the walk, never reached.
  const int maxSteps = int(dot(abs(gD), vec3(b - a))) + 4;
  bool visible = (texelFetch(uClipVolume, clamp(cell, ivec3(0), dims - 1), 0).r > 0.5) != cut;
  float start = a;
  int m = 0;
  for (int s = 0; s < maxSteps; ++s) {
    const int k = tFace.x <= tFace.y ? (tFace.x <= tFace.z ? 0 : 2) : (tFace.y <= tFace.z ? 1 : 2);
    const float t = tFace[k];
    if (!(t < b)) break;
    cell[k] += stepDir[k];
    tFace[k] = a + (float(cell[k] + (gD[k] > 0.0 ? 1 : 0)) - g0[k]) / gD[k];
    INCISE_COUNT(3);
    const bool now = (texelFetch(uClipVolume, clamp(cell, ivec3(0), dims - 1), 0).r > 0.5) != cut;
    if (now == visible) continue;
    if (now) {
      start = t;
    } else if (t > start) {
      INCISE_CLIP_EMIT(start, t, vec4(0.0));  // a mask has no usable normal: no clip-surface shading
    }
    visible = now;
  }
  if (visible && b > start) {
    INCISE_CLIP_EMIT(start, b, vec4(0.0));
  }
  return m;
}
#else
int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS]) {
  const bool cut = (uClipCut != 0) != gClipInvert;  // the exploded view's removed part swaps them
  const float dx = ray.viewport.z;
  // The map is affine: march in clip texture space (one multiply-add per probe).
  const vec3 tcO = (uClipWorldToTex * vec4(o, 1.0)).xyz, tcD = mat3(uClipWorldToTex) * d;
  float tPrev = a;
  bool visible = (clipFieldAt(tcO + a * tcD) < 0.0) != cut;
  float start = a;
  vec4 startNormal = vec4(0.0);
  int m = 0;
  // Probe at the clip texture's own spacing too (issue 11): at most half a clip voxel per
  // axis between probes, so a structure one clip voxel thin is not stepped over when the
  // volume step dx is larger. Bisection then places each crossing.
  const vec3 perAxis = abs(tcD) / uClipVoxel.xyz;  // clip voxels per mm along the ray, per axis
  const float h = min(dx, 0.5 / max(max(perAxis.x, perAxis.y), max(perAxis.z, 1.0e-6)));
  const int n = max(1, int(ceil((b - a) / h - 1.0e-5)));
  for (int s = 1; s <= n; ++s) {
    const float t = s == n ? b : a + float(s) * h;
    const float field = clipFieldAt(tcO + t * tcD);
    const bool now = (field < 0.0) != cut;
    if (now != visible) {
      float t0 = tPrev, t1 = t;  // bisection: t0 keeps the old state, t1 the new one
      for (int k = 0; k < 16; ++k) {
        const float tm = 0.5 * (t0 + t1);
        if (((clipFieldAt(tcO + tm * tcD) < 0.0) != cut) == visible) t0 = tm; else t1 = tm;
      }
      const float tc = 0.5 * (t0 + t1);
      if (now) {
        start = tc;
        startNormal = vec4(clipFieldNormal(o + tc * d), 1.0);
      } else if (tc > start) {
        INCISE_CLIP_EMIT(start, tc, startNormal);
      }
      visible = now;
    }
    tPrev = t;
#ifdef INCISE_FAST_PATHS
    // Skip the probes that cannot see another sign (clipped-away and visible space far from
    // the clip surface): the same probes at the same t decide every crossing, so the
    // intervals are those of probing each one.
    const int skip = min(int(abs(field) * uClipSafeStep / h), n - 1 - s);
    if (skip > 0) {
      s += skip;
      tPrev = a + float(s) * h;
    }
#endif
  }
  if (visible && b > start) {
    INCISE_CLIP_EMIT(start, b, startNormal);
  }
  return m;
}
#endif

#if defined(INCISE_CLIP_IMPREGNATION) || defined(INCISE_CLIP_FADE)
float clipDistance(vec3 p) { return clipField(p); }
vec3 clipDistanceNormal(vec3 p) { return clipFieldNormal(p); }
#endif
