// Fills hook `clip_intervals` with voxel clipping (paper section 4) in the ray caster: the
// clip volume (render/clip/clip_volume.h) on its own grid, placed by its pose through
// texture coordinates. VoxelBinary (INCISE_CLIP_VOXEL_BINARY): the inside mask, constant on
// each clip voxel (nearest): the ray walks the voxels it crosses (3D DDA) and reads each
// one's mask by its index, so the clip surface sits exactly on the voxel faces. Probing the
// mask at points instead put every other probe exactly on a voxel face whenever the ray
// entered through one (the volume's box faces are clip voxel faces) and the probe spacing
// was half a voxel, and which voxel a point on a face reads is float rounding (issue 11).
// VoxelDistance: the signed distance sampled trilinearly, probed every min(dx, half a clip
// voxel), each change of sign placed on the trilinear zero crossing (false position from the
// probes' bracket; docs/performance.md, "Voxel clipping and bricks"). Both walks read only
// within the clip bounds. Probe keeps the inside, cut the outside (inversion). Distance
// normals: the field's gradient.
#include "common/units.glsl"
layout(binding = UNIT_RAY_CLIP_VOLUME) uniform sampler3D uClipVolume;  // R32F: binary 1 inside / 0 outside (nearest), or signed mm (linear)
uniform mat4 uClipWorldToTex;  // ClipVolume::worldToTexture (pose included)
uniform vec4 uClipVoxel;       // xyz: one clip voxel in texture space (1 / dims), w: pose scale (object mm -> world mm)
uniform int uClipCut;
// Late normals: where a clip-surface model reads the clip surface's normal (skin, the surface
// model), the distance walk computes it after its loop, once per interval that starts on the
// surface, instead of at the crossing inside the loop, whose iterations all carried its six
// reads (llvmpipe runs a loop body's branches masked; docs/performance.md, "Voxel clipping's
// walk"). INCISE_NO_LATE_NORMALS: in the loop. The same point, the same float: the same normal.
// Elsewhere the normal is unused and the compiler drops its reads from the loop already.
#if (defined(INCISE_CLIP_SKIN) || defined(INCISE_CLIP_SURFACE)) && !defined(INCISE_NO_LATE_NORMALS)
#define INCISE_VOXEL_LATE_NORMALS 1
#endif
#if defined(INCISE_FAST_PATHS) && !defined(INCISE_CLIP_VOXEL_BINARY)
// Sphere tracing between the probes: along a unit ray the trilinear field changes by at most
// this factor times its value's distance in mm (render/ray/voxel_clip.cpp: 1 / (sqrt(3) x the
// pose's largest stretch), the distance volume changing by at most one voxel spacing per voxel
// along each axis), so no probe closer than |field| x this can see another sign.
uniform float uClipSafeStep;
#endif

#ifndef INCISE_NO_CLIP_BOUNDS
// The clip bounds (render/ray/voxel_clip.cpp): the box in clip texture coordinates outside
// which every read of the clip volume says "outside" (the voxels inside the clip object, one
// voxel wider for the mask's rounding, two for the trilinear field's cells; unbounded on a
// side where they touch the grid's edge, which GL_CLAMP_TO_EDGE repeats; no inside voxel: a
// point far outside the grid). No read is needed there: the walks below start at the box and
// stop past it, in the same state and on the same probes or voxel faces as walking the whole
// ray, so the intervals are the same bit for bit (INCISE_NO_CLIP_BOUNDS walks the whole ray,
// for the A/B).
uniform vec3 uClipInsideLo, uClipInsideHi;

// The t range [e0, e1] of the ray tcO + t tcD (clip texture coordinates) in the clip bounds.
bool clipInsideSpan(vec3 tcO, vec3 tcD, out float e0, out float e1) {
  e0 = -3.0e38;
  e1 = 3.0e38;
  for (int k = 0; k < 3; ++k) {
    if (tcD[k] == 0.0) {
      if (tcO[k] < uClipInsideLo[k] || tcO[k] > uClipInsideHi[k]) return false;
      continue;
    }
    const float ta = (uClipInsideLo[k] - tcO[k]) / tcD[k], tb = (uClipInsideHi[k] - tcO[k]) / tcD[k];
    e0 = max(e0, min(ta, tb));
    e1 = min(e1, max(ta, tb));
  }
  return e1 >= e0;
}
#endif

// The normal of an interval starting on the clip surface at t (ray o + t d): with late normals
// a placeholder that visibleIntervals fills after the walk.
#ifdef INCISE_VOXEL_LATE_NORMALS
#define INCISE_CLIP_START_NORMAL(t) vec4(0.0, 0.0, 0.0, 1.0)
#else
#define INCISE_CLIP_START_NORMAL(t) vec4(clipFieldNormal(o + (t) * d), 1.0)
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
  float start = a;
  int m = 0;
#ifdef INCISE_NO_CLIP_BOUNDS
  bool visible = (texelFetch(uClipVolume, clamp(cell, ivec3(0), dims - 1), 0).r > 0.5) != cut;
#else
  float e0, e1;
  if (!clipInsideSpan((uClipWorldToTex * vec4(o, 1.0)).xyz, mat3(uClipWorldToTex) * d, e0, e1) || e1 < a || e0 > b) {
    if (cut && b > a) INCISE_CLIP_EMIT(a, b, vec4(0.0));  // no voxel of the mask on the ray: all outside
    return m;
  }
  bool visible = cut;  // outside the bounds: outside
  if (e0 > a) {
    // Jump to the voxel the walk is in at e0: per axis, the first of its voxels whose exit
    // face lies past e0, with that face's t from the walk's own formula (the same float).
    for (int k = 0; k < 3; ++k) {
      if (gD[k] == 0.0) continue;
      const int off = gD[k] > 0.0 ? 1 : 0, c0 = cell[k];
      int c = int(floor(g0[k] + (e0 - a) * gD[k]));
      c = stepDir[k] > 0 ? max(c, c0) : min(c, c0);
      for (int r = 0; r < 3 && a + (float(c + off) - g0[k]) / gD[k] <= e0; ++r) c += stepDir[k];
      for (int r = 0; r < 3 && c != c0 && a + (float(c - stepDir[k] + off) - g0[k]) / gD[k] > e0; ++r)
        c -= stepDir[k];
      cell[k] = c;
      tFace[k] = a + (float(c + off) - g0[k]) / gD[k];
    }
  } else {
    visible = (texelFetch(uClipVolume, clamp(cell, ivec3(0), dims - 1), 0).r > 0.5) != cut;
  }
#endif
  for (int s = 0; s < maxSteps; ++s) {
    const int k = tFace.x <= tFace.y ? (tFace.x <= tFace.z ? 0 : 2) : (tFace.y <= tFace.z ? 1 : 2);
    const float t = tFace[k];
    if (!(t < b)) break;
#ifndef INCISE_NO_CLIP_BOUNDS
    if (t > e1 && visible == cut) break;  // every voxel from here on is outside: no change left
#endif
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
int visibleIntervalsWalk(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS]);
int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS]) {
  const int m = visibleIntervalsWalk(o, d, a, b, iv, n0);
#ifdef INCISE_VOXEL_LATE_NORMALS
  for (int i = 0; i < m; ++i)
    if (n0[i].w > 0.5) n0[i] = vec4(clipFieldNormal(o + iv[i].x * d), 1.0);
#endif
  return m;
}
int visibleIntervalsWalk(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS]) {
  const bool cut = (uClipCut != 0) != gClipInvert;  // the exploded view's removed part swaps them
  const float dx = ray.viewport.z;
  // The map is affine: march in clip texture space (one multiply-add per probe).
  const vec3 tcO = (uClipWorldToTex * vec4(o, 1.0)).xyz, tcD = mat3(uClipWorldToTex) * d;
  float start = a;
  vec4 startNormal = vec4(0.0);
  int m = 0;
  // Probe at the clip texture's own spacing too (issue 11): at most half a clip voxel per
  // axis between probes, so a structure one clip voxel thin is not stepped over when the
  // volume step dx is larger. Bisection then places each crossing.
  const vec3 perAxis = abs(tcD) / uClipVoxel.xyz;  // clip voxels per mm along the ray, per axis
  const float h = min(dx, 0.5 / max(max(perAxis.x, perAxis.y), max(perAxis.z, 1.0e-6)));
  const int n = max(1, int(ceil((b - a) / h - 1.0e-5)));
  // The probes read: sFirst .. sLast of 0 .. n (probe s at a + s h, probe n at b), the state
  // before sFirst that of probe sFirst - 1 at tPrev.
  int sFirst = 1, sLast = n;
  float tPrev = a, fieldPrev = 0.0;  // the field at tPrev where it was read (prevRead)
  bool visible, prevRead = true;
#ifdef INCISE_NO_CLIP_BOUNDS
  fieldPrev = clipFieldAt(tcO + a * tcD);
  visible = (fieldPrev < 0.0) != cut;
#else
  float e0, e1;
  if (!clipInsideSpan(tcO, tcD, e0, e1) || e1 < a || e0 > b) {
    if (cut && b > a) INCISE_CLIP_EMIT(a, b, startNormal);  // the field is outside all along the ray
    return m;
  }
  // Probes before the bounds read outside, and so do those past them (one probe of margin).
  const int j0 = int(clamp(floor((e0 - a) / h) - 1.0, 0.0, float(n - 1)));
  if (j0 > 0) {
    visible = cut;
    tPrev = a + float(j0) * h;
    prevRead = false;
    sFirst = j0 + 1;
  } else {
    fieldPrev = clipFieldAt(tcO + a * tcD);
    visible = (fieldPrev < 0.0) != cut;
  }
  sLast = int(clamp(ceil((e1 - a) / h) + 1.0, float(sFirst), float(n)));
#endif
#ifdef INCISE_NO_FLAT_BISECTION
  for (int s = sFirst; s <= sLast; ++s) {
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
        startNormal = INCISE_CLIP_START_NORMAL(tc);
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
    const int skip = min(int(abs(field) * uClipSafeStep / h), sLast - 1 - s);
    if (skip > 0) {
      s += skip;
      tPrev = a + float(s) * h;
    }
#endif
  }
#else
  // The same probes and crossings in one loop, one clip texture read per iteration: a probe,
  // or one step of placing the crossing under way. Nested in the probe loop, a bisection ran
  // for llvmpipe's whole SIMD group each time any one of its rays crossed the clip surface, once
  // per distinct crossing; here each ray pays for its own crossings only (INCISE_NO_FLAT_BISECTION
  // compiles the nest back in: with INCISE_NO_FALSE_POSITION the reads are at the same t in the
  // same order, and the intervals bit for bit the nest's).
  // False position (INCISE_NO_FALSE_POSITION: 16 bisection steps instead): each step reads the
  // field where the line through the bracket's ends crosses zero (Illinois: the end kept twice
  // in a row has its value halved, so both ends move; a bisection step where the line's zero
  // falls outside); done when the field read is within tol of its zero along the line's slope,
  // or after 8 steps. The bracket is the bisection's, and so is the crossing to tol (h / 4096:
  // 16 bisection steps placed it to h / 2^17). Where the field at the bracket's old end was not
  // read (a probe skipped by sphere tracing, or before the clip bounds) it is read first, so
  // that the crossing depends on the bracket alone, as the bisection's did: the same with and
  // without the fast paths and the clip bounds.
  int s = sFirst, k = -1;  // the next probe; the step of placing the crossing (-1: probing)
  float t0 = 0.0, t1 = 0.0, tProbe = tPrev, fieldProbe = 0.0;
#ifndef INCISE_NO_FALSE_POSITION
  float f0 = 0.0, f1 = 0.0;  // the field at t0 (where f0Known) and t1, Illinois-scaled
  bool f0Known = false;
  int kept = 0;  // the end the last step kept: -1 t0, 1 t1, 0 none yet
  const float tol = h * (1.0 / 4096.0);
#endif
  for (int it = 0; it < 17 * n + 1; ++it) {  // n probes and at most n crossings of 16 steps
    float tq;
    if (k < 0) {
      if (s > sLast) break;
      tq = s == n ? b : a + float(s) * h;
    } else {
      tq = 0.5 * (t0 + t1);
#ifndef INCISE_NO_FALSE_POSITION
      if (!f0Known) {
        tq = t0;
      } else {
        const float line = t1 - f1 * (t1 - t0) / (f1 - f0);
        if (line > t0 && line < t1) tq = line;
      }
#endif
    }
    const float field = clipFieldAt(tcO + tq * tcD);
    const bool now = (field < 0.0) != cut;
    if (k < 0) {
      tProbe = tq;
      fieldProbe = field;
      if (now != visible) {  // t0 keeps the old state, t1 the new one
        t0 = tPrev;
        t1 = tq;
        k = 0;
#ifndef INCISE_NO_FALSE_POSITION
        f0 = fieldPrev;
        f0Known = prevRead;
        f1 = field;
        kept = 0;
#endif
        continue;
      }
      fieldPrev = field;
      prevRead = true;
    } else {
#ifdef INCISE_NO_FALSE_POSITION
      if (now == visible) t0 = tq; else t1 = tq;
      if (++k < 16) continue;
      const float tc = 0.5 * (t0 + t1);
#else
      if (!f0Known) {  // the bracket's old end was not read (skipped, or before the clip bounds)
        f0 = field;
        f0Known = true;
        continue;
      }
      const float slope = abs(f1 - f0) / (t1 - t0);
      if (now == visible) {
        t0 = tq;
        f0 = field;
        f0Known = true;
        if (kept == 1) f1 *= 0.5;
        kept = 1;
      } else {
        t1 = tq;
        f1 = field;
        if (kept == -1) f0 *= 0.5;
        kept = -1;
      }
      if (++k < 8 && !(abs(field) <= slope * tol)) continue;
      const float tc = tq;
#endif
      if (!visible) {
        start = tc;
        startNormal = INCISE_CLIP_START_NORMAL(tc);
      } else if (tc > start) {
        INCISE_CLIP_EMIT(start, tc, startNormal);
      }
      visible = !visible;
      k = -1;
      fieldPrev = fieldProbe;
      prevRead = true;
    }
    tPrev = tProbe;
#ifdef INCISE_FAST_PATHS
    const int skip = min(int(abs(fieldProbe) * uClipSafeStep / h), sLast - 1 - s);
    if (skip > 0) {
      s += skip;
      tPrev = a + float(s) * h;
      prevRead = false;
    }
#endif
    ++s;
  }
#endif
  if (visible && b > start) {
    INCISE_CLIP_EMIT(start, b, startNormal);
  }
  return m;
}
#endif

// The n0 the walk gave the interval starting at ta (shaders/ray/bricks.glsl keeps only the
// intervals between its draws): the clip-surface normal there, computed as the walk did (the
// same point, the same float), where the interval starts on the clip surface; a mask has none.
vec4 clipStartNormal(vec3 o, vec3 d, float ta, bool onSurface) {
#ifdef INCISE_CLIP_VOXEL_BINARY
  return vec4(0.0);
#else
  return onSurface ? vec4(clipFieldNormal(o + ta * d), 1.0) : vec4(0.0);
#endif
}

#if defined(INCISE_CLIP_IMPREGNATION) || defined(INCISE_CLIP_FADE)
float clipDistance(vec3 p) { return clipField(p); }
vec3 clipDistanceNormal(vec3 p) { return clipFieldNormal(p); }
#endif
