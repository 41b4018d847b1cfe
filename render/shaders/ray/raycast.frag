// The GL ray caster: one ray per pixel, emission-absorption front to back, premultiplied,
// exactly the scheme of render/step_scheme.h and the CPU reference's traceRay. Variants
// differ only in the #define block (render/common/feature_key.cpp) and in the snippets filling the
// hooks below; program.cpp refuses to build with a hook left unfilled.
#include "common/units.glsl"
#include "common/step_alpha.glsl"
#include "ray/ray_params.glsl"

layout(binding = UNIT_VOLUME) uniform sampler3D uVolume;    // texel values: physical = texel * scale + offset (folded into ray.transfer)
layout(binding = UNIT_TRANSFER) uniform sampler1D uTransfer;  // rgb: emission colour, a: extinction tau (1/mm)
// Empty-space skipping (render/common/volume_textures.h): one texel per brick of the volume,
// 0 where every transfer function of the frame has zero extinction at every value a
// trilinear sample inside the brick can take. Skipping whole steps there leaves the image
// bit for bit the same.
layout(binding = UNIT_OCCUPANCY) uniform sampler3D uOccupancy;
layout(location = 0) out vec4 outColour;
#ifdef INCISE_BRICKS
uniform vec3 uBrickTexel;  // one voxel of the brick being drawn (ray/bricks.glsl; the on-the-fly gradient step)
#endif

#ifndef MAX_INTERVALS
#error "MAX_INTERVALS comes from the variant's #define block (render/common/feature_key.cpp)"
#endif
// clip-one-interval (a half-space, a convex probe): the one visible interval is marched by the
// nest below as the unclipped program marches [a, b]. INCISE_NO_ONE_INTERVAL (bench_table1
// --ab-defines) keeps two intervals as the one-shape program does; with INCISE_NO_ONE_SHAPE_NEST
// too, in the flat loop, the session-4 program.
#if defined(INCISE_CLIP_ONE_INTERVAL) && defined(INCISE_NO_ONE_INTERVAL)
#undef MAX_INTERVALS
#define MAX_INTERVALS 2
#endif
// Lit samples apart (session 7, docs/performance.md "Lit frames (session 7)"), with on-the-fly
// gradients: the nest's inner loop (marchSteps) classifies steps until one contributes, and the
// six fetches of the central differences and Blinn-Phong run outside it, once per contributing
// sample. llvmpipe runs every branch of an `if` for the whole SIMD group (masked), so in one loop
// they cost every step; apart, a group pays them as often as its lane with the most contributing
// samples (on-the-fly shaded frames 1.2-1.4x faster). Not with precomputed gradients (the
// packed texture's one fetch serves both; apart, 1.1-1.4x slower, whether the contributing step
// fetched the packed texel again or kept the one classify read) or gradient opacity
// (every sample needs the gradient); the flat loop, bricks and fade / explode march in their own
// loops, as before. INCISE_NO_LIT_SPLIT: one loop, as before.
#if defined(INCISE_SHADING) && defined(INCISE_FAST_PATHS) && !defined(INCISE_GRADIENT_TEXTURE) && \
    !defined(INCISE_GRADIENT_OPACITY) && !defined(INCISE_NO_LIT_SPLIT)
#define INCISE_LIT_SPLIT 1
#endif

// Benchmark diagnostics (RayRenderer::setDiagnosticDefines; bench_table1 --count-steps): with
// INCISE_COUNT_STEPS the pixel's colour is its ray's counts instead: samples classified, loop
// steps (brick skips included), samples lit, clip texture reads (voxel clipping). Off, the
// counting lines are empty.
// What a pixel costs before its samples (docs/performance.md, "What a pixel costs"; bench_table1
// --ab-defines, never in a product program): INCISE_FLOOR_WRITE writes the background at once,
// INCISE_FLOOR_SETUP after the primary ray and its volume interval, INCISE_FLOOR_INTERVALS after
// the clip intervals too; INCISE_FLOOR_TRANSPARENT marches every sample as usual but lets none
// contribute (a transparent transfer function that empty-space skipping does not know of).
#ifdef INCISE_COUNT_STEPS
vec4 gCounts = vec4(0.0);
#define INCISE_COUNT(k) gCounts[k] += 1.0
#else
#define INCISE_COUNT(k)
#endif

#ifdef INCISE_GRADIENT_OPACITY
uniform float uOpacityPerGradient;  // scale / window: extinction x clamp(|grad| x this, 0, 1)
#endif

// HOOK: classify - defines `vec4 classify(vec3 tex)`: emission colour (rgb) and extinction tau per mm (a) of the volume at texture coordinate tex, after volume tagging if the variant has it.

// A clip snippet that finds more visible intervals than MAX_INTERVALS calls intervalsDropped();
// the pixel is counted once (RenderReport::intervalOverflowPixels), never silently wrong.
layout(binding = ATOMIC_RAY_INTERVAL_OVERFLOW, offset = 0) uniform atomic_uint uIntervalOverflow;
bool gIntervalsDropped = false;
void intervalsDropped() { gIntervalsDropped = true; }

// Set by the exploded view (hook clip_parts) while it asks for the clipped-away part: clip
// snippets that draw it (analytic, voxel) swap probe and cut while it is true.
bool gClipInvert = false;
// The start of the interval being integrated (xyz, world) when it lies on a clip surface (w
// 1, else 0) and the surface normal there: clip snippets whose impregnation distance is
// measured along the ray from that boundary (ray-depth) read them.
vec4 gClipEntry = vec4(0.0);
vec3 gClipEntryNormal = vec3(0.0, 0.0, 1.0);

// HOOK: clip_intervals - defines `int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS])`: the sorted, disjoint, non-empty parts of [a, b] to integrate along the world ray o + t d (|d| = 1, t in mm), in iv[0 .. count-1]; returns count (0 .. MAX_INTERVALS), calling intervalsDropped() when it had to drop one. n0[i].xyz is the unit clip-surface normal at iv[i].x and n0[i].w 1 when that start lies on a clip surface (0 where it is the volume's entry or the near plane). Probe/cut and union/intersection are the snippet's business. With INCISE_CLIP_IMPREGNATION it also defines `float clipDistance(vec3 p)` (signed mm, < 0 inside the combined clip object) and `vec3 clipDistanceNormal(vec3 p)` (its unit gradient).

// HOOK: gradient - defines `vec3 volumeGradient(vec3 tex)`: the data gradient in world units (value per mm) at texture coordinate tex, as VolumeData::gradient (central differences of one voxel in index space, or the precomputed texture). Only shading variants call it.

// HOOK: clip_surface - defines `vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit)`: the lit colour of a volume sample given its unlit emission `colour` and its volume-lit colour (paper 5.2-5.4: skin on the first step of an interval that starts on a clip surface, `skin`, with normal clipNormal; the impregnation layer's weighted mix; otherwise volumeLit), and `vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n, float len)`: premultiplied colour and alpha of the clip surface with normal n drawn at the start of an interval on it of length len, before the volume steps (the surface model, 5.5: its thickness min(dx_srf, len); vec4(0) for the others).

// HOOK: shade - defines `vec3 shadeSample(vec3 p, vec3 tex, vec3 colour, vec3 d, bool skin, vec3 clipNormal)`: the colour of the volume sample at world p / texture tex with unlit emission `colour` seen along d: Blinn-Phong with the data gradient, then clipSurfaceShade; unshaded variants return `colour` and fetch no gradient.

// The ray through this pixel's centre and the t where integration may start: the near
// plane for both projections, as the CPU reference does.
void primaryRay(out vec3 o, out vec3 d, out float tStart) {
  const vec2 ndc = 2.0 * gl_FragCoord.xy / ray.viewport.xy - 1.0;  // GL rows run bottom-up
#ifdef INCISE_ORTHOGRAPHIC
  const float h = 0.5 * ray.projection.z;
  o = ray.eye.xyz + ndc.x * h * ray.projection.y * ray.right.xyz + ndc.y * h * ray.up.xyz;
  d = ray.forward.xyz;
  tStart = ray.projection.w;  // the near plane, as rasterized clip geometry sees it
#else
  const float t = ray.projection.x;
  o = ray.eye.xyz;
  d = normalize(ray.forward.xyz + ndc.x * t * ray.projection.y * ray.right.xyz + ndc.y * t * ray.up.xyz);
  tStart = ray.projection.w / dot(d, ray.forward.xyz);
#endif
}

// The ray's interval in the volume's extent, the unit cube of texture space (voxel cells,
// index in [-0.5, dim - 0.5]). The map is affine, so t is the same in both spaces.
bool volumeInterval(vec3 oTex, vec3 dTex, out float t0, out float t1) {
  t0 = -3.0e38;
  t1 = 3.0e38;
  for (int k = 0; k < 3; ++k) {
    if (dTex[k] == 0.0) {
      if (oTex[k] < 0.0 || oTex[k] > 1.0) return false;
      continue;
    }
    float ta = (0.0 - oTex[k]) / dTex[k], tb = (1.0 - oTex[k]) / dTex[k];
    t0 = max(t0, min(ta, tb));
    t1 = min(t1, max(ta, tb));
  }
  return t1 > t0;
}

// Whether the brick holding texture coordinate tex is empty (ray.bricks.xyz: bricks per unit
// of texture space, i.e. dims / brick size).
bool brickEmpty(vec3 tex) {
  const ivec3 n = textureSize(uOccupancy, 0);
  const ivec3 b = clamp(ivec3(floor(tex * ray.bricks.xyz)), ivec3(0), n - 1);
  return texelFetch(uOccupancy, b, 0).r == 0.0;
}

// The t where the ray oTex + t dTex leaves the brick holding tex.
float brickExit(vec3 oTex, vec3 dTex, vec3 tex) {
  const vec3 b = floor(tex * ray.bricks.xyz);
  const vec3 lo = b / ray.bricks.xyz, hi = (b + 1.0) / ray.bricks.xyz;
  float t = 3.0e38;
  for (int k = 0; k < 3; ++k) {
    if (dTex[k] > 0.0) t = min(t, (hi[k] - oTex[k]) / dTex[k]);
    else if (dTex[k] < 0.0) t = min(t, (lo[k] - oTex[k]) / dTex[k]);
  }
  return t;
}

// HOOK: clip_parts - fading and exploded views (INCISE_CLIP_FADE / INCISE_CLIP_EXPLODE): defines `void marchParts(vec3 o, vec3 d, float tStart, inout vec3 colour, inout float T)`, the whole ray as the reference's traceFadedOrExploded integrates it (the clipped volume weighted by the fade, the clipped-away part displaced by the explode offset); the default defines nothing.

// The surface model's layer at the start ta of the visible interval [ta, tb] (normal n): the
// material is the volume's value on the clip surface, the segment style that of the label
// just behind it, at the midpoint of the interval's first step, ta + min(dx, tb - ta) / 2
// (docs/conventions.md): on a segment clip object the clip surface is the label map's own
// boundary, where the label a point reads is float rounding. The reference does the same.
vec4 surfaceLayer(vec3 oTex, vec3 dTex, vec3 d, float ta, float tb, vec3 n) {
#ifdef INCISE_CLIP_SURFACE
  const float behind = ta + 0.5 * min(ray.viewport.z, tb - ta);
  return clipSurfaceLayerOf(classifyStyled(oTex + ta * dTex, oTex + behind * dTex), d, n, tb - ta);
#else
  return clipSurfaceLayer(oTex + ta * dTex, d, n, tb - ta);
#endif
}


#ifdef INCISE_BRICKS
#include "ray/bricks.glsl"
#endif

// The nest's inner loop: steps s .. sEnd - 1 of the visible interval [ta, tb] of n steps (the
// last one shortened), from s on (brick skips may leave s past sEnd); false when the ray
// terminated early.
bool marchSteps(inout int s, int sEnd, int n, float ta, float tb, vec3 o, vec3 d, vec3 oTex, vec3 dTex, bool onSurface,
                vec4 startNormal, inout bool probe, inout vec3 colour, inout float T) {
  const float dx = ray.viewport.z;
#ifdef INCISE_LIT_SPLIT
  while (s < sEnd) {
    // The steps up to the next contributing one: the same steps, skips and classification as the
    // one loop below (#else), without the lighting.
    vec4 cs = vec4(0.0);
    float t = 0.0, ds = 0.0;
    vec3 tex = vec3(0.0);
    for (; s < sEnd; ++s) {
      INCISE_COUNT(1);
      const float t0 = ta + float(s) * dx;
      ds = (s == n - 1) ? (tb - t0) : dx;
      t = t0 + 0.5 * ds;
      tex = oTex + t * dTex;
      if (probe && brickEmpty(tex)) {
        const int next = int(ceil((brickExit(oTex, dTex, tex) - ta) / dx - 0.5));
        s = max(s, next - 1);
        continue;
      }
      INCISE_COUNT(0);
      cs = classify(tex);
#ifdef INCISE_FLOOR_TRANSPARENT
      cs.a = cs.a > 1.0e30 ? cs.a : 0.0;
#endif
      probe = ray.bricks.w > 0.5 && !(cs.a > 0.0);
      if (cs.a > 0.0) break;
    }
    if (s >= sEnd) break;
    // Step s contributes: lit and added as the one loop does.
    INCISE_COUNT(2);
    const vec3 c = shadeSample(o + t * d, tex, cs.rgb, d, onSurface && s == 0, startNormal.xyz);
    const float alpha = stepAlpha(cs.a * ds);
    colour += T * alpha * c;
    T *= 1.0 - alpha;
    if (!(T > ray.viewport.w)) return false;  // early ray termination, as the reference tests it
    ++s;
  }
  return true;
#else
#ifdef INCISE_LIT_PREFIX
  // The transparent prefix (ray/gradient_packed.glsl): the steps before the first contributing one,
  // classified from the one-channel volume texture; that step and the rest by the loop below.
  for (; s < sEnd; ++s) {
    INCISE_COUNT(1);
    const float t0 = ta + float(s) * dx;
    const float ds = (s == n - 1) ? (tb - t0) : dx;
    const float t = t0 + 0.5 * ds;
    const vec3 tex = oTex + t * dTex;
    if (probe && brickEmpty(tex)) {
      const int next = int(ceil((brickExit(oTex, dTex, tex) - ta) / dx - 0.5));
      s = max(s, next - 1);
      continue;
    }
    INCISE_COUNT(0);
    vec4 cs = classifyScalar(tex);
#ifdef INCISE_FLOOR_TRANSPARENT
    cs.a = cs.a > 1.0e30 ? cs.a : 0.0;
#endif
    probe = ray.bricks.w > 0.5 && !(cs.a > 0.0);
    if (cs.a > 0.0) {
#ifdef INCISE_COUNT_STEPS
      gCounts[0] -= 1.0;  // counted again below
      gCounts[1] -= 1.0;
#endif
      break;
    }
  }
#endif
  for (; s < sEnd; ++s) {
    INCISE_COUNT(1);
    const float t0 = ta + float(s) * dx;
    const float ds = (s == n - 1) ? (tb - t0) : dx;
    const float t = t0 + 0.5 * ds;
    const vec3 tex = oTex + t * dTex;
    if (probe && brickEmpty(tex)) {
      // Every step whose midpoint lies in this brick is transparent: go on with the
      // first one whose midpoint is at or past the brick's exit.
      const int next = int(ceil((brickExit(oTex, dTex, tex) - ta) / dx - 0.5));
      s = max(s, next - 1);
      continue;
    }
    INCISE_COUNT(0);
    vec4 cs = classify(tex);
#ifdef INCISE_FLOOR_TRANSPARENT
    cs.a = cs.a > 1.0e30 ? cs.a : 0.0;
#endif
#ifdef INCISE_GRADIENT_OPACITY
    cs.a *= clamp(length(volumeGradient(tex)) * uOpacityPerGradient, 0.0, 1.0);
#endif
    probe = ray.bricks.w > 0.5 && !(cs.a > 0.0);
    if (!(cs.a > 0.0)) continue;  // no extinction, no emission: nothing to light or add
    INCISE_COUNT(2);
    const vec3 c = shadeSample(o + t * d, tex, cs.rgb, d, onSurface && s == 0, startNormal.xyz);
    const float alpha = stepAlpha(cs.a * ds);
    colour += T * alpha * c;
    T *= 1.0 - alpha;
    if (!(T > ray.viewport.w)) return false;  // early ray termination, as the reference tests it
  }
  return true;
#endif
}


void main() {
#ifdef INCISE_FLOOR_WRITE
  outColour = vec4(ray.background.rgb, 1.0);
  return;
#endif
  vec3 o, d;
  float tStart;
  primaryRay(o, d, tStart);
#ifdef INCISE_SHADE_PER_RAY
  shadeBeginRay(d);
#endif
#if defined(INCISE_CLIP_FADE) || defined(INCISE_CLIP_EXPLODE)
  {
    vec3 colourParts = vec3(0.0);
    float tParts = 1.0;
    marchParts(o, d, tStart, colourParts, tParts);
    if (gIntervalsDropped) atomicCounterIncrement(uIntervalOverflow);
    outColour = vec4(colourParts + tParts * ray.background.rgb, 1.0);
    return;
  }
#endif
#ifdef INCISE_BRICKS
  marchBrick(o, d, tStart);  // a volume beyond the 3D texture limit: one draw per brick
  return;
#endif
  const vec3 oTex = (ray.worldToTex * vec4(o, 1.0)).xyz;
  const vec3 dTex = mat3(ray.worldToTex) * d;
  const float dx = ray.viewport.z;
  vec3 colour = vec3(0.0);
  float T = 1.0;
  float a, b;
#ifdef INCISE_FLOOR_SETUP
  outColour = vec4(ray.background.rgb + (volumeInterval(oTex, dTex, a, b) && b > max(a, tStart) ? 1.0e-30 : 0.0), 1.0);
  return;
#endif
  if (volumeInterval(oTex, dTex, a, b)) {
    a = max(a, tStart);
    if (b > a) {
      vec2 iv[MAX_INTERVALS];
      vec4 n0[MAX_INTERVALS];
      const int count = visibleIntervals(o, d, a, b, iv, n0);
      if (gIntervalsDropped) atomicCounterIncrement(uIntervalOverflow);
#ifdef INCISE_FLOOR_INTERVALS
      outColour = vec4(ray.background.rgb + 1.0e-30 * float(count) * iv[0].x * n0[0].x, 1.0);
      return;
#endif
#if defined(INCISE_FAST_PATHS) && defined(INCISE_CLIP) && MAX_INTERVALS > 1 && !defined(INCISE_CLIP_PLANAR_LAYER) && \
    !(defined(INCISE_CLIP_ONE_SHAPE) && !defined(INCISE_NO_ONE_SHAPE_NEST)) && \
    !(defined(INCISE_CLIP_DEPTH) && !defined(INCISE_NO_DEPTH_NEST)) && \
    !(defined(INCISE_CLIP_VOXEL_DISTANCE) && !defined(INCISE_NO_VOXEL_NEST))
      // One loop over the steps of every clip interval, the next interval taken when one
      // ends: the same steps at the same t as the nest below (#else), which llvmpipe ran
      // 1.1-1.3x slower in clip variants with many intervals (docs/performance.md). llvmpipe
      // runs every branch of an `if` (masked), so here the interval switch costs every step:
      // the nest marches one convex shape's one or two intervals faster (clip-one-shape;
      // INCISE_NO_ONE_SHAPE_NEST gives them this loop again), and the impregnation layer of
      // ray-depth, lit once per interval (INCISE_CLIP_PLANAR_LAYER), is lit in the nest's outer
      // loop. Ray-depth's intervals are marched by the nest too (session 6: 1.15x faster unlit,
      // 1.05x lit on CT, bonsai and engine, frames alternating; INCISE_NO_DEPTH_NEST gives them
      // this loop again), and so are voxel distance's few intervals (8-15% faster unlit on bonsai
      // and engine, docs/performance.md "Voxel clipping's walk"; INCISE_NO_VOXEL_NEST: this loop).
      // Without clipping the one interval's loop is the nest's inner loop already. What is left
      // here: voxel-binary clipping, the torus's span algebra, several shapes.
      int i = -1, s = 0, n = 0;
      float ta = 0.0, tb = 0.0;
      vec4 startNormal = vec4(0.0);
      bool onSurface = false, probe = false;
      while (true) {
        if (s >= n) {
          if (++i >= count) break;
          ta = iv[i].x;
          tb = iv[i].y;
          startNormal = n0[i];
          onSurface = startNormal.w > 0.5;
          gClipEntry = vec4(o + ta * d, startNormal.w);
          gClipEntryNormal = startNormal.xyz;
          if (onSurface) {  // the surface model's lit 2D layer, before the volume steps
            const vec4 srf = surfaceLayer(oTex, dTex, d, ta, tb, startNormal.xyz);
            colour += T * srf.rgb;
            T *= 1.0 - srf.a;
          }
          if (!(T > ray.viewport.w)) break;
          const float len = tb - ta;
          // ceil(len / dx) steps, the last one shortened (see below).
          n = len > 0.0 ? max(1, int(ceil(len / dx - 1.0e-5))) : 0;
          s = 0;
          probe = ray.bricks.w > 0.5;
          continue;
        }
        INCISE_COUNT(1);
        const float t0 = ta + float(s) * dx;
        const float ds = (s == n - 1) ? (tb - t0) : dx;
        const float t = t0 + 0.5 * ds;
        const vec3 tex = oTex + t * dTex;
        if (probe && brickEmpty(tex)) {
          const int next = int(ceil((brickExit(oTex, dTex, tex) - ta) / dx - 0.5));
          s = max(s, next - 1) + 1;
          continue;
        }
        INCISE_COUNT(0);
        vec4 cs = classify(tex);
#ifdef INCISE_FLOOR_TRANSPARENT
        cs.a = cs.a > 1.0e30 ? cs.a : 0.0;
#endif
#ifdef INCISE_GRADIENT_OPACITY
        cs.a *= clamp(length(volumeGradient(tex)) * uOpacityPerGradient, 0.0, 1.0);
#endif
        probe = ray.bricks.w > 0.5 && !(cs.a > 0.0);
        if (cs.a > 0.0) {
          INCISE_COUNT(2);
          const vec3 c = shadeSample(o + t * d, tex, cs.rgb, d, onSurface && s == 0, startNormal.xyz);
          const float alpha = stepAlpha(cs.a * ds);
          colour += T * alpha * c;
          T *= 1.0 - alpha;
          if (!(T > ray.viewport.w)) break;  // early ray termination, as the reference tests it
        }
        ++s;
      }
#else
      bool go = true;
      for (int i = 0; i < count && go; ++i) {
        // Copied out of the array: indexing it per step is slow on SIMD rasterizers (llvmpipe).
        const float ta = iv[i].x, tb = iv[i].y;
        const vec4 startNormal = n0[i];
        const bool onSurface = startNormal.w > 0.5;
        gClipEntry = vec4(o + ta * d, startNormal.w);
        gClipEntryNormal = startNormal.xyz;
#ifdef INCISE_CLIP_PLANAR_LAYER
        clipLayerBegin(-d);  // the impregnation layer's lighting, once per interval
#endif
        if (onSurface) {  // the surface model's lit 2D layer, before the volume steps
          const vec4 srf = surfaceLayer(oTex, dTex, d, ta, tb, startNormal.xyz);
          colour += T * srf.rgb;
          T *= 1.0 - srf.a;
        }
        const float len = tb - ta;
        if (!(T > ray.viewport.w)) break;
        if (!(len > 0.0)) continue;
        // ceil(len / dx) steps, the last one shortened; the epsilon keeps an exact multiple
        // from adding an empty step (float: 1e-5 where the double reference uses 1e-9).
        const int n = max(1, int(ceil(len / dx - 1.0e-5)));
        bool probe = ray.bricks.w > 0.5;  // look at the occupancy after a transparent sample only
        int s = 0;
#ifdef INCISE_CLIP_LAYER_SPLIT
        // The impregnation layer's steps, then the rest of the interval, where no sample lies in
        // the layer (w = 0) and clipSurfaceShade is volumeLit: compiled without the layer's code
        // (gLayerSteps false, folded), which llvmpipe would run on every step (masked).
        gLayerSteps = true;
        if (!marchSteps(s, clipLayerSteps(d, dx, n), n, ta, tb, o, d, oTex, dTex, onSurface, startNormal, probe,
                        colour, T)) {
          go = false;
          break;
        }
        gLayerSteps = false;
#endif
        if (!marchSteps(s, n, n, ta, tb, o, d, oTex, dTex, onSurface, startNormal, probe, colour, T)) go = false;
      }
#endif
    }
  }
  outColour = vec4(colour + T * ray.background.rgb, 1.0);
#ifdef INCISE_COUNT_STEPS
  outColour = gCounts;
#endif
}
