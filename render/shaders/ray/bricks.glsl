// The ray caster over a bricked volume (INCISE_BRICKS; render/common/bricks.h,
// render/ray/ray_renderer.cpp): one draw per brick, front to back, each fragment marching only
// the steps of its ray whose sample lies in this brick's core, with the brick's textures
// (volume, labels, gradients) bound where the one texture would be. The clip intervals are
// the ray's own, found over the whole volume in every brick's draw (analytic, depth layers, the clip
// volume: textures of their own, not bricked), and the steps are those of the unbricked ray
// (the same t grid, the same ownership test in every draw), so the image is the unbricked
// one up to float rounding. Colour and transmittance carry from draw to draw in uBrickAccum
// (RGBA32F, one texel per pixel): a start draw over the tile sets colour 0 and T 1, each
// brick's draw (scissored to the brick's footprint on the screen) marches, a finish draw over
// the tile writes the composite over the background (the brick draws write no colour).
layout(binding = IMAGE_BRICK_ACCUM, rgba32f) uniform coherent image2D uBrickAccum;
#if (defined(INCISE_CLIP_VOXEL_BINARY) || defined(INCISE_CLIP_VOXEL_DISTANCE)) && defined(INCISE_BRICK_KEEP_INTERVALS)
// An experiment, off (docs/performance.md, "Voxel clipping and bricks"): with
// INCISE_BRICK_KEEP_INTERVALS the start draw walks each ray's clip volume once and keeps its
// intervals here for the brick draws (the normals at their starts recomputed where used,
// clipStartNormal: bit for bit the walk's) instead of every brick's draw walking the ray again.
// The same image, but slower on llvmpipe since the walk got cheap (the clip bounds, false
// position): the image loads and the start draw's walk over every pixel cost more than the
// walks they save. The renderer binds the two images where the program declares them.
#define INCISE_BRICK_INTERVALS 1
#if MAX_INTERVALS > 24
#error "the interval flags hold 8 bits of count and 24 of surface starts"
#endif
layout(binding = IMAGE_BRICK_INTERVALS, rgba32f) uniform coherent image2DArray uBrickIntervals;
layout(binding = IMAGE_BRICK_INTERVAL_FLAGS, r32ui) uniform coherent uimage2D uBrickIntervalFlags;

// The start draw's walk: the ray's intervals over the whole volume into the two images.
void storeRayIntervals(vec3 o, vec3 d, float tStart, ivec2 px) {
  const vec3 oTex = (ray.worldToTex * vec4(o, 1.0)).xyz;
  const vec3 dTex = mat3(ray.worldToTex) * d;
  float a, b;
  uint flags = 0u;
  if (volumeInterval(oTex, dTex, a, b)) {
    a = max(a, tStart);
    if (b > a) {
      vec2 iv[MAX_INTERVALS];
      vec4 n0[MAX_INTERVALS];
      const int count = visibleIntervals(o, d, a, b, iv, n0);
      if (gIntervalsDropped) atomicCounterIncrement(uIntervalOverflow);  // once per pixel
      for (int i = 0; i < count; i += 2) {
        const vec2 second = i + 1 < count ? iv[i + 1] : vec2(0.0);
        imageStore(uBrickIntervals, ivec3(px, i >> 1), vec4(iv[i], second));
      }
      flags = uint(count);
      for (int i = 0; i < count; ++i)
        if (n0[i].w > 0.5) flags |= 256u << uint(i);
    }
  }
  imageStore(uBrickIntervalFlags, px, uvec4(flags));
}
#endif
uniform int uBrickPass;         // 0: start, 1: march this brick, 2: finish
uniform ivec3 uBrickIndex;      // this brick in the grid of bricks
uniform ivec3 uBrickCount;      // bricks per axis
uniform vec3 uBrickCells;       // dims / core: sample tex -> brick coordinate (floor: the owner)
uniform vec3 uBrickScale;       // global texture coordinate -> this brick's: tex * scale + offset
uniform vec3 uBrickOffset;
uniform vec3 uBrickLo, uBrickHi;  // this brick's core in global texture coordinates (outer faces open)

bool brickOwns(vec3 tex) {
  return all(equal(clamp(ivec3(floor(tex * uBrickCells)), ivec3(0), uBrickCount - 1), uBrickIndex));
}

// The t range where the ray oTex + t dTex lies in this brick's core (outer faces open).
bool brickSpan(vec3 oTex, vec3 dTex, out float t0, out float t1) {
  t0 = -3.0e38;
  t1 = 3.0e38;
  for (int k = 0; k < 3; ++k) {
    if (dTex[k] == 0.0) {
      if (oTex[k] < uBrickLo[k] || oTex[k] > uBrickHi[k]) return false;
      continue;
    }
    const float ta = (uBrickLo[k] - oTex[k]) / dTex[k], tb = (uBrickHi[k] - oTex[k]) / dTex[k];
    t0 = max(t0, min(ta, tb));
    t1 = min(t1, max(ta, tb));
  }
  return t1 >= t0;
}

void marchBrick(vec3 o, vec3 d, float tStart) {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  if (uBrickPass == 0) {
    imageStore(uBrickAccum, px, vec4(0.0, 0.0, 0.0, 1.0));
#ifdef INCISE_BRICK_INTERVALS
    storeRayIntervals(o, d, tStart, px);
#endif
    outColour = vec4(0.0);  // masked off
    return;
  }
  const vec4 acc = imageLoad(uBrickAccum, px);
  if (uBrickPass == 2) {
    outColour = vec4(acc.rgb + acc.a * ray.background.rgb, 1.0);
    return;
  }
  vec3 colour = acc.rgb;
  float T = acc.a;
  const vec3 oTex = (ray.worldToTex * vec4(o, 1.0)).xyz;
  const vec3 dTex = mat3(ray.worldToTex) * d;
  const float dx = ray.viewport.z;
  float a, b, s0, s1;
  if (T > ray.viewport.w && volumeInterval(oTex, dTex, a, b)) {
    a = max(a, tStart);
    if (b > a && brickSpan(oTex, dTex, s0, s1) && s1 >= a - dx && s0 <= b + dx) {
#ifdef INCISE_BRICK_INTERVALS
      const uint flags = imageLoad(uBrickIntervalFlags, px).r;  // the start draw's walk
      const int count = int(flags & 255u);
#else
      // The ray's first sample decides which draw counts an interval overflow (one per pixel).
      const bool counts = brickOwns(oTex + a * dTex);
      vec2 iv[MAX_INTERVALS];
      vec4 n0[MAX_INTERVALS];
      const int count = visibleIntervals(o, d, a, b, iv, n0);
      if (gIntervalsDropped && counts) atomicCounterIncrement(uIntervalOverflow);
#endif
      for (int i = 0; i < count; ++i) {
#ifdef INCISE_BRICK_INTERVALS
        const vec4 pair = imageLoad(uBrickIntervals, ivec3(px, i >> 1));
        const float ta = (i & 1) == 0 ? pair.x : pair.z, tb = (i & 1) == 0 ? pair.y : pair.w;
        if (tb < s0 - dx) continue;  // before this brick: another draw's
        if (ta > s1 + dx) break;     // past it: later draws'
        const vec4 startNormal = clipStartNormal(o, d, ta, (flags & (256u << uint(i))) != 0u);
        const bool onSurface = startNormal.w > 0.5;
        gClipEntry = vec4(o + ta * d, startNormal.w);
        gClipEntryNormal = startNormal.xyz;
#else
        const float ta = iv[i].x, tb = iv[i].y;
        const vec4 startNormal = n0[i];
        const bool onSurface = startNormal.w > 0.5;
        gClipEntry = vec4(o + ta * d, startNormal.w);
        gClipEntryNormal = startNormal.xyz;
        if (tb < s0 - dx) continue;  // before this brick: another draw's
        if (ta > s1 + dx) break;     // past it: later draws'
#endif
        if (onSurface && brickOwns(oTex + ta * dTex)) {  // the surface model's layer, where it lies
#ifdef INCISE_CLIP_SURFACE  // its segment style behind the surface, as raycast.frag's surfaceLayer
          const vec3 texTa = (oTex + ta * dTex) * uBrickScale + uBrickOffset;
          const vec3 texBehind = (oTex + (ta + 0.5 * min(dx, tb - ta)) * dTex) * uBrickScale + uBrickOffset;
          const vec4 srf = clipSurfaceLayerOf(classifyStyled(texTa, texBehind), d, startNormal.xyz, tb - ta);
#else
          const vec4 srf = clipSurfaceLayer((oTex + ta * dTex) * uBrickScale + uBrickOffset, d, startNormal.xyz, tb - ta);
#endif
          colour += T * srf.rgb;
          T *= 1.0 - srf.a;
        }
        if (!(T > ray.viewport.w)) break;
        const float len = tb - ta;
        if (!(len > 0.0)) continue;
        const int n = max(1, int(ceil(len / dx - 1.0e-5)));
        // The steps whose midpoints may lie in the core, one more each side for rounding;
        // brickOwns decides each.
        const float lo = clamp((s0 - ta) / dx, -2.0, float(n) + 2.0), hi = clamp((s1 - ta) / dx, -2.0, float(n) + 2.0);
        const int sa = max(0, int(floor(lo)) - 1);
        const int sb = min(n - 1, int(ceil(hi)) + 1);
        bool probe = ray.bricks.w > 0.5;
        for (int s = sa; s <= sb; ++s) {
          const float t0 = ta + float(s) * dx;
          const float ds = (s == n - 1) ? (tb - t0) : dx;
          const float t = t0 + 0.5 * ds;
          const vec3 tex = oTex + t * dTex;
          if (!brickOwns(tex)) continue;
          if (probe && brickEmpty(tex)) {  // the occupancy grid is global (one texture)
            const int next = int(ceil((brickExit(oTex, dTex, tex) - ta) / dx - 0.5));
            s = max(s, next - 1);
            continue;
          }
          const vec3 texB = tex * uBrickScale + uBrickOffset;
          vec4 cs = classify(texB);
#ifdef INCISE_GRADIENT_OPACITY
          cs.a *= clamp(length(volumeGradient(texB)) * uOpacityPerGradient, 0.0, 1.0);
#endif
          probe = ray.bricks.w > 0.5 && !(cs.a > 0.0);
          if (!(cs.a > 0.0)) continue;
          const vec3 c = shadeSample(o + t * d, texB, cs.rgb, d, onSurface && s == 0, startNormal.xyz);
          const float alpha = stepAlpha(cs.a * ds);
          colour += T * alpha * c;
          T *= 1.0 - alpha;
          if (!(T > ray.viewport.w)) break;  // early ray termination; later draws see T and stop
        }
        if (!(T > ray.viewport.w)) break;
      }
    }
  }
  imageStore(uBrickAccum, px, vec4(colour, T));
  outColour = vec4(0.0);  // masked off: the finish draw writes the image
}
